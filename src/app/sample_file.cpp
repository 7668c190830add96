#include "app/sample_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <unordered_map>

#include "common/error.hpp"
#include "common/text.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "dem/checkpoint.hpp"

namespace rd::app {

void save_sample(const dem::DemEngine& e, const std::string& filename, const nlohmann::json& config,
                 const nlohmann::json& provenance, const SampleState* state) {
  const auto tmp = io::temp_path(filename);
  {
    io::H5Writer h(tmp.string());
    h.attribute("/", "format", "reactdem sample 1");
    h.write_text("/config", config.dump(2));
    h.write_text("/provenance", provenance.dump(2));
    const auto& p = e.particles();
    const std::size_t n = p.size();
    std::vector<double> x(3 * n), r(n);
    std::vector<std::int64_t> id(n), mineral(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      for (int k = 0; k < 3; ++k) x[3 * i + static_cast<std::size_t>(k)] = p.x(k, ii);
      r[i] = p.radius[ii];
      id[i] = p.id[i];
      mineral[i] = static_cast<std::int64_t>(p.mineral[i]);
    }
    h.write("/particles/id", id);
    h.write("/particles/position", x, 3);
    h.write("/particles/radius", r);
    h.write("/particles/mineral", mineral);
    h.write_text("/particles/mineral_names", join(e.params().minerals, ","));
    std::vector<double> pts, nrm;
    std::vector<std::string> names;
    for (const auto& w : e.walls()) {
      for (int k = 0; k < 3; ++k) {
        pts.push_back(w.point[k]);
        nrm.push_back(w.normal[k]);
      }
      names.push_back(w.name);
    }
    h.write("/walls/point", pts, 3);
    h.write("/walls/normal", nrm, 3);
    h.attribute("/walls", "names", join(names, ","));
    if (const dem::CylinderWall* c = e.cylinder()) {
      h.write("/cylinder/radius", c->radius);
      h.write("/cylinder/geometry", std::vector<double>{c->cx, c->cy, static_cast<double>(c->n_z),
                                                        static_cast<double>(c->n_theta), c->z_lo, c->z_hi});
    }
    const auto& b = e.bonds();
    std::vector<std::int64_t> pair, cement;
    std::vector<double> rb, rb0, sc, tc;
    for (std::size_t k = 0; k < b.size(); ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      pair.push_back(p.id[static_cast<std::size_t>(b.i[k])]);
      pair.push_back(p.id[static_cast<std::size_t>(b.j[k])]);
      cement.push_back(static_cast<std::int64_t>(b.cement[k]));
      rb.push_back(b.radius[kk]);
      rb0.push_back(b.radius0[kk]);
      sc.push_back(b.sigma_c[kk]);
      tc.push_back(b.tau_c[kk]);
    }
    h.write("/bonds/particle_ids", pair, 2);
    h.write("/bonds/cement", cement);
    h.write("/bonds/radius", rb);
    h.write("/bonds/radius0", rb0);
    h.write("/bonds/tensile_strength", sc);
    h.write("/bonds/shear_strength", tc);
    if (state != nullptr && !state->rng_bonded.empty()) {  // empty: a sample that was read, not built
      const std::vector<char> bonded = e.checkpoint();
      h.write_bytes("/state/bonded", bonded);
      h.write_bytes("/state/unbonded", state->unbonded.empty() ? bonded : state->unbonded);
      h.attribute("/state", "rng_unbonded", state->rng_unbonded);
      h.attribute("/state", "rng_bonded", state->rng_bonded);
      h.attribute("/state", "format", fmt::format("reactdem DEM checkpoint {}", dem::kCheckpointVersion));
    }
    h.close();
  }
  io::commit(tmp, filename);
}

namespace {
/// The file's mineral table: /particles/mineral_names, or the default table for files written
/// before tables existed.
std::vector<std::string> file_minerals(const io::H5Reader& r) {
  return r.exists("/particles/mineral_names") ? split(r.read_text("/particles/mineral_names"), ',') : dem::default_mineral_names();
}

/// The readable arrays of the file into `e` (validated: shapes, finiteness, ranges, ids).
std::size_t load_arrays(dem::DemEngine& e, const io::H5Reader& r, const std::string& filename, bool with_bonds) {
  if (!r.exists("/particles/position") || !r.exists("/walls/point"))
    throw InputError(fmt::format("{}: not a reactdem sample file (no /particles or /walls); make one with "
                                 "'reactdem sample SCENARIO.yaml'",
                                 filename));
  // Every dataset is checked for shape, finiteness and range before it reaches the engine: a file
  // that disagrees with itself gets a located error, never a crash or an endless loop.
  auto need = [&](bool ok, const std::string& path, const std::string& what) {
    if (!ok) throw InputError(fmt::format("{}: {}: {} (a corrupt or foreign sample file)", filename, path, what));
  };
  auto finite = [](const std::vector<double>& v) {
    for (double d : v)
      if (!std::isfinite(d)) return false;
    return true;
  };
  // Codes are ids into the file's table; each becomes its name's id in the engine's table.
  const std::vector<std::string> table = file_minerals(r);
  const std::vector<std::string>& mine = e.params().minerals;
  const auto kMineralCodes = static_cast<double>(table.size());
  auto codes_ok = [&](const std::vector<double>& v) {
    for (double d : v)
      if (!(d >= 0 && d < kMineralCodes && d == std::floor(d))) return false;
    return true;
  };
  auto engine_id = [&](double code, const char* what) {
    const std::string& name = table[static_cast<std::size_t>(code)];
    const auto it = std::find(mine.begin(), mine.end(), name);
    if (it == mine.end())
      throw InputError(fmt::format("{}: the sample holds {} of '{}', which the scenario's mineral table (dem.minerals: [{}]) "
                                   "lacks; add '{}' to dem.minerals",
                                   filename, what, name, join(mine, ", "), name));
    return static_cast<dem::MineralId>(it - mine.begin());
  };
  const auto x = r.read_doubles("/particles/position");
  const auto rad = r.read_doubles("/particles/radius");
  const auto ids = r.read_doubles("/particles/id");
  const auto min = r.read_doubles("/particles/mineral");
  const std::size_t np = rad.size();
  need(np > 0, "/particles/radius", "no particles");
  need(x.size() == 3 * np, "/particles/position", fmt::format("{} values for {} particles (3 each)", x.size(), np));
  need(ids.size() == np, "/particles/id", fmt::format("{} ids for {} particles", ids.size(), np));
  need(min.size() == np, "/particles/mineral", fmt::format("{} codes for {} particles", min.size(), np));
  need(finite(x), "/particles/position", "a value is not finite");
  for (double v : rad) need(std::isfinite(v) && v > 0, "/particles/radius", fmt::format("radius {:g} m", v));
  need(codes_ok(min), "/particles/mineral", fmt::format("a code outside 0-{} ({})", kMineralCodes - 1, join(table, ", ")));
  std::unordered_map<std::int64_t, std::size_t> slot;
  for (std::size_t i = 0; i < np; ++i)
    need(slot.emplace(static_cast<std::int64_t>(ids[i]), i).second, "/particles/id", fmt::format("id {:g} appears twice", ids[i]));
  slot.clear();
  for (std::size_t i = 0; i < rad.size(); ++i) {
    e.add_particle(Eigen::Vector3d(x[3 * i], x[3 * i + 1], x[3 * i + 2]), rad[i], engine_id(min[i], "grains"));
    slot[static_cast<std::int64_t>(ids[i])] = i;
  }
  const auto pts = r.read_doubles("/walls/point"), nrm = r.read_doubles("/walls/normal");
  const auto names = split(r.attribute("/walls", "names"), ',');
  need(pts.size() % 3 == 0 && nrm.size() == pts.size(), "/walls/normal",
       fmt::format("{} point and {} normal values (3 per wall each)", pts.size(), nrm.size()));
  need(names.size() == pts.size() / 3, "/walls@names", fmt::format("{} names for {} walls", names.size(), pts.size() / 3));
  need(finite(pts) && finite(nrm), "/walls", "a value is not finite");
  for (std::size_t w = 0; w * 3 < nrm.size(); ++w)
    need(std::abs(std::hypot(nrm[3 * w], nrm[3 * w + 1], nrm[3 * w + 2]) - 1.0) < 1e-6, "/walls/normal",
         fmt::format("wall {} has a normal of length {:g}, not 1", w, std::hypot(nrm[3 * w], nrm[3 * w + 1], nrm[3 * w + 2])));
  for (std::size_t w = 0; w * 3 < pts.size(); ++w) {
    dem::PlanarWall pw;
    pw.name = w < names.size() ? names[w] : "";
    pw.role = dem::role_named(pw.name);  // the builder names each wall after its role
    pw.point = Eigen::Vector3d(pts[3 * w], pts[3 * w + 1], pts[3 * w + 2]);
    pw.normal = Eigen::Vector3d(nrm[3 * w], nrm[3 * w + 1], nrm[3 * w + 2]);
    e.add_wall(pw);
  }
  if (r.exists("/cylinder/radius")) {
    const auto g = r.read_doubles("/cylinder/geometry");
    need(g.size() == 6 && finite(g), "/cylinder/geometry", fmt::format("{} values (cx, cy, n_z, n_theta, z_lo, z_hi)", g.size()));
    // At most 10,000 segments each way: far beyond any servo cylinder, small enough to allocate.
    need(g[2] >= 1 && g[2] <= 1e4 && g[3] >= 1 && g[3] <= 1e4 && g[2] == std::floor(g[2]) && g[3] == std::floor(g[3]),
         "/cylinder/geometry", fmt::format("segment counts {:g} x {:g} (whole numbers 1-10000)", g[2], g[3]));
    need(g[5] > g[4], "/cylinder/geometry", fmt::format("z_hi {:g} m is not above z_lo {:g} m", g[5], g[4]));
    dem::CylinderWall c;
    c.init(0.0, static_cast<int>(g[2]), static_cast<int>(g[3]));
    const auto cr = r.read_doubles("/cylinder/radius");
    need(cr.size() == c.radius.size(), "/cylinder/radius", fmt::format("{} radii for {} segments", cr.size(), c.radius.size()));
    for (double v : cr) need(std::isfinite(v) && v > 0, "/cylinder/radius", fmt::format("radius {:g} m", v));
    c.radius = cr;
    c.cx = g[0];
    c.cy = g[1];
    c.z_lo = g[4];
    c.z_hi = g[5];
    c.rigid = true;
    e.set_cylinder(c);
  }
  if (!with_bonds) return 0;
  const auto pair = r.read_doubles("/bonds/particle_ids"), cem = r.read_doubles("/bonds/cement");
  const auto rb = r.read_doubles("/bonds/radius"), rb0 = r.read_doubles("/bonds/radius0");
  const auto sc = r.read_doubles("/bonds/tensile_strength"), tc = r.read_doubles("/bonds/shear_strength");
  const std::size_t nb = rb.size();
  need(pair.size() == 2 * nb, "/bonds/particle_ids", fmt::format("{} ids for {} bonds (2 each)", pair.size(), nb));
  need(cem.size() == nb && rb0.size() == nb && sc.size() == nb && tc.size() == nb, "/bonds",
       "cement, radius, radius0, tensile_strength and shear_strength differ in length");
  need(codes_ok(cem), "/bonds/cement", "a cement code outside the mineral codes");
  for (std::size_t k = 0; k < nb; ++k) {
    need(std::isfinite(rb[k]) && rb[k] >= 0 && std::isfinite(rb0[k]) && rb0[k] > 0, "/bonds/radius",
         fmt::format("bond {}: radius {:g} m, initial {:g} m", k, rb[k], rb0[k]));
    need(std::isfinite(sc[k]) && sc[k] >= 0 && std::isfinite(tc[k]) && tc[k] >= 0, "/bonds",
         fmt::format("bond {}: strengths {:g} / {:g} Pa", k, sc[k], tc[k]));
    need(pair[2 * k] != pair[2 * k + 1], "/bonds/particle_ids", fmt::format("bond {} joins particle {:g} to itself", k, pair[2 * k]));
  }
  for (std::size_t k = 0; k < rb.size(); ++k) {
    const auto a = slot.find(static_cast<std::int64_t>(pair[2 * k])), b = slot.find(static_cast<std::int64_t>(pair[2 * k + 1]));
    if (a == slot.end() || b == slot.end())
      throw InputError(fmt::format("{}: bond {} joins a particle id that is not in the file (corrupt sample)", filename, k));
    e.add_bond(a->second, b->second, engine_id(cem[k], "cement"), sc[k], tc[k], rb[k], rb0[k]);
  }
  return rb.size();
}

/// The same sample in both engines: particles (position, radius, mineral; `ids` of the file
/// against b's, a numbers its particles anew), walls and bonds.
bool same_sample(const dem::DemEngine& a, const dem::DemEngine& b, const std::vector<double>& ids) {
  const auto &pa = a.particles(), &pb = b.particles();
  if (pa.size() != pb.size() || a.bonds().size() != b.bonds().size() || a.walls().size() != b.walls().size()) return false;
  if (!(pa.x == pb.x) || !(pa.radius == pb.radius) || pa.mineral != pb.mineral || ids.size() != pb.size()) return false;
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (static_cast<double>(pb.id[i]) != ids[i]) return false;
  for (std::size_t w = 0; w < a.walls().size(); ++w)
    if (a.walls()[w].point != b.walls()[w].point || a.walls()[w].normal != b.walls()[w].normal) return false;
  const auto &ba = a.bonds(), &bb = b.bonds();
  // A bond's two ends are ordered by particle id, and a's ids are new: compare them unordered.
  for (std::size_t k = 0; k < ba.size(); ++k)
    if (std::minmax(ba.i[k], ba.j[k]) != std::minmax(bb.i[k], bb.j[k])) return false;
  return ba.radius == bb.radius && ba.sigma_c == bb.sigma_c && ba.tau_c == bb.tau_c && ba.cement == bb.cement;
}
}  // namespace

std::vector<std::string> sample_mineral_names(const std::string& filename) { return file_minerals(io::H5Reader(filename)); }

std::size_t load_sample(dem::DemEngine& e, const std::string& filename, bool with_bonds, std::mt19937_64* rng) {
  if (e.particles().size() != 0) throw ModelError("load_sample needs an empty engine");
  io::H5Reader r(filename);
  const std::size_t nb = load_arrays(e, r, filename, with_bonds);
  // The state image (sample_file.hpp): the exact engine, if it is the sample the arrays describe.
  const std::string image = with_bonds ? "/state/bonded" : "/state/unbonded";
  if (!r.exists(image)) return nb;
  dem::DemEngine exact(e.params());
  try {
    exact.restore(r.read_bytes(image));
  } catch (const InputError& err) {
    throw InputError(fmt::format("{}: {}: the state image is damaged ({}); remove /state from the file to use its "
                                 "arrays alone, or make the sample again",
                                 filename, image, err.what()));
  }
  exact.set_params(e.params());  // the engine's parameters, its mineral table matched by name
  if (!same_sample(e, exact, r.read_doubles("/particles/id"))) return nb;  // arrays edited after the save: they are what the user asked for
  e = std::move(exact);
  if (rng != nullptr) {
    std::istringstream in(r.attribute("/state", with_bonds ? "rng_bonded" : "rng_unbonded"));
    std::mt19937_64 g;
    in >> g;
    if (in.fail()) throw InputError(fmt::format("{}: /state: the random-number state is damaged; make the sample again", filename));
    *rng = g;
  }
  return nb;
}

}  // namespace rd::app
