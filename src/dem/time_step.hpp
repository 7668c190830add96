// reactdem DEM: the critical time step of the explicit scheme. Each particle is an oscillator of
// mass m (inertia I) on the summed stiffness of its contacts and bonds; dt_crit = min over particles
// of sqrt(m / k_trans) and sqrt(I / k_rot) (the PFC estimate, Itasca PFC manual "time step"; the
// leapfrog is stable below 2 sqrt(m/k), the safety factor covers the coupling). Contact stiffness
// comes from the law's traits (contact_laws.hpp): kn translational, kt R^2 rotational, for the
// particle against its mirror image at 1 % overlap and at least 6 contacts; bonds from the
// parallel-bond law's time_step_stiffness.
#pragma once
#include "dem/state.hpp"

namespace rd::dem {

/// safety * the critical time step (s); 0 for an empty sample.
double critical_time_step(const DemState& s);

}  // namespace rd::dem
