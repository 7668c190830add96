// reactdem DEM throughput benchmark on the shared peer problem (../shared/peers/dem/README.md):
// 8000 spheres (50-100 um), Hertz-Mindlin with friction mu = 0.5, restitution 0.5, E = 1 GPa,
// nu = 0.3, six planar walls (friction 0.5 as in the LAMMPS/LIGGGHTS inputs), top wall moving
// down at 0.146 m/s, dt = 2e-8 s, skin 12.5 um, no local damping.
//
// usage: bench_dem PACKDIR MODE NSTEPS [REPLICATE] [THREADS]
//   MODE hertz | bonded (parallel bonds on every initial contact, same compression) |
//        bonded_intact (the same bonds, unbreakable: a constant bond count)
//   REPLICATE 1 (8000 grains), 8 (2x2x2 copies: 64,000), or 0.125 (the grains of one octant: ~1000)
// prints one JSON line: particles, bonds, steps, loop_s, particle_steps_per_s, threads, peak_rss_kb
#include <omp.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "common/process.hpp"
#include "dem/engine.hpp"

using namespace rd::dem;

static long peak_rss_kb() {
  std::ifstream s("/proc/self/status");
  for (std::string line; std::getline(s, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

int main(int argc, char** argv) {
  rd::default_process_environment(argv);
  if (argc < 4) {
    std::cerr << "usage: bench_dem PACKDIR hertz|bonded|bonded_intact NSTEPS [REPLICATE] [THREADS] [PARALLEL_MIN_ITEMS]\n";
    return 2;
  }
  const std::string dir = argv[1], mode = argv[2];
  const long nsteps = std::stol(argv[3]);
  const double rep = argc > 4 ? std::stod(argv[4]) : 1.0;
  if (argc > 5) omp_set_num_threads(std::stoi(argv[5]));
  std::ifstream box(dir + "/box.txt");
  double lo[3], hi[3];
  box >> lo[0] >> hi[0] >> lo[1] >> hi[1] >> lo[2] >> hi[2];
  if (!box) {
    std::cerr << dir << "/box.txt: cannot read the six wall positions\n";
    return 2;
  }
  std::vector<Eigen::Vector4d> grains;
  std::ifstream pk(dir + "/packing.txt");
  for (double x, y, z, r; pk >> x >> y >> z >> r;) grains.emplace_back(x, y, z, r);
  if (grains.empty()) {
    std::cerr << dir << "/packing.txt: no grains read\n";
    return 2;
  }

  DemParams p;
  HertzMindlinLaw h;
  h.E = 1e9;
  h.nu = 0.3;
  h.mu = 0.5;
  h.beta = damping_ratio_from_restitution(0.5);
  p.contact = h;
  p.wall_friction = 0.5;
  p.local_damping = 0.0;
  p.skin = 12.5e-6;
  p.bond.lambda = 0.5;
  p.bond.E = 1e9;
  p.bond.sigma_c = p.bond.tau_c = 1e6;  // as YADE's cohesive variant (yade_bench.py, coh = 1e6 Pa)
  // bonded_intact: bonds that never break, so the bond count stays constant over the timed loop.
  if (mode == "bonded_intact") p.bond.sigma_c = p.bond.tau_c = 1e30;
  p.bond.gap_tolerance = 0.0;
  if (argc > 6) p.parallel_min_items = std::stol(argv[6]);
  DemEngine e(p);

  const double L[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  int copies = 1;
  double span[3] = {L[0], L[1], L[2]};
  if (rep > 1.5) {  // 2 x 2 x 2 copies (64,000 grains)
    copies = 2;
    for (double& s : span) s *= 2;
  }
  for (int a = 0; a < copies; ++a)
    for (int b = 0; b < copies; ++b)
      for (int c = 0; c < copies; ++c)
        for (const auto& g : grains) {
          Eigen::Vector3d x(g[0] + a * L[0], g[1] + b * L[1], g[2] + c * L[2]);
          if (rep < 0.5) {  // one octant of the box
            bool in = true;
            for (int k = 0; k < 3; ++k) in = in && x[k] < lo[k] + 0.5 * L[k];
            if (!in) continue;
            for (int k = 0; k < 3; ++k) span[k] = 0.5 * L[k];
          }
          e.add_particle(x, g[3]);
        }
  auto wall = [&](WallRole role, Eigen::Vector3d pt, Eigen::Vector3d n, double v) {
    PlanarWall w;
    w.role = role;
    w.point = pt;
    w.normal = n;
    w.mode = v != 0.0 ? WallMode::velocity : WallMode::fixed;
    w.velocity = v;
    e.add_wall(w);
  };
  const Eigen::Vector3d o(lo[0], lo[1], lo[2]);
  wall(WallRole::x_low, o, {1, 0, 0}, 0);
  wall(WallRole::x_high, o + Eigen::Vector3d(span[0], 0, 0), {-1, 0, 0}, 0);
  wall(WallRole::y_low, o, {0, 1, 0}, 0);
  wall(WallRole::y_high, o + Eigen::Vector3d(0, span[1], 0), {0, -1, 0}, 0);
  wall(WallRole::bottom, o, {0, 0, 1}, 0);
  wall(WallRole::top, o + Eigen::Vector3d(0, 0, span[2]), {0, 0, -1}, 0.146);
  e.set_time_step(2e-8);
  std::size_t nb = 0;
  if (mode == "bonded" || mode == "bonded_intact") {
    std::mt19937_64 rng(1);
    nb = e.install_bonds(rng);
  } else if (mode != "hertz") {
    std::cerr << "MODE must be hertz, bonded or bonded_intact, got '" << mode << "'\n";
    return 2;
  }
  e.step();  // set-up (first neighbour build) outside the timed loop, as the peers' "run" excludes setup
  const auto t0 = std::chrono::steady_clock::now();
  e.run(nsteps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(e.particles().size());
  const long rss_kb = peak_rss_kb();  // before the checkpoint's copy of the state below
  // FNV-1a of the engine's full checkpoint: equal digests = bit-identical states (thread counts,
  // code changes that must not change the physics).
  auto fnv = [](const char* data, std::size_t size) {
    std::uint64_t acc = 1469598103934665603ull;
    for (std::size_t k = 0; k < size; ++k) acc = (acc ^ static_cast<unsigned char>(data[k])) * 1099511628211ull;
    return acc;
  };
  const std::vector<char> image = e.checkpoint();
  const std::uint64_t digest = fnv(image.data(), image.size());
  // The motion alone (positions, velocities, spins by slot): equal when the trajectories are, even
  // where a change of bookkeeping (what a lost contact's slots hold) changes the checkpoint.
  const ParticleStore& ps = e.particles();
  std::uint64_t motion = 0;
  for (const Eigen::Matrix3Xd* m : {&ps.x, &ps.v, &ps.omega})
    motion ^= fnv(reinterpret_cast<const char*>(m->data()), sizeof(double) * static_cast<std::size_t>(m->size())) + motion * 31;
  std::printf(
      "{\"mode\": \"%s\", \"particles\": %zu, \"bonds\": %zu, \"bonds_left\": %zu, \"steps\": %ld, \"loop_s\": %.4f, "
      "\"particle_steps_per_s\": %.4g, \"threads\": %d, \"rebuilds\": %ld, \"top_wall_stress_Pa\": %.4g, "
      "\"peak_rss_kb\": %ld, \"state_digest\": \"%016llx\", \"motion_digest\": \"%016llx\"}\n",
      mode.c_str(), e.particles().size(), nb, e.bonds().size(), nsteps, s, n * nsteps / s, omp_get_max_threads(),
      e.neighbor_rebuilds(), e.walls()[5].stress, rss_kb, static_cast<unsigned long long>(digest),
      static_cast<unsigned long long>(motion));
  return 0;
}
