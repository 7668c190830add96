// reactdem coupler: prescribed dissolution, no chemistry (validation, and the seed paper's own
// workflow of altering bonds and pore-filling grains by hand; Sun, Espinoza & Balhoff, section 3).
//   Bonds: every intact bond of a dissolving cement mineral inside the zone loses the same
//   fraction of its initial section area pi Rb0^2 per second (`bond_area_rate`, 1/s), or of its
//   initial radius (`bond_radius_rate`, 1/s).
//   Grains: grains of `grain_mineral` inside the zone shrink by `grain_radius_rate` (1/s) of their
//   radius at the start, or are removed whole at the first step (`remove_grains`). With a size
//   exponent s (`grain_size_exponent`) the rate of a grain of initial radius r0 is
//   grain_radius_rate (r_ref / r0)^s, r_ref the mean initial radius of the zone's shrinking
//   grains: s = 0 every grain loses the same fraction (the default); s = 1 every grain the same
//   dr/dt, as a surface-reaction-controlled flux per area gives (dr/dt = -k Vm; Lasaga 1998,
//   Kinetic Theory in the Earth Sciences, ch. 7); s = 2 dr/dt ~ 1/r, as diffusion from a sphere
//   into still fluid gives (flux D c_s / r; Levenspiel 1999, Chemical Reaction Engineering, ch. 25,
//   shrinking particles). Small grains then vanish first.
//   Stress corrosion (`stress_corrosion`), the parallel-bond stress-corrosion model of Potyondy
//   2007 (IJRMMS 44:677, eq. 2: dR/dt = -beta1 exp(beta2 sigma/sigma_c) for sigma >= sigma_a, the
//   bond's peak tensile stress sigma of P&C 2004 eq. 12): a bond of a dissolving cement in the zone
//   whose sigma >= activation sigma_c loses rate R0 exp(sensitivity (sigma/sigma_c - 1)) of radius
//   per second, on top of the uniform rates (rate: the loss rate of a bond at its strength; beta1 =
//   rate R0 exp(-sensitivity)). The corroded part of the thinning keeps its load on the remaining
//   section (Potyondy 2007: the bond force and moment do not change as R shrinks;
//   Dissolution::bond_kept_fraction), so the stress of a loaded bond rises until it breaks:
//   delayed (subcritical) failure under constant load.
// The moles handed back are the volume each change removes over the molar volume, at the current
// geometry, so the coupler's conservation check compares them with what it applied.
#pragma once
#include <array>
#include <unordered_map>
#include <unordered_set>

#include "coupler/chemistry.hpp"

namespace rd::coupler {

/// A slab along an axis, in fractions of the sample's extent at the start ([0, 1] = everywhere).
/// Membership is material: the bonds (by centre) and grains inside it at the start are the
/// reactive ones for the whole run, wherever compaction moves them.
struct Zone {
  int axis = 2;
  double from = 0.0, to = 1.0;
};

/// Potyondy 2007's stress corrosion of the parallel bonds (see the header); rate 0 = off.
struct StressCorrosion {
  double rate = 0.0;         ///< fraction of R0 a bond at sigma = sigma_c loses per second (1/s)
  double sensitivity = 5.0;  ///< beta2: the rate grows by e^beta2 from sigma = 0 to sigma_c (-)
  double activation = 0.0;   ///< sigma_a / sigma_c: below it a bond does not corrode (-)
};

struct PrescribedSpec {
  double bond_area_rate = 0.0;    ///< fraction of pi Rb0^2 lost per second (1/s)
  double bond_radius_rate = 0.0;  ///< fraction of Rb0 lost per second (1/s); exclusive with area
  /// By mineral id; the default, for the default table (dem::default_mineral_names), dissolves
  /// every cement but quartz and inert (the app sets it from the names, prescribed_cements).
  std::array<bool, dem::kMaxMinerals> cement_dissolves{false, true, true, true, false, false, false, false};
  int grain_mineral = -1;         ///< mineral id of the shrinking grains; -1 none
  double grain_radius_rate = 0.0; ///< fraction of the initial radius lost per second (1/s)
  bool remove_grains = false;     ///< remove the grains whole at the first step
  double grain_size_exponent = 0.0;  ///< s of the size-selective rate (r_ref / r0)^s (-)
  StressCorrosion stress_corrosion;
  Zone zone;
};

class PrescribedChemistry final : public ChemistryModel {
 public:
  /// `molar_volume` (m^3/mol) by mineral id; the zone is fixed from `engine`'s extent now.
  PrescribedChemistry(const PrescribedSpec& spec, const std::array<double, dem::kMaxMinerals>& molar_volume, const dem::DemEngine& engine);
  std::string name() const override { return "prescribed"; }
  Dissolution dissolve(const dem::DemEngine& engine, double dt) override;
  void accept() override { first_ = false; }
  /// No bond of a dissolving cement with its centre in the zone is left.
  bool exhausted(const dem::DemEngine& engine, const std::vector<dem::MineralId>& cements) const override;
  /// The zone's bonds and grains, the initial grain radii and the first-step flag.
  bool checkpointable() const override { return true; }
  std::vector<char> save() const override;
  void load(const std::vector<char>& bytes) override;

 private:
  PrescribedSpec spec_;
  std::array<double, dem::kMaxMinerals> vm_;
  std::unordered_set<std::int64_t> bonds_in_zone_, grains_in_zone_;  ///< ids
  std::unordered_map<std::int64_t, double> r0_;  ///< initial radius of each shrinking grain, by id (m)
  double r_ref_ = 0.0;  ///< mean initial radius of the zone's shrinking grains (m), the size-selective reference
  bool first_ = true;
};

}  // namespace rd::coupler
