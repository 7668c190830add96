// Coupled alteration under constant boundary stress (src/coupler), with prescribed dissolution:
// the cement-ring inverse, the run-time conservation check, the boundary stress held, the
// Sac-Morane et al. (2024) k0 evolution and the Cha & Santamarina (2022) bound on shortening
// (../shared/reference/published.md, "DEM dissolution results"). Small boxes of about 350 grains.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <iostream>
#include <map>
#include <random>

#include "../test_util.hpp"
#include "coupler/alteration.hpp"
#include "coupler/cement.hpp"
#include "coupler/computed.hpp"
#include "chem/brine.hpp"
#include "chem/rates.hpp"
#include "../chem_test_util.hpp"
#include "coupler/prescribed.hpp"
#include "pore/geometry.hpp"
#include "common/error.hpp"
#include "dem/compression.hpp"
#include "dem/sample_builder.hpp"

using namespace rd;
using dem::DemEngine;

namespace {

// Molar volumes of the builtin database (data/reactdem_co2brine.dat, -Vm): calcite 36.9, hematite
// 30.39 cm3/mol; the tests only need them consistent between chemistry and coupler.
std::array<double, dem::kMaxMinerals> molar_volumes() {
  std::array<double, dem::kMaxMinerals> vm{};
  vm[static_cast<std::size_t>(dem::default_minerals::calcite)] = 36.9e-6;
  vm[static_cast<std::size_t>(dem::default_minerals::hematite)] = 30.39e-6;
  return vm;
}

dem::DemParams params() {
  dem::DemParams p;
  p.density_scaling = 100;
  p.bond.lambda = 0.5;
  p.bond.sigma_c = p.bond.tau_c = 10e6;
  p.bond.gap_tolerance = 0.05;
  return p;
}

/// A bonded box (a cube of `side`, 0.5 mm by default; grains 50-100 um), `calcite_grains` of them
/// pore-filling calcite.
DemEngine box_sample(unsigned seed, double calcite_grains = 0.0, const dem::DemParams& p = params(), double side = 0.5e-3) {
  DemEngine e(p);
  std::mt19937_64 rng(seed);
  dem::SampleSpec s;
  s.shape = dem::SampleShape::box;
  s.box = Eigen::Vector3d(side, side, side);
  s.calcite_grain_fraction = calcite_grains;
  s.calcite_in_largest_pores = calcite_grains > 0.0;
  dem::build_sample(e, s, rng);
  e.install_bonds(rng);
  e.set_time_step(e.critical_time_step());
  return e;
}

const DemEngine& sample(unsigned seed) {
  static std::map<unsigned, DemEngine> cache;  // built once per seed, copied by each test
  auto it = cache.find(seed);
  if (it == cache.end()) it = cache.emplace(seed, box_sample(seed)).first;
  return it->second;
}

coupler::AlterationSpec oedometric(double duration, double k0 = 0.2) {
  coupler::AlterationSpec a;
  a.path.kind = coupler::PathKind::oedometric;
  a.path.sigma_v = 2e6;
  a.path.initial_k0 = k0;
  a.duration = duration;
  a.dt_initial = 1.0;
  a.max_radius_change = 0.05;
  a.molar_volume = molar_volumes();
  return a;
}

coupler::AlterationResult dissolve_bonds(DemEngine& e, coupler::AlterationSpec a, double area_rate) {
  coupler::PrescribedSpec p;
  p.bond_area_rate = area_rate;
  coupler::PrescribedChemistry chem(p, a.molar_volume, e);
  return coupler::run_alteration(e, chem, a);
}

}  // namespace

TEST(CementRing, InverseRecoversTheRadiusApartTouchingAndOverlapping) {
  const double ri = 40e-6, rj = 30e-6;
  for (double gap : {2e-6, 0.0, -0.5e-6})
    for (double rb : {6e-6, 10e-6, 25e-6}) {  // beyond the 4.1 um overlap circle of the -0.5 um gap
      const double d = ri + rj + gap;
      const double v = coupler::cement_volume(ri, rj, d, rb);
      ASSERT_GT(v, 0.0);
      // Newton to 1e-15 relative in volume; V ~ Rb^4 near the axis, so Rb to ~1e-15 too.
      EXPECT_NEAR(coupler::cement_radius_for_volume(ri, rj, d, v, 1.2 * rb), rb, 1e-12 * rb) << gap << " " << rb;
      const double half = coupler::cement_radius_for_volume(ri, rj, d, 0.5 * v, rb);
      EXPECT_NEAR(coupler::cement_volume(ri, rj, d, half), 0.5 * v, 1e-13 * v);
    }
}

TEST(CementRing, ThinBondsTouchingFollowTheClosedForm) {
  // DESIGN.md section 3: V = pi Rb^4 / (4 R*), 1/R* = 1/Ri + 1/Rj, for Rb << R; the next term is
  // O((Rb/R)^2) relative, so 1e-3 relative at Rb/R = 0.01 is the closed form's own accuracy.
  const double ri = 50e-6, rj = 35e-6, rb = 0.01 * rj;
  const double rstar = 1.0 / (1.0 / ri + 1.0 / rj);
  EXPECT_NEAR(coupler::cement_volume(ri, rj, ri + rj, rb), std::numbers::pi * std::pow(rb, 4) / (4 * rstar),
              1e-3 * std::numbers::pi * std::pow(rb, 4) / (4 * rstar));
}

TEST(Alteration, ZeroRatesMoveNothingBeyondTheRelaxTolerance) {
  DemEngine e = sample(11);
  const auto res = dissolve_bonds(e, oedometric(5.0), 0.0);
  ASSERT_GE(res.rows.size(), 2u);
  const auto& last = res.rows.back();
  // A relaxed packing under held boundary stresses creeps only by what the relax tolerance lets
  // through; 1e-5 is a quarter of the strain of a first 2 %-of-area dissolution step (3.9e-5 in
  // inputs/examples/prescribed_k0.yaml). Measured: 1.5e-7.
  EXPECT_LT(std::fabs(last.axial_strain), 1e-5);
  EXPECT_EQ(last.bonds_intact, res.rows.front().bonds_intact);
  EXPECT_EQ(last.dissolved_mol[1], 0.0);
  std::cout << "zero-rate strain " << last.axial_strain << " rows " << res.rows.size() << "\n";
}

namespace {

/// A chemistry that books more moles than bond 0 holds: the run-time check must stop the run.
class OverDissolving final : public coupler::ChemistryModel {
 public:
  explicit OverDissolving(double vm) : vm_(vm) {}
  std::string name() const override { return "over-dissolving"; }
  coupler::Dissolution dissolve(const DemEngine& e, double) override {
    coupler::Dissolution d;
    d.bond_mol.assign(e.bonds().size(), 0.0);
    d.grain_mol.assign(e.particles().size(), 0.0);
    const auto& P = e.particles();
    const auto& B = e.bonds();
    const auto i = static_cast<Eigen::Index>(B.i[0]), j = static_cast<Eigen::Index>(B.j[0]);
    const double v = coupler::cement_volume(P.radius[i], P.radius[j], (P.x.col(j) - P.x.col(i)).norm(), B.radius[0]);
    d.bond_mol[0] = 1.5 * v / vm_;  // half as much again as the ring holds
    return d;
  }

