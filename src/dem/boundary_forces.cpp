// reactdem DEM: particle contacts with the planar walls and the segmented cylinder. The walls use
// the particle law's stiffness and damping with the particle mirrored (Rj = Ri), their own
// friction and no rolling resistance; geometry from wall_geometry.hpp.
#include "dem/contact_kernel.hpp"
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
  // One contact of particle i with a boundary moving at vw along the touch normal's frame.
  auto contact = [&](WallContacts& wc, std::size_t c, std::int32_t i, const WallTouch& t, const Vec3& vw) {
    const auto cc = static_cast<Eigen::Index>(c);
    const double R = p.radius[i];
    const Vec3 ri = t.branch * t.n;
    const Vec3 wi = p.omega.col(i);
    const Vec3 vr = vw - (p.v.col(i) + wi.cross(ri));
    Vec3 us = wc.us.col(cc), ur = Vec3::Zero(), F, M;
    double kn;
    contact_kernel<false>(law, lim, R, R, R, s.dyn_mass(i), t.delta, t.n, vr, -wi, dt, us, ur, F, M, kn);
    wc.us.col(cc) = us;
    wc.f.col(cc) = F;
    wc.kn[c] = kn;
    return F;
  };
  auto release = [](WallContacts& wc, std::size_t c) {
    wc.us.col(static_cast<Eigen::Index>(c)).setZero();
    wc.f.col(static_cast<Eigen::Index>(c)).setZero();
    wc.kn[c] = 0.0;
  };
  for (std::size_t w = 0; w < bd.walls.size(); ++w) {
    PlanarWall& wl = bd.walls[w];
    WallContacts& wc = bd.wall_contacts[w];
    const Vec3 vw = wl.current_velocity * wl.normal;
    double force = 0.0, stiff = 0.0;
    for (std::size_t c = 0; c < wc.cand.size(); ++c) {
      const std::int32_t i = wc.cand[c];
      const WallTouch t = plane_touch(wl, p.x.col(i), p.radius[i]);
      if (t.delta <= 0.0) {
        release(wc, c);
        continue;
      }
      const Vec3 F = contact(wc, c, i, t, vw);
      force += F.dot(t.n);
      stiff += wc.kn[c];
    }
    wl.force = force;
    wl.stiffness = stiff;
  }
  if (!bd.cylinder) return;
  CylinderWall& cy = *bd.cylinder;
  WallContacts& wc = bd.cyl_contacts;
  std::fill(cy.force.begin(), cy.force.end(), 0.0);
  std::fill(cy.stiffness.begin(), cy.stiffness.end(), 0.0);
  for (std::size_t c = 0; c < wc.cand.size(); ++c) {
    const std::int32_t i = wc.cand[c];
    const int seg = cylinder_segment(cy, p.x.col(i));
    wc.seg[c] = seg;
    const WallTouch t = cylinder_touch(cy, seg, p.x.col(i), p.radius[i]);
    if (t.delta <= 0.0) {
      release(wc, c);
      continue;
    }
    const auto k = static_cast<std::size_t>(seg);
    const Vec3 F = contact(wc, c, i, t, cy.velocity[k] * t.n);
    cy.force[k] += F.dot(t.n);
    cy.stiffness[k] += wc.kn[c];
  }
}

}  // namespace

void boundary_forces(DemState& s) {
  std::visit([&](const auto& law) { boundary_forces_impl(s, law); }, s.params.contact);
}

void apply_boundary_forces(DemState& s) {
  ParticleStore& p = s.p;
  auto apply = [&](const WallContacts& wc, std::size_t c, const WallTouch& t) {
    const std::int32_t i = wc.cand[c];
    const Vec3 F = wc.f.col(static_cast<Eigen::Index>(c));
    p.f.col(i) -= F;
    p.torque.col(i) += (t.branch * t.n).cross(-F);
  };
  for (std::size_t w = 0; w < s.bnd.walls.size(); ++w) {
    const WallContacts& wc = s.bnd.wall_contacts[w];
    for (std::size_t c = 0; c < wc.cand.size(); ++c) {
      if (wc.kn[c] == 0.0) continue;
      const std::int32_t i = wc.cand[c];
      apply(wc, c, plane_touch(s.bnd.walls[w], p.x.col(i), p.radius[i]));
    }
  }
  if (!s.bnd.cylinder) return;
  const WallContacts& wc = s.bnd.cyl_contacts;
  for (std::size_t c = 0; c < wc.cand.size(); ++c) {
    if (wc.kn[c] == 0.0) continue;
    const std::int32_t i = wc.cand[c];
    apply(wc, c, cylinder_touch(*s.bnd.cylinder, wc.seg[c], p.x.col(i), p.radius[i]));
  }
}

}  // namespace rd::dem
