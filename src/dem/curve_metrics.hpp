// reactdem DEM: what a triaxial stress-strain curve tells, each with its algorithm stated.
// Inputs are sampled curves (axial strain, deviatoric stress, lateral strain), compression positive.
#pragma once
#include <vector>

namespace rd::dem {

struct CurveMetrics {
  double peak_q = 0.0;              ///< peak deviatoric stress tau_p (Pa)
  double strain_at_peak = 0.0;      ///< axial strain at the peak (-)
  double young_modulus = 0.0;       ///< E50: tangent at 50 % of the peak on the pre-peak branch (Pa)
  double poisson_ratio = 0.0;       ///< -d(lateral)/d(axial) over the same window (-)
  double residual_q = 0.0;          ///< tau_r: mean q over the residual stage (Pa)
  double residual_start_strain = 0.0;  ///< axial strain where the residual stage starts (-)
  double k_ac = 0.0;                ///< slope peak -> start of residual (Pa per unit strain), <= 0
  double bi_p1 = 0.0, bi_p2 = 0.0, bi_p = 0.0;  ///< Meng et al. (2015) brittleness index and factors
  bool has_residual = false;        ///< false when the curve never left the peak region
};

/// Computes the metrics.
///  - Peak: the largest q sample.
///  - E50: least-squares slope of q(eps_a) over the pre-peak samples with q in [0.4, 0.6] q_peak
///    (at least 3 samples, else the two samples around 0.5 q_peak).
///  - Poisson ratio: least-squares slope of -eps_lat(eps_a)... taken as -d eps_lat / d eps_a with the
///    lateral strain compression positive, over the same window.
///  - Residual stage: q is smoothed by a moving mean over `smooth` samples; the residual stage starts
///    at the first post-peak sample after which the smoothed q stays within `band` * (q_peak - q_end)
///    of its final value q_end (the mean of the last 10 % of samples); tau_r is the mean q from there
///    to the end. When the post-peak drop is below 5 % of the peak there is no residual stage and
///    BIp = 0.
///  - k_ac = (tau_r - tau_p) / (eps_r - eps_p) (Meng et al. 2015, Rock Mech. Rock Eng. 48:1787);
///    BIp1 = (tau_p - tau_r) / tau_p, BIp2 = log10(|k_ac| / MPa) / 10 clipped to [0, 1],
///    BIp = BIp1 BIp2 (seed paper eq. 2).
CurveMetrics curve_metrics(const std::vector<double>& axial_strain, const std::vector<double>& q,
                           const std::vector<double>& lateral_strain, int smooth = 5, double band = 0.1);

struct MohrCoulomb {
  double cohesion = 0.0;        ///< c (Pa)
  double friction_angle = 0.0;  ///< phi (rad)
  double ucs = 0.0;             ///< intercept sigma_1 at sigma_3 = 0 (Pa)
  double slope = 0.0;           ///< d sigma_1 / d sigma_3 = (1 + sin phi) / (1 - sin phi) (-)
};

/// Least-squares line sigma_1 = ucs + slope sigma_3 through the peak states (sigma_1 = sigma_3 + q),
/// then sin phi = (slope - 1) / (slope + 1) and c = ucs (1 - sin phi) / (2 cos phi) (Jaeger, Cook &
/// Zimmerman 2007, Fundamentals of Rock Mechanics, eq. 4.42-4.44). Needs two or more states.
MohrCoulomb mohr_coulomb_fit(const std::vector<double>& sigma3, const std::vector<double>& peak_q);

}  // namespace rd::dem
