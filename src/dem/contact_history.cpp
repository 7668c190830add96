// reactdem DEM: contact history across neighbour rebuilds. The tangential and rolling springs of
// each touching pair and wall contact are keyed by stable ids before a rebuild and put back on the
// entries of the new lists, so a rebuild (or a re-sort of the slots) never changes the physics.
#include <algorithm>
#include <cmath>

#include "dem/pair_key.hpp"
#include "dem/rooms.hpp"

namespace rd::dem {

using Vec3 = Eigen::Vector3d;

namespace {

/// History of the candidates of one boundary, keyed by particle id and sorted.
std::vector<std::pair<std::int64_t, Vec3>> keyed_wall_history(const DemState& s, const WallContacts& wc) {
  std::vector<std::pair<std::int64_t, Vec3>> out;
  for (std::size_t c = 0; c < wc.cand.size(); ++c) {
    const auto slot = static_cast<std::size_t>(wc.cand[c]);
    if (slot < s.p.size() && wc.us.col(static_cast<Eigen::Index>(c)).squaredNorm() > 0.0)
      out.emplace_back(s.p.id[slot], wc.us.col(static_cast<Eigen::Index>(c)));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

/// New candidates' history from the keyed history of the same boundary.
void carry(const DemState& s, const std::vector<std::pair<std::int64_t, Vec3>>& old, WallContacts& wc) {
  wc.us.setZero(3, static_cast<Eigen::Index>(wc.cand.size()));
  for (std::size_t c = 0; c < wc.cand.size(); ++c) {
    const std::int64_t id = s.p.id[static_cast<std::size_t>(wc.cand[c])];
    const auto it = std::lower_bound(old.begin(), old.end(), id, [](const auto& a, std::int64_t v) { return a.first < v; });
    if (it != old.end() && it->first == id) wc.us.col(static_cast<Eigen::Index>(c)) = it->second;
  }
  wc.f.setZero(3, static_cast<Eigen::Index>(wc.cand.size()));
  wc.kn.assign(wc.cand.size(), 0.0);
  wc.seg.assign(wc.cand.size(), -1);
}

}  // namespace

HistoryKeyed collect_history(const DemState& s) {
  HistoryKeyed h;
  const NeighborList& nl = s.pairs.nl;
  const std::size_t n = nl.offset.empty() ? 0 : nl.offset.size() - 1;
  const bool valid = n == s.p.size() && static_cast<Eigen::Index>(nl.entries()) == s.pairs.us.cols();
  if (valid) {
    std::vector<std::pair<std::uint64_t, std::size_t>> keyed;
    for (std::size_t i = 0; i < n; ++i)
      for (std::int32_t e = nl.offset[i]; e < nl.offset[i + 1]; ++e) {
        const auto ee = static_cast<Eigen::Index>(e);
        if (s.pairs.us.col(ee).squaredNorm() > 0.0 || s.pairs.ur.col(ee).squaredNorm() > 0.0)
          keyed.emplace_back(pair_key(s.p.id[i], s.p.id[static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(e)])]),
                             static_cast<std::size_t>(e));
      }
    std::sort(keyed.begin(), keyed.end());
    for (const auto& [key, e] : keyed) {
      h.pair_key.push_back(key);
      h.pair_us.emplace_back(s.pairs.us.col(static_cast<Eigen::Index>(e)));
      h.pair_ur.emplace_back(s.pairs.ur.col(static_cast<Eigen::Index>(e)));
    }
  }
  h.wall_us.resize(s.bnd.walls.size());
  for (std::size_t w = 0; w < s.bnd.walls.size() && w < s.bnd.wall_contacts.size(); ++w)
    h.wall_us[w] = keyed_wall_history(s, s.bnd.wall_contacts[w]);
  h.cyl_us = keyed_wall_history(s, s.bnd.cyl_contacts);
  return h;
}

void rebuild_contacts(DemState& s, const HistoryKeyed& h) {
  if (s.params.sort_particles) sort_particles(s);
  const double sk = s.skin();
  const ParticleStore& p = s.p;
  PairState& ps = s.pairs;
  build_neighbor_list(p.x, p.radius, p.id, sk, s.params.max_cells_per_particle, ps.nl,
                      static_cast<std::int64_t>(p.size()) > s.params.parallel_min_items);
  s.bres.groups_current = false;  // the blocks may have changed with N
  const auto ne = static_cast<Eigen::Index>(ps.nl.entries());
  ps.us.setZero(3, ne);
  ps.ur.setZero(3, ne);
  ps.pf.setZero(3, ne);
  ps.xf.setZero(3, static_cast<Eigen::Index>(ps.nl.cross_entries()));
  ps.xtj.setZero(3, static_cast<Eigen::Index>(ps.nl.cross_entries()));
  ps.touch.assign(static_cast<std::size_t>(ne), 0);
  index_pair_entries(ps);
  const std::size_t n = p.size();
  if (!h.pair_key.empty()) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::int32_t e = ps.nl.offset[i]; e < ps.nl.offset[i + 1]; ++e) {
        const std::uint64_t key = pair_key(p.id[i], p.id[static_cast<std::size_t>(ps.nl.partner[static_cast<std::size_t>(e)])]);
        const auto it = std::lower_bound(h.pair_key.begin(), h.pair_key.end(), key);
        if (it != h.pair_key.end() && *it == key) {
          const auto k = static_cast<std::size_t>(it - h.pair_key.begin());
          ps.us.col(e) = h.pair_us[k];
          ps.ur.col(e) = h.pair_ur[k];
        }
      }
  }
  // Planar walls: candidates within skin of the plane, in slot order (ids are unique per slot).
  BoundaryState& bd = s.bnd;
  bd.wall_contacts.assign(bd.walls.size(), {});
  bd.wall_ref.assign(bd.walls.size(), 0.0);
  for (std::size_t w = 0; w < bd.walls.size(); ++w) {
    const PlanarWall& wl = bd.walls[w];
    WallContacts& wc = bd.wall_contacts[w];
    for (std::size_t i = 0; i < n; ++i) {
      const double gap = (p.x.col(static_cast<Eigen::Index>(i)) - wl.point).dot(wl.normal);
      if (gap - p.radius[static_cast<Eigen::Index>(i)] < sk) wc.cand.push_back(static_cast<std::int32_t>(i));
    }
    carry(s, w < h.wall_us.size() ? h.wall_us[w] : std::vector<std::pair<std::int64_t, Vec3>>{}, wc);
    bd.wall_ref[w] = wl.point.dot(wl.normal);
  }
  bd.cyl_contacts.cand.clear();
  if (bd.cylinder) {
    const CylinderWall& cy = *bd.cylinder;
    const double rmin = *std::min_element(cy.radius.begin(), cy.radius.end());
    for (std::size_t i = 0; i < n; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      const double rho = std::hypot(p.x(0, ii) - cy.cx, p.x(1, ii) - cy.cy);
      if (rho + p.radius[ii] > rmin - sk) bd.cyl_contacts.cand.push_back(static_cast<std::int32_t>(i));
    }
    bd.cyl_ref = cy.radius;
  }
  carry(s, h.cyl_us, bd.cyl_contacts);
  index_wall_contacts(s);
  ps.x_ref = p.x;
  ps.skin = sk;
  s.clock.need_rebuild = false;
  ++s.clock.rebuilds;
}