 private:
  double vm_;
};

}  // namespace

TEST(Alteration, ConservationIsCheckedAtRunTimeAndNamesTheBond) {
  DemEngine e = sample(11);
  auto a = oedometric(1.0);
  OverDissolving chem(a.molar_volume[1]);
  const std::int64_t id = e.bonds().id[0];
  try {
    coupler::run_alteration(e, chem, a);
    FAIL() << "the run should have stopped";
  } catch (const ModelError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("conservation violated for calcite"), std::string::npos) << m;
    EXPECT_NE(m.find("bond " + std::to_string(id)), std::string::npos) << m;
  }
}

TEST(Alteration, BondsAndPoreFillingGrainsDissolveWithVolumeConserved) {
  DemEngine e = box_sample(5, 0.1);
  auto a = oedometric(30.0, 0.0);
  coupler::PrescribedSpec p;
  p.bond_area_rate = 0.04;  // all cement gone after 25 s
  p.grain_mineral = static_cast<int>(dem::default_minerals::calcite);
  p.grain_radius_rate = 0.03;  // below 0.3 R0 after 23 s: they leave with their bonds
  coupler::PrescribedChemistry chem(p, a.molar_volume, e);
  const double grains0 = static_cast<double>(e.particles().size());
  const auto res = coupler::run_alteration(e, chem, a);
  // Every step's solid loss matched moles x Vm (plus detached) to 1e-9 (the run would have thrown);
  // the rounding of the ring inverse is ~1e-15, so the recorded worst step is far below.
  EXPECT_LT(res.max_conservation_error, 1e-9);
  EXPECT_GT(res.rows.back().dissolved_mol[1], 0.0);
  EXPECT_GT(res.rows.back().bonds_dissolved, 0);
  EXPECT_GT(res.rows.back().grains_removed, 0);
  EXPECT_LE(res.rows.back().grains_removed, static_cast<long>(0.1 * grains0) + 1);
  std::cout << "conservation " << res.max_conservation_error << " removed " << res.rows.back().grains_removed
            << " dissolved bonds " << res.rows.back().bonds_dissolved << " strain " << res.rows.back().axial_strain << "\n";
}

// `alteration.stop_cements`: cement_gone waits only for the named cements. A box bonded half with
// calcite and half with hematite, both dissolving: with every calcite bond gone (removed here as
// dissolution removes them) the run is exhausted for [calcite] but not for every dissolving
// cement, nor for [hematite] (the paper's case: the carbonate cement gone while hematite, 10^4 times
// slower, stays).
TEST(Alteration, CementGoneWaitsOnlyForTheNamedCements) {
  dem::DemParams dp = params();
  const auto calcite = dem::default_minerals::calcite, hematite = dem::default_minerals::hematite;
  dp.bond.cement_fraction[calcite] = 0.5;
  dp.bond.cement_fraction[hematite] = 0.5;
  DemEngine e = box_sample(5, 0.0, dp);
  coupler::PrescribedSpec p;
  p.bond_area_rate = 0.04;
  p.cement_dissolves.fill(false);
  p.cement_dissolves[calcite] = p.cement_dissolves[hematite] = true;
  coupler::PrescribedChemistry chem(p, molar_volumes(), e);
  long n_calcite = 0, n_hematite = 0;
  for (auto c : e.bonds().cement) (c == calcite ? n_calcite : n_hematite) += 1;
  ASSERT_GT(n_calcite, 0);
  ASSERT_GT(n_hematite, 0);
  EXPECT_FALSE(chem.exhausted(e, {}));
  EXPECT_FALSE(chem.exhausted(e, {calcite}));
  std::vector<std::int64_t> ids;
  for (std::size_t b = 0; b < e.bonds().size(); ++b)
    if (e.bonds().cement[b] == calcite) ids.push_back(e.bonds().id[b]);
  EXPECT_EQ(e.set_bond_radii(ids, std::vector<double>(ids.size(), 0.0)), ids.size());  // below removal_fraction: dissolved
  EXPECT_TRUE(chem.exhausted(e, {calcite}));
  EXPECT_FALSE(chem.exhausted(e, {}));
  EXPECT_FALSE(chem.exhausted(e, {hematite}));
  EXPECT_FALSE(chem.exhausted(e, {calcite, hematite}));
}

TEST(Alteration, OedometricK0RisesFromPointTwoIntoThePublishedBand) {
  // Sac-Morane et al. (2024): from k0 = 0.2, dissolving the bonds under oedometric load raises k0
  // towards an attractor of 0.3-0.4. Three seeds; each must cross into the band from below and
  // hold the vertical stress within 1 % at every recorded state.
  for (unsigned seed : {11u, 12u, 13u}) {
    DemEngine e = sample(seed);
    auto a = oedometric(60.0);
    a.stop_when_cement_gone = true;
    const auto res = dissolve_bonds(e, a, 0.02);
    EXPECT_NEAR(res.rows.front().k0, 0.2, 0.01) << seed;
    bool in_band = false;
    double max_err = 0.0;
    for (const auto& r : res.rows) {
      in_band = in_band || (r.k0 >= 0.3 && r.k0 <= 0.4);
      max_err = std::fmax(max_err, std::fabs(r.sigma_axial / a.path.sigma_v - 1.0));
    }
    EXPECT_TRUE(in_band) << seed;
    EXPECT_GT(res.rows.back().k0, 0.3) << seed;
    EXPECT_LT(max_err, 0.01) << seed;
    EXPECT_EQ(res.stop_reason, "cement_gone");
    std::cout << "seed " << seed << " k0 final " << res.rows.back().k0 << " strain " << res.rows.back().axial_strain
              << " steps " << res.coupled_steps << " relax mean " << res.relax_steps_total / std::max<long>(1, res.coupled_steps)
              << " err " << max_err << "\n";
  }
}

