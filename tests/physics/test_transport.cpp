// Reactive transport: a closed kinetic cell equals the batch reactor; a tracer on a chain against
// Ogata & Banks (1961); the PHREEQC TRANSPORT column with kinetic calcite
// (tests/data/reference/phreeqc/cases/col_kin.pqi and column_kin_effluent.csv);
// element mass balance; bit-identical on 1 and 2 threads.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include "../chem_test_util.hpp"
#include <omp.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "chem/batch.hpp"
#include "chem/brine.hpp"
#include "chem/state_io.hpp"
#include "chem/transport.hpp"
#include "common/archive.hpp"
#include "common/error.hpp"

using namespace rd::chem;

namespace {
ChemicalSystem make_system() { return rd::test::builtin_system(); }

BrineRecipe nacl(double m) {
  BrineRecipe r;
  r.molalities = {{"Na", m}, {"Cl", m}};
  return r;
}

/// A chain of n cells without minerals over length L (m), one shift per dt (s), dispersivity
/// alpha (m), explicit or implicit transport, cells at `cell0`, `inflow` entering.
TransportProblem tracer_chain(const ChemicalSystem& sys, int n, double L, double dt, double alpha, bool implicit,
                              const Brine& cell0, const Brine& inflow) {
  TransportProblem p;
  p.sys = &sys;
  p.graph = chain_graph(n, L / n, 1.0, dt, alpha, 0.0, false);
  p.graph.implicit = implicit;
  p.boundary = inflow.input;
  p.boundary_water_kg = inflow.input.water_moles / 55.508;
  for (int i = 0; i < n; ++i) {
    BatchProblem b;
    b.sys = &sys;
    b.initial = cell0.input;
    p.cells.push_back(b);
  }
  return p;
}

// PHREEQC's col_kin.pqi: inlet = 1 m NaCl saturated with CO2(g) + H2O(g) at 10 MPa, 50 C; cells =
// 1 m NaCl at calcite equilibrium with CO2(g) at SI -1 (0.1 atm), 1 kg water each, 10 mol kinetic
// calcite with A = 1e-3 m2 (Palandri & Kharaka, fugacity convention); 1 cm cells, 60 s per shift,
// dispersivity 2 mm, De 1e-9 m2/s, -correct_disp true, flux boundaries.
struct Column {
  ChemicalSystem sys = make_system();
  Brine inlet, initial;
  std::shared_ptr<const RateLaw> law = palandri_kharaka("calcite");
  TransportProblem problem(int cells, double rtol = 1e-9) const {
    TransportProblem p;
    p.sys = &sys;
    p.graph = chain_graph(cells, 0.2 / cells, 20.0 / cells, 60.0 * 20 / cells, 0.002, 1e-9, true);
    p.boundary = inlet.input;
    p.boundary_water_kg = inlet.state.water_kg;
    for (int i = 0; i < cells; ++i) {
      SpeciationInput s = initial.input;
      const double scale = 20.0 / cells;  // water (and everything) per cell
      s.totals *= scale;
      s.water_moles *= scale;
      BatchProblem b = single_mineral_problem(sys, s, inlet.phi_co2, "Calcite", 10.0 * scale, 1e-3 * scale, law);
      b.rtol = rtol;
      b.atol = 1e-15;
      b.warm_start = &initial.state;
      p.cells.push_back(b);
    }
    return p;
  }
  Column() {
    BrineRecipe in = nacl(1.0);
    in.co2_saturated = true;
    inlet = make_brine(sys, in);
    BrineRecipe init = nacl(1.0);
    init.co2_saturated = true;  // at the fugacity below: CO2(g) at SI = -1 as in col_kin.pqi
    init.co2_fugacity_atm = 0.1;
    init.equilibrate_with = {"Calcite"};
    initial = make_brine(sys, init);
  }
};

std::vector<std::vector<double>> read_csv(const std::string& file, std::vector<std::string>& header) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string tok;
    std::vector<std::string> toks;
    while (std::getline(ss, tok, ',')) toks.push_back(tok);
    if (header.empty()) {
      header = toks;
      continue;
    }
    std::vector<double> r;
    for (const auto& t : toks) r.push_back(std::stod(t));
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

TEST(KineticCell, ClosedCellInStepsEqualsTheBatchReactor) {
  const ChemicalSystem sys = make_system();
  BrineRecipe r = nacl(1.0);
  r.co2_saturated = true;
  const Brine b = make_brine(sys, r);
  BatchProblem p = single_mineral_problem(sys, b.input, b.phi_co2, "Calcite", 1.0, 0.01, palandri_kharaka("calcite"));
  p.times = {10.0, 100.0, 1000.0};
  const BatchResult ref = run_batch(p);
  KineticCell cell(p);
  double t = 0, dissolved = 0;
  for (std::size_t k = 0; k < p.times.size(); ++k) {
    dissolved += cell.advance(p.times[k] - t)[0];
    t = p.times[k];
    // CVODE restarts at every step: the two integrations differ by their local errors, rtol 1e-9
    // on the extents, a few 1e-9 relative after three steps; 1e-7 leaves room and still catches a
    // wrong fold of the extents (which would be O(1)).
    EXPECT_NEAR(dissolved / ref.records[k + 1].extents[0], 1.0, 1e-7) << p.times[k];
  }
  EXPECT_NEAR(cell.moles(0), 1.0 - dissolved, 1e-15);
  EXPECT_NEAR(cell.state().ph(), ref.records.back().state.ph(), 1e-7);
}

TEST(ReactiveTransport, TracerOnAChainAgainstOgataBanks) {
  // Ogata & Banks (1961), USGS PP 411-A: C/C0 = 1/2 [erfc((x - v t)/(2 sqrt(D t))) +
  // exp(v x / D) erfc((x + v t)/(2 sqrt(D t)))] for a step input at x = 0. Column L = 1 m,
  // v = L / (n dt), alpha = 1 cm (Peclet 100, so the Danckwerts inlet of the scheme and the
  // Dirichlet inlet of the solution differ negligibly), Na and Cl from 0.1 to 1 mol/kg.
  const ChemicalSystem sys = make_system();
  const Brine cell0 = make_brine(sys, nacl(0.1)), inflow = make_brine(sys, nacl(1.0));
  const int na = sys.basis_index("Na");
  std::vector<double> errors;
  for (int n : {50, 100, 200}) {
    const double L = 1.0, dt = 10.0, v = L / (n * dt), alpha = 0.01;
    ReactiveTransport rt(tracer_chain(sys, n, L, dt, alpha, false, cell0, inflow));
    double worst = 0;
    const double D = alpha * v;
    for (int s = 1; s <= 2 * n; ++s) {
      rt.step(dt);
      const double t = rt.time();
      const double c = (rt.effluent_per_kg()[na] - 0.1) / 0.9;
      // The effluent of a step is the outlet cell's content, the mean over the cell at x in
      // [L - dx, L] after the shift: compare with the solution at the cell's centre.
      const double x = L - 0.5 * L / n;
      const double ob = 0.5 * (std::erfc((x - v * t) / (2 * std::sqrt(D * t))) +
                               std::exp(v * x / D) * std::erfc((x + v * t) / (2 * std::sqrt(D * t))));
      worst = std::max(worst, std::abs(c - ob));
    }
    EXPECT_LT(rt.balance().relative_error(), 1e-12);
    errors.push_back(worst);
  }
  // The explicit dispersion on the grid is first order in dx for the front's position (cell-mean
  // effluent): the error must fall as the cells are refined, and be below 2 % at 200 cells.
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 0.02);
  std::printf("Ogata-Banks max |dC/C0|: n=50 %.4f, n=100 %.4f, n=200 %.4f\n", errors[0], errors[1], errors[2]);
}

