#include "app/run_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>

#include "common/archive.hpp"
#include "common/constants.hpp"
#include "common/error.hpp"
#include "common/text.hpp"
#include "dem/checkpoint.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/vtk.hpp"
#include "io/xdmf.hpp"

namespace rd::app {

namespace fs = std::filesystem;

namespace {
/// "0=quartz,1=calcite,..." for the mineral and cement code datasets.
std::string mineral_codes(const std::vector<std::string>& table) {
  std::vector<std::string> c;
  for (std::size_t k = 0; k < table.size(); ++k) c.push_back(fmt::format("{}={}", k, table[k]));
  return join(c, ",");
}

/// The walls of `engine` as quadrilaterals (Snapshot::wall_*).
void capture_walls(const dem::DemEngine& engine, Snapshot& s) {
  const auto& p = engine.particles();
  if (p.size() == 0) return;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (Eigen::Index i = 0; i < p.radius.size(); ++i) {
    lo = lo.cwiseMin(p.x.col(i) - Eigen::Vector3d::Constant(p.radius[i]));
    hi = hi.cwiseMax(p.x.col(i) + Eigen::Vector3d::Constant(p.radius[i]));
  }
  auto quad = [&](const std::array<Eigen::Vector3d, 4>& c, double stress, std::int64_t kind) {
    const auto first = static_cast<std::int64_t>(s.wall_position.size() / 3);
    for (const auto& v : c)
      for (int k = 0; k < 3; ++k) s.wall_position.push_back(v[k]);
    for (std::int64_t k = 0; k < 4; ++k) s.wall_connectivity.push_back(first + k);
    s.wall_stress.push_back(stress);
    s.wall_kind.push_back(kind);
  };
  for (const auto& w : engine.walls()) {
    // Axis-aligned walls (every wall the sample builder makes) span the particles' extent.
    int a = -1;
    for (int k = 0; k < 3; ++k)
      if (std::fabs(w.normal[k]) > 0.999) a = k;
    if (a < 0) continue;
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    std::array<Eigen::Vector3d, 4> q;
    for (int k = 0; k < 4; ++k) {
      q[static_cast<std::size_t>(k)][a] = w.point[a];
      q[static_cast<std::size_t>(k)][b] = (k == 1 || k == 2) ? hi[b] : lo[b];
      q[static_cast<std::size_t>(k)][c] = k >= 2 ? hi[c] : lo[c];
    }
    quad(q, w.stress, 0);
  }
  if (const dem::CylinderWall* cy = engine.cylinder()) {
    const double dth = 2.0 * kPi / cy->n_theta, dz = (cy->z_hi - cy->z_lo) / cy->n_z;
    for (int iz = 0; iz < cy->n_z; ++iz)
      for (int it = 0; it < cy->n_theta; ++it) {
        const auto k = static_cast<std::size_t>(iz * cy->n_theta + it);
        const double r = cy->radius[k], z0 = cy->z_lo + iz * dz, z1 = z0 + dz;
        const double t0 = it * dth, t1 = t0 + dth;
        auto at = [&](double t, double z) { return Eigen::Vector3d(cy->cx + r * std::cos(t), cy->cy + r * std::sin(t), z); };
        quad({at(t0, z0), at(t1, z0), at(t1, z1), at(t0, z1)}, cy->stress[k], 1);
      }
  }
}
}  // namespace

Snapshot capture(const dem::DemEngine& engine, const std::string& specimen, const std::string& detail) {
  const auto& p = engine.particles();
  const auto& b = engine.bonds();
  Snapshot s;
  s.time = engine.time();
  s.specimen = specimen;
  s.label = specimen + " " + detail;
  capture_walls(engine, s);
  const std::size_t n = p.size();
  s.position.resize(3 * n);
  s.velocity.resize(3 * n);
  s.force.resize(3 * n);
  s.radius.resize(n);
  s.id.resize(n);
  s.mineral.resize(n);
  s.minerals = engine.params().minerals;
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (int k = 0; k < 3; ++k) {
      s.position[3 * i + static_cast<std::size_t>(k)] = p.x(k, ii);
      s.velocity[3 * i + static_cast<std::size_t>(k)] = p.v(k, ii);
      s.force[3 * i + static_cast<std::size_t>(k)] = p.f(k, ii);
    }
    s.radius[i] = p.radius[ii];
    s.id[i] = p.id[i];
    s.mineral[i] = static_cast<std::int64_t>(p.mineral[i]);
  }
  const std::size_t m = b.size();
  const auto& bf = engine.bond_forces();
  for (std::size_t k = 0; k < m; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    s.connectivity.push_back(b.i[k]);
    s.connectivity.push_back(b.j[k]);
    s.bond_id.push_back(b.id[k]);
    s.cement.push_back(static_cast<std::int64_t>(b.cement[k]));
    s.bond_radius.push_back(b.radius[kk]);
    s.bond_normal_force.push_back(b.fn[kk]);
    for (int c = 0; c < 3; ++c) s.bond_force.push_back(kk < bf.cols() ? bf(c, kk) : 0.0);
  }
  return s;
}