TEST(Alteration, OedometricK0EndsInThePublishedBandAtThePublishedStressToStiffnessRatio) {
  // Sac-Morane et al. (2024) report k0 tending to 0.3-0.4 once every bond has dissolved. At our
  // default stiffness (E = 1 GPa under 2 MPa) k0 ends at 0.53-0.58 (docs/alteration.md); the
  // contact stiffness relative to the vertical stress is what differs. Their public YADE script
  // (AcidOedo_Rock.py, cement "11BB": young 760 MPa, P_load 10 MPa; contact stiffness
  // kn = 2 E Ra Rb / (Ra + Rb) = E r for equal spheres, YADE's FrictPhys convention) has
  // sigma_v / (kn / r) = 10 / 760 = 0.013. Ours is kn = E pi r^2 / (2 r) = 1.571 E r (LinearLaw,
  // "min" rc), so under 2 MPa the same ratio is E = 2 MPa / (0.013 x 1.571) = 98 MPa, bond modulus
  // alike. There, from k0 = 0.2 to full dissolution, k0 must end inside 0.3-0.4 on three seeds,
  // with sigma_v held within 1 % throughout (measured here: 0.386, 0.392, 0.371). The box is
  // inputs/examples/prescribed_k0.yaml's 0.6 mm (510-560 grains; theirs has 3000): with that
  // example's build, seeds 11-17 end at 0.347-0.386 (at 50 MPa 0.347-0.375, at 152 MPa
  // 0.378-0.425), while on the 0.5 mm box (about 300 grains) they scatter more (0.349, 0.414,
  // 0.368 for seeds 11-13).
  dem::DemParams p = params();
  std::get<dem::LinearLaw>(p.contact).E = 98e6;
  p.bond.E = 98e6;
  for (unsigned seed : {11u, 12u, 13u}) {
    DemEngine e = box_sample(seed, 0.0, p, 0.6e-3);
    auto a = oedometric(200.0);
    a.stop_when_cement_gone = true;
    const auto res = dissolve_bonds(e, a, 0.02);
    double max_err = 0.0;
    for (const auto& r : res.rows) max_err = std::fmax(max_err, std::fabs(r.sigma_axial / a.path.sigma_v - 1.0));
    EXPECT_EQ(res.stop_reason, "cement_gone") << seed;
    EXPECT_NEAR(res.rows.front().k0, 0.2, 0.01) << seed;
    EXPECT_GE(res.rows.back().k0, 0.3) << seed;
    EXPECT_LE(res.rows.back().k0, 0.4) << seed;
    EXPECT_LT(max_err, 0.01) << seed;
    std::cout << "seed " << seed << " k0 final " << res.rows.back().k0 << " axial strain " << res.rows.back().axial_strain
              << " steps " << res.coupled_steps << "\n";
  }
}

TEST(Alteration, ShorteningStaysBelowTheSolubleVolumeFraction) {
  // Cha & Santamarina (2022): under constant vertical stress and zero lateral strain the vertical
  // shortening dH/H0 stays below the soluble (dissolved) volume fraction of the sample.
  DemEngine e = box_sample(7, 0.15);
  auto a = oedometric(30.0, 0.0);
  coupler::PrescribedSpec p;
  p.bond_area_rate = 0.03;
  p.grain_mineral = static_cast<int>(dem::default_minerals::calcite);
  p.grain_radius_rate = 0.03;
  coupler::PrescribedChemistry chem(p, a.molar_volume, e);
  double v0 = 0.0;
  const auto res = coupler::run_alteration(e, chem, a, [&](const DemEngine& eng, const coupler::AlterationRow& r) {
    if (r.step == 0) v0 = eng.sample_volume();
  });
  double soluble = 0.0;
  for (std::size_t m = 0; m < 5; ++m) soluble += res.rows.back().dissolved_mol[m] * a.molar_volume[m] + res.detached_m3[m];
  const double fraction = soluble / v0;
  EXPECT_GT(res.rows.back().axial_strain, 0.0);
  EXPECT_LT(res.rows.back().axial_strain, fraction);
  std::cout << "shortening " << res.rows.back().axial_strain << " soluble fraction " << fraction << "\n";
}

TEST(Alteration, HalvingTheStepGivesTheSameEndState) {
  // dt is bounded by the radius change per step; halving that bound halves dt. The end state must
  // agree: k0 to 0.01 and the axial strain to 2 % (measured: 0.0014 and 0.4 %; bond breaks are
  // discrete events and the relax tolerance leaves a path-dependent residue, so not to rounding).
  auto run = [](double change) {
    DemEngine e = sample(11);
    auto a = oedometric(30.0);
    a.max_radius_change = change;
    a.dt_initial = 0.5;
    return dissolve_bonds(e, a, 0.02);
  };
  const auto coarse = run(0.04), fine = run(0.02);
  EXPECT_GT(fine.coupled_steps, coarse.coupled_steps);
  EXPECT_NEAR(fine.rows.back().k0, coarse.rows.back().k0, 0.01);
  EXPECT_NEAR(fine.rows.back().axial_strain, coarse.rows.back().axial_strain, 0.02 * coarse.rows.back().axial_strain);
  std::cout << "k0 " << coarse.rows.back().k0 << " vs " << fine.rows.back().k0 << "; strain " << coarse.rows.back().axial_strain
            << " vs " << fine.rows.back().axial_strain << "; steps " << coarse.coupled_steps << " vs " << fine.coupled_steps << "\n";
}

TEST(Alteration, TriaxialPathHoldsBothStresses) {
  DemEngine e = sample(12);
  coupler::AlterationSpec a = oedometric(20.0, 0.0);
  a.path.kind = coupler::PathKind::triaxial;
  a.path.sigma_v = 3e6;
  a.path.sigma_h = 1e6;
  const auto res = dissolve_bonds(e, a, 0.02);
  for (const auto& r : res.rows) {
    // The relax criterion holds every servo to 0.5 %; 1 % is the bound on the path.
    EXPECT_NEAR(r.sigma_axial / 3e6, 1.0, 0.01) << r.t;
    EXPECT_NEAR(r.sigma_lateral / 1e6, 1.0, 0.01) << r.t;
  }
  EXPECT_GT(res.rows.back().axial_strain, 0.0);
}

namespace {

/// Peak deviatoric stress (Pa) of a triaxial test at 2 MPa on `e`.
double peak_at_2mpa(const DemEngine& e) {
  DemEngine run = e;
  dem::CompressionSpec spec;
  spec.confining_stress = 2e6;
  spec.strain_rate = 20;
  spec.strain_limit = 0.04;
  spec.history_interval = 100;
  return dem::run_compression(run, spec, {}, 2.0).peak_deviatoric_stress;
}

/// The seed's alterations on a copy of `base` under 1 MPa isotropic stress: pore-filling calcite
/// grains removed and/or every bond thinned to half its section.
DemEngine altered(const DemEngine& base, bool remove_grains, bool thin_bonds) {
  DemEngine e = base;
  coupler::AlterationSpec a;
  a.path.kind = coupler::PathKind::isotropic;
  a.path.sigma_v = 1e6;
  a.duration = 10.0;
  a.dt_initial = 1.0;
  a.max_radius_change = 0.05;
  a.molar_volume = molar_volumes();
  coupler::PrescribedSpec p;
  p.bond_area_rate = thin_bonds ? 0.05 : 0.0;
  if (remove_grains) {
    p.grain_mineral = static_cast<int>(dem::default_minerals::calcite);
    p.remove_grains = true;
  }
  coupler::PrescribedChemistry chem(p, a.molar_volume, e);
  coupler::run_alteration(e, chem, a);
  return e;
}

}  // namespace

