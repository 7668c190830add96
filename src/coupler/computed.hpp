// reactdem coupler: computed chemistry - CO2 brine flowing through the sample's pore network
// (coupler/network_transport.hpp on chem::ReactiveTransport) dissolves each bond's cement and each
// pore-filling grain at the rate its own pores' brine gives it.
//   dissolve(dt): one reactive-transport step of dt (the flow field of the start); the moles each
//     pore's kinetic cell dissolved are booked to its surfaces by area and mapped to the engine's
//     bonds and grains by id. A plain step cannot be redone (the transport state is not copied),
//     so the coupler takes it and shortens the next one instead; an accelerated one (QuasiSteady)
//     books its aqueous step's mean rate over dt, so a redo at a smaller dt rescales that booking
//     and runs no transport. accept() takes the step (its unbooked moles, the aqueous time).
//   sync(engine): the network is updated or rebuilt (NetworkRebuild says when).
//     Update: the network follows the new cement radii (pore::update_bond_radii, no
//     retriangulation: pore volumes, exposures and the throats' cement sections) and every pore's
//     mineral amounts and areas are set from the new solids: ring volumes V(Rb) and current grain
//     volumes, shared by area; the flow is solved again on the new throats and the transport takes
//     its fluxes (update_flow), so the permeability follows the dissolution. Grains keep the
//     positions, areas and pores of the last build.
//     Rebuild (a grain left, or grains or walls moved or grains shrank past the thresholds since
//     the last build): a new triangulation of the engine's packing as it is now (positions, radii,
//     bonds, walls), a new flow and a new transport; the old pores' solutions are carried onto
//     the new pores conserving every component (coupler/remap.hpp: each old pore's content shared
//     among the new pores nearest to it by centroid, pore::nearest_sites), each new pore at its own
//     water (its fluid volume x 1000 kg/m3). The water the new pore space holds more (a removed
//     grain's volume) or less (compaction) carries the local solution in or out, and that
//     exchange is booked (rebuild_water_change_kg, rebuild_solute_change_mol,
//     rebuild_gross_exchange_kg) rather than hidden. The moles dissolved
//     are booked per bond and grain by id, so the solids' ledger runs on across a rebuild.
// save()/load(): the model's whole mutable state (the network's cement-dependent fields, the
//   surfaces, every kinetic cell and the transport, the booking and the effluent's warm start, and
//   after a rebuild the packing it was built from with every pore's initial solution). A model
//   made from the engine as it was when the first one was made (the alteration's start) and loaded
//   continues bit for bit: a save taken after a rebuild rebuilds that network on load. One made
//   from a later engine is refused by load (its network does not have the saved one's size) or
//   would differ, so the run keeps that engine's image.
// The step is bounded by max_step_pore_volumes pore volumes of flow (see there), or by QuasiSteady's
// acceleration times that once the brine is spun up (see there); Lie splitting by
// default, Strang or the transport as a source as options (NetworkChemistrySpec::split, scenario
// key transport.split).
// A bond can be booked more than its ring still holds within one step (its pores' dissolution is
// shared by area, its amount by volume); the excess is capped at what it holds and reported as
// unbooked moles, per mineral.
#pragma once
#include <memory>
#include <string>
#include <unordered_map>

#include "chem/transport.hpp"
#include "coupler/chemistry.hpp"
#include "coupler/network_transport.hpp"

namespace rd::coupler {

/// When sync rebuilds the network instead of updating it. The update follows the cement alone; a
/// grain that left, grains or walls that moved and grains that shrank change the triangulation's
/// points and weights, which only a rebuild follows. A rebuild costs a triangulation, a flow solve
/// and one speciation per pore (about the cost of the run's start), the update O(exposure entries).
struct NetworkRebuild {
  bool enabled = true;          ///< false: always update (the network of the start throughout)
  /// Largest displacement of a grain centre or of a wall since the last build, in mean grain radii
  /// of that build (-). 0.1: the pore volumes then change by a few per cent (a throat's length by
  /// up to 10 % of a radius) before the network follows. A grain that touches nothing counts only
  /// once it moved one mean radius (it flies about its cage: computed.cpp).
  double displacement = 0.1;
  double radius_change = 0.05;  ///< largest relative change of a grain radius since the last build (-)
};

/// Quasi-steady coupling (Lichtner 1988, GCA 52:143, the quasi-stationary state approximation):
/// the brine in the pores relaxes to a stationary state in about a pore volume of flow, while the
/// cement takes tens to hundreds of pore volumes to dissolve. Once the brine is spun up, every
/// coupled step advances the reactive transport by one aqueous step of max_step_pore_volumes pore
/// volumes and books its mean dissolution rate over the coupled step dt, which may be up to
/// `acceleration` aqueous steps long: the minerals advance dt, the brine dt / (dt / aqueous step).
/// The stationary state the brine tracks moves with the solids, so the approximation holds while
/// the solids change little per pore volume of aqueous time; its error is measured against the
/// unaccelerated coupling (docs/alteration.md, "Quasi-steady coupling").
struct QuasiSteady {
  /// Largest ratio of a coupled step to its aqueous step (-); 1: off, every step as plain.
  double acceleration = 1.0;
  /// Aqueous time at ratio 1 first, in pore volumes (-): the initial brine flushed and the
  /// dissolution profile formed before the rates are taken as stationary.
  double spin_up_pore_volumes = 2.0;
};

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
  /// The split of each reactive-transport step (chem::Split): Lie (transport, reactions), Strang
  /// (reactions dt/2, transport dt, reactions dt/2: two reaction solves per step) or the transport
  /// as a source during the reactions.
  chem::Split split = chem::Split::lie;
  NetworkRebuild rebuild;
  QuasiSteady quasi_steady;
};

