// reactdem relaxation benchmark (issue 11): steps to static equilibrium after a 1 % bond-radius
// reduction on a bonded sample held by its servos, with the damped leapfrog and with FIRE, at
// several force-ratio tolerances, from one checkpoint (so every method starts from the same state
// bit for bit). The equilibrium each reaches is compared: sample height, porosity, mean stresses.
//
// usage: bench_relax [DIAMETER_MM HEIGHT_MM SEGMENTS_Z SEGMENTS_THETA] [THREADS]
//   (bench/run_relax_bench.sh runs it and writes bench/results/relax_<date>_<commit>.md)
//   default 1.27 2.54 10 12: the seed paper's sample (about 7,900 grains, 10 x 12 servo segments)
// prints one JSON line per (method, tolerance): steps, converged, ratio, stress error, height_m,
// porosity, axial_Pa, lateral_Pa, wall_s; and a first line with the sample and the set-up cost.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "common/process.hpp"
#include "dem/boundary.hpp"
#include "dem/engine.hpp"
#include "dem/sample_builder.hpp"

using namespace rd::dem;

int main(int argc, char** argv) {
  rd::default_process_environment(argv);
  SampleSpec spec;  // the seed paper's sample at the struct defaults
  spec.shape = SampleShape::cylinder;
  if (argc >= 5) {
    spec.diameter = std::stod(argv[1]) * 1e-3;
    spec.height = std::stod(argv[2]) * 1e-3;
    spec.n_z = std::stoi(argv[3]);
    spec.n_theta = std::stoi(argv[4]);
  }
  if (argc >= 6) omp_set_num_threads(std::stoi(argv[5]));
  DemParams p;  // scenario defaults (linear law, local damping 0.7)
  p.density_scaling = 100.0;
  p.bond.sigma_c = p.bond.tau_c = 1e12;  // bonds that do not break: the relax, not the damage, is measured
  const double stress = 1e6;
  DemEngine e(p);
  std::mt19937_64 rng(1);
  const auto t0 = std::chrono::steady_clock::now();
  build_sample(e, spec, rng);
  e.install_bonds(rng);
  set_platens(e, WallMode::servo, stress);
  set_lateral(e, WallMode::servo, stress);
  RelaxCriterion tight;
  tight.force_tolerance = tight.force_tolerance_segmented = 1e-4;
  tight.max_steps = 200000;
  const RelaxStats pre = e.relax(tight);
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("{\"particles\": %zu, \"bonds\": %zu, \"threads\": %d, \"setup_s\": %.1f, \"prerelax_steps\": %ld, "
              "\"prerelax_converged\": %s}\n",
              e.particles().size(), e.bonds().size(), omp_get_max_threads(), setup_s, pre.steps, pre.converged ? "true" : "false");
  const std::vector<char> start = e.checkpoint();
  // Every bond radius down by 1 % (the coupler's typical step), by bond id.
  auto shrink_bonds = [&e] {
    std::vector<std::int64_t> ids(e.bonds().id.begin(), e.bonds().id.end());
    std::vector<double> radii(ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) radii[k] = 0.99 * e.bonds().radius[static_cast<Eigen::Index>(k)];
    e.set_bond_radii(ids, radii);
  };
  const SampleGeometry g0 = sample_geometry(e);
  std::printf("{\"height0_m\": %.9e, \"radius0_m\": %.9e}\n", g0.height, g0.radius);
  {
    // The approach to equilibrium after the shrink, every 10 steps, with the damped dynamics.
    shrink_bonds();
    for (long s = 0; s <= 4000; s += 10) {
      const SampleGeometry g = sample_geometry(e);
      std::printf("{\"trace_step\": %ld, \"ratio\": %.3e, \"stress_error\": %.3e, \"height_m\": %.12e, \"radius_m\": %.12e, "
                  "\"ke_J\": %.3e, \"elastic_J\": %.3e}\n",
                  s, e.unbalanced_ratio(), servo_error(e.state()), g.height, g.radius, e.kinetic_energy(), e.elastic_energy());
      e.run(10);
    }
  }

  for (const double motion : {0.0, RelaxCriterion{}.boundary_motion_tolerance})
  for (const double tol : {1e-2, 1e-3, 1e-4}) {
    for (const RelaxMethod method : {RelaxMethod::damped, RelaxMethod::fire}) {
      e.restore(start);
      shrink_bonds();
      RelaxCriterion c;
      c.force_tolerance = c.force_tolerance_segmented = tol;
      c.max_steps = 40000;
      c.boundary_motion_tolerance = motion;
      c.method = method;
      const auto t1 = std::chrono::steady_clock::now();
      const RelaxStats r = e.relax(c);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      const SampleGeometry g = sample_geometry(e);
      const Measurements m = e.measure();
      std::printf("{\"method\": \"%s\", \"boundary_motion_tolerance\": %g, \"tolerance\": %g, \"steps\": %ld, \"converged\": %s, \"ratio\": %.3e, "
                  "\"stress_error\": %.3e, \"height_m\": %.9e, \"porosity\": %.7f, \"axial_Pa\": %.6e, \"lateral_Pa\": %.6e, "
                  "\"wall_s\": %.2f}\n",
                  method == RelaxMethod::fire ? "fire" : "damped", motion, tol, r.steps, r.converged ? "true" : "false", r.unbalanced_ratio,
                  r.stress_error, g.height, m.porosity, axial_stress(e), lateral_stress(e), wall);
      std::fflush(stdout);
    }
  }
  // The old criterion (force ratio only, every 10 steps) right after the shrink.
  for (const double tol : {1e-2, 1e-3}) {
    e.restore(start);
    shrink_bonds();
    long steps = 0;
    while (steps < 200000) {
      e.run(10);
      steps += 10;
      if (e.unbalanced_ratio() < tol) break;
    }
    std::printf("{\"method\": \"force_ratio_only\", \"tolerance\": %g, \"steps\": %ld, \"height_m\": %.9e, \"stress_error\": %.3e}\n",
                tol, steps, sample_geometry(e).height, servo_error(e.state()));
  }
  return 0;
}
