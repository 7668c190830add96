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

namespace rd::coupler {

NetworkChemistry::NetworkChemistry(const NetworkChemistrySpec& spec, const dem::DemEngine& engine)
    : spec_(spec), packing_(packing_from_engine(engine)) {
  nt_ = assemble_network_transport(packing_, spec.build, spec.flow, spec.kinetics, spec.surfaces, spec.initial, spec.inlet,
                                   spec.dispersivity, spec.diffusion);
  rt_ = std::make_unique<chem::ReactiveTransport>(nt_.problem);
  reacted_before_ = rt_->reacted();
  for (std::size_t b = 0; b < packing_.bond_id.size(); ++b) bond_index_[packing_.bond_id[b]] = static_cast<std::int32_t>(b);
  for (std::size_t g = 0; g < packing_.id.size(); ++g) grain_index_[packing_.id[g]] = static_cast<std::int32_t>(g);
  for (const auto& s : spec.surfaces) molar_volume_[static_cast<std::size_t>(s.code)] = s.molar_volume;
  effluent_state_ = spec.initial.state;
}

NetworkChemistry::~NetworkChemistry() = default;

Dissolution NetworkChemistry::dissolve(const dem::DemEngine& engine, double dt) {
  rt_->step(dt, spec_.strang);
  const SurfaceBooking book = book_dissolution(nt_, *rt_, packing_.bonds(), packing_.grains(), &reacted_before_);
  reacted_before_ = rt_->reacted();
  const auto& P = engine.particles();
  const auto& B = engine.bonds();
  Dissolution d;
  d.bond_mol.assign(B.size(), 0.0);
  d.grain_mol.assign(P.size(), 0.0);
  // Moles booked to packing item k over all kinetic minerals, capped at what it holds (mol).
  auto take = [&](const std::vector<std::vector<double>>& booked, std::int32_t k, std::size_t mineral, double held_m3) {
    double n = 0.0;
    for (const auto& m : booked) n += m[static_cast<std::size_t>(k)];
    const double held = held_m3 / molar_volume_[mineral];
    if (n > held) unbooked_[mineral] += n - held;
    return std::fmax(std::fmin(n, held), 0.0);
  };
  for (std::size_t b = 0; b < B.size(); ++b) {
    const auto f = bond_index_.find(B.id[b]);
    if (f == bond_index_.end()) continue;
    const auto i = static_cast<Eigen::Index>(B.i[b]), j = static_cast<Eigen::Index>(B.j[b]);
    const double v = cement_volume(P.radius[i], P.radius[j], (P.x.col(j) - P.x.col(i)).norm(), B.radius[static_cast<Eigen::Index>(b)]);
    d.bond_mol[b] = take(book.bonds, f->second, static_cast<std::size_t>(B.cement[b]), v);
  }
  for (std::size_t g = 0; g < P.size(); ++g) {
    const auto f = grain_index_.find(P.id[g]);
    if (f == grain_index_.end()) continue;
    d.grain_mol[g] = take(book.grains, f->second, static_cast<std::size_t>(P.mineral[g]),
                          sphere_volume(P.radius[static_cast<Eigen::Index>(g)]));
  }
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
  return d;
}

void NetworkChemistry::sync(const dem::DemEngine& engine) {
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
constexpr const char* kNetworkTag = "RDCOMPUTED2";  // 2: per-mineral arrays of dem::kMaxMinerals
constexpr const char* kNetworkWhat = "reactdem computed-chemistry checkpoint of format 2";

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

bool NetworkChemistry::exhausted(const dem::DemEngine& engine) const {
  for (auto c : engine.bonds().cement)
    for (const auto& s : spec_.surfaces)
      if (s.on_bonds && s.code == static_cast<int>(c)) return false;
  return true;
}

}  // namespace rd::coupler