TEST(ReactiveTransport, ImplicitTransportConservesAndConvergesToOgataBanks) {
  // The backward-Euler scheme used on pore networks, on the same tracer problem at Courant 0.2:
  // exactly conservative, and first-order accurate, so its error against Ogata & Banks must fall
  // as the cells are refined (its numerical dispersion v dx (1 + C) / 2 shrinks with dx).
  const ChemicalSystem sys = make_system();
  const Brine cell0 = make_brine(sys, nacl(0.1)), inflow = make_brine(sys, nacl(1.0));
  const int na = sys.basis_index("Na");
  std::vector<double> errors;
  for (int n : {50, 200}) {
    const double L = 1.0, shift = 10.0, v = L / (n * shift), alpha = 0.01, D = alpha * v;
    ReactiveTransport rt(tracer_chain(sys, n, L, shift, alpha, true, cell0, inflow));
    double worst = 0;
    for (int s = 1; s <= 10 * n; ++s) {
      rt.step(0.2 * shift);
      const double t = rt.time(), x = L - 0.5 * L / n;
      const double c = (rt.effluent_per_kg()[na] - 0.1) / 0.9;
      const double ob = 0.5 * (std::erfc((x - v * t) / (2 * std::sqrt(D * t))) +
                               std::exp(v * x / D) * std::erfc((x + v * t) / (2 * std::sqrt(D * t))));
      worst = std::max(worst, std::abs(c - ob));
    }
    EXPECT_LT(rt.balance().relative_error(), 1e-12);
    errors.push_back(worst);
  }
  // First order: a quarter of the cell size must at least nearly halve the error (measured 0.46).
  EXPECT_LT(errors[1], 0.6 * errors[0]);
  // At 200 cells the scheme's numerical dispersion v dx (1 + C) / 2 = 0.003 v adds 30 % to the
  // physical alpha v = 0.01 v; a front 14 % wider in its width sqrt(2 D t) is off by ~5 % of C0 at
  // most (measured 0.0475).
  EXPECT_LT(errors[1], 0.05);
  std::printf("implicit Ogata-Banks max |dC/C0|: n=50 %.4f, n=200 %.4f\n", errors[0], errors[1]);
}

