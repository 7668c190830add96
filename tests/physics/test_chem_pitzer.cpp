// reactdem's Pitzer model against PHREEQC 3 on pitzer.dat (tests/data/reference/phreeqc/cases/
// equilibrium_pitzer_50C.csv, computed by PHREEQC 3 from equil_pitzer.pqi beside it): CO2-saturated
// NaCl brines at 50 C, 1-20 MPa, 0-3 mol/kg, with and without calcite (24 states); and batch
// kinetics on the same model.
#include <gtest/gtest.h>

#include <array>
#include <tuple>
#include <vector>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "chem/batch.hpp"
#include "chem/brine.hpp"
#include "reference_csv.hpp"

using namespace rd::chem;

namespace {
const std::string kRef = std::string(REACTDEM_SHARED_DIR) + "/reference/phreeqc/";

using rd::test::Csv;
using rd::test::read_csv;

ChemicalSystem pitzer_system() {
  SystemOptions o;
  o.components = {"Na", "Cl", "C", "Ca"};
  return build_system(read_phreeqc_database(kRef + "databases/pitzer.dat"), o);
}
}  // namespace

// The tolerances: pH within 0.01, CO2 molality within 0.5 %, Ca within 0.5 %.
TEST(PitzerPhreeqc, Co2SolubilityPhAndCalciteAt50C) {
  const ChemicalSystem sys = pitzer_system();
  ASSERT_EQ(sys.activity, ActivityModel::kPitzer);
  const Csv c = read_csv(kRef + "cases/equilibrium_pitzer_50C.csv");
  ASSERT_EQ(c.rows.size(), 24u);
  double worst_co2 = 0, worst_ph = 0, worst_ca = 0, worst_aw = 0, worst_gco2 = 0;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    BrineRecipe rec;
    rec.temperature = 323.15;
    rec.pressure = c.num(r, "P_MPa") * 1e6;
    rec.molalities = {{"Na", c.num(r, "NaCl_molal")}, {"Cl", c.num(r, "NaCl_molal")}};
    rec.co2_saturated = true;
    const bool calcite = c.num(r, "calcite") > 0;
    if (calcite) rec.equilibrate_with = {"Calcite"};
    const Brine b = make_brine(sys, rec);
    const double co2 = b.state.molality(sys, "CO2");
    const double rel = std::abs(co2 / c.num(r, "mCO2_solubility") - 1.0);
    const double dph = std::abs(b.state.ph() - c.num(r, "pH"));
    const double gco2 = std::pow(10.0, b.state.log_gamma[sys.species_index("CO2")]);
    const double daw = std::abs(std::exp(b.state.ln_aw) - c.num(r, "a_H2O"));
    worst_co2 = std::max(worst_co2, rel);
    worst_ph = std::max(worst_ph, dph);
    worst_aw = std::max(worst_aw, daw);
    worst_gco2 = std::max(worst_gco2, std::abs(gco2 / c.num(r, "gamma_CO2") - 1.0));
    EXPECT_LT(rel, 0.005) << "row " << r << ": CO2 " << co2 << " vs PHREEQC " << c.num(r, "mCO2_solubility");
    EXPECT_LT(dph, 0.01) << "row " << r << ": pH " << b.state.ph() << " vs PHREEQC " << c.num(r, "pH");
    // The activity model itself, tighter than the issue asks: PHREEQC prints 5 significant digits,
    // so gamma_CO2 within 1e-4 relative and a_w within 2e-5 are twice its rounding.
    EXPECT_NEAR(gco2, c.num(r, "gamma_CO2"), 1e-4 * c.num(r, "gamma_CO2")) << "row " << r;
    EXPECT_LT(daw, 2e-5) << "row " << r << ": a_w " << std::exp(b.state.ln_aw) << " vs " << c.num(r, "a_H2O");
    if (calcite) {
      const double ca = component_totals(sys, b.state)[sys.basis_index("Ca")] / b.state.water_kg;
      const double rca = std::abs(ca / c.num(r, "Ca_molal") - 1.0);
      worst_ca = std::max(worst_ca, rca);
      // The 0.5 %. Measured: 0.009 % at worst. Until 2026-12-24 Ca was low by a deviation
      // that grew with pressure and salinity (0.51 % at 20 MPa and 3 mol/kg NaCl): PHREEQC lowers
      // the Debye-Hueckel b of the ions of charge 1 and 2 above 1 atm (pitzer_pressure_terms).
      EXPECT_LT(rca, 0.005) << "row " << r << ": Ca " << ca << " vs PHREEQC " << c.num(r, "Ca_molal");
    }
  }
  std::printf("pitzer.dat vs PHREEQC: worst CO2 %.3f %%, pH %.4f, Ca %.3f %%, gamma_CO2 %.3f %%, a_w %.2e\n",
              100 * worst_co2, worst_ph, 100 * worst_ca, 100 * worst_gco2, worst_aw);
}