TEST(Alteration, RemovingGrainsAndThinningBondsEachWeakenTheSample) {
  // The seed paper's finding (section 3.3): both alterations lower the peak strength on their own,
  // and together more than either. Same sample (about 260 grains, 10 % calcite in the largest
  // pores) and the same 1 MPa isotropic path for all four.
  DemEngine base(params());
  std::mt19937_64 rng(3);
  dem::SampleSpec s = test::small_cylinder(0.4e-3, 0.8e-3, 3, 6);
  s.calcite_grain_fraction = 0.1;
  s.calcite_in_largest_pores = true;
  dem::build_sample(base, s, rng);
  base.install_bonds(rng);
  base.set_time_step(base.critical_time_step());
  const double q0 = peak_at_2mpa(altered(base, false, false));
  const double q_grains = peak_at_2mpa(altered(base, true, false));
  const double q_bonds = peak_at_2mpa(altered(base, false, true));
  const double q_both = peak_at_2mpa(altered(base, true, true));
  std::cout << "peaks (MPa): unaltered " << q0 / 1e6 << ", grains removed " << q_grains / 1e6 << ", bonds thinned "
            << q_bonds / 1e6 << ", both " << q_both / 1e6 << "\n";
  EXPECT_LT(q_grains, q0);
  EXPECT_LT(q_bonds, q0);
  EXPECT_LT(q_both, std::fmin(q_grains, q_bonds));
}

TEST(BondHeterogeneity, BondedFractionAndLognormalAreasHaveTheirStatistics) {
  // Same packing (same seed) bonded on every candidate contact, and on a fraction 0.5 of them with
  // lognormal section areas of CV 0.5 about the rule's pi Rb^2 (mean kept).
  auto bonded = [](double fraction, double cv) {
    dem::DemParams p = params();
    p.bond.bonded_fraction = fraction;
    p.bond.area_cv = cv;
    return box_sample(21, 0.0, p);
  };
  const DemEngine all = bonded(1.0, 0.0), half = bonded(0.5, 0.5);
  const double n = static_cast<double>(all.bonds().size()), k = static_cast<double>(half.bonds().size());
  // Binomial(n, 0.5): 4 standard deviations, sqrt(n / 4) each.
  EXPECT_NEAR(k / n, 0.5, 4.0 * std::sqrt(0.25 / n)) << k << " of " << n;
  double ratio = 0.0, ratio2 = 0.0;
  const auto& P = half.particles();
  const auto& B = half.bonds();
  for (std::size_t b = 0; b < B.size(); ++b) {
    const double rule = 0.5 * 0.5 * (P.radius[B.i[b]] + P.radius[B.j[b]]);  // lambda (Ri + Rj) / 2
    const double f = std::pow(B.radius[static_cast<Eigen::Index>(b)] / rule, 2);
    ratio += f;
    ratio2 += f * f;
    EXPECT_EQ(B.radius[static_cast<Eigen::Index>(b)], B.radius0[static_cast<Eigen::Index>(b)]);
  }
  const double mean = ratio / k, var = ratio2 / k - mean * mean;
  // Mean 1 to 4 standard errors (0.5 / sqrt(k)); the cap at min(Ri, Rj) only trims the far tail
  // (factor > (2 min / (lambda (Ri + Rj)))^2 >= 1.77 for 50-100 um grains), lowering the mean a little.
  EXPECT_NEAR(mean, 1.0, 4.0 * 0.5 / std::sqrt(k));
  EXPECT_NEAR(std::sqrt(var), 0.5, 0.1);
}

namespace {

/// CO2-saturated 1 molal NaCl flowing into calcite-equilibrated brine (0.1 atm CO2), Palandri &
/// Kharaka calcite on the calcite bonds; 1 kPa across a 0.5 mm box.
coupler::NetworkChemistrySpec calcite_network(const chem::ChemicalSystem& sys, double max_step_pv,
                                             chem::Split split = chem::Split::lie) {
  coupler::NetworkChemistrySpec n;
  n.split = split;
  chem::BrineRecipe in;
  in.molalities = {{"Na", 1.0}, {"Cl", 1.0}};
  in.co2_saturated = true;
  n.inlet = chem::make_brine(sys, in);
  chem::BrineRecipe ini = in;
  ini.co2_fugacity_atm = 0.1;
  ini.equilibrate_with = {"Calcite"};
  n.initial = chem::make_brine(sys, ini);
  n.kinetics = chem::single_mineral_problem(sys, n.initial.input, n.inlet.phi_co2, "Calcite", 1.0, 1.0,
                                            chem::palandri_kharaka("calcite"));
  n.kinetics.rtol = 1e-8;
  n.kinetics.atol = 1e-20;
  n.surfaces = {{0, true, static_cast<int>(dem::default_minerals::calcite), 36.9e-6}};
  n.flow.pressure_drop = 1.0;
  n.dispersivity = 5e-5;
  n.diffusion = 1e-9;
  n.max_step_pore_volumes = max_step_pv;
  return n;
}

struct ComputedRun {
  coupler::AlterationResult res;
  double reacted = 0, unbooked = 0, balance = 0, pv_time = 0;
  double cvode_steps_per_cell_step = 0;
  double aqueous_time = 0;  ///< s the reactive transport advanced
};

ComputedRun computed_run(const chem::ChemicalSystem& sys, double duration, double max_step_pv,
                         chem::Split split = chem::Split::lie, const coupler::QuasiSteady& qs = {},
                         double max_radius_change = 0.05) {
  DemEngine e = sample(11);
  auto a = oedometric(duration, 0.3);
  a.dt_initial = duration;  // every step at the chemistry's bound, max_step_pv pore volumes
  a.max_radius_change = max_radius_change;
  coupler::NetworkChemistrySpec ns = calcite_network(sys, max_step_pv, split);
  ns.quasi_steady = qs;
  std::unique_ptr<coupler::ChemistryModel> kept;
  ComputedRun out;
  out.res = coupler::run_alteration(
      e, [&](const DemEngine& eng) { return std::make_unique<coupler::NetworkChemistry>(ns, eng); }, a, {}, {}, &kept);
  const auto& net = dynamic_cast<const coupler::NetworkChemistry&>(*kept);
  for (const auto& r : net.transport().reacted()) out.reacted += r.sum();
  out.unbooked = net.unbooked_mol()[1];
  out.balance = net.transport().balance().relative_error();
  out.pv_time = net.pore_volume_time();
  const chem::BatchStats st = net.integration();
  out.cvode_steps_per_cell_step = static_cast<double>(st.steps) / static_cast<double>(st.advances);
  out.aqueous_time = net.aqueous_time();
  return out;
}

}  // namespace

namespace {
// One coupled step of a network model on an engine that does not move: dissolve, accept, sync.
void coupled_step(coupler::NetworkChemistry& m, const DemEngine& e, double dt) {
  m.dissolve(e, dt);
  m.accept();
  m.sync(e);
}
}  // namespace