TEST(ReactiveTransport, PhreeqcKineticCalciteColumn) {
  const Column col;
  std::vector<std::string> header;
  const auto ref = read_csv(std::string(REACTDEM_TEST_DIR) + "/data/reference/phreeqc/cases/column_kin_effluent.csv", header);
  auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t ica = column("Ca_molal"), iph = column("pH"), ipv = column("pore_volumes");
  std::vector<double> rpv, rca;
  for (const auto& r : ref) {
    rpv.push_back(r[ipv]);
    rca.push_back(r[ica]);
  }
  const double plateau = rca.back();
  EXPECT_NEAR(plateau, 0.039728, 1e-6);  // the README's steady effluent Ca
  const double half = 0.5 * (plateau + rca.front());
  auto breakthrough = [](const std::vector<double>& x, const std::vector<double>& y, double level) -> double {
    for (std::size_t k = 1; k < y.size(); ++k)
      if (y[k] >= level && y[k - 1] < level) return x[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (x[k] - x[k - 1]);
    return NAN;
  };
  const double b_ref = breakthrough(rpv, rca, half);
  // Strang (the chain's default in code) and Lie at rtol 1e-9, and Lie at rtol 1e-5 (the column
  // scenario's setting: inputs/transport/column_kin.yaml).
  struct Case {
    Split split;
    double rtol;
  };
  std::vector<std::vector<double>> effluents;
  for (const Case c : {Case{Split::strang, 1e-9}, Case{Split::lie, 1e-9}, Case{Split::lie, 1e-5}}) {
    ReactiveTransport rt(col.problem(20, c.rtol));
    std::vector<double> pv{0}, ca{col.initial.input.totals[col.sys.basis_index("Ca")] / col.initial.state.water_kg};
    std::vector<double> ph;
    for (int s = 1; s <= 100; ++s) {
      rt.step(60.0, c.split);
      pv.push_back(s / 20.0);
      // Effluent = the last cell after the shift and the reactions, as PHREEQC punches cell 20.
      const SpeciationInput& last = rt.cell(19).solution();
      ca.push_back(last.totals[col.sys.basis_index("Ca")] / rt.cell(19).state().water_kg);
      if (s >= 40) ph.push_back(rt.cell(19).state().ph());
    }
    // Plateau: pore volumes >= 2 (shifts >= 40): Ca within 1 %, pH within 0.01 (the bounds).
    double worst_ca = 0, worst_ph = 0;
    for (const auto& r : ref) {
      const int s = static_cast<int>(std::lround(r[0]));
      if (s < 40 || s > 100) continue;
      worst_ca = std::max(worst_ca, std::abs(ca[static_cast<std::size_t>(s)] / r[ica] - 1));
      worst_ph = std::max(worst_ph, std::abs(ph[static_cast<std::size_t>(s - 40)] - r[iph]));
    }
    const std::string name = fmt::format("{} rtol {:g}", split_names()[static_cast<std::size_t>(c.split)], c.rtol);
    EXPECT_LT(worst_ca, 0.01) << name;
    EXPECT_LT(worst_ph, 0.01) << name;
    // Breakthrough: the pore volume at which the effluent Ca reaches half the plateau (linear
    // interpolation between shifts), within 2 %.
    const double b = breakthrough(pv, ca, half);
    EXPECT_NEAR(b / b_ref, 1.0, 0.02) << name;
    EXPECT_LT(rt.balance().relative_error(), 1e-8) << name;
    std::printf("column (%s): plateau Ca %.6f (PHREEQC %.6f), worst Ca %.4f %%, worst pH %.4f, breakthrough %.4f PV (PHREEQC %.4f), "
                "%.1f CVODE steps per cell-shift\n",
                name.c_str(), ca.back(), plateau, 100 * worst_ca, worst_ph, b, b_ref,
                static_cast<double>(rt.stats().steps) / (20.0 * 100.0));
    effluents.push_back(ca);
  }
  // The looser tolerance gives the same effluent: each of CVODE's steps keeps its local error below
  // rtol, and the transport mixes what is left; measured 6.9e-7 relative at most over the 100 shifts
  // (bench/results: the same to 4e-7 at rtol 1e-6). 1e-5 = rtol itself: an error that grew beyond
  // one step's bound would show.
  double worst = 0;
  for (std::size_t k = 0; k < effluents[1].size(); ++k) worst = std::max(worst, std::abs(effluents[2][k] / effluents[1][k] - 1));
  EXPECT_LT(worst, 1e-5);
}

TEST(ReactiveTransport, BitIdenticalOnOneAndTwoThreads) {
  const Column col;
  std::vector<std::vector<double>> runs;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    ReactiveTransport rt(col.problem(20));
    std::vector<double> out;
    for (int s = 0; s < 15; ++s) {
      rt.step(60.0, Split::strang);
      for (std::size_t i = 0; i < rt.cells(); ++i) out.push_back(rt.cell(i).solution().totals[col.sys.basis_index("Ca")]);
    }
    runs.push_back(out);
  }
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t k = 0; k < runs[0].size(); ++k) EXPECT_EQ(runs[0][k], runs[1][k]) << k;
}