void index_pair_entries(PairState& ps) {
  const NeighborList& nl = ps.nl;
  const std::size_t ne = nl.entries();
  ps.owner.resize(ne);
  for (std::size_t i = 0; i + 1 < nl.offset.size(); ++i)
    for (std::int32_t e = nl.offset[i]; e < nl.offset[i + 1]; ++e) ps.owner[static_cast<std::size_t>(e)] = static_cast<std::int32_t>(i);
  ps.hit.resize(ne);
  ps.hit_cross.resize(nl.block_shift >= 0 ? ne : 0);  // the second hit list, with pair blocks only
}

void clear_untouched_entries(DemState& s) {
  PairState& ps = s.pairs;
  const auto ne = static_cast<Eigen::Index>(ps.nl.entries());
  // read_checkpoint has checked pf, xf, xtj and rev_pos against the list.
  if (static_cast<Eigen::Index>(ps.touch.size()) != ne) return;
  for (Eigen::Index e = 0; e < ne; ++e)
    if (!ps.touch[static_cast<std::size_t>(e)]) {
      ps.pf.col(e).setZero();
      if (const std::int32_t r = ps.nl.rev_pos[static_cast<std::size_t>(e)]; r >= 0) {
        ps.xf.col(r).setZero();
        ps.xtj.col(r).setZero();
      }
    }
}

}  // namespace rd::dem