RunOutput::RunOutput(fs::path dir, nlohmann::json config, nlohmann::json provenance)
    : dir_(std::move(dir)), config_(std::move(config)), provenance_(std::move(provenance)) {
  io::ensure_dir(dir_ / "histories");
}

io::Table& RunOutput::history(const std::string& name, const std::vector<std::string>& columns) {
  auto it = histories_.find(name);
  if (it == histories_.end()) it = histories_.emplace(name, io::Table(columns)).first;
  return it->second;
}

void RunOutput::write(bool complete) {
  const fs::path target = dir_ / "run.h5";
  const fs::path tmp = io::temp_path(target);
  {
    io::H5Writer h(tmp.string());
    h.write_text("/config", config_.dump(2));
    h.write_text("/provenance", provenance_.dump(2));
    h.attribute("/", "status", complete ? "complete" : "partial");
    h.attribute("/", "git_commit", provenance_.value("git_commit", "unknown"));
    h.group("/histories");
    for (const auto& [name, t] : histories_) {
      const std::string g = "/histories/" + name;
      h.group(g);
      h.attribute(g, "columns", join(t.columns, ","));
      for (std::size_t c = 0; c < t.columns.size(); ++c) {
        const std::string d = g + "/" + t.columns[c];
        if (io::is_count_column(t.columns[c])) {
          std::vector<std::int64_t> n(t.data[c].size());
          for (std::size_t r = 0; r < n.size(); ++r) n[r] = static_cast<std::int64_t>(std::llround(t.data[c][r]));
          h.write(d, n);
        } else {
          h.write(d, t.data[c]);
        }
        h.attribute(d, "units", io::unit_of_column(t.columns[c]));
      }
    }
    h.group("/snapshots");
    std::vector<std::pair<std::string, io::XdmfSnapshot>> xs;  // (specimen, snapshot)
    for (std::size_t k = 0; k < snapshots_.size(); ++k) {
      const Snapshot& s = snapshots_[k];
      const std::string g = fmt::format("/snapshots/{:04d}", k);
      h.group(g);
      h.attribute(g, "t_s", s.time);
      h.attribute(g, "label", s.label);
      h.write(g + "/particles/position", s.position, 3);
      h.write(g + "/particles/velocity", s.velocity, 3);
      h.write(g + "/particles/force", s.force, 3);
      h.write(g + "/particles/radius", s.radius);
      h.write(g + "/particles/id", s.id);
      h.write(g + "/particles/mineral", s.mineral);
      h.write(g + "/bonds/connectivity", s.connectivity, 2);
      h.write(g + "/bonds/id", s.bond_id);
      h.write(g + "/bonds/cement", s.cement);
      h.write(g + "/bonds/radius", s.bond_radius);
      h.write(g + "/bonds/normal_force", s.bond_normal_force);
      h.write(g + "/bonds/force", s.bond_force, 3);
      h.write(g + "/walls/position", s.wall_position, 3);
      h.write(g + "/walls/connectivity", s.wall_connectivity, 4);
      h.write(g + "/walls/stress", s.wall_stress);
      h.write(g + "/walls/kind", s.wall_kind);
      h.attribute(g + "/walls/kind", "codes", "0=planar wall (platen or box wall),1=cylinder segment");
      h.attribute(g + "/particles/mineral", "codes", mineral_codes(s.minerals));
      h.attribute(g + "/bonds/cement", "codes", mineral_codes(s.minerals));
      h.attribute(g, "specimen", s.specimen);
      // One vertex cell per particle (XDMF Polyvertex with explicit connectivity): without it the
      // Xdmf3 readers of ParaView give 0 cells and draw nothing as Points.
      std::vector<std::int64_t> vertices(s.radius.size());
      for (std::size_t v = 0; v < vertices.size(); ++v) vertices[v] = static_cast<std::int64_t>(v);
      h.write(g + "/particles/connectivity", vertices);
      // Units of every dataset (SI; "-" for counts, codes and ids).
      for (const auto& [name, unit] : std::vector<std::pair<std::string, std::string>>{
               {"particles/position", "m"}, {"particles/velocity", "m/s"}, {"particles/force", "N"},
               {"particles/radius", "m"}, {"particles/id", "-"}, {"particles/mineral", "-"},
               {"particles/connectivity", "-"}, {"bonds/connectivity", "-"}, {"bonds/id", "-"},
               {"bonds/cement", "-"}, {"bonds/radius", "m"}, {"bonds/normal_force", "N"}, {"bonds/force", "N"},
               {"walls/position", "m"}, {"walls/connectivity", "-"}, {"walls/stress", "Pa"}, {"walls/kind", "-"}})
        h.attribute(g + "/" + name, "units", unit);
      io::XdmfSnapshot x;
      x.time = s.time;
      x.group = g;
      x.particles = s.radius.size();
      x.bonds = s.bond_radius.size();
      x.walls = s.wall_stress.size();
      x.wall_attributes = {{"stress", g + "/walls/stress", 1, false}, {"kind", g + "/walls/kind", 1, true}};
      x.particle_attributes = {{"radius", g + "/particles/radius", 1, false},
                               {"velocity", g + "/particles/velocity", 3, false},
                               {"force", g + "/particles/force", 3, false},
                               {"mineral", g + "/particles/mineral", 1, true},
                               {"id", g + "/particles/id", 1, true}};
      x.bond_attributes = {{"radius", g + "/bonds/radius", 1, false},
                           {"normal_force", g + "/bonds/normal_force", 1, false},
                           {"force", g + "/bonds/force", 3, false},
                           {"cement", g + "/bonds/cement", 1, true}};
      xs.emplace_back(s.specimen, x);
    }
    // Bond-break events.
    const std::string e = "/events/bond_breaks";
    h.group(e);
    std::vector<std::int64_t> bid, pi, pj, cause, test;
    std::vector<double> t, pos;
    for (const auto& [k, list] : events_) {
      for (const auto& ev : list) {
        test.push_back(k);
        bid.push_back(ev.bond_id);
        pi.push_back(ev.particle_i);
        pj.push_back(ev.particle_j);
        cause.push_back(static_cast<std::int64_t>(ev.cause));
        t.push_back(ev.time);
        for (int c = 0; c < 3; ++c) pos.push_back(ev.position[c]);
      }
    }
    h.write(e + "/bond_id", bid);
    h.write(e + "/particle_i", pi);
    h.write(e + "/particle_j", pj);
    h.write(e + "/t_s", t);
    h.write(e + "/position_m", pos, 3);
    h.write(e + "/cause", cause);
    h.write(e + "/test", test);
    h.attribute(e, "cause_names", "0=tension,1=shear,2=dissolved,3=removed");
    h.attribute(e, "test", "index of the test in the series (summary.json triaxial[i])");
    for (const auto& [name, pf] : points_) {
      const std::string g = "/" + name;
      h.group(g);
      h.attribute(g, "t_s", pf.time);
      const std::size_t n = pf.position.size() / 3;
      h.write(g + "/position", pf.position, 3);
      h.attribute(g + "/position", "units", "m");
      std::vector<std::int64_t> conn(n);
      for (std::size_t k = 0; k < n; ++k) conn[k] = static_cast<std::int64_t>(k);
      h.write(g + "/connectivity", conn);
      std::vector<io::XdmfAttribute> attrs;
      for (const auto& f : pf.fields) {
        h.write(g + "/" + f.name, f.values);
        h.attribute(g + "/" + f.name, "units", f.unit);
        attrs.push_back({f.name, g + "/" + f.name, 1, false});
      }
      io::write_text_atomic(dir_ / (name + ".xdmf"), io::xdmf_points_text("run.h5", name, g, n, pf.time, attrs));
    }
    for (const auto& [path, d] : datasets_) {
      const auto slash = path.rfind('/');
      if (slash != std::string::npos && slash > 0) h.group(path.substr(0, slash));
      h.write(path, d.first);
      h.attribute(path, "units", d.second);
    }
    h.close();
    // One time series per specimen (a triaxial series runs several on copies of one sample, with
    // overlapping times): the first specimen's in run.xdmf (and particles/bonds/walls.xdmf), each
    // specimen's in its own files when there are several.
    std::vector<std::string> specimens;
    for (const auto& [sp, x] : xs)
      if (std::find(specimens.begin(), specimens.end(), sp) == specimens.end()) specimens.push_back(sp);
    auto of = [&](const std::string& sp) {
      std::vector<io::XdmfSnapshot> list;
      for (const auto& [name, x] : xs)
        if (name == sp) list.push_back(x);
      return list;
    };
    auto write_set = [&](const std::string& prefix, const std::vector<io::XdmfSnapshot>& list) {
      io::write_text_atomic(dir_ / (prefix.empty() ? std::string("run.xdmf") : prefix.substr(0, prefix.size() - 1) + ".xdmf"),
                            io::xdmf_text("run.h5", list));
      io::write_text_atomic(dir_ / (prefix + "particles.xdmf"), io::xdmf_text("run.h5", list, io::XdmfGrids::kParticles));
      io::write_text_atomic(dir_ / (prefix + "bonds.xdmf"), io::xdmf_text("run.h5", list, io::XdmfGrids::kBonds));
      io::write_text_atomic(dir_ / (prefix + "walls.xdmf"), io::xdmf_text("run.h5", list, io::XdmfGrids::kWalls));
    };
    write_set("", of(specimens.empty() ? std::string() : specimens.front()));
    if (specimens.size() > 1)
      for (const auto& sp : specimens) write_set(sp + "_", of(sp));
  }
  io::commit(tmp, target);
  for (const auto& [name, t] : histories_) io::write_text_atomic(dir_ / "histories" / (name + ".csv"), io::to_csv(t));
  if (vtp_) write_vtp();
}