namespace {
// A transport made from `prob`, run over steps [0, n) by `run`, saved, and loaded into one made
// afresh from `prob` (what a resumed run does): the loaded one and the saved bytes.
struct Loaded {
  std::unique_ptr<ReactiveTransport> rt;
  std::vector<char> bytes;
};
template <class Run> Loaded saved_and_loaded(const TransportProblem& prob, Run&& run, int n) {
  ReactiveTransport first(prob);
  run(first, 0, n);
  rd::ArchiveWriter w;
  first.save(w);
  Loaded out{std::make_unique<ReactiveTransport>(prob), w.out};
  rd::ArchiveReader r(out.bytes, "transport test", "none");
  out.rt->load(r);
  r.finish();
  return out;
}
}  // namespace

// A transport saved part-way (ReactiveTransport::save: every cell's solution, minerals and
// speciation warm start, the balance, the clock, the implicit matrix's step and water) and loaded
// into a transport made afresh from the same problem continues bit for bit as the uninterrupted
// one: what a resumed alteration run needs. Both transport schemes, Strang and Lie steps; a
// buffer cut short, or a transport of another size, is refused with the field it failed at.
TEST(ReactiveTransport, LoadedFromASaveContinuesBitForBit) {
  const Column col;
  for (bool implicit : {false, true}) {
    TransportProblem prob = col.problem(12);
    prob.graph.implicit = implicit;
    auto steps = [&](ReactiveTransport& rt, int from, int to) {
      for (int s = from; s < to; ++s) rt.step(s % 3 == 2 ? 30.0 : 60.0, implicit ? Split::lie : Split::strang);
    };
    ReactiveTransport whole(prob);
    steps(whole, 0, 9);
    const Loaded loaded = saved_and_loaded(prob, steps, 4);
    ReactiveTransport& resumed = *loaded.rt;
    const std::vector<char>& saved = loaded.bytes;
    steps(resumed, 4, 9);
    ASSERT_EQ(resumed.time(), whole.time());
    for (std::size_t i = 0; i < whole.cells(); ++i) {
      const SpeciationInput& a = whole.cell(i).solution();
      const SpeciationInput& b = resumed.cell(i).solution();
      for (Eigen::Index j = 0; j < a.totals.size(); ++j) EXPECT_EQ(a.totals[j], b.totals[j]) << implicit << " cell " << i;
      EXPECT_EQ(a.water_moles, b.water_moles);
      EXPECT_EQ(whole.cell(i).moles(0), resumed.cell(i).moles(0));
      EXPECT_EQ(whole.reacted()[i][0], resumed.reacted()[i][0]);
      // Equal counts: the warm start (and its predictor) works from the same state.
      EXPECT_EQ(whole.cell(i).stats().speciations, resumed.cell(i).stats().speciations);
      EXPECT_EQ(whole.cell(i).stats().speciation_iterations, resumed.cell(i).stats().speciation_iterations) << i;
      EXPECT_EQ(whole.cell(i).stats().steps, resumed.cell(i).stats().steps);
    }
    for (Eigen::Index j = 0; j < whole.effluent_per_kg().size(); ++j)
      EXPECT_EQ(whole.effluent_per_kg()[j], resumed.effluent_per_kg()[j]);
    EXPECT_EQ(whole.balance().relative_error(), resumed.balance().relative_error());
    EXPECT_EQ(whole.water_in_kg(), resumed.water_in_kg());

    // A damaged buffer and a transport of another size are refused, naming the field.
    std::vector<char> cut(saved.begin(), saved.begin() + static_cast<std::ptrdiff_t>(saved.size() / 2));
    ReactiveTransport other(prob);
    rd::ArchiveReader rc(cut, "transport test", "none");
    EXPECT_THROW(other.load(rc), rd::InputError);
    ReactiveTransport smaller(col.problem(6));
    rd::ArchiveReader rs(saved, "transport test", "none");
    try {
      smaller.load(rs);
      ADD_FAILURE() << "a save of 12 cells loaded into 6";
    } catch (const rd::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("12 cells for a transport of 6"), std::string::npos) << e.what();
    }
  }
}

