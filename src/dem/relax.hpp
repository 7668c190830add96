// reactdem DEM: relaxation to static equilibrium under the current boundary conditions (servo
// platens and segments active), the step the coupler pays after every chemical sub-step.
//
// Criterion (all of them, on two consecutive checks): the unbalanced-force ratio below its
// tolerance (PFC's average ratio), the largest relative servo error below its tolerance, the
// boundary at rest, and the kinetic energy not falling by more than 10 % since the previous check.
// "Boundary at rest": the boundary strain of the last check interval (axial from the platens,
// lateral from the cylinder radius or the box widths) at most `boundary_motion_tolerance` of the
// boundary strain since the relax began. The force ratio alone cannot see a sample that creeps
// under its servos: after a 1 % bond shrink on the paper's sample it falls below 1e-3 within
// 120 steps while 66 % of the settlement is still to come, and below 1e-2 after 10 steps
// (bench/results/relax_*.md); the motion test at 0.01 passes at 5 % of the settlement left.
// Two consecutive passes keep a state that crosses the thresholds while oscillating from passing.
//
// Dynamics: the run's own damped leapfrog (local damping), or FIRE (Bitzek, Bulatov, Gumbsch et
// al. 2006, Phys. Rev. Lett. 97:170201, the "fast inertial relaxation engine"), the velocity mixing
// v <- (1 - a) v + a |v| F/|F| with an adaptive time step, which reaches the same equilibrium in
// fewer steps on most packings (bench/results/relax_*.md).
#pragma once

namespace rd::dem {

enum class RelaxMethod : unsigned char { damped, fire };

struct RelaxCriterion {
  double force_tolerance = 1e-3;   ///< unbalanced-force ratio (-)
  /// The ratio while a segmented servo cylinder is active (-): its segments keep nudging the
  /// grains, a floor measured at 2.5e-3 - 1.2e-2 on 4 x 8 segments at 1 MPa (about 500 grains).
  double force_tolerance_segmented = 1e-2;
  double stress_tolerance = 5e-3;  ///< relative servo error (-)
  /// Boundary strain of the last interval over the boundary strain since the start (-); 0 = off.
  double boundary_motion_tolerance = 0.01;
  long check_interval = 50;        ///< steps between checks
  long max_steps = 50000;          ///< per relax; an unconverged relax is counted and reported
  RelaxMethod method = RelaxMethod::damped;
};

struct RelaxStats {
  long steps = 0;
  bool converged = false;
  double unbalanced_ratio = 0.0;
  double stress_error = 0.0;  ///< largest relative servo error at the end (-)
  double boundary_motion = 0.0;  ///< last interval's boundary strain over the total since the start (-)
};

}  // namespace rd::dem
