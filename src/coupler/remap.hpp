// reactdem coupler: the solutions of an old pore network carried onto a new one (a rebuild),
// conserving every component.
//
// Each old pore hands its whole content (component totals, H2O component, charge; mol) and its
// free water (kg) to its receivers, shared in proportion to the receivers' water: the new pores
// whose nearest old pore (by centroid) it is, or, when no new pore picked it (two old pores merged
// into one new one, as where a grain left), its own nearest new pore. What the new pores receive
// therefore sums to what the old ones held, to round-off (the mapping is a partition of every old
// pore's content). A new pore then holds its own free water w_j = rho V_j, not the F_j it received:
// its content is scaled by w_j / F_j, so its composition per kg of water is the mixture it
// received, and the difference w_j - F_j is the water the new pore space took in (+, a removed
// grain's volume) or gave off (-, compaction) with that local solution. That exchange is what the
// new network holds more than the old, and it is returned (water_change_kg, solute_change_mol,
// gross_exchange_kg) so that a caller books it rather than hides it.
//
// Before 2026-12-24 every new pore copied the solution (per kg) of its nearest old pore: solute was
// then duplicated where an old pore was nearest to several new ones and lost where it was nearest
// to none. Where the pore space is unchanged (each old pore the nearest of exactly one new pore)
// the two agree bit for bit.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace rd::coupler {

/// One pore's solution as extensive amounts (mol; charge in mol of charge).
struct PoreContent {
  Eigen::VectorXd totals;  ///< per basis component (mol)
  double water_moles = 0;  ///< the H2O component (mol)
  double charge = 0;       ///< mol of charge
};

struct Remapped {
  std::vector<PoreContent> content;  ///< per new pore, scaled to its own free water
  std::vector<double> received_water_kg;  ///< F_j: the free water each new pore received (kg)
  double water_change_kg = 0;    ///< sum_j (w_j - F_j), kg
  double gross_exchange_kg = 0;  ///< sum_j |w_j - F_j|, kg
  Eigen::VectorXd solute_change_mol;  ///< per component: new total - old total (mol)
};

/// `old_content[i]` and `old_free_water_kg[i]` (kg, > 0) of each old pore; `nearest_old[j]` the
/// nearest old pore of each new pore, `nearest_new[i]` the nearest new pore of each old pore;
/// `new_water_kg[j]` (> 0) each new pore's own free water.
Remapped remap_solutions(const std::vector<PoreContent>& old_content, const std::vector<double>& old_free_water_kg,
                         const std::vector<std::int32_t>& nearest_old, const std::vector<std::int32_t>& nearest_new,
                         const std::vector<double>& new_water_kg);

}  // namespace rd::coupler
