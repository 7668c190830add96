#include "dem/checkpoint.hpp"

#include <fmt/format.h>

#include <cstring>
#include <string>
#include <type_traits>

#include "common/archive.hpp"
#include "common/error.hpp"
#include "dem/engine.hpp"
#include "dem/rooms.hpp"

namespace rd::dem {
namespace {

constexpr char kMagic[8] = {'R', 'D', 'E', 'M', 'C', 'K', 'P', 'T'};

template <class A, class W> void io_wall(A& a, W& w) {
  a.io("wall.name", w.name);
  a.io("wall.role", w.role);
  a.io("wall.point", w.point);
  a.io("wall.normal", w.normal);
  a.io("wall.mode", w.mode);
  a.io("wall.velocity", w.velocity);
  a.io("wall.target_stress", w.target_stress);
  a.io("wall.force", w.force);
  a.io("wall.stiffness", w.stiffness);
  a.io("wall.stress", w.stress);
  a.io("wall.area", w.area);
  a.io("wall.current_velocity", w.current_velocity);
}

template <class A, class C> void io_contacts(A& a, C& c) {
  a.io("contacts.cand", c.cand);
  a.io("contacts.us", c.us);
  a.io("contacts.f", c.f);
  a.io("contacts.kn", c.kn);
  a.io("contacts.seg", c.seg);
}

template <class A, class S> void io_cylinder(A& a, S& cy) {
  a.io("cyl.cx", cy.cx);
  a.io("cyl.cy", cy.cy);
  a.io("cyl.n_z", cy.n_z);
  a.io("cyl.n_theta", cy.n_theta);
  a.io("cyl.rigid", cy.rigid);
  a.io("cyl.target_stress", cy.target_stress);
  a.io("cyl.z_lo", cy.z_lo);
  a.io("cyl.z_hi", cy.z_hi);
  a.io("cyl.radius", cy.radius);
  a.io("cyl.force", cy.force);
  a.io("cyl.stiffness", cy.stiffness);
  a.io("cyl.stress", cy.stress);
  a.io("cyl.velocity", cy.velocity);
}

/// Reads the pair arrays of a format-2 image (before the pair blocks): the reverse index of every
/// entry (rev_entry) and the partner torques per entry (ptj). Those are the arrays of format 3
/// without blocks (block_shift -1: every entry parks its load), so the state is the same. (The
/// parked loads of touching entries are written again by the next pair loop before the gather
/// reads them; those of the others are zero.)
void read_pairs_format2(ArchiveReader& a, PairState& ps) {
  std::vector<std::int32_t> rev_entry;
  Eigen::Matrix3Xd ptj;
  a.io("nl.rev_offset", ps.nl.rev_offset);
  a.io("nl.rev_entry", rev_entry);
  a.io("pairs.us", ps.us);
  a.io("pairs.ur", ps.ur);
  a.io("pairs.pf", ps.pf);
  a.io("pairs.ptj", ptj);
  const std::size_t ne = ps.nl.partner.size();
  if (rev_entry.size() != ne || ptj.cols() != static_cast<Eigen::Index>(ne) || ps.pf.cols() != static_cast<Eigen::Index>(ne))
    a.fail("pairs.ptj", "the pair loads do not match the neighbour list");
  ps.nl.block_shift = -1;
  ps.nl.rev_pos.assign(ne, -1);
  ps.xf.resize(3, static_cast<Eigen::Index>(ne));
  ps.xtj.resize(3, static_cast<Eigen::Index>(ne));
  for (std::size_t r = 0; r < ne; ++r) {
    const std::int32_t e = rev_entry[r];
    if (e < 0 || static_cast<std::size_t>(e) >= ne || ps.nl.rev_pos[static_cast<std::size_t>(e)] >= 0)
      a.fail("nl.rev_entry", "not a permutation of the entries");
    ps.nl.rev_pos[static_cast<std::size_t>(e)] = static_cast<std::int32_t>(r);
    ps.xf.col(static_cast<Eigen::Index>(r)) = ps.pf.col(e);
    ps.xtj.col(static_cast<Eigen::Index>(r)) = ptj.col(e);
  }
}

/// Every field of the state, in one order, for writing (S const) and reading (`version`: the
/// image's format, 2 or kCheckpointVersion).
template <class A, class S> void io_state(A& a, S& s, std::uint32_t version = kCheckpointVersion) {
  // Structs go field by field: a struct's padding bytes are not copied by assignment, so a raw
  // image of one would differ between two equal states.
  auto& P = s.params;
  std::uint64_t law = P.contact.index();
  a.io("params.contact.law", law);
  if constexpr (!std::is_const_v<S>) {
    if (law == 0) P.contact = LinearLaw{};
    else if (law == 1) P.contact = HertzMindlinLaw{};
    else a.fail("params.contact.law", fmt::format("law {} is not registered", law));
  }
  std::visit(
      [&](auto& l) {
        a.io("law.E", l.E);
        a.io("law.mu", l.mu);
        a.io("law.beta", l.beta);
        a.io("law.mu_roll", l.mu_roll);
        if constexpr (requires { l.kn_kt; }) {
          a.io("law.kn_kt", l.kn_kt);
          a.io("law.rc_mean", l.rc_mean);
        }
        if constexpr (requires { l.nu; }) a.io("law.nu", l.nu);
      },
      P.contact);
  static_assert(std::variant_size_v<ContactLaw> == 2, "a new contact law needs its fields in the checkpoint");
  a.io("params.minerals", P.minerals);
  a.io("params.limit_damping", P.limit_damping);
  a.io("params.density", P.density);
  a.io("params.wall_friction", P.wall_friction);
  a.io("params.local_damping", P.local_damping);
  a.io("params.density_scaling", P.density_scaling);
  a.io("params.time_step", P.time_step);
  a.io("params.time_step_safety", P.time_step_safety);
  a.io("params.skin", P.skin);
  a.io("params.max_cells_per_particle", P.max_cells_per_particle);
  a.io("params.sort_particles", P.sort_particles);
  a.io("params.track_orientation", P.track_orientation);
  a.io("params.parallel_min_items", P.parallel_min_items);
  a.io("params.gravity", P.gravity);
  a.io("params.servo.alpha", P.servo.alpha);
  a.io("params.servo.v_max", P.servo.v_max);
  auto& B = P.bond;
  a.io("bond.lambda", B.lambda);
  a.io("bond.rule", B.rule);
  a.io("bond.E", B.E);
  a.io("bond.kn_kt", B.kn_kt);
  a.io("bond.sigma_c", B.sigma_c);
  a.io("bond.tau_c", B.tau_c);
  a.io("bond.strength_cv", B.strength_cv);
  a.io("bond.gap_tolerance", B.gap_tolerance);
  a.io("bond.removal_fraction", B.removal_fraction);
  a.io("bond.bonded_fraction", B.bonded_fraction);
  a.io("bond.area_cv", B.area_cv);
  a.io("bond.cement", B.cement);
  a.io("bond.cement_fraction", B.cement_fraction);
  s.p.for_each_field([&](const char* name, auto& f) { a.io(name, f); });
  s.b.for_each_field([&](const char* name, auto& f) { a.io(name, f); });
  a.io("nl.offset", s.pairs.nl.offset);
  a.io("nl.partner", s.pairs.nl.partner);
  if constexpr (!std::is_const_v<S>) {
    if (version == 2) read_pairs_format2(a, s.pairs);
  }
  if (version != 2) {
    a.io("nl.block_shift", s.pairs.nl.block_shift);
    a.io("nl.rev_offset", s.pairs.nl.rev_offset);
    a.io("nl.rev_pos", s.pairs.nl.rev_pos);
    a.io("pairs.us", s.pairs.us);
    a.io("pairs.ur", s.pairs.ur);
    a.io("pairs.pf", s.pairs.pf);
    a.io("pairs.xf", s.pairs.xf);
    a.io("pairs.xtj", s.pairs.xtj);
  }
  a.io("pairs.touch", s.pairs.touch);
  a.io("pairs.x_ref", s.pairs.x_ref);
  // Counts go through ArchiveReader::count, which refuses a count larger than the bytes left (a
  // damaged count would otherwise allocate without bound).
  a.count("walls.count", s.bnd.walls);
  for (auto& w : s.bnd.walls) io_wall(a, w);
  a.count("wall_contacts.count", s.bnd.wall_contacts);
  for (auto& c : s.bnd.wall_contacts) io_contacts(a, c);
  bool has_cyl = s.bnd.cylinder.has_value();
  a.io("cylinder.present", has_cyl);
  if constexpr (!std::is_const_v<S>) {
    if (has_cyl) s.bnd.cylinder.emplace();
    else s.bnd.cylinder.reset();
  }
  if (has_cyl) io_cylinder(a, *s.bnd.cylinder);
  io_contacts(a, s.bnd.cyl_contacts);
  a.io("bnd.wall_ref", s.bnd.wall_ref);
  a.io("bnd.cyl_ref", s.bnd.cyl_ref);
  a.io("bres.f", s.bres.f);
  a.io("bres.ti", s.bres.ti);
  a.io("bres.tj", s.bres.tj);
  a.io("bres.brk", s.bres.brk);
  a.io("bres.pb_offset", s.bres.pb_offset);
  a.io("bres.pb_list", s.bres.pb_list);
  a.io("bres.dirty", s.bres.dirty);
  a.io("ids.slot_of_pid", s.ids.slot_of_pid);
  a.io("ids.slot_of_bid", s.ids.slot_of_bid);
  a.io("ids.next_pid", s.ids.next_pid);
  a.io("ids.next_bid", s.ids.next_bid);
  a.io("clock.t", s.clock.t);
  a.io("clock.dt", s.clock.dt);
  a.io("clock.step", s.clock.step);
  a.io("clock.rebuilds", s.clock.rebuilds);
  a.io("clock.need_rebuild", s.clock.need_rebuild);
  a.count("events.count", s.events);
  for (auto& e : s.events) io_event(a, e);
  a.io("broken", s.broken);
}

}  // namespace

std::vector<char> write_checkpoint(const DemState& s) {
  ArchiveWriter w;
  w.raw(kMagic, sizeof kMagic);
  const std::uint32_t v = kCheckpointVersion;
  w.raw(&v, sizeof v);
  io_state(w, s);
  w.tag("end");
  return std::move(w.out);
}

DemState read_checkpoint(const std::vector<char>& bytes) {
  ArchiveReader r(bytes, fmt::format("reactdem DEM checkpoint of format {}", kCheckpointVersion),
                  "start the run again with --overwrite");
  char magic[8];
  r.raw("magic", magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) r.fail("magic", "not a reactdem DEM checkpoint");
  std::uint32_t v = 0;
  r.raw("version", &v, sizeof v);
  if (v != kCheckpointVersion && v != 2)
    r.fail("version", fmt::format("format {} (this build reads 2 and {})", v, kCheckpointVersion));
  DemState s;
  io_state(r, s, v);
  r.tag("end");
  r.finish();
  // The parked loads are written through rev_pos: a list that does not match them is refused.
  const NeighborList& nl = s.pairs.nl;
  const auto cross = static_cast<Eigen::Index>(nl.cross_entries());
  bool parked_ok = nl.rev_pos.size() == nl.partner.size() && s.pairs.xf.cols() == cross && s.pairs.xtj.cols() == cross &&
                   s.pairs.pf.cols() == static_cast<Eigen::Index>(nl.partner.size());
  for (std::size_t e = 0; e < nl.rev_pos.size() && parked_ok; ++e) parked_ok = nl.rev_pos[e] < cross;
  if (!parked_ok) r.fail("pairs.xf", "the parked pair loads do not match the neighbour list");
  index_wall_contacts(s);  // derived from the candidates, not stored
  clear_untouched_entries(s);
  index_pair_entries(s.pairs);
  s.pairs.skin = s.skin();  // the radii have not changed since the last rebuild, or one is due
  return s;
}

std::vector<char> DemEngine::checkpoint() const { return write_checkpoint(s_); }

void DemEngine::restore(const std::vector<char>& bytes) { s_ = read_checkpoint(bytes); }

}  // namespace rd::dem