TEST(ComputedAlteration, MolesTheBrineDissolvedAreTheMolesTheBondsLost) {
  // Every mole the pores' kinetic cells dissolved is booked to a bond (or reported as unbooked when
  // a bond held less), the bonds lost exactly that solid volume (run-time check, 1e-9), and the
  // transport conserves every component (inflow - outflow - reacted - stored, PHREEQC-style book).
  const chem::ChemicalSystem sys = test::builtin_system();
  const ComputedRun r = computed_run(sys, 30.0, 0.5);
  const auto& last = r.res.rows.back();
  ASSERT_GT(last.dissolved_mol[1], 0.0);
  // Summing ~1e3 pores' extents in another order: 1e-12 relative.
  EXPECT_NEAR(last.dissolved_mol[1] + r.unbooked, r.reacted, 1e-12 * r.reacted);
  EXPECT_LT(r.res.max_conservation_error, 1e-9);
  EXPECT_LT(r.balance, 1e-9);
  // CO2 brine at 25 C against calcite: acidic at the outlet and carrying Ca out.
  EXPECT_LT(last.effluent.pH, 6.5);
  EXPECT_GT(last.effluent.Ca_molal, 1e-4);
  // Steps bounded by half a residence time, the residence time of the step's start: the flow
  // follows the cement (at a fixed pressure drop the water rate is proportional to k).
  for (std::size_t i = 1; i < r.res.rows.size(); ++i) {
    const double pv_then = r.pv_time * r.res.rows.back().permeability / r.res.rows[i - 1].permeability;
    EXPECT_LE(r.res.rows[i].dt, 0.5 * pv_then * (1 + 1e-9)) << "row " << i;
  }
  // Dissolving cement opens the throats: the permeability rises from step to step.
  for (std::size_t i = 1; i < r.res.rows.size(); ++i) EXPECT_GT(r.res.rows[i].permeability, r.res.rows[i - 1].permeability) << i;
  std::cout << "dissolved " << last.dissolved_mol[1] << " mol, unbooked " << r.unbooked << ", pH " << last.effluent.pH
            << ", Ca " << last.effluent.Ca_molal << ", steps " << r.res.coupled_steps << ", balance " << r.balance << "\n";
}

TEST(ComputedAlteration, TheLieSplitConvergesAsTheStepShrinks) {
  // The split closes each pore for a step: its error is first order in the step. Steps of 0.4,
  // 0.2 and 0.1 pore volumes over the same 10 s: the dissolved moles must converge (each halving
  // changes them less than the one before, by at least 1.5x; first order gives 2x, measured 1.86x
  // with the flow following the cement), and the last halving by under 10 % (measured 7.5 %: the
  // default 0.1 carries an error of that order, stated in docs/alteration.md).
  const chem::ChemicalSystem sys = test::builtin_system();
  std::vector<double> n;
  for (double pv : {0.4, 0.2, 0.1}) n.push_back(computed_run(sys, 10.0, pv).res.rows.back().dissolved_mol[1]);
  std::cout << "dissolved " << n[0] << ", " << n[1] << ", " << n[2] << "\n";
  EXPECT_GT(std::fabs(n[1] - n[0]), 1.5 * std::fabs(n[2] - n[1]));
  EXPECT_LT(std::fabs(n[2] / n[1] - 1.0), 0.10);
}

TEST(Alteration, OedometricCylinderHasNoLateralStrainAndHoldsTheVerticalStress) {
  // The rigid lateral wall of a cylinder (zero lateral strain) with the top platen a servo: the
  // lateral strain stays exactly zero (rigid segments do not move), sigma_v within 1 %, and the
  // sample shortens as its bonds thin.
  DemEngine e(params());
  std::mt19937_64 rng(3);
  dem::SampleSpec s = test::small_cylinder(0.4e-3, 0.8e-3, 3, 6);
  dem::build_sample(e, s, rng);
  e.install_bonds(rng);
  e.set_time_step(e.critical_time_step());
  const auto res = dissolve_bonds(e, oedometric(20.0, 0.0), 0.04);
  for (const auto& r : res.rows) {
    EXPECT_EQ(r.lateral_strain, 0.0) << r.t;
    EXPECT_NEAR(r.sigma_axial / 2e6, 1.0, 0.01) << r.t;
  }
  EXPECT_GT(res.rows.back().axial_strain, 0.0);
  EXPECT_GT(res.rows.back().k0, 0.0);
}

TEST(ComputedAlteration, StrangAndLieDifferFarLessThanHalvingTheStep) {
  // The splitting error is not what limits the coupled step: Strang (reactions dt/2, transport,
  // reactions dt/2) and Lie (transport, reactions) dissolve the same moles over 10 s at 0.2 pore
  // volumes per step to well under a tenth of what halving the step changes (measured: 1.7e-12 of
  // 2.16e-9 mol against 1.6e-10, a ratio of 0.010). The first-order term is the backward-Euler
  // transport's (chem/transport.hpp), which Strang does not remove. Strang also runs on pores at
  // equilibrium from the first half-step (it failed in CVODE before the extents' tolerance floor).
  const chem::ChemicalSystem sys = test::builtin_system();
  const double lie = computed_run(sys, 10.0, 0.2).res.rows.back().dissolved_mol[1];
  const double strang = computed_run(sys, 10.0, 0.2, chem::Split::strang).res.rows.back().dissolved_mol[1];
  const double halved = computed_run(sys, 10.0, 0.1).res.rows.back().dissolved_mol[1];
  std::cout << "lie " << lie << ", strang " << strang << ", lie at half the step " << halved << "\n";
  ASSERT_GT(lie, 0.0);
  EXPECT_LT(std::fabs(strang - lie), 0.1 * std::fabs(halved - lie));
}

TEST(ComputedAlteration, ModelLoadedFromItsSaveDissolvesTheSameMoles) {
  // NetworkChemistry::save/load (what a resumed computed run uses): a model made from the same
  // start and loaded from a save taken after two steps books the third step's moles bit for bit as
  // the saved model does; a save of another sample's network is refused by its lengths.
  const chem::ChemicalSystem sys = test::builtin_system();
  const DemEngine e = sample(11);
  const coupler::NetworkChemistrySpec ns = calcite_network(sys, 0.2);
  coupler::NetworkChemistry a(ns, e);
  const double dt = 0.2 * a.pore_volume_time();
  for (int s = 0; s < 2; ++s) coupled_step(a, e, dt);
  const std::vector<char> bytes = a.save();
  coupler::NetworkChemistry b(ns, e);
  b.load(bytes);
  EXPECT_TRUE(b.save() == bytes) << "the loaded model saves other bytes";
  const coupler::Dissolution da = a.dissolve(e, dt), db = b.dissolve(e, dt);
  double total = 0.0;
  ASSERT_EQ(da.bond_mol.size(), db.bond_mol.size());
  for (std::size_t k = 0; k < da.bond_mol.size(); ++k) {
    EXPECT_EQ(da.bond_mol[k], db.bond_mol[k]) << "bond slot " << k;
    total += da.bond_mol[k];
  }
  EXPECT_GT(total, 0.0);
  EXPECT_EQ(a.effluent().pH, b.effluent().pH);
  EXPECT_EQ(a.transport().balance().relative_error(), b.transport().balance().relative_error());
  coupler::NetworkChemistry other(ns, sample(12));
  try {
    other.load(bytes);
    ADD_FAILURE() << "another sample's network loaded";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("computed-chemistry checkpoint"), std::string::npos) << err.what();
  }
}