class NetworkChemistry final : public ChemistryModel {
 public:
  NetworkChemistry(const NetworkChemistrySpec& spec, const dem::DemEngine& engine);
  ~NetworkChemistry() override;
  std::string name() const override { return "computed"; }
  /// An accelerated step (QuasiSteady) can be asked again: its aqueous step is taken once, and
  /// a shorter coupled step books the same rate over less time. A plain step cannot.
  bool can_redo() const override { return pending_ && pending_accelerated_; }
  Dissolution dissolve(const dem::DemEngine& engine, double dt) override;
  void accept() override;
  void sync(const dem::DemEngine& engine) override;
  Effluent effluent() const override { return effluent_; }
  double permeability() const override { return nt_.flow.permeability; }
  bool exhausted(const dem::DemEngine& engine, const std::vector<dem::MineralId>& cements) const override;
  /// One aqueous step (max_step_pore_volumes pore volumes), or `acceleration` of them once the
  /// quasi-steady coupling is spun up (s).
  double max_step() const override;
  bool checkpointable() const override { return true; }
  std::vector<char> save() const override;
  void load(const std::vector<char>& bytes) override;
  const NetworkTransport& network() const { return nt_; }
  const chem::ReactiveTransport& transport() const { return *rt_; }
  /// Moles the pores dissolved beyond what a bond or grain still held (capped), by mineral id.
  const std::array<double, dem::kMaxMinerals>& unbooked_mol() const { return unbooked_; }
  /// One pore volume of brine takes this long (s).
  double pore_volume_time() const { return nt_.water_kg / nt_.water_rate; }
  /// Why sync would rebuild the network now, "" when an update suffices (NetworkRebuild).
  std::string rebuild_reason(const dem::DemEngine& engine) const;
  /// Rebuilds the network from the engine now, mapping the solutions (see the header comment).
  void rebuild(const dem::DemEngine& engine);
  long rebuilds() const { return rebuilds_; }
  const std::string& last_rebuild_reason() const { return last_rebuild_reason_; }
  /// Water (kg) and solute (mol per basis component) the rebuilds' new pore space took in (+) or
  /// gave off (-), with the local solution (coupler/remap.hpp: the mapping itself conserves).
  double rebuild_water_change_kg() const { return water_change_; }
  const Eigen::VectorXd& rebuild_solute_change_mol() const { return solute_change_; }
  /// sum over the rebuilds and their new pores of |w_j - F_j| (kg): the water exchanged in either
  /// direction, which bounds the solute change (|change_k| <= max c_k x this).
  double rebuild_gross_exchange_kg() const { return gross_exchange_; }
  /// The worst relative mass-balance error of the transports of this run (each rebuild starts a
  /// new one; chem::TransportTotals::relative_error).
  double balance_error() const;
  /// The kinetic cells' integration counters over the run (every transport since the start).
  chem::BatchStats integration() const;
  /// Time the reactive transport has advanced since the start (s): the alteration's time when the
  /// quasi-steady coupling is off, less once it accelerates.
  double aqueous_time() const { return aqueous_time_; }
  /// Whether the next coupled step may be accelerated (QuasiSteady: spun up, acceleration > 1).
  bool accelerating() const;

 private:
  template <class A, class Self> static void io_state(A& a, Self& self);  // save / load (computed.cpp)
  // Flow, transport and id maps of the network `net` of `packing` (as built: its bond radii are
  // those of the build), each pore's solution from `initial` when given.
  void assemble(pore::PoreNetwork net, const pore::Packing& packing, const PoreInitial& initial);
  // One aqueous step: max_step_pore_volumes pore volumes of flow (s).
  double aqueous_step() const;
  // effluent_ from the transport's last step: its outflow's mean composition, speciated.
  void effluent_from_transport();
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
  // The coupled step in progress (dissolve to accept): the aqueous step it took (s), whether it is
  // accelerated, its booking per packing item (mol over the aqueous step) and what it leaves
  // unbooked; a redo of an accelerated step rescales that booking.
  bool pending_ = false, pending_accelerated_ = false;
  double pending_aqueous_dt_ = 0;
  SurfaceBooking pending_book_;
  std::array<double, dem::kMaxMinerals> pending_unbooked_{};
  double aqueous_time_ = 0;  ///< s, over every transport of the run
  long rebuilds_ = 0;
  Eigen::VectorXd built_bond_radius_;  ///< m, the bond radii of the last build
  double water_change_ = 0, gross_exchange_ = 0, balance_before_ = 0;
  chem::BatchStats stats_before_;  ///< of the transports the rebuilds replaced
  Eigen::VectorXd solute_change_;
  std::string last_rebuild_reason_;
};

}  // namespace rd::coupler