// Batch kinetics with the Pitzer model: calcite dissolving into a CO2-saturated 3 mol/kg NaCl
// brine (50 C, 10 MPa, closed) ends at the state that a direct equilibrium speciation of the same
// closed system gives (two independent paths: CVODE on the rate law to 1e9 s, and one Newton solve
// with calcite at SI = 0): Ca within 1e-6 relative (the integrator's rtol 1e-10 and the rate's
// approach to SI = 0, whose residual rate times the remaining time is below 1e-7 of Ca), and the
// elements of solution plus calcite conserved to 1e-12 relative (by the extents formulation).
TEST(PitzerPhreeqc, BatchCalciteEndsAtTheClosedEquilibrium) {
  const ChemicalSystem sys = pitzer_system();
  BrineRecipe rec;
  rec.temperature = 323.15;
  rec.pressure = 1e7;
  rec.molalities = {{"Na", 3.0}, {"Cl", 3.0}};
  rec.co2_saturated = true;
  const Brine b = make_brine(sys, rec);
  BatchProblem p = single_mineral_problem(sys, b.input, b.phi_co2, "Calcite", 1.0, 0.01, palandri_kharaka("calcite"));
  p.times = {1e2, 1e4, 1e6, 1e9};
  p.rtol = 1e-10;
  p.warm_start = &b.state;
  const BatchResult res = run_batch(p);
  const AqueousState& fin = res.records.back().state;
  const int cal = sys.phase_index("Calcite"), ca = sys.basis_index("Ca");
  EXPECT_LT(std::abs(saturation_indices(sys, fin)[cal]), 1e-6);
  SpeciationInput eq = b.input;
  eq.constraints = {{cal, 0.0}};
  AqueousState direct;
  speciate(sys, eq, direct);
  const double ca_kin = component_totals(sys, fin)[ca], ca_eq = component_totals(sys, direct)[ca];
  EXPECT_NEAR(ca_kin, ca_eq, 1e-6 * ca_eq);
  EXPECT_NEAR(ca_kin, res.records.back().extents[0], 1e-12 * ca_kin + 1e-20);  // all Ca came from calcite
  const double c0 = component_totals(sys, b.state)[sys.basis_index("C")];
  EXPECT_NEAR(component_totals(sys, fin)[sys.basis_index("C")], c0 + res.records.back().extents[0], 1e-12 * c0);
}