namespace {
// Composition of every cell's solution: totals per mole of its H2O component (-), by pore.
std::vector<Eigen::VectorXd> composition(const chem::ReactiveTransport& rt) {
  std::vector<Eigen::VectorXd> c;
  for (std::size_t i = 0; i < rt.cells(); ++i) c.push_back(rt.cell(i).solution().totals / rt.cell(i).solution().water_moles);
  return c;
}

// The slot of the grain nearest the sample's centre (every wall at least three radii away).
std::size_t interior_grain(const DemEngine& e) {
  const auto& P = e.particles();
  const Eigen::Vector3d mid = P.x.leftCols(static_cast<Eigen::Index>(P.size())).rowwise().mean();
  std::size_t best = 0;
  for (std::size_t g = 1; g < P.size(); ++g)
    if ((P.x.col(static_cast<Eigen::Index>(g)) - mid).norm() < (P.x.col(static_cast<Eigen::Index>(best)) - mid).norm()) best = g;
  return best;
}
}  // namespace

TEST(NetworkRebuild, AnUnchangedPackingKeepsEveryPoresSolution) {
  // A rebuild of the same packing gives the same network, and every pore takes its own solution
  // back (its centroid is the nearest), scaled to rho V of free water: its composition (totals
  // per mole of H2O component) is unchanged to round-off (1e-13 relative: one scaling, one
  // division). The next step dissolves the moles the model without the rebuild dissolves, to
  // within 10 x the relative water change: the old transport carries the free water of its
  // matrix's factorisation (the start's, rho V), the rebuilt one the water the dissolution left,
  // which shifts every concentration by that fraction (4.2e-4), and a rate near saturation,
  // proportional to 1 - Omega, changes up to 1 / (1 - Omega) times more (measured: 1.6e-3).
  const chem::ChemicalSystem sys = test::builtin_system();
  const DemEngine e = sample(11);
  const coupler::NetworkChemistrySpec ns = calcite_network(sys, 0.2);
  coupler::NetworkChemistry a(ns, e), b(ns, e);
  const double dt = 0.2 * a.pore_volume_time();
  for (auto* m : {&a, &b})
    for (int s = 0; s < 2; ++s) coupled_step(*m, e, dt);
  EXPECT_EQ(a.rebuilds(), 0) << a.last_rebuild_reason();
  EXPECT_EQ(a.rebuild_reason(e), "");
  const std::size_t pores = a.network().net.pores(), throats = a.network().net.throats();
  const std::vector<Eigen::VectorXd> c0 = composition(a.transport());
  a.rebuild(e);
  EXPECT_EQ(a.rebuilds(), 1);
  ASSERT_EQ(a.network().net.pores(), pores);
  EXPECT_EQ(a.network().net.throats(), throats);
  const std::vector<Eigen::VectorXd> c1 = composition(a.transport());
  double worst = 0.0;
  for (std::size_t q = 0; q < pores; ++q)
    for (Eigen::Index k = 1; k < c0[q].size(); ++k)
      worst = std::fmax(worst, std::fabs(c1[q][k] - c0[q][k]) / std::fmax(std::fabs(c0[q][k]), 1e-300));
  EXPECT_LT(worst, 1e-13);
  EXPECT_NEAR(a.permeability(), b.permeability(), 1e-9 * b.permeability());
  const coupler::Dissolution da = a.dissolve(e, dt), db = b.dissolve(e, dt);
  double na = 0.0, nb = 0.0;
  for (double n : da.bond_mol) na += n;
  for (double n : db.bond_mol) nb += n;
  ASSERT_GT(nb, 0.0);
  EXPECT_NEAR(na, nb, 10.0 * std::fabs(a.rebuild_water_change_kg()) / a.network().water_kg * nb);
  std::cout << "worst composition change " << worst << ", moles " << na << " vs " << nb << ", water change "
            << a.rebuild_water_change_kg() << " kg of " << a.network().water_kg << "\n";
}