// The speciation's warm start through a checkpoint: a state saved and loaded into a fresh one
// gives the next solve (with its predictor step from the saved Jacobian and last species) the
// same bits and the same iteration count as the state itself.
TEST(ReactiveTransport, SpeciationWarmStartThroughACheckpoint) {
  const Column col;
  SpeciationInput in = col.initial.input;
  AqueousState st = col.initial.state;
  speciate(col.sys, in, st);
  rd::ArchiveWriter w;
  io_aqueous_state(w, st);
  AqueousState loaded;
  rd::ArchiveReader r(w.out, "state test", "none");
  io_aqueous_state(r, loaded);
  r.finish();
  in.totals[col.sys.basis_index("Ca")] *= 1.0 + 1e-4;
  in.totals[col.sys.basis_index("C")] *= 1.0 + 1e-4;
  in.charge += 1e-7;  // the charge row's scale is the one that reads the last species' molalities
  speciate(col.sys, in, st);
  speciate(col.sys, in, loaded);
  EXPECT_EQ(st.iterations, loaded.iterations);
  for (Eigen::Index i = 0; i < st.ln_m.size(); ++i) EXPECT_EQ(st.ln_m[i], loaded.ln_m[i]) << i;
}

// A component absent from both brines (Fe here) sits at the trace floor in every cell
// (floor_totals keeps totals >= 1e-30 mol); the floor's additions are booked (balance.floored),
// so the component balance closes for it too. Unbooked they are the whole imbalance of that
// component (the computed alteration example with Fe among its components reported 1.2).
TEST(ReactiveTransport, TraceFloorAdditionsAreBookedInTheBalance) {
  const ChemicalSystem sys = rd::test::builtin_system({"Na", "Cl", "C", "Ca", "Fe"});
  BrineRecipe in = nacl(1.0);
  in.co2_saturated = true;
  const Brine inlet = make_brine(sys, in);
  BrineRecipe ini = nacl(1.0);
  ini.co2_saturated = true;
  ini.co2_fugacity_atm = 0.1;
  ini.equilibrate_with = {"Calcite"};
  const Brine initial = make_brine(sys, ini);
  TransportProblem p;
  p.sys = &sys;
  p.graph = chain_graph(10, 0.01, 1.0, 60.0, 0.002, 1e-9, true);
  p.graph.implicit = true;
  p.boundary = inlet.input;
  p.boundary_water_kg = inlet.state.water_kg;
  for (int i = 0; i < 10; ++i) {
    BatchProblem b = single_mineral_problem(sys, initial.input, inlet.phi_co2, "Calcite", 1.0, 1e-3, palandri_kharaka("calcite"));
    b.warm_start = &initial.state;
    p.cells.push_back(b);
  }
  ReactiveTransport rt(p);
  for (int s = 0; s < 10; ++s) rt.step(60.0);
  const TransportTotals& t = rt.balance();
  const int fe = sys.basis_index("Fe");
  EXPECT_GT(t.floored[fe], 0.0);
  const double scale = std::max({std::abs(t.stored0[fe]), std::abs(t.in[fe]), std::abs(t.stored[fe])});
  // Unbooked, the floor is Fe's whole imbalance (measured 7.3e-5 here, 1.2 on the alteration example).
  EXPECT_GT(std::abs(t.stored[fe] - t.stored0[fe] - t.in[fe] + t.out[fe] - t.reacted[fe]) / scale, 1e-6);
  EXPECT_LT(t.relative_error(), 1e-12);
}