// CO2 solubility of every model reactdem offers against the measured sets in inputs/data/measured
// (README there): Hou, Maitland & Trusler 2013 in NaCl (36 points) and in KCl (36), 2.5 and 4 mol/kg,
// 323-423 K, 2.6-18 MPa; Chabab et al. 2019, NaCl, 21 points, 1-3 mol/kg, 323-373 K; dos Santos et al.
// 2021, 6 m NaCl and 3 m NaCl + 1 m Na2SO4, 30 points, 303-423 K, 1.5-20 MPa; 57 points at 323 K from
// five laboratories' NaCl and KCl brines and 59 in pure Na2SO4 brines at 323-423 K from four
// (GasBrineBench co2_part1). Nothing is fitted here. What each model was fitted on: Duan & Sun (2003)
// on data published before 2003, so on none of these but perhaps Corti 1990 and Rumpf 1993 (in the
// Na2SO4 set); phreeqc.dat's and pitzer.dat's CO2 terms by Appelo et al. (2014) and Appelo (2015) on
// high-P, T solubilities that may include Hou et al. (2013), pitzer.dat's CO2-SO4 term on Rumpf &
// Maurer (1993). Mean absolute relative deviation and mean deviation (bias), as recorded in
// docs/chemistry.md (the 3 % goal is not reached: see there); a change of a model moves
// them, so they are pinned to +-0.1 percentage point.
TEST(MeasuredCo2Solubility, MeanAbsoluteDeviationPerModelAndDataSet) {
  const std::string db = kRef + "databases/";
  SystemOptions o;
  o.components = {"Na", "K", "Cl", "S", "C"};
  const ChemicalSystem phq = build_system(read_phreeqc_database(db + "phreeqc.dat"), o);
  const ChemicalSystem pz = build_system(read_phreeqc_database(db + "pitzer.dat"), o);
  struct Expect {
    const char* file;
    double mad[3], bias[3];  // %, per model: phreeqc.dat, duan_sun, pitzer.dat
  };
  const Expect sets[] = {
      {"co2_solubility_nacl_hou2013", {12.15, 6.90, 6.61}, {11.86, 6.86, 5.17}},
      {"co2_solubility_nacl_chabab2019", {6.50, 7.04, 6.95}, {5.57, 0.67, -0.21}},
      {"co2_solubility_kcl_hou2013", {6.83, 10.40, 11.96}, {-5.74, -9.65, 11.96}},
      {"co2_solubility_nacl_na2so4_dossantos2021", {28.31, 10.03, 9.78}, {28.31, 7.20, 1.29}},
      {"co2_solubility_323K_multilab", {8.53, 7.99, 3.50}, {2.07, -6.90, 0.03}},
      {"co2_solubility_na2so4_multilab", {51.37, 29.25, 11.38}, {51.37, 29.25, 6.21}},
  };
  const char* model[3] = {"phreeqc.dat", "duan_sun", "pitzer.dat"};
  for (const Expect& e : sets) {
    const Csv c = read_csv(std::string(REACTDEM_SOURCE_DIR_FOR_TESTS) + "/inputs/data/measured/" + e.file + ".csv");
    ASSERT_GT(c.rows.size(), 20u) << e.file;
    double mad[3] = {0, 0, 0}, bias[3] = {0, 0, 0};
    // Per laboratory where the file names its rows ("#   rows 1-6: Teymouri 2017, NaCl"), else the
    // set's 323.15 K points on their own: printed for docs/chemistry.md, not asserted.
    std::vector<std::tuple<std::size_t, std::size_t, std::string>> labs;
    {
      std::ifstream in(std::string(REACTDEM_SOURCE_DIR_FOR_TESTS) + "/inputs/data/measured/" + e.file + ".csv");
      for (std::string line; std::getline(in, line);) {
        std::size_t a = 0, b = 0;
        char label[128] = {0};
        if (std::sscanf(line.c_str(), "#   rows %zu-%zu: %127[^\n]", &a, &b, label) == 3) labs.emplace_back(a, b, label);
      }
    }
    if (labs.empty()) labs.emplace_back(0, 0, "its 323.15 K points");
    std::vector<std::array<double, 4>> lab_sum(labs.size(), {0, 0, 0, 0});  // bias per model, count
    for (std::size_t r = 0; r < c.rows.size(); ++r) {
      std::vector<std::pair<std::string, double>> salts;
      for (const auto& [column, salt] : {std::pair{"nacl_molal", "NaCl"}, {"kcl_molal", "KCl"}, {"na2so4_molal", "Na2SO4"}})
        if (c.col(column) >= 0) salts.emplace_back(salt, c.num(r, column));
      for (int k = 0; k < 3; ++k) {
        BrineRecipe rec;
        rec.temperature = c.num(r, "temperature_K");
        rec.pressure = c.num(r, "pressure_Pa");
        rec.molalities = salt_ions(salts);
        rec.co2_saturated = true;
        if (k == 1) rec.co2_model = "duan_sun";
        const ChemicalSystem& sys = k == 2 ? pz : phq;
        const Brine b = make_brine(sys, rec);
        const double m = component_totals(sys, b.state)[sys.basis_index("C")] / b.state.water_kg;
        const double d = m / c.num(r, "co2_molality") - 1.0;
        mad[k] += std::abs(d);
        bias[k] += d;
        for (std::size_t l = 0; l < labs.size(); ++l) {
          const auto& [first, last, label] = labs[l];
          const bool in =
              first > 0 ? (r + 1 >= first && r + 1 <= last) : std::abs(c.num(r, "temperature_K") - 323.15) < 0.5;
          if (in) {
            lab_sum[l][static_cast<std::size_t>(k)] += d;
            if (k == 0) lab_sum[l][3] += 1;
          }
        }
      }
    }
    for (std::size_t l = 0; l < labs.size(); ++l)
      std::printf("%s, %s (%g points): bias phreeqc.dat %+.1f %%, duan_sun %+.1f %%, pitzer.dat %+.1f %%\n", e.file,
                  std::get<2>(labs[l]).c_str(), lab_sum[l][3], 100 * lab_sum[l][0] / lab_sum[l][3],
                  100 * lab_sum[l][1] / lab_sum[l][3], 100 * lab_sum[l][2] / lab_sum[l][3]);
    for (int k = 0; k < 3; ++k) {
      mad[k] *= 100.0 / static_cast<double>(c.rows.size());
      bias[k] *= 100.0 / static_cast<double>(c.rows.size());
      std::printf("%s: %s MAD %.2f %%, bias %+.2f %%\n", e.file, model[k], mad[k], bias[k]);
      EXPECT_NEAR(mad[k], e.mad[k], 0.1) << e.file << " " << model[k];
      EXPECT_NEAR(bias[k], e.bias[k], 0.1) << e.file << " " << model[k];
    }
  }
}