TEST(NetworkRebuild, ARemovedGrainsSpaceJoinsThePores) {
  // Removing an interior grain (its bonds leave with it) makes the network rebuild, and the pore
  // volume grows by what the grain and its cement held: 4/3 pi r^3 - the lenses it shared with the
  // grains it overlaps + the rings V(Rb) of its bonds (closed forms, the triangulation not used),
  // to 1e-9 of the sample volume (the network's own volume closure, tested in test_pore_network).
  // The run goes on: the next step's moles go to bonds of the engine, all of them booked.
  const chem::ChemicalSystem sys = test::builtin_system();
  DemEngine e = sample(11);
  const coupler::NetworkChemistrySpec ns = calcite_network(sys, 0.2);
  coupler::NetworkChemistry a(ns, e);
  const double dt = 0.2 * a.pore_volume_time();
  coupled_step(a, e, dt);
  const double pore_before = a.network().net.health.pore_volume;
  const auto& P = e.particles();
  const std::size_t g = interior_grain(e);
  const auto gi = static_cast<Eigen::Index>(g);
  double freed = coupler::sphere_volume(P.radius[gi]);
  for (std::size_t h = 0; h < P.size(); ++h)
    if (h != g) {
      const auto hi = static_cast<Eigen::Index>(h);
      freed -= pore::sphere_overlap(P.radius[gi], P.radius[hi], (P.x.col(hi) - P.x.col(gi)).norm()).lens;
    }
  const auto& B = e.bonds();
  int bonds = 0;
  for (std::size_t k = 0; k < B.size(); ++k)
    if (B.i[k] == static_cast<std::int32_t>(g) || B.j[k] == static_cast<std::int32_t>(g)) {
      const auto i = static_cast<Eigen::Index>(B.i[k]), j = static_cast<Eigen::Index>(B.j[k]);
      freed += coupler::cement_volume(P.radius[i], P.radius[j], (P.x.col(j) - P.x.col(i)).norm(), B.radius[static_cast<Eigen::Index>(k)]);
      ++bonds;
    }
  ASSERT_GT(bonds, 0);
  // Every component's total over the pores, and its largest concentration per mole of the H2O
  // component (the transport's own composition; a mixture of pores stays within their range).
  auto totals_and_peak = [](const chem::ReactiveTransport& rt) {
    const Eigen::Index nc = rt.cell(0).solution().totals.size();
    std::pair<Eigen::VectorXd, Eigen::VectorXd> tp{Eigen::VectorXd::Zero(nc), Eigen::VectorXd::Zero(nc)};
    for (std::size_t i = 0; i < rt.cells(); ++i) {
      const chem::SpeciationInput& s = rt.cell(i).solution();
      tp.first += s.totals;
      tp.second = tp.second.cwiseMax(s.totals.cwiseAbs() / s.water_moles);
    }
    return tp;
  };
  const auto [total_before, peak_before] = totals_and_peak(a.transport());
  e.remove_particles({P.id[g]});
  EXPECT_NE(a.rebuild_reason(e).find("left"), std::string::npos) << a.rebuild_reason(e);
  a.sync(e);
  ASSERT_EQ(a.rebuilds(), 1);
  const auto& h = a.network().net.health;
  EXPECT_NEAR(h.pore_volume - pore_before, freed, 1e-9 * h.sample_volume);
  EXPECT_LT(h.volume_closure, 1e-9);
  // The new pore space took water in (rho x the freed volume, less the bound-water difference).
  EXPECT_GT(a.rebuild_water_change_kg(), 0.0);
  // The remap conserves every component but for the water exchange (coupler/remap.hpp; its exact
  // identities in tests/unit/test_remap.cpp): the booked change is what the pores hold more (1e-12
  // of the totals: one sum over ~1,700 pores in another order), and the new pores hold mixtures of
  // old ones, so no composition exceeds the old pores' largest (1e-12: one scaling each).
  const auto [total_after, peak_after] = totals_and_peak(a.transport());
  for (Eigen::Index k = 1; k < total_before.size(); ++k) {
    EXPECT_NEAR(total_after[k] - total_before[k], a.rebuild_solute_change_mol()[k], 1e-12 * std::fabs(total_before[k])) << k;
    EXPECT_LE(peak_after[k], peak_before[k] * (1.0 + 1e-12)) << k;
  }
  EXPECT_GE(a.rebuild_gross_exchange_kg(), std::fabs(a.rebuild_water_change_kg()) * (1.0 - 1e-9));
  const std::array<double, dem::kMaxMinerals> unbooked0 = a.unbooked_mol();
  const coupler::Dissolution d = a.dissolve(e, dt);
  a.accept();  // what the step left unbooked is booked when it is taken
  ASSERT_EQ(d.bond_mol.size(), e.bonds().size());
  double booked = 0.0, reacted = 0.0;
  for (double n : d.bond_mol) booked += n;
  for (const auto& r : a.transport().reacted()) reacted += r.sum();
  EXPECT_GT(booked, 0.0);
  EXPECT_NEAR(booked + a.unbooked_mol()[1] - unbooked0[1], reacted, 1e-12 * reacted);
  EXPECT_LT(a.balance_error(), 1e-9);
  std::cout << "freed " << freed << " m3 (" << bonds << " bonds), pore volume +" << h.pore_volume - pore_before
            << ", water change " << a.rebuild_water_change_kg() << " kg (gross " << a.rebuild_gross_exchange_kg()
            << "), solute change " << a.rebuild_solute_change_mol().transpose() << " mol of " << total_before.transpose() << "\n";
}

TEST(NetworkRebuild, AFloatingGrainCountsOnlyOnceItLeftItsCage) {
  // A grain that touches nothing (no contact, no bond) keeps its velocity under local damping and
  // flies about its cage; moved 0.5 mean radii it keeps the network (threshold 0.1), moved 1.2 it
  // rebuilds it; a change of its radius counts as any grain's. A grain of the skeleton moved 0.5
  // rebuilds it.
  const chem::ChemicalSystem sys = test::builtin_system();
  DemEngine e = sample(11);
  const coupler::NetworkChemistrySpec ns = calcite_network(sys, 0.2);
  coupler::NetworkChemistry a(ns, e);
  coupled_step(a, e, 0.2 * a.pore_volume_time());
  ASSERT_EQ(a.rebuild_reason(e), "");
  const auto& P = e.particles();
  const double mean_r = P.radius.head(static_cast<Eigen::Index>(P.size())).mean();
  const std::vector<int> c = e.coordination_per_particle();
  const auto floating = std::find(c.begin(), c.end(), 0);
  ASSERT_NE(floating, c.end()) << "the sample has no grain that touches nothing";
  const auto g = static_cast<std::size_t>(floating - c.begin());
  const Eigen::Vector3d x0 = P.x.col(static_cast<Eigen::Index>(g));
  e.set_position(g, x0 + Eigen::Vector3d(0.5 * mean_r, 0, 0));
  EXPECT_EQ(a.rebuild_reason(e), "");
  e.set_position(g, x0 + Eigen::Vector3d(1.2 * mean_r, 0, 0));
  EXPECT_NE(a.rebuild_reason(e).find(fmt::format("grain {};", P.id[g])), std::string::npos) << a.rebuild_reason(e);
  e.set_position(g, x0);
  EXPECT_EQ(a.rebuild_reason(e), "");
  // Its radius still counts as any grain's (a pore-filling grain that dissolves floats, often).
  const double r0 = P.radius[static_cast<Eigen::Index>(g)];
  e.set_particle_radii({P.id[g]}, {0.9 * r0});
  EXPECT_NE(a.rebuild_reason(e).find("radius changed by 0.1"), std::string::npos) << a.rebuild_reason(e);
  e.set_particle_radii({P.id[g]}, {r0});
  const std::size_t held = interior_grain(e);
  ASSERT_GT(c[held], 0);
  const Eigen::Vector3d y0 = P.x.col(static_cast<Eigen::Index>(held));
  e.set_position(held, y0 + Eigen::Vector3d(0.5 * mean_r, 0, 0));
  EXPECT_NE(a.rebuild_reason(e).find("moved"), std::string::npos) << a.rebuild_reason(e);
}

TEST(NetworkRebuild, TheThresholdsSayWhenAndASaveAfterARebuildLoadsBitForBit) {
  // A grain moved by 0.05 mean radii keeps the network (threshold 0.1), by 0.2 rebuilds it; a
  // model made from the start and loaded from a save taken after the rebuild rebuilds the same
  // network and dissolves the next step's moles bit for bit.
  const chem::ChemicalSystem sys = test::builtin_system();
  const DemEngine start = sample(11);
  DemEngine e = start;
  const coupler::NetworkChemistrySpec ns = calcite_network(sys, 0.2);
  coupler::NetworkChemistry a(ns, e);
  const double dt = 0.2 * a.pore_volume_time();
  coupled_step(a, e, dt);
  const auto& P = e.particles();
  const double mean_r = P.radius.head(static_cast<Eigen::Index>(P.size())).mean();
  const std::size_t g = interior_grain(e);
  const Eigen::Vector3d x0 = P.x.col(static_cast<Eigen::Index>(g));
  e.set_position(g, x0 + Eigen::Vector3d(0.05 * mean_r, 0, 0));
  EXPECT_EQ(a.rebuild_reason(e), "");
  e.set_position(g, x0 + Eigen::Vector3d(0.2 * mean_r, 0, 0));
  EXPECT_NE(a.rebuild_reason(e).find("moved"), std::string::npos) << a.rebuild_reason(e);
  a.sync(e);
  ASSERT_EQ(a.rebuilds(), 1);
  coupled_step(a, e, dt);
  EXPECT_EQ(a.rebuilds(), 1) << a.last_rebuild_reason();
  const std::vector<char> bytes = a.save();
  coupler::NetworkChemistry b(ns, start);
  b.load(bytes);
  EXPECT_EQ(b.rebuilds(), 1);
  EXPECT_TRUE(b.save() == bytes) << "the loaded model saves other bytes";
  const coupler::Dissolution da = a.dissolve(e, dt), db = b.dissolve(e, dt);
  ASSERT_EQ(da.bond_mol.size(), db.bond_mol.size());
  for (std::size_t k = 0; k < da.bond_mol.size(); ++k) EXPECT_EQ(da.bond_mol[k], db.bond_mol[k]) << "bond slot " << k;
  EXPECT_EQ(a.effluent().pH, b.effluent().pH);
  // A save of the start's network is refused by a model that has rebuilt its own.
  coupler::NetworkChemistry c(ns, start);
  const std::vector<char> start_bytes = c.save();
  try {
    a.load(start_bytes);
    ADD_FAILURE() << "a start save loaded into a rebuilt model";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("rebuilt"), std::string::npos) << err.what();
  }
}