// Split::source (the step's transport as a constant source while each cell reacts): the books
// close (inflow - outflow - reacted - stored, 1e-12 relative as for the other splits), the result
// is the same on 1 and 2 threads, a transport loaded from a save continues bit for bit (the
// extents' tolerance follows the previous step's extents, which the cell's save holds), and on the
// shared PHREEQC column it takes fewer CVODE steps per cell-step than Strang (a count, not a time:
// measured 18.7 against 41.3; asserted below 0.7x).
TEST(ReactiveTransport, SourceSplitConservesIsThreadIndependentAndResumes) {
  const Column col;
  for (bool implicit : {false, true}) {
    TransportProblem prob = col.problem(12);
    prob.graph.implicit = implicit;
    auto run = [&](ReactiveTransport& rt, int from, int to) {
      for (int s = from; s < to; ++s) rt.step(60.0, Split::source);
    };
    std::vector<std::vector<double>> totals;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      ReactiveTransport rt(prob);
      run(rt, 0, 9);
      EXPECT_LT(rt.balance().relative_error(), 1e-12) << implicit;
      totals.emplace_back();
      for (std::size_t i = 0; i < rt.cells(); ++i) totals.back().push_back(rt.cell(i).solution().totals[col.sys.basis_index("Ca")]);
    }
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_EQ(totals[0], totals[1]) << implicit;
    const Loaded loaded = saved_and_loaded(prob, run, 4);
    ReactiveTransport& resumed = *loaded.rt;
    run(resumed, 4, 9);
    for (std::size_t i = 0; i < resumed.cells(); ++i)
      EXPECT_EQ(resumed.cell(i).solution().totals[col.sys.basis_index("Ca")], totals[0][i]) << implicit << " cell " << i;
  }
  std::vector<double> per_step;
  for (Split split : {Split::strang, Split::source}) {
    ReactiveTransport rt(col.problem(20));
    for (int s = 0; s < 100; ++s) rt.step(60.0, split);
    const BatchStats st = rt.stats();
    per_step.push_back(static_cast<double>(st.steps) / static_cast<double>(st.advances));
  }
  std::printf("column CVODE steps per cell-step: strang %.1f, source %.1f\n", per_step[0], per_step[1]);
  EXPECT_LT(per_step[1], 0.7 * per_step[0]);
}
