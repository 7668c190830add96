#include "app/sample_file.hpp"

#include <fmt/format.h>

#include <unordered_map>

#include "common/error.hpp"
#include "common/text.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"

namespace rd::app {

void save_sample(const dem::DemEngine& e, const std::string& filename, const nlohmann::json& config,
                 const nlohmann::json& provenance) {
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
    h.close();
  }
  io::commit(tmp, filename);
}

std::size_t load_sample(dem::DemEngine& e, const std::string& filename, bool with_bonds) {
  if (e.particles().size() != 0) throw ModelError("load_sample needs an empty engine");
  io::H5Reader r(filename);
  if (!r.exists("/particles/position") || !r.exists("/walls/point"))
    throw InputError(fmt::format("{}: not a reactdem sample file (no /particles or /walls); make one with "
                                 "'reactdem sample SCENARIO.yaml'",
                                 filename));
  const auto x = r.read_doubles("/particles/position");
  const auto rad = r.read_doubles("/particles/radius");
  const auto ids = r.read_doubles("/particles/id");
  const auto min = r.read_doubles("/particles/mineral");
  std::unordered_map<std::int64_t, std::size_t> slot;
  for (std::size_t i = 0; i < rad.size(); ++i) {
    e.add_particle(Eigen::Vector3d(x[3 * i], x[3 * i + 1], x[3 * i + 2]), rad[i], static_cast<dem::Mineral>(min[i]));
    slot[static_cast<std::int64_t>(ids[i])] = i;
  }
  const auto pts = r.read_doubles("/walls/point"), nrm = r.read_doubles("/walls/normal");
  const auto names = split(r.attribute("/walls", "names"), ',');
  for (std::size_t w = 0; w * 3 < pts.size(); ++w) {
    dem::PlanarWall pw;
    pw.name = w < names.size() ? names[w] : "";
    pw.point = Eigen::Vector3d(pts[3 * w], pts[3 * w + 1], pts[3 * w + 2]);
    pw.normal = Eigen::Vector3d(nrm[3 * w], nrm[3 * w + 1], nrm[3 * w + 2]);
    e.add_wall(pw);
  }
  if (r.exists("/cylinder/radius")) {
    const auto g = r.read_doubles("/cylinder/geometry");
    dem::CylinderWall c;
    c.init(0.0, static_cast<int>(g[2]), static_cast<int>(g[3]));
    c.radius = r.read_doubles("/cylinder/radius");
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
  for (std::size_t k = 0; k < rb.size(); ++k) {
    const auto a = slot.find(static_cast<std::int64_t>(pair[2 * k])), b = slot.find(static_cast<std::int64_t>(pair[2 * k + 1]));
    if (a == slot.end() || b == slot.end())
      throw InputError(fmt::format("{}: bond {} joins a particle id that is not in the file (corrupt sample)", filename, k));
    e.add_bond(a->second, b->second, static_cast<dem::Mineral>(cem[k]), sc[k], tc[k], rb[k], rb0[k]);
  }
  return rb.size();
}

}  // namespace rd::app