TEST(ComputedAlteration, TheSourceSplitConvergesToLiesLimitWithFewerSteps) {
  // Split::source hands each pore the step's transport as a constant source while it reacts. It
  // is first order in the step, as Lie is (the backward-Euler transport's error, the same in both,
  // dominates): over 10 s at 0.4, 0.2 and 0.1 pore volumes per step each halving must change the
  // dissolved moles less than the one before, by at least 1.5x (first order gives 2x), and the
  // Richardson limits 2 n(0.1) - n(0.2) of the two splits must agree within 2 % (measured 1.1 %:
  // the extrapolation keeps the second-order remainder, which Lie's ratio of 1.86 instead of 2
  // puts near 0.5 % of the moles). The source split never integrates a closed pore's relaxation
  // from fresh inflow, so its CVODE steps per pore-step (a deterministic count, not a time) must
  // stay well below Lie's: asserted below 0.7x (measured 92 against 171 here).
  const chem::ChemicalSystem sys = test::builtin_system();
  std::vector<ComputedRun> src;
  for (double pv : {0.4, 0.2, 0.1}) src.push_back(computed_run(sys, 10.0, pv, chem::Split::source));
  std::vector<ComputedRun> lie;
  for (double pv : {0.2, 0.1}) lie.push_back(computed_run(sys, 10.0, pv));
  auto moles = [](const ComputedRun& r) { return r.res.rows.back().dissolved_mol[1]; };
  const double s4 = moles(src[0]), s2 = moles(src[1]), s1 = moles(src[2]), l2 = moles(lie[0]), l1 = moles(lie[1]);
  const double src_limit = 2.0 * s1 - s2, lie_limit = 2.0 * l1 - l2;
  std::cout << "source " << s4 << ", " << s2 << ", " << s1 << " (limit " << src_limit << "); lie " << l2 << ", " << l1
            << " (limit " << lie_limit << "); CVODE steps per pore-step lie " << lie[1].cvode_steps_per_cell_step
            << ", source " << src[2].cvode_steps_per_cell_step << "\n";
  EXPECT_GT(std::fabs(s2 - s4), 1.5 * std::fabs(s1 - s2));
  EXPECT_NEAR(src_limit, lie_limit, 0.02 * lie_limit);
  for (const auto& r : src) {
    EXPECT_LT(r.balance, 1e-9);
    EXPECT_LT(r.res.max_conservation_error, 1e-9);
  }
  EXPECT_LT(src[2].cvode_steps_per_cell_step, 0.7 * lie[1].cvode_steps_per_cell_step);
}

TEST(ComputedAlteration, TheQuasiSteadyCouplingFollowsThePlainOneInFewerAqueousSteps) {
  // QuasiSteady (Lichtner 1988's quasi-stationary state): once the brine is spun up (2 pore
  // volumes here), a coupled step books one aqueous step's mean rate over up to `acceleration`
  // aqueous steps. Over 8 pore volumes at 0.25 per aqueous step, with the radius bound loose (0.5)
  // so that the acceleration, not the dying bonds, sets the step:
  // - the spin-up is the plain coupling: every row before 2 pore volumes is the same bits;
  // - the dissolved moles converge to the plain run's as the acceleration falls to 1: the error at
  //   2 is well below that at 8 (asserted below 0.7 of it; measured -0.36 % and -0.80 %, a ratio of
  //   0.45; over 12 pore volumes -0.44 %, -0.96 %, -1.79 % at 2, 4, 8: the error grows more slowly
  //   than the acceleration), and at 8 within 3 %, under half the plain coupling's own first-order
  //   error at 0.1 pore volumes per step (7 %, TheLieSplitConvergesAsTheStepShrinks), so that the
  //   acceleration does not dominate the error budget;
  // - the brine advances less: at 8, under half the duration (measured 3.47 of 8 pore volumes, in
  //   14 coupled steps against the plain run's 33);
  // - the solids' ledger and the transport's balance hold as in every run (1e-9).
  const chem::ChemicalSystem sys = test::builtin_system();
  const double pv = computed_run(sys, 1.0, 0.25).pv_time;
  const double duration = 8.0 * pv, spin_up = 2.0;
  std::vector<ComputedRun> runs;
  for (double f : {1.0, 2.0, 8.0})
    runs.push_back(computed_run(sys, duration, 0.25, chem::Split::lie, {f, spin_up}, 0.5));
  auto moles = [](const ComputedRun& r) { return r.res.rows.back().dissolved_mol[1]; };
  for (const auto& r : runs)
    std::cout << "dissolved " << moles(r) << " mol, brine advanced " << r.aqueous_time / pv << " of " << duration / pv
              << " pore volumes, " << r.res.coupled_steps << " coupled steps (" << r.res.rejected_steps << " redone)\n";
  const double plain = moles(runs[0]);
  ASSERT_GT(plain, 0.0);
  EXPECT_LT(std::fabs(moles(runs[1]) - plain), 0.7 * std::fabs(moles(runs[2]) - plain));
  EXPECT_LT(std::fabs(moles(runs[2]) / plain - 1.0), 0.03);
  EXPECT_LT(runs[2].aqueous_time, 0.5 * duration);
  EXPECT_EQ(runs[0].aqueous_time, runs[0].res.rows.back().t);  // plain: the brine keeps the solids' time
  for (const auto& r : runs) {
    EXPECT_LT(r.res.max_conservation_error, 1e-9);
    EXPECT_LT(r.balance, 1e-9);
    for (std::size_t i = 0; i < r.res.rows.size() && r.res.rows[i].t <= spin_up * pv; ++i) {
      EXPECT_EQ(r.res.rows[i].t, runs[0].res.rows[i].t) << i;
      EXPECT_EQ(r.res.rows[i].dissolved_mol[1], runs[0].res.rows[i].dissolved_mol[1]) << i;
    }
  }
}