void RunOutput::write_vtp() const {
  // Every snapshot's dump is written (again, atomically: a rewrite of the same snapshot gives the
  // same bytes) and each specimen's collection lists its snapshots in time order.
  io::ensure_dir(dir_ / "vtp");
  std::map<std::string, std::vector<io::PvdEntry>> series;
  for (std::size_t k = 0; k < snapshots_.size(); ++k) {
    const Snapshot& s = snapshots_[k];
    const std::string file = fmt::format("vtp/{}_{:04d}.vtp", s.specimen, k);
    std::vector<double> mineral(s.mineral.begin(), s.mineral.end()), id(s.id.begin(), s.id.end());
    const std::vector<io::VtkArray> arrays = {{"radius", 1, s.radius},     {"velocity", 3, s.velocity},
                                              {"force", 3, s.force},       {"mineral", 1, mineral},
                                              {"id", 1, id}};
    if (!fs::exists(dir_ / file))
      io::write_text_atomic(dir_ / file, io::vtp_points_text(s.radius.size(), s.position, arrays));
    auto& list = series[s.specimen];
    if (!list.empty() && list.back().time == s.time) list.pop_back();  // one dataset per time (the later)
    list.push_back({s.time, file});
  }
  for (const auto& [specimen, list] : series) io::write_text_atomic(dir_ / (specimen + ".pvd"), io::pvd_text(list));
}

