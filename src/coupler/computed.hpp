// reactdem coupler: computed chemistry - CO2 brine flowing through the sample's pore network
// (coupler/network_transport.hpp on chem::ReactiveTransport) dissolves each bond's cement and each
// pore-filling grain at the rate its own pores' brine gives it.
//   dissolve(dt): one reactive-transport step of dt (the flow field of the start); the moles each
//     pore's kinetic cell dissolved are booked to its surfaces by area and mapped to the engine's
//     bonds and grains by id. A step cannot be redone (the transport state is not copied), so the
//     coupler takes it and shortens the next one instead.
//   sync(engine): the network follows the new cement radii (pore::update_bond_radii, no
//     retriangulation: pore volumes, exposures and the throats' cement sections) and every pore's
//     mineral amounts and areas are set from the new solids: ring volumes V(Rb) and current grain
//     volumes, shared by area; the flow is solved again on the new throats and the transport takes
//     its fluxes (update_flow), so the permeability follows the dissolution. Grains that shrink keep
//     the areas and the pores of the network built at the start, and grain positions are those of
//     the start: the network is not rebuilt during the run (a rebuild would need the transport
//     state mapped onto new pores).
// save()/load(): the model's whole mutable state (the network's cement-dependent fields, the
//   surfaces, every kinetic cell and the transport, the booking and the effluent's warm start). A
//   model made from the engine as it was when the first one was made (the alteration's start) and
//   loaded continues bit for bit; one made from a later engine is refused by load (its network
//   does not have the saved one's size) or would differ, so the run keeps that engine's image.
// The step is bounded by max_step_pore_volumes pore volumes of flow (see there); Lie splitting by
// default, Strang as an option (NetworkChemistrySpec::strang, scenario key transport.split).
// A bond can be booked more than its ring still holds within one step (its pores' dissolution is
// shared by area, its amount by volume); the excess is capped at what it holds and reported as
// unbooked moles, per mineral.
#pragma once
#include <memory>
#include <unordered_map>

#include "chem/transport.hpp"
#include "coupler/chemistry.hpp"
#include "coupler/network_transport.hpp"

namespace rd::coupler {

struct NetworkChemistrySpec {
  pore::BuildOptions build;
  pore::FlowOptions flow;
  chem::BatchProblem kinetics;        ///< rate laws; amounts and areas come from the surfaces
  std::vector<SurfaceSpec> surfaces;  ///< codes are mineral ids (dem::MineralId)
  chem::Brine initial, inlet;
  double dispersivity = 0;            ///< m
  double diffusion = 0;               ///< m^2/s
  /// Largest coupled step, in pore volumes of brine flowed (-). The split leaves each pore's
  /// reactions closed for the step: with steps much longer than the residence time every pore
  /// saturates once per step and the dissolution follows the step count, not the time.
  double max_step_pore_volumes = 0.1;
  /// Strang splitting of each reactive-transport step (reactions dt/2, transport dt, reactions
  /// dt/2; second order in dt, two reaction solves per step) instead of Lie (transport, reactions).
  bool strang = false;
};

class NetworkChemistry final : public ChemistryModel {
 public:
  NetworkChemistry(const NetworkChemistrySpec& spec, const dem::DemEngine& engine);
  ~NetworkChemistry() override;
  std::string name() const override { return "computed"; }
  bool can_redo() const override { return false; }
  Dissolution dissolve(const dem::DemEngine& engine, double dt) override;
  void sync(const dem::DemEngine& engine) override;
  Effluent effluent() const override { return effluent_; }
  double permeability() const override { return nt_.flow.permeability; }
  bool exhausted(const dem::DemEngine& engine) const override;
  double max_step() const override { return spec_.max_step_pore_volumes * pore_volume_time(); }
  bool checkpointable() const override { return true; }
  std::vector<char> save() const override;
  void load(const std::vector<char>& bytes) override;
  const NetworkTransport& network() const { return nt_; }
  const chem::ReactiveTransport& transport() const { return *rt_; }
  /// Moles the pores dissolved beyond what a bond or grain still held (capped), by mineral id.
  const std::array<double, dem::kMaxMinerals>& unbooked_mol() const { return unbooked_; }
  /// One pore volume of brine takes this long (s).
  double pore_volume_time() const { return nt_.water_kg / nt_.water_rate; }

 private:
  template <class A, class Self> static void io_state(A& a, Self& self);  // save / load (computed.cpp)
  NetworkChemistrySpec spec_;
  pore::Packing packing_;  ///< as built (positions, radii), bond radii following the engine
  NetworkTransport nt_;
  std::unique_ptr<chem::ReactiveTransport> rt_;
  std::unordered_map<std::int64_t, std::int32_t> bond_index_, grain_index_;  ///< engine id -> packing index
  std::vector<Eigen::VectorXd> reacted_before_;
  std::array<double, dem::kMaxMinerals> unbooked_{};
  std::array<double, dem::kMaxMinerals> molar_volume_{};  ///< by mineral id, from the surfaces
  Effluent effluent_;
  chem::AqueousState effluent_state_;
};

}  // namespace rd::coupler
