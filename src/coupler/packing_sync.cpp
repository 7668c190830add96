#include "coupler/packing_sync.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/error.hpp"

namespace rd::coupler {

pore::Packing packing_from_engine(const dem::DemEngine& e) {
  const auto& P = e.particles();
  const auto& B = e.bonds();
  pore::Packing p;
  const auto n = static_cast<Eigen::Index>(P.size());
  p.centre = P.x.leftCols(n);
  p.radius = P.radius.head(n);
  p.id = P.id;
  for (std::size_t b = 0; b < B.size(); ++b) {
    p.bond_id.push_back(B.id[b]);
    p.bond_i.push_back(B.i[b]);
    p.bond_j.push_back(B.j[b]);
  }
  p.bond_radius = B.radius.head(static_cast<Eigen::Index>(B.size()));
  p.mineral_names = e.params().minerals;
  for (auto m : P.mineral) p.grain_mineral.push_back(static_cast<std::int32_t>(m));
  for (auto m : B.cement) p.bond_mineral.push_back(static_cast<std::int32_t>(m));
  SampleWalls w = walls_from_engine(e);
  p.box = w.box;
  p.region = std::move(w.region);
  return p;
}

SampleWalls walls_from_engine(const dem::DemEngine& e) {
  SampleWalls out;
  double zlo = NAN, zhi = NAN;
  pore::Box box;
  int found = 0;
  for (const auto& w : e.walls()) {
    // The wall's normal points into the sample.
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (std::abs(std::abs(w.normal[a]) - 1.0) < 1e-12) axis = a;
    if (axis < 0) throw InputError(fmt::format("wall '{}' is not normal to an axis: the pore network needs a box or a cylinder", w.name));
    if (w.normal[axis] > 0) box.lo[axis] = w.point[axis];
    else box.hi[axis] = w.point[axis];
    if (axis == 2) (w.normal[axis] > 0 ? zlo : zhi) = w.point[axis];
    ++found;
  }
  if (const auto* c = e.cylinder()) {
    if (std::isnan(zlo) || std::isnan(zhi)) throw InputError("a cylindrical sample needs its two platens for a pore network");
    const int sides = std::max(48, 4 * c->n_theta);
    out.region = pore::Region::cylinder(c->cx, c->cy, c->mean_radius(), zlo, zhi, sides);
    out.box.lo = out.region.lo;
    out.box.hi = out.region.hi;
  } else {
    if (found != 6) throw InputError(fmt::format("the sample has {} planar walls and no cylinder: the pore network needs a box or a cylinder", found));
    out.box = box;
    out.region = pore::Region::from_box(box);
  }
  return out;
}

}  // namespace rd::coupler