void RunOutput::set_input_warnings(const std::vector<std::string>& warnings, bool quiet) {
  input_warnings_ = warnings;
  if (!quiet)
    for (const auto& w : warnings) fmt::print(stderr, "reactdem: warning: {}\n", w);
}

void RunOutput::write_summary(nlohmann::json summary) const {
  if (!input_warnings_.empty()) summary["input_warnings"] = input_warnings_;
  summary["provenance"] = provenance_;
  summary["effective_config"] = config_;
  io::write_text_atomic(dir_ / "summary.json", summary.dump(2) + "\n");
}

template <class A, class O> void io_output(A& a, O& o) {
  // Maps go as a count and (key, value) entries in key order; the reader rebuilds them.
  auto map_io = [&](const char* what, auto& m, auto&& entry) {
    std::uint64_t n = m.size();
    a.io(what, n);
    if constexpr (A::reading) {
      if (n > a.in.size() - a.pos) a.fail(what, "a count past the end");
      for (std::uint64_t k = 0; k < n; ++k) {
        typename std::remove_reference_t<decltype(m)>::key_type key{};
        a.io("key", key);
        entry(m[key]);
      }
    } else {
      for (auto& [key, value] : m) {
        a.io("key", key);
        entry(value);
      }
    }
  };
  map_io("histories", o.histories_, [&](auto& t) {
    a.io("columns", t.columns);
    a.count("data", t.data);
    for (auto& c : t.data) a.io("column", c);
  });
  a.count("snapshots", o.snapshots_);
  for (auto& s : o.snapshots_) {
    a.io("time", s.time);
    a.io("specimen", s.specimen);
    a.io("label", s.label);
    a.io("position", s.position);
    a.io("velocity", s.velocity);
    a.io("force", s.force);
    a.io("radius", s.radius);
    a.io("id", s.id);
    a.io("mineral", s.mineral);
    a.io("connectivity", s.connectivity);
    a.io("bond_id", s.bond_id);
    a.io("cement", s.cement);
    a.io("bond_radius", s.bond_radius);
    a.io("bond_normal_force", s.bond_normal_force);
    a.io("bond_force", s.bond_force);
    a.io("wall_position", s.wall_position);
    a.io("wall_connectivity", s.wall_connectivity);
    a.io("wall_stress", s.wall_stress);
    a.io("wall_kind", s.wall_kind);
    a.io("minerals", s.minerals);
  }
  map_io("events", o.events_, [&](auto& list) {
    a.count("count", list);
    for (auto& e : list) dem::io_event(a, e);
  });
  map_io("points", o.points_, [&](auto& p) {
    a.io("name", p.name);
    a.io("time", p.time);
    a.io("position", p.position);
    a.count("fields", p.fields);
    for (auto& f : p.fields) {
      a.io("name", f.name);
      a.io("unit", f.unit);
      a.io("values", f.values);
    }
  });
  map_io("datasets", o.datasets_, [&](auto& d) {
    a.io("values", d.first);
    a.io("unit", d.second);
  });
}

