// reactdem DEM: particle contacts with the planar walls and the segmented cylinder. The walls use
// the particle law's stiffness and damping with the particle mirrored (Rj = Ri), their own
// friction and no rolling resistance; geometry from wall_geometry.hpp. The candidates of each
// boundary are shared over the team (each writes its own slots); the wall totals are summed
// afterwards in candidate order, and the gather (gather.hpp) adds each particle's wall forces
// through the particle -> candidates index.
#include "common/buckets.hpp"
#include "dem/contact_kernel.hpp"
#include "dem/parallel.hpp"
#include "dem/rooms.hpp"
#include "dem/wall_geometry.hpp"

namespace rd::dem {
namespace {

template <class Law>
void boundary_forces_impl(DemState& s, const Law& particle_law) {
  typename Law::Prepared law = particle_law.prepare();  // walls: same stiffness and damping,
  law.mu = s.params.wall_friction;                      // their own friction, no rolling
  law.mu_roll = 0.0;
  const double dt = s.clock.dt;
  const bool lim = s.params.limit_damping;
  const ParticleStore& p = s.p;
  BoundaryState& bd = s.bnd;
  // One contact of particle i with a boundary moving at vw along the touch normal's frame: the
  // force on the wall, its normal part, the stiffness and the torque on the particle.
  auto contact = [&](WallContacts& wc, std::size_t c, std::int32_t i, const WallTouch& t, const Vec3& vw) {
    const auto cc = static_cast<Eigen::Index>(c);
    const double R = p.radius[i];
    const Vec3 ri = t.branch * t.n;
    const Vec3 wi = p.omega.col(i);
    const Vec3 vr = vw - (p.v.col(i) + wi.cross(ri));
    Vec3 us = wc.us.col(cc), ur = Vec3::Zero(), F, M;
    double kn;
    contact_kernel<false>(law, lim, R, R, R, s.dyn_mass(i), t.delta, t.n, vr, Vec3(-wi), dt, us, ur, F, M, kn);
    wc.us.col(cc) = us;
    wc.f.col(cc) = F;
    wc.kn[c] = kn;
    wc.fn[c] = F.dot(t.n);
    wc.torque.col(cc) = ri.cross(-F);
  };
  auto release = [](WallContacts& wc, std::size_t c) {
    const auto cc = static_cast<Eigen::Index>(c);
    wc.us.col(cc).setZero();
    wc.f.col(cc).setZero();
    wc.torque.col(cc).setZero();
    wc.kn[c] = 0.0;
    wc.fn[c] = 0.0;
  };
  for (std::size_t w = 0; w < bd.walls.size(); ++w) {
    const PlanarWall& wl = bd.walls[w];
    WallContacts& wc = bd.wall_contacts[w];
    const Vec3 vw = wl.current_velocity * wl.normal;
    team_for_nowait(static_cast<std::int64_t>(wc.cand.size()), [&](std::int64_t cs) {
      const auto c = static_cast<std::size_t>(cs);
      const std::int32_t i = wc.cand[c];
      const WallTouch t = plane_touch(wl, p.x.col(i), p.radius[i]);
      if (t.delta <= 0.0) release(wc, c);
      else contact(wc, c, i, t, vw);
    });
  }
  if (!bd.cylinder) return;
  const CylinderWall& cy = *bd.cylinder;
  WallContacts& wc = bd.cyl_contacts;
  team_for_nowait(static_cast<std::int64_t>(wc.cand.size()), [&](std::int64_t cs) {
    const auto c = static_cast<std::size_t>(cs);
    const std::int32_t i = wc.cand[c];
    const int seg = cylinder_segment(cy, p.x.col(i));
    wc.seg[c] = seg;
    const WallTouch t = cylinder_touch(cy, seg, p.x.col(i), p.radius[i]);
    if (t.delta <= 0.0) release(wc, c);
    else contact(wc, c, i, t, cy.velocity[static_cast<std::size_t>(seg)] * t.n);
  });
}

}  // namespace

void boundary_forces(DemState& s) {
  std::visit([&](const auto& law) { boundary_forces_impl(s, law); }, s.params.contact);
}

void sum_boundary_forces(DemState& s) {
  // Candidate order, touching candidates only: the sums do not depend on the thread count.
  BoundaryState& bd = s.bnd;
  for (std::size_t w = 0; w < bd.walls.size(); ++w) {
    const WallContacts& wc = bd.wall_contacts[w];
    double force = 0.0, stiff = 0.0;
    for (std::size_t c = 0; c < wc.cand.size(); ++c) {
      if (wc.kn[c] == 0.0) continue;
      force += wc.fn[c];
      stiff += wc.kn[c];
    }
    bd.walls[w].force = force;
    bd.walls[w].stiffness = stiff;
  }
  if (!bd.cylinder) return;
  CylinderWall& cy = *bd.cylinder;
  const WallContacts& wc = bd.cyl_contacts;
  std::fill(cy.force.begin(), cy.force.end(), 0.0);
  std::fill(cy.stiffness.begin(), cy.stiffness.end(), 0.0);
  for (std::size_t c = 0; c < wc.cand.size(); ++c) {
    if (wc.kn[c] == 0.0) continue;
    const auto k = static_cast<std::size_t>(wc.seg[c]);
    cy.force[k] += wc.fn[c];
    cy.stiffness[k] += wc.kn[c];
  }
}

void index_wall_contacts(DemState& s) {
  BoundaryState& bd = s.bnd;
  const std::size_t n = s.p.size();
  auto size_results = [](WallContacts& wc) {
    const auto m = static_cast<Eigen::Index>(wc.cand.size());
    if (wc.torque.cols() != m) wc.torque.setZero(3, m);
    wc.fn.resize(wc.cand.size(), 0.0);
  };
  for (auto& wc : bd.wall_contacts) size_results(wc);
  size_results(bd.cyl_contacts);
  // Particle -> wall candidates, walls in ascending order and the cylinder last: the gather's order.
  std::vector<std::int32_t> wall, cand, slot;  // every candidate of every boundary, in that order
  auto list = [&](std::size_t w, const WallContacts& wc) {
    for (std::size_t c = 0; c < wc.cand.size(); ++c) {
      wall.push_back(static_cast<std::int32_t>(w));
      cand.push_back(static_cast<std::int32_t>(c));
      slot.push_back(wc.cand[c]);
    }
  };
  for (std::size_t w = 0; w < bd.wall_contacts.size(); ++w) list(w, bd.wall_contacts[w]);
  list(bd.wall_contacts.size(), bd.cyl_contacts);
  Buckets by_particle = bucket_items(slot.size(), n, [&](std::size_t k) { return slot[k]; });
  bd.pw_offset = std::move(by_particle.offset);
  bd.pw_wall.clear();
  bd.pw_cand.clear();
  for (const std::int32_t k : by_particle.item) {
    bd.pw_wall.push_back(wall[static_cast<std::size_t>(k)]);
    bd.pw_cand.push_back(cand[static_cast<std::size_t>(k)]);
  }
}

}  // namespace rd::dem
