// reactdem chemistry benchmark: the batch calcite case of PHREEQC's reference
// (../shared/reference/phreeqc/cases/kin_calcite_A0.01_closed_phreeqc.pqi: 1 m NaCl, CO2-saturated
// at 50 C and 10 MPa, A = 0.01 m2, 1 ms to 1e6 s on PHREEQC's output grid), and the cost of one
// speciation solve (warm, as inside a right-hand side, and cold).
// Usage: bench_chem DATABASE [REPEATS]    prints one JSON object.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

#include "chem/batch.hpp"
#include "chem/brine.hpp"

using namespace rd::chem;

namespace {
double cpu() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: bench_chem DATABASE [REPEATS]\n");
    return 2;
  }
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 20;  // 0: no batch run
  const double c0 = cpu();
  SystemOptions o;
  o.components = {"Na", "Cl", "C", "Ca"};
  const ChemicalSystem sys = build_system(read_phreeqc_database(argv[1]), o);
  BrineRecipe r;
  r.molalities = {{"Na", 1.0}, {"Cl", 1.0}};
  r.co2_saturated = true;
  const Brine b = make_brine(sys, r);
  const double setup = cpu() - c0;

  BatchProblem p = single_mineral_problem(sys, b.input, b.phi_co2, "Calcite", 1.0, 0.01, palandri_kharaka("calcite"));
  for (int i = 0; i <= 90; ++i) p.times.push_back(1e-3 * std::pow(10.0, i / 10.0));
  p.rtol = 1e-9;

  std::vector<double> integ, per_rhs;
  BatchResult last;
  for (int i = 0; i < repeats; ++i) {
    last = run_batch(p);
    integ.push_back(last.stats.cpu_integration_s);
    per_rhs.push_back(last.stats.cpu_integration_s / static_cast<double>(last.stats.speciations));
  }
  const int ca = sys.basis_index("Ca");
  if (repeats <= 0) {  // setup and speciation loops only (the baseline of instruction counts)
    integ.push_back(0.0);
    per_rhs.push_back(0.0);
    last.records.push_back({});
    last.records.back().state = b.state;
    last.stats.speciations = 1;
  }
  const auto& fin = last.records.back().state;
  const double ca_final = component_totals(sys, fin)[ca] / fin.water_kg;

  // One speciation solve: warm (totals moved by up to 1 % of the calcite dissolved between solves,
  // as between right-hand sides of a kinetic step) and cold (crude start).
  SpeciationInput in = b.input;
  AqueousState st = b.state;
  const int n_warm = repeats > 1 ? 20000 : 200;  // fewer under callgrind (repeats 0 and 1)
  double t0 = cpu();
  long iters = 0;
  const int cc = sys.basis_index("C");
  for (int i = 0; i < n_warm; ++i) {
    const double d = 0.02 * (1.0 + 0.01 * std::sin(0.7 * i));
    in.totals[ca] = b.input.totals[ca] + d;
    in.totals[cc] = b.input.totals[cc] + d;
    speciate(sys, in, st);
    iters += st.iterations;
  }
  const double warm_us = 1e6 * (cpu() - t0) / n_warm;
  const int n_cold = repeats > 1 ? 500 : 5;
  t0 = cpu();
  for (int i = 0; i < n_cold; ++i) {
    AqueousState cold;
    speciate(sys, in, cold);
  }
  const double cold_us = 1e6 * (cpu() - t0) / n_cold;
  fmt::print(
      "{{\"species\": {}, \"components\": {}, \"setup_cpu_s\": {:.6f}, \"repeats\": {}, \"integration_cpu_s_median\": "
      "{:.6f}, \"integration_cpu_s_min\": {:.6f}, \"cpu_per_rhs_us_median\": {:.3f}, \"cvode_steps\": {}, "
      "\"rhs_evaluations\": {}, \"jacobians\": {}, \"speciations_per_run\": {}, \"newton_iterations_per_speciation\": "
      "{:.3f}, \"final_Ca_molal\": {:.8g}, \"final_pH\": {:.6f}, \"speciation_warm_us\": {:.3f}, "
      "\"speciation_warm_newton_iterations\": {:.3f}, \"speciation_cold_us\": {:.2f}}}\n",
      sys.species.size(), sys.n_basis(), setup, repeats, median(integ), *std::min_element(integ.begin(), integ.end()),
      1e6 * median(per_rhs), last.stats.steps, last.stats.rhs_evals + last.stats.rhs_evals_jacobian,
      last.stats.jacobian_evals, last.stats.speciations,
      static_cast<double>(last.stats.speciation_iterations) / static_cast<double>(last.stats.speciations), ca_final,
      fin.ph(), warm_us, static_cast<double>(iters) / n_warm, cold_us);
  return 0;
}