std::vector<char> RunOutput::save() const {
  return archive_bytes("RDRUNOUTPUT2", [&](ArchiveWriter& w) { io_output(w, *this); });
}

void RunOutput::load(const std::vector<char>& bytes) {
  RunOutput o(dir_, config_, provenance_);
  read_archive(bytes, "RDRUNOUTPUT2", "reactdem run-output checkpoint of format 2", "start the run again with --overwrite",
               [&](ArchiveReader& r) { io_output(r, o); });
  histories_ = std::move(o.histories_);
  snapshots_ = std::move(o.snapshots_);
  events_ = std::move(o.events_);
  points_ = std::move(o.points_);
  datasets_ = std::move(o.datasets_);
}

io::Table read_history(const std::string& h5file, const std::string& name) {
  io::H5Reader r(h5file);
  if (!r.exists("/histories/" + name)) {
    const auto names = r.exists("/histories") ? r.members("/histories") : std::vector<std::string>{};
    throw InputError(fmt::format("{}: no history '{}'{}; histories in this file: {}", h5file, name,
                                 did_you_mean(name, names), names.empty() ? "none" : join(names)));
  }
  const std::string g = "/histories/" + name;
  const std::vector<std::string> cols = split(r.attribute(g, "columns"), ',');
  io::Table t(cols);
  for (std::size_t k = 0; k < cols.size(); ++k) {
    if (!r.exists(g + "/" + cols[k]))
      throw IoError(fmt::format("{}: history '{}' lists column '{}' but has no such dataset (a damaged file)", h5file,
                                name, cols[k]));
    t.data[k] = r.read_doubles(g + "/" + cols[k]);
    if (t.data[k].size() != t.data[0].size())
      throw IoError(fmt::format("{}: history '{}': column '{}' has {} rows, '{}' has {} (a damaged file)", h5file, name,
                                cols[k], t.data[k].size(), cols[0], t.data[0].size()));
  }
  return t;
}

}  // namespace rd::app
