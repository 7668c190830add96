// Triaxial behaviour of small bonded samples (about 260 grains, seconds per test): trends that any
// bonded-particle model of a cemented sandstone must show, each against an independent expectation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "dem/compression.hpp"
#include "dem/curve_metrics.hpp"
#include "dem/sample_builder.hpp"
#include "../test_util.hpp"

using namespace rd;
using dem::DemEngine;

namespace {

dem::DemParams params(double lambda) {
  dem::DemParams p;
  p.density_scaling = 100;
  p.bond.lambda = lambda;
  p.bond.sigma_c = p.bond.tau_c = 10e6;
  p.bond.gap_tolerance = 0.05;
  return p;
}

/// One sample (built once per lambda), tested at each sigma_3; returns the curve metrics and the
/// largest servo error during loading.
struct Series {
  std::vector<dem::CurveMetrics> m;
  std::vector<double> servo_error, servo_error_to_peak;
};

Series run_series(double lambda, const std::vector<double>& s3) {
  DemEngine e(params(lambda));
  std::mt19937_64 rng(3);
  dem::build_sample(e, test::small_cylinder(0.4e-3, 0.8e-3, 3, 6), rng);
  if (lambda > 0) e.install_bonds(rng);
  e.set_time_step(e.critical_time_step());
  Series out;
  for (double c : s3) {
    DemEngine run = e;
    dem::CompressionSpec spec;
    spec.confining_stress = c;
    spec.strain_rate = 20;
    spec.strain_limit = 0.04;
    spec.history_interval = 100;
    const auto res = dem::run_compression(run, spec, {}, 2.0);
    std::vector<double> ea, q, el;
    for (const auto& r : res.rows) {
      ea.push_back(r.axial_strain);
      q.push_back(r.deviatoric_stress);
      el.push_back(r.lateral_strain);
    }
    out.m.push_back(dem::curve_metrics(ea, q, el));
    out.servo_error.push_back(res.max_confining_error);
    out.servo_error_to_peak.push_back(res.max_confining_error_to_peak);
  }
  return out;
}

const std::vector<double> kS3{0.5e6, 2e6, 6e6};

const Series& bonded() {
  static const Series s = run_series(0.5, kS3);  // shared by the tests below (built once)
  return s;
}

}  // namespace

TEST(Triaxial, PeakStrengthRisesWithConfiningStress) {
  const auto& s = bonded();
  EXPECT_LT(s.m[0].peak_q, s.m[1].peak_q);
  EXPECT_LT(s.m[1].peak_q, s.m[2].peak_q);
}

TEST(Triaxial, BrittlenessFallsAsConfiningStressRises) {
  // Brittle-to-ductile transition with confinement (Meng et al. 2015; seed paper section 2.2).
  const auto& s = bonded();
  EXPECT_GT(s.m[0].bi_p, s.m[2].bi_p);
  EXPECT_GT(s.m[0].bi_p, 0.05);  // a clear post-peak drop at low confinement
}

TEST(Triaxial, ServoHoldsConfiningStressWithinTwoPercent) {
  // Mean lateral stress of the 3 x 6 segments, averaged over each 100-step history interval.
  // Up to the peak at every confining stress; over the whole test where the confinement is well
  // above the stress jumps of single grain contacts on a segment (at 0.5 MPa the post-peak
  // collapse of this 260-grain sample moves the stress more: see the issue note).
  for (double err : bonded().servo_error_to_peak) EXPECT_LT(err, 0.02);
  EXPECT_LT(bonded().servo_error[1], 0.02);
  EXPECT_LT(bonded().servo_error[2], 0.02);
}

TEST(Triaxial, BondedSampleIsStrongerThanTheSamePackingUnbonded) {
  const Series loose = run_series(0.0, {kS3[0]});
  EXPECT_GT(bonded().m[0].peak_q, 1.5 * loose.m[0].peak_q);
}

TEST(Triaxial, WithoutCementTheFrictionAngleIsThatOfAFrictionalPacking) {
  // lambda -> 0: a cohesionless packing of spheres with mu = 0.5 and no rolling resistance. DEM
  // studies of such packings report peak friction angles of about 20-30 degrees (Thornton 2000,
  // Geotechnique 50:43; Suiker & Fleck 2004, J. Appl. Mech. 71:350); cohesion near zero.
  const Series s = run_series(0.0, {0.5e6, 2e6});
  const dem::MohrCoulomb mc = dem::mohr_coulomb_fit({0.5e6, 2e6}, {s.m[0].peak_q, s.m[1].peak_q});
  const double phi = mc.friction_angle * 180.0 / std::numbers::pi;
  EXPECT_GT(phi, 15.0);
  EXPECT_LT(phi, 33.0);
  EXPECT_LT(std::fabs(mc.cohesion), 0.2e6);
}
