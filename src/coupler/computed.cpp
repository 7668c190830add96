#include "coupler/computed.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "chem/speciation.hpp"
#include "chem/state_io.hpp"
#include "common/archive.hpp"
#include "common/error.hpp"
#include "coupler/cement.hpp"
#include "coupler/packing_sync.hpp"
#include "coupler/remap.hpp"
#include "pore/nearest.hpp"

namespace rd::coupler {

NetworkChemistry::NetworkChemistry(const NetworkChemistrySpec& spec, const dem::DemEngine& engine) : spec_(spec) {
  const pore::Packing packing = packing_from_engine(engine);
  assemble(pore::build_network(packing, spec_.build), packing, {});
  for (const auto& s : spec.surfaces) molar_volume_[static_cast<std::size_t>(s.code)] = s.molar_volume;
  effluent_state_ = spec.initial.state;
  solute_change_ = Eigen::VectorXd::Zero(spec.kinetics.sys->n_basis());
}

void NetworkChemistry::assemble(pore::PoreNetwork net, const pore::Packing& packing, const PoreInitial& initial) {
  NetworkTransport nt = assemble_network_transport(std::move(net), packing, spec_.flow, spec_.kinetics,
                                                   spec_.surfaces, spec_.initial, spec_.inlet, spec_.dispersivity,
                                                   spec_.diffusion, initial);
  // Made before the old transport goes: `initial` may read its cells.
  auto rt = std::make_unique<chem::ReactiveTransport>(nt.problem);
  nt_ = std::move(nt);
  rt_ = std::move(rt);
  packing_ = packing;
  built_bond_radius_ = packing.bond_radius;
  reacted_before_ = rt_->reacted();
  bond_index_.clear();
  grain_index_.clear();
  for (std::size_t b = 0; b < packing_.bond_id.size(); ++b) bond_index_[packing_.bond_id[b]] = static_cast<std::int32_t>(b);
  for (std::size_t g = 0; g < packing_.id.size(); ++g) grain_index_[packing_.id[g]] = static_cast<std::int32_t>(g);
}

std::string NetworkChemistry::rebuild_reason(const dem::DemEngine& engine) const {
  const NetworkRebuild& r = spec_.rebuild;
  if (!r.enabled) return "";
  const auto& P = engine.particles();
  std::size_t held = 0;
  double moved = 0.0, shrunk = 0.0;
  std::int64_t grain = -1;  // the grain that moved most (its id), or -1
  std::size_t wall = 0;     // else the wall plane, when one moved more
  // A grain that touches nothing (no contact, no bond) is not part of the skeleton: local damping
  // acts on unbalanced force, so such a grain keeps the velocity it had (on the paper-size sample
  // one flew at 0.016 m/s through every relax and moved 0.144 mean radii in 2.5 s, rebuilding the
  // network at every coupled step). Its cage bounds its flight; it counts only once it has left
  // that (one mean radius).
  const std::vector<int> coordination = engine.coordination_per_particle();
  const double mean_radius = packing_.radius.mean();
  for (std::size_t g = 0; g < P.size(); ++g) {
    const auto f = grain_index_.find(P.id[g]);
    if (f == grain_index_.end()) return fmt::format("grain {} is not in the network", P.id[g]);
    ++held;
    const auto k = static_cast<Eigen::Index>(f->second), gi = static_cast<Eigen::Index>(g);
    shrunk = std::fmax(shrunk, std::fabs(P.radius[gi] - packing_.radius[k]) / packing_.radius[k]);
    const double d = (P.x.col(gi) - packing_.centre.col(k)).norm();
    if (d > moved && (coordination[g] > 0 || d >= mean_radius)) {
      moved = d;
      grain = P.id[g];
    }
  }
  if (held < packing_.grains()) return fmt::format("{} grain(s) left", packing_.grains() - held);
  const pore::Region now = walls_from_engine(engine).region;  // the walls alone, not a copy of the packing
  if (now.planes.size() != packing_.region.planes.size()) return "the walls changed";
  for (std::size_t w = 0; w < now.planes.size(); ++w) {
    const double d = std::fabs(now.planes[w].offset - packing_.region.planes[w].offset);
    if (d > moved) {
      moved = d;
      grain = -1;
      wall = w;
    }
  }
  if (moved > r.displacement * mean_radius)
    return fmt::format("a grain or wall moved {:.3g} mean radii ({}; threshold {:g})", moved / mean_radius,
                       grain >= 0 ? fmt::format("grain {}", grain) : fmt::format("wall plane {}", wall), r.displacement);
  if (shrunk > r.radius_change) return fmt::format("a grain radius changed by {:.3g} (threshold {:g})", shrunk, r.radius_change);
  return "";
}

void NetworkChemistry::rebuild(const dem::DemEngine& engine) {
  balance_before_ = balance_error();
  stats_before_ = integration();
  // The new network of the engine as it is; the old pores' solutions are carried onto it
  // conserving every component (coupler/remap.hpp), each new pore at its own free water.
  const pore::Packing fresh = packing_from_engine(engine);
  double water_before = 0.0, water_after = 0.0;  // kg, as the transports carry it
  // Each old solution's free water by its speciation (a cell without reactions carries the water
  // of its H2O component instead: chem/transport.cpp), so that a new cell of fluid volume V holds
  // rho V of free water, as the cells of the start do.
  std::vector<PoreContent> content(rt_->cells());
  std::vector<double> free_water(rt_->cells());
  for (std::size_t i = 0; i < rt_->cells(); ++i) {
    const chem::SpeciationInput& s = rt_->cell(i).solution();
    content[i] = {s.totals, s.water_moles, s.charge};
    water_before += rt_->cell_water_kg(i);
    free_water[i] = rt_->cell(i).state().water_kg;
  }
  pore::PoreNetwork net = pore::build_network(fresh, spec_.build);
  std::vector<double> new_water(net.pores());
  for (std::size_t q = 0; q < net.pores(); ++q) new_water[q] = kWaterDensity * net.volume[static_cast<Eigen::Index>(q)];
  const Remapped moved = remap_solutions(content, free_water, pore::nearest_sites(nt_.net.centroid, net.centroid),
                                         pore::nearest_sites(net.centroid, nt_.net.centroid), new_water);
  auto remap = [&](std::size_t q, double water_kg, chem::BatchProblem& cell) {
    if (water_kg != new_water[q]) throw ModelError("network rebuild: a pore's water differs from the remap's");
    const PoreContent& c = moved.content[q];
    cell.initial.totals = c.totals;
    cell.initial.water_moles = c.water_moles;
    cell.initial.charge = c.charge;
  };
  assemble(std::move(net), fresh, remap);
  for (std::size_t i = 0; i < rt_->cells(); ++i) water_after += rt_->cell_water_kg(i);
  water_change_ += water_after - water_before;
  gross_exchange_ += moved.gross_exchange_kg;
  solute_change_ += moved.solute_change_mol;
  ++rebuilds_;
}

double NetworkChemistry::balance_error() const { return std::fmax(balance_before_, rt_->balance().relative_error()); }

chem::BatchStats NetworkChemistry::integration() const {
  chem::BatchStats s = stats_before_;
  s += rt_->stats();
  return s;
}

NetworkChemistry::~NetworkChemistry() = default;

bool NetworkChemistry::accelerating() const {
  return spec_.quasi_steady.acceleration > 1.0 &&
         aqueous_time_ >= spec_.quasi_steady.spin_up_pore_volumes * pore_volume_time() * (1.0 - 1e-12);
}

double NetworkChemistry::aqueous_step() const { return spec_.max_step_pore_volumes * pore_volume_time(); }

double NetworkChemistry::max_step() const {
  return accelerating() ? spec_.quasi_steady.acceleration * aqueous_step() : aqueous_step();
}

Dissolution NetworkChemistry::dissolve(const dem::DemEngine& engine, double dt) {
  // A coupled step takes one reactive-transport step: of dt, or, accelerated (QuasiSteady), of one
  // aqueous step at most, whose booking is asked again at another dt when the coupler redoes it.
  if (!pending_) {
    pending_accelerated_ = accelerating();
    pending_aqueous_dt_ = pending_accelerated_ ? std::fmin(dt, aqueous_step()) : dt;
    rt_->step(pending_aqueous_dt_, spec_.split);
    pending_book_ = book_dissolution(nt_, *rt_, packing_.bonds(), packing_.grains(), &reacted_before_);
    reacted_before_ = rt_->reacted();
    pending_ = true;
    effluent_from_transport();
  }
  // The mean rate of the aqueous step over the coupled step (1 when it is not accelerated).
  const double scale = dt / pending_aqueous_dt_;
  pending_unbooked_.fill(0.0);
  const auto& P = engine.particles();
  const auto& B = engine.bonds();
  Dissolution d;
  d.bond_mol.assign(B.size(), 0.0);
  d.grain_mol.assign(P.size(), 0.0);
  // Moles booked to packing item k over all kinetic minerals, capped at what it holds (mol).
  auto take = [&](const std::vector<std::vector<double>>& booked, std::int32_t k, std::size_t mineral, double held_m3) {
    double n = 0.0;
    for (const auto& m : booked) n += m[static_cast<std::size_t>(k)];
    n *= scale;  // exact when 1 (dt / dt): a plain step books its moles unchanged
    const double held = held_m3 / molar_volume_[mineral];
    if (n > held) pending_unbooked_[mineral] += n - held;
    return std::fmax(std::fmin(n, held), 0.0);
  };
  for (std::size_t b = 0; b < B.size(); ++b) {
    const auto f = bond_index_.find(B.id[b]);
    if (f == bond_index_.end()) continue;
    const auto i = static_cast<Eigen::Index>(B.i[b]), j = static_cast<Eigen::Index>(B.j[b]);
    const double v = cement_volume(P.radius[i], P.radius[j], (P.x.col(j) - P.x.col(i)).norm(), B.radius[static_cast<Eigen::Index>(b)]);
    d.bond_mol[b] = take(pending_book_.bonds, f->second, static_cast<std::size_t>(B.cement[b]), v);
  }
  for (std::size_t g = 0; g < P.size(); ++g) {
    const auto f = grain_index_.find(P.id[g]);
    if (f == grain_index_.end()) continue;
    d.grain_mol[g] = take(pending_book_.grains, f->second, static_cast<std::size_t>(P.mineral[g]),
                          sphere_volume(P.radius[static_cast<Eigen::Index>(g)]));
  }
  return d;
}

void NetworkChemistry::accept() {
  if (!pending_) return;
  for (std::size_t m = 0; m < unbooked_.size(); ++m) unbooked_[m] += pending_unbooked_[m];
  aqueous_time_ += pending_aqueous_dt_;
  pending_ = false;
}

void NetworkChemistry::effluent_from_transport() {
  // The effluent: the outflow's mean composition over the step, speciated.
  const chem::ChemicalSystem& sys = *spec_.kinetics.sys;
  const Eigen::VectorXd& e = rt_->effluent_per_kg();
  const int nb = sys.n_basis();
  chem::SpeciationInput in = spec_.inlet.input;
  in.totals = e.head(nb);
  chem::floor_totals(sys, in.totals);
  in.water_moles = e[nb];
  in.charge = e[nb + 1];
  chem::scale_state(effluent_state_, 1.0 / effluent_state_.water_kg);
  chem::speciate(sys, in, effluent_state_);
  effluent_.pH = effluent_state_.ph();
  // Element totals per kg water: Ca, and Fe summed over its valence states (Fe, Fe(2), Fe(3)).
  effluent_.Ca_molal = effluent_.Fe_molal = 0.0;
  for (int k = 1; k < nb; ++k) {
    const std::string& el = sys.basis_element[static_cast<std::size_t>(k)];
    if (el == "Ca") effluent_.Ca_molal += e[k];
    if (el == "Fe" || el.rfind("Fe(", 0) == 0) effluent_.Fe_molal += e[k];
  }
}

void NetworkChemistry::sync(const dem::DemEngine& engine) {
  if (std::string why = rebuild_reason(engine); !why.empty()) {
    last_rebuild_reason_ = std::move(why);
    rebuild(engine);  // the new network holds the engine's cement radii and grains as they are
    return;
  }
  // Bond radii by id (a bond that left has none: radius 0, no ring); the grains' positions and
  // radii stay those of the network's triangulation, their volumes follow the engine.
  packing_.bond_radius.setZero();
  const auto& B = engine.bonds();
  for (std::size_t b = 0; b < B.size(); ++b)
    if (const auto f = bond_index_.find(B.id[b]); f != bond_index_.end())
      packing_.bond_radius[f->second] = B.radius[static_cast<Eigen::Index>(b)];
  pore::update_bond_radii(nt_.net, packing_);
  pore::Packing current = packing_;
  current.radius.setZero();
  const auto& P = engine.particles();
  for (std::size_t g = 0; g < P.size(); ++g)
    if (const auto f = grain_index_.find(P.id[g]); f != grain_index_.end())
      current.radius[f->second] = P.radius[static_cast<Eigen::Index>(g)];
  refresh_minerals(nt_, current, *rt_);
  update_flow(nt_, *rt_);  // the throats followed the cement: the flow and the transport's rates follow them
}

namespace {
// 2: per-mineral arrays of dem::kMaxMinerals; 3: the rebuilt network's packing and solutions;
// 4: rebuild.gross_exchange (2026-12-24); 5: aqueous_time, the quasi-steady coupling's (2026-12-25).
constexpr const char* kNetworkTag = "RDCOMPUTED5";
constexpr const char* kNetworkWhat = "reactdem computed-chemistry checkpoint of format 5";

// A packing as plain lists (Region's planes split into normals, offsets and names).
template <class A, class P> void io_packing(A& a, P& p) {
  a.io("built.centre", p.centre);
  a.io("built.radius", p.radius);
  a.io("built.id", p.id);
  a.io("built.bond_id", p.bond_id);
  a.io("built.bond_i", p.bond_i);
  a.io("built.bond_j", p.bond_j);
  a.io("built.bond_radius", p.bond_radius);
  a.io("built.grain_mineral", p.grain_mineral);
  a.io("built.bond_mineral", p.bond_mineral);
  a.io("built.mineral_names", p.mineral_names);
  a.io("built.box_lo", p.box.lo);
  a.io("built.box_hi", p.box.hi);
  Eigen::Matrix3Xd normal(3, static_cast<Eigen::Index>(p.region.planes.size()));
  Eigen::VectorXd offset(static_cast<Eigen::Index>(p.region.planes.size()));
  std::vector<std::string> name;
  for (std::size_t w = 0; w < p.region.planes.size(); ++w) {
    normal.col(static_cast<Eigen::Index>(w)) = p.region.planes[w].normal;
    offset[static_cast<Eigen::Index>(w)] = p.region.planes[w].offset;
    name.push_back(p.region.planes[w].name);
  }
  a.io("built.plane_normal", normal);
  a.io("built.plane_offset", offset);
  a.io("built.plane_name", name);
  if constexpr (A::reading) {
    if (offset.size() != normal.cols() || name.size() != static_cast<std::size_t>(offset.size()))
      a.fail("built.plane_name", "wall lists of different lengths");
    p.region.planes.assign(name.size(), {});
    for (std::size_t w = 0; w < name.size(); ++w)
      p.region.planes[w] = {normal.col(static_cast<Eigen::Index>(w)), offset[static_cast<Eigen::Index>(w)], name[w]};
  }
  a.io("built.axis_plane", p.region.axis_plane);
  a.io("built.region_volume", p.region.volume);
  a.io("built.region_lo", p.region.lo);
  a.io("built.region_hi", p.region.hi);
}

// The network's fields that follow the cement radii (pore::update_bond_radii); the rest is fixed
// by the triangulation of the start. Lengths are checked on reading: a network of another sample
// is refused.
template <class A, class N> void io_network_state(A& a, N& net) {
  const auto sized = [&](const char* name, auto& v) {
    const auto n = static_cast<std::size_t>(v.size());
    a.io(name, v);
    if constexpr (A::reading)
      if (static_cast<std::size_t>(v.size()) != n)
        a.fail(name, fmt::format("{} entries for a network of {}: not the network this run built", v.size(), n));
  };
  sized("net.volume", net.volume);
  sized("net.cement_volume", net.cement_volume);
  sized("net.pore_bond", net.pore_bond.value);
  sized("net.pore_grain", net.pore_grain.value);
  sized("net.pore_grain_raw", net.pore_grain_raw.value);
  sized("net.grain_free_area", net.grain_free_area);
  sized("net.bond_ring_area", net.bond_ring_area);
  sized("net.bond_ring_volume", net.bond_ring_volume);
  sized("net.bond_radius", net.bond_radius);
  sized("net.throat_area", net.throat_area);
  sized("net.throat_perimeter", net.throat_perimeter);
  sized("net.throat_length", net.throat_length);
  sized("net.conductance", net.conductance);
  sized("net.facet_bond", net.facet_bond.value);
  a.io("net.health", net.health);
}

// The surfaces per pore as plain lists (a PoreSurface has padding bytes, which must not reach the
// file: equal states give equal bytes).
template <class A, class S> void io_surfaces(A& a, S& surfaces) {
  std::vector<std::uint64_t> per_pore, mineral;
  std::vector<std::uint8_t> on_bonds;
  std::vector<std::int32_t> index;
  std::vector<double> area;
  if constexpr (!A::reading)
    for (const auto& pore : surfaces) {
      per_pore.push_back(pore.size());
      for (const auto& e : pore) {
        mineral.push_back(e.mineral);
        on_bonds.push_back(e.on_bonds ? 1 : 0);
        index.push_back(e.index);
        area.push_back(e.area);
      }
    }
  a.io("surfaces.per_pore", per_pore);
  a.io("surfaces.mineral", mineral);
  a.io("surfaces.on_bonds", on_bonds);
  a.io("surfaces.index", index);
  a.io("surfaces.area", area);
  if constexpr (A::reading) {
    if (per_pore.size() != surfaces.size()) a.fail("surfaces.per_pore", "a list of another length than the pores");
    const std::size_t n = mineral.size();
    if (on_bonds.size() != n || index.size() != n || area.size() != n) a.fail("surfaces.area", "lists of different lengths");
    std::size_t k = 0;
    for (std::size_t q = 0; q < per_pore.size(); ++q) {
      if (per_pore[q] > n - k) a.fail("surfaces.per_pore", "more surfaces than the lists hold");
      surfaces[q].clear();
      for (std::uint64_t m = 0; m < per_pore[q]; ++m, ++k)
        surfaces[q].push_back({static_cast<std::size_t>(mineral[k]), on_bonds[k] != 0, index[k], area[k]});
    }
    if (k != n) a.fail("surfaces.per_pore", "fewer surfaces than the lists hold");
  }
}

// The flow on the current throats (the next one is warm-started from its pressure field).
template <class A, class F> void io_flow(A& a, F& f) {
  const auto np = f.pressure.size(), nt = f.throat_flux.size();
  a.io("flow.pressure", f.pressure);
  a.io("flow.throat_flux", f.throat_flux);
  if constexpr (A::reading)
    if (f.pressure.size() != np || f.throat_flux.size() != nt) a.fail("flow.pressure", "a flow field of another network");
  a.io("flow.flow_rate", f.flow_rate);
  a.io("flow.outflow_rate", f.outflow_rate);
  a.io("flow.permeability", f.permeability);
  a.io("flow.permeability_layers", f.permeability_layers);
  a.io("flow.iterations", f.iterations);
  a.io("flow.unconnected_pores", f.unconnected_pores);
}
}  // namespace

// One field list for save and load; lengths and indices are checked on reading.
template <class A, class Self> void NetworkChemistry::io_state(A& a, Self& self) {
  // After a rebuild: the packing it was built from and every pore's initial solution, from which
  // load rebuilds the same network and transport problem before the fields below are read into it.
  long rebuilds = self.rebuilds_;
  a.io("rebuilds", rebuilds);
  const int nbasis = self.spec_.kinetics.sys->n_basis();
  if (rebuilds > 0) {
    pore::Packing built = self.packing_;
    built.bond_radius = self.built_bond_radius_;
    io_packing(a, built);
    Eigen::MatrixXd initial(nbasis + 2, static_cast<Eigen::Index>(self.nt_.problem.cells.size()));
    for (std::size_t q = 0; q < self.nt_.problem.cells.size(); ++q) {
      const chem::SpeciationInput& in = self.nt_.problem.cells[q].initial;
      const auto c = static_cast<Eigen::Index>(q);
      initial.col(c).head(nbasis) = in.totals;
      initial(nbasis, c) = in.water_moles;
      initial(nbasis + 1, c) = in.charge;
    }
    a.io("built.initial", initial);
    if constexpr (A::reading) {
      if (rebuilds < 0) a.fail("rebuilds", "a negative count");
      pore::PoreNetwork net;
      try {
        pore::validate(built, "the rebuilt packing");
        net = pore::build_network(built, self.spec_.build);
      } catch (const std::runtime_error& e) {
        a.fail("built", e.what());
      }
      if (initial.rows() != nbasis + 2 || initial.cols() != static_cast<Eigen::Index>(net.pores()))
        a.fail("built.initial", fmt::format("{} x {} initial solutions for {} pores", initial.rows(), initial.cols(), net.pores()));
      self.assemble(std::move(net), built, [&](std::size_t q, double, chem::BatchProblem& cell) {
        const auto c = static_cast<Eigen::Index>(q);
        cell.initial.totals = initial.col(c).head(nbasis);
        cell.initial.water_moles = initial(nbasis, c);
        cell.initial.charge = initial(nbasis + 1, c);
      });
    }
  } else if constexpr (A::reading) {
    if (self.rebuilds_ > 0) a.fail("rebuilds", "a save of the start's network for a model that has rebuilt its own");
  }
  if constexpr (A::reading) self.rebuilds_ = rebuilds;
  a.io("rebuild.water_change", self.water_change_);
  a.io("rebuild.solute_change", self.solute_change_);
  a.io("rebuild.gross_exchange", self.gross_exchange_);
  if constexpr (A::reading)
    if (self.solute_change_.size() != nbasis) a.fail("rebuild.solute_change", "a list of another length than the components");
  a.io("rebuild.balance_before", self.balance_before_);
  a.io("rebuild.stats_before", self.stats_before_);
  a.io("rebuild.reason", self.last_rebuild_reason_);
  const Eigen::Index nb = self.packing_.bond_radius.size();
  a.io("packing.bond_radius", self.packing_.bond_radius);
  if constexpr (A::reading)
    if (self.packing_.bond_radius.size() != nb)
      a.fail("packing.bond_radius", fmt::format("{} bonds for a packing of {}", self.packing_.bond_radius.size(), nb));
  io_network_state(a, self.nt_.net);
  io_flow(a, self.nt_.flow);
  a.io("water_rate", self.nt_.water_rate);
  io_surfaces(a, self.nt_.surfaces);
  if constexpr (A::reading) {
    // Entries index the packing's bonds or grains and the kinetic minerals: a damaged one is
    // refused here, not met as an access out of range in the next booking.
    for (const auto& pore : self.nt_.surfaces)
      for (const auto& e : pore)
        if (e.mineral >= self.nt_.mineral_moles0.size() || e.index < 0 ||
            static_cast<std::size_t>(e.index) >= (e.on_bonds ? self.packing_.bonds() : self.packing_.grains()) ||
            !(e.area >= 0.0))
          a.fail("surfaces", fmt::format("an entry (mineral {}, {} {}, area {}) outside this network", e.mineral,
                                         e.on_bonds ? "bond" : "grain", e.index, e.area));
    self.rt_->load(a);
  } else {
    self.rt_->save(a);
  }
  for (auto& v : self.reacted_before_) {
    const Eigen::Index n = v.size();
    a.io("reacted_before", v);
    if constexpr (A::reading)
      if (v.size() != n) a.fail("reacted_before", "a cell with another number of reactions");
  }
  a.io("unbooked", self.unbooked_);
  a.io("aqueous_time", self.aqueous_time_);  // a checkpoint falls between coupled steps: none pending
  a.io("effluent", self.effluent_);
  chem::io_aqueous_state(a, self.effluent_state_);
}

std::vector<char> NetworkChemistry::save() const {
  return archive_bytes(kNetworkTag, [&](ArchiveWriter& w) { io_state(w, *this); });
}

void NetworkChemistry::load(const std::vector<char>& bytes) {
  read_archive(bytes, kNetworkTag, kNetworkWhat, "start the run again with --overwrite",
               [&](ArchiveReader& r) { io_state(r, *this); });
}

bool NetworkChemistry::exhausted(const dem::DemEngine& engine, const std::vector<dem::MineralId>& cements) const {
  for (auto c : engine.bonds().cement)
    for (const auto& s : spec_.surfaces)
      if (s.on_bonds && s.code == static_cast<int>(c) && counts_for_exhaustion(cements, c)) return false;
  return true;
}

}  // namespace rd::coupler
