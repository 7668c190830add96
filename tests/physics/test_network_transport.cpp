// Reactive transport on a pore network (app/network_transport): CO2-saturated brine through a
// bonded simple-cubic array whose bonds carry calcite cement. The moles dissolved per bond add up
// to what the pores reacted (the booking is exact), the component balance closes, every exposed
// bond dissolves, and the bonds near the inlet (fresh acid brine) dissolve more than those near the
// outlet.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

#include "../chem_test_util.hpp"
#include "../pore_test_util.hpp"
#include "coupler/network_transport.hpp"
#include "chem/brine.hpp"

using namespace rd;


namespace {
/// CO2-saturated 1 molal NaCl flowing into a brine at calcite equilibrium under 0.1 atm CO2, and
/// Palandri & Kharaka calcite kinetics (1 mol, 1 m2 per cell before the network sets them).
struct CalciteBrines {
  chem::Brine inlet, initial;
  chem::BatchProblem kinetics;
};
CalciteBrines calcite_brines(const chem::ChemicalSystem& sys) {
  chem::BrineRecipe in;
  in.molalities = {{"Na", 1.0}, {"Cl", 1.0}};
  in.co2_saturated = true;
  const chem::Brine inlet = chem::make_brine(sys, in);
  chem::BrineRecipe ini = in;
  ini.co2_fugacity_atm = 0.1;
  ini.equilibrate_with = {"Calcite"};
  const chem::Brine initial = chem::make_brine(sys, ini);
  chem::BatchProblem kin =
      chem::single_mineral_problem(sys, initial.input, inlet.phi_co2, "Calcite", 1.0, 1.0, chem::palandri_kharaka("calcite"));
  return {inlet, initial, kin};
}
}  // namespace

TEST(NetworkTransport, CementDissolutionIsBookedPerBondAndConserved) {
  const chem::ChemicalSystem sys = test::builtin_system();
  const CalciteBrines cb = calcite_brines(sys);
  const chem::Brine& inlet = cb.inlet;
  const chem::Brine& initial = cb.initial;
  chem::BatchProblem kin = cb.kinetics;
  kin.rtol = 1e-8;
  kin.atol = 1e-20;
  const double a = 5e-5;
  const pore::Packing p = test::cubic_packing(4, a, test::LatticeBonds::all, 0.3 * a);
  pore::FlowOptions fo;
  fo.pressure_drop = 10.0;
  const coupler::SurfaceSpec cement{0, true, 1, 3.6934e-5};  // calcite -Vm of phreeqc.dat, m3/mol
  coupler::NetworkTransport nt = coupler::assemble_network_transport(p, {}, fo, kin, {cement}, initial, inlet, 5e-6, 1e-9);
  chem::ReactiveTransport rt(nt.problem);
  const double dt = 0.2 * nt.water_kg / nt.water_rate;  // 0.2 pore volumes per step
  for (int s = 0; s < 10; ++s) rt.step(dt, chem::Split::lie);
  // The component balance (in - out - reacted - stored) closes to round-off (the implicit
  // transport is in flux form; the LU solve's residual is ~1e-15).
  EXPECT_LT(rt.balance().relative_error(), 1e-10);
  const coupler::SurfaceBooking book = coupler::book_dissolution(nt, rt, p.bonds(), p.grains());
  double by_bonds = 0, by_pores = 0;
  for (double v : book.bonds[0]) by_bonds += v;
  for (std::size_t q = 0; q < rt.cells(); ++q)
    for (Eigen::Index k = 0; k < rt.reacted()[q].size(); ++k) by_pores += rt.reacted()[q][k];
  ASSERT_GT(by_pores, 0);
  EXPECT_NEAR(by_bonds / by_pores, 1.0, 1e-12);
  // Every bond is exposed to the brine and dissolves; the inlet layer more than the outlet layer.
  double inlet_mean = 0, outlet_mean = 0;
  int ni = 0, no = 0;
  for (std::size_t b = 0; b < p.bonds(); ++b) {
    EXPECT_GT(book.bonds[0][b], 0) << b;
    const double z = 0.5 * (p.centre(2, p.bond_i[b]) + p.centre(2, p.bond_j[b]));
    if (z < 2 * a) {
      inlet_mean += book.bonds[0][b];
      ++ni;
    } else if (z > 6 * a) {
      outlet_mean += book.bonds[0][b];
      ++no;
    }
  }
  ASSERT_GT(ni, 0);
  ASSERT_GT(no, 0);
  EXPECT_GT(inlet_mean / ni, outlet_mean / no);
  // No bond loses more than it had.
  for (std::size_t b = 0; b < p.bonds(); ++b) EXPECT_LT(book.bonds[0][b], nt.net.bond_ring_volume[static_cast<Eigen::Index>(b)] / 3.6934e-5);
}

TEST(NetworkTransport, BitIdenticalOnOneAndTwoThreads) {
  // Every pore's Ca after 4 steps, on 1 and on 2 threads. (A warm-start predictor that read an
  // uninitialised Jacobian once made such runs depend on which thread speciated a pore.)
  const chem::ChemicalSystem sys = test::builtin_system();
  const CalciteBrines cb = calcite_brines(sys);
  const chem::Brine& inlet = cb.inlet;
  const chem::Brine& initial = cb.initial;
  chem::BatchProblem kin = cb.kinetics;
  kin.atol = 1e-20;
  const pore::Packing p = test::cubic_packing(4, 5e-5, test::LatticeBonds::all, 1.5e-5);
  pore::FlowOptions fo;
  fo.pressure_drop = 10.0;
  std::vector<std::vector<double>> runs;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    coupler::NetworkTransport nt = coupler::assemble_network_transport(p, {}, fo, kin, {{0, true, 1, 3.6934e-5}}, initial, inlet, 5e-6, 1e-9);
    chem::ReactiveTransport rt(nt.problem);
    const double dt = 0.25 * nt.water_kg / nt.water_rate;
    std::vector<double> ca;
    for (int s = 0; s < 4; ++s) {
      rt.step(dt, chem::Split::strang);
      for (std::size_t q = 0; q < rt.cells(); ++q) ca.push_back(rt.cell(q).solution().totals[sys.basis_index("Ca")]);
    }
    runs.push_back(ca);
  }
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t k = 0; k < runs[0].size(); ++k) ASSERT_EQ(runs[0][k], runs[1][k]) << k;
}
