#include "dem/sample_builder.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <limits>
#include <numbers>

#include "common/archive.hpp"

#include "common/error.hpp"

namespace rd::dem {
namespace {

void set_wall_modes(DemEngine& e, WallMode mode, double stress) {
  for (std::size_t w = 0; w < e.walls().size(); ++w) e.set_wall_control(w, {mode, stress, 0.0, true});
  e.set_cylinder_control(mode != WallMode::servo, stress, true);
}
/// Mean normal stress on the container: planar walls and the lateral cylinder, area-weighted by
/// wall count (each planar wall and the cylinder count once).
double mean_wall_stress(const DemEngine& e) {
  double s = 0.0;
  int n = 0;
  for (const auto& w : e.walls()) {
    s += w.stress;
    ++n;
  }
  if (e.cylinder()) {
    s += 2.0 * e.cylinder()->mean_stress();  // the lateral wall stands for two principal directions
    n += 2;
  }
  return n ? s / n : 0.0;
}

}  // namespace

namespace {
constexpr std::array<double, 4> kStages{0.55, 0.75, 0.9, 1.0};  ///< expansion radii over the final ones (-)
constexpr double kStart = 0.35;   ///< radii at placement over the final ones (-)
constexpr long kConsolidationChunk = 500;  ///< steps between the consolidation's checks
constexpr long kRelaxCheck = 10;  ///< DemEngine::relax(tolerance, n) checks every 10 steps
}  // namespace

SampleBuilder::SampleBuilder(const SampleSpec& spec, const ContactLaw& law) : spec_(spec), law_(law) {}

void SampleBuilder::set_radii(DemEngine& engine, double factor) const {
  for (std::size_t i = 0; i < radii_.size(); ++i) engine.set_particle_radius(i, factor * radii_[i]);
}

void SampleBuilder::begin_relax(long max_steps) {
  relax_ = {true, spec_.relax_tolerance, max_steps, 0};
}

void SampleBuilder::start(DemEngine& engine, std::mt19937_64& rng) {
  if (engine.particles().size() != 0) throw ModelError("build_sample needs an empty engine");
  if (started_) throw ModelError("SampleBuilder::start: the build has started already");
  started_ = true;
  const SampleSpec& spec = spec_;
  const bool cyl = spec.shape == SampleShape::cylinder;
  const double R = 0.5 * spec.diameter;
  const double volume = cyl ? kPi * R * R * spec.height : spec.box.prod();
  const double H = cyl ? spec.height : spec.box.z();

  // Draw grain sizes until their volume fills (1 - porosity) of the container.
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::lognormal_distribution<double> lnd(std::log(spec.d_median), spec.sigma_ln);
  std::vector<double>& radii = radii_;
  double solid = 0.0;
  const double target_solid = (1.0 - spec.porosity) * volume;
  while (solid < target_solid) {
    double d = spec.distribution == SizeDistribution::uniform_diameter ? spec.d_min + (spec.d_max - spec.d_min) * u01(rng)
                                                                       : lnd(rng);
    d = std::clamp(d, 0.2 * spec.d_min, 5.0 * spec.d_max);
    const double r = 0.5 * d;
    radii.push_back(r);
    solid += 4.0 / 3.0 * kPi * r * r * r;
    if (radii.size() > 50'000'000)
      throw ModelError("sample.*: more than 5e7 grains requested; reduce the sample size or raise the grain size");
  }
  // Remove the last grain if that brings the porosity closer to the target.
  if (radii.size() > 1) {
    const double r = radii.back(), v = 4.0 / 3.0 * kPi * r * r * r;
    if (std::fabs(solid - v - target_solid) < std::fabs(solid - target_solid)) {
      radii.pop_back();
      solid -= v;
    }
  }
  // Random centres at a third of the final size, inside the container by a full radius.
  for (double r : radii) {
    Eigen::Vector3d x;
    if (cyl) {
      const double rr = (R - r) * std::sqrt(u01(rng)), th = 2.0 * kPi * u01(rng);
      x = Eigen::Vector3d(rr * std::cos(th), rr * std::sin(th), r + (H - 2.0 * r) * u01(rng));
    } else {
      x = Eigen::Vector3d(r + (spec.box.x() - 2 * r) * u01(rng), r + (spec.box.y() - 2 * r) * u01(rng),
                          r + (spec.box.z() - 2 * r) * u01(rng));
    }
    const bool calcite = !spec.calcite_in_largest_pores && u01(rng) < spec.calcite_grain_fraction;
    engine.add_particle(x, kStart * r, calcite ? spec.pore_filling_mineral : kDefaultGrainMineral);
  }
  // Container.
  auto wall = [&](const char* name, Eigen::Vector3d p, Eigen::Vector3d n) {
    PlanarWall w;
    w.name = name;
    w.role = role_named(name);
    w.point = p;
    w.normal = n;
    engine.add_wall(w);
  };
  wall("bottom", {0, 0, 0}, {0, 0, 1});
  wall("top", {0, 0, H}, {0, 0, -1});
  if (cyl) {
    CylinderWall c;
    c.init(R, spec.n_z, spec.n_theta);
    c.rigid = true;
    c.z_lo = 0.0;
    c.z_hi = H;
    engine.set_cylinder(c);
  } else {
    wall("x_lo", {0, 0, 0}, {1, 0, 0});
    wall("x_hi", {spec.box.x(), 0, 0}, {-1, 0, 0});
    wall("y_lo", {0, 0, 0}, {0, 1, 0});
    wall("y_hi", {0, spec.box.y(), 0}, {0, -1, 0});
  }
  // Frictionless expansion in stages; the final time step is fixed by the full-size grains.
  ContactLaw frictionless = law_;
  std::visit([](auto& l) { l.mu = 0.0; l.mu_roll = 0.0; }, frictionless);
  engine.set_contact_law(frictionless);
  phase_ = Phase::expand;
  stage_ = 0;
}

// One move of the build, taken when no relaxation is in progress: either a stage's action (new
// radii, a relaxation begun, a consolidation chunk) or the reading of the relaxation just ended.
// The seating by radius is the bracketing and bisection of the multiplier m (seat_*), each probe a
// relaxation of max_steps_per_stage / 4 steps; the *_done phases read its mean wall stress.
void SampleBuilder::step_phase(DemEngine& engine, const BuildProgress& progress) {
  const double target = spec_.seating_stress;
  const auto probe = [&](double m, Phase next) {
    set_radii(engine, m);
    begin_relax(spec_.max_steps_per_stage / 4);
    phase_ = next;
  };
  switch (phase_) {
    case Phase::expand:
      set_radii(engine, kStages[static_cast<std::size_t>(stage_)]);
      engine.set_time_step(engine.critical_time_step());
      begin_relax(spec_.max_steps_per_stage);
      phase_ = Phase::expand_done;
      return;
    case Phase::expand_done:
      ++stage_;
      if (progress) progress("radius expansion", static_cast<double>(stage_) / static_cast<double>(kStages.size() + 1));
      if (stage_ < static_cast<int>(kStages.size())) {
        phase_ = Phase::expand;
        return;
      }
      rep_.porosity_packed = engine.measure().porosity;
      phase_ = spec_.seat_by_radius ? Phase::seat_init : Phase::consolidate_init;
      return;
    // Seating by a common radius multiplier with the container fixed (PFC's isotropic-stress
    // installation): the sample keeps the dimensions asked for. The mean wall stress grows
    // monotonically with the multiplier m; bracket the seating stress, then bisect to 2 %.
    case Phase::seat_init:
      lo_ = hi_ = 1.0;
      probe(1.0, Phase::seat_init_done);
      return;
    case Phase::seat_init_done:
      s_lo_ = s_hi_ = mean_wall_stress(engine);
      k_ = 0;
      phase_ = Phase::seat_down;
      return;
    case Phase::seat_down:
      if (k_ < 60 && s_lo_ > target) {
        ++k_;
        probe(lo_ *= 0.995, Phase::seat_down_done);
        return;
      }
      if (s_hi_ <= target) hi_ = lo_;
      k_ = 0;
      phase_ = Phase::seat_up;
      return;
    case Phase::seat_down_done:
      s_lo_ = mean_wall_stress(engine);
      phase_ = Phase::seat_down;
      return;
    case Phase::seat_up:
      if (k_ < 60 && s_hi_ <= target) {
        ++k_;
        probe(hi_ *= 1.005, Phase::seat_up_done);
        return;
      }
      k_ = 0;
      phase_ = Phase::seat_bisect;
      return;
    case Phase::seat_up_done:
      s_hi_ = mean_wall_stress(engine);
      phase_ = Phase::seat_up;
      return;
    case Phase::seat_bisect:
      if (k_ < 20) {
        m_ = 0.5 * (lo_ + hi_);
        probe(m_, Phase::seat_bisect_done);
        return;
      }
      phase_ = Phase::seat_final;
      return;
    case Phase::seat_bisect_done: {
      const double sm = mean_wall_stress(engine);
      if (std::fabs(sm / target - 1.0) < 0.02) {
        phase_ = Phase::seat_final;
        return;
      }
      (sm > target ? hi_ : lo_) = m_;
      ++k_;
      phase_ = Phase::seat_bisect;
      return;
    }
    case Phase::seat_final:
      engine.set_contact_law(law_);
      begin_relax(spec_.max_steps_per_stage);
      phase_ = Phase::seat_final_done;
      return;
    case Phase::seat_final_done:
      if (progress) progress("seating", 1.0);
      phase_ = Phase::finish;
      return;
    case Phase::consolidate_init:
      // Consolidation to the seating stress, all walls servo.
      engine.set_contact_law(law_);
      set_wall_modes(engine, WallMode::servo, target);
      used_ = 0;
      phase_ = Phase::consolidate;
      return;
    case Phase::consolidate: {
      bool reached = false;
      if (used_ < 10 * spec_.max_steps_per_stage) {
        engine.run(kConsolidationChunk);
        used_ += kConsolidationChunk;
        double worst = 0.0;
        for (const auto& w : engine.walls()) worst = std::fmax(worst, std::fabs(w.stress / target - 1.0));
        if (engine.cylinder()) worst = std::fmax(worst, std::fabs(engine.cylinder()->mean_stress() / target - 1.0));
        reached = worst < 0.01 && engine.unbalanced_ratio() < spec_.relax_tolerance;
        if (!reached && used_ < 10 * spec_.max_steps_per_stage) return;
      }
      rep_.consolidated = reached;
      rep_.steps += used_;
      if (progress) progress("consolidation", 1.0);
      set_wall_modes(engine, WallMode::fixed, 0.0);
      phase_ = Phase::finish;
      return;
    }
    case Phase::finish:
      rep_.porosity_consolidated = engine.measure().porosity;
      if (spec_.calcite_in_largest_pores && spec_.calcite_grain_fraction > 0.0) {
        const std::vector<int> coord = engine.coordination_per_particle();
        std::vector<std::size_t> order(coord.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        const auto& ids = engine.particles().id;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
          return coord[a] != coord[b] ? coord[a] < coord[b] : ids[a] < ids[b];
        });
        const auto count = static_cast<std::size_t>(std::llround(spec_.calcite_grain_fraction * static_cast<double>(order.size())));
        for (std::size_t k = 0; k < count; ++k) engine.set_mineral(order[k], spec_.pore_filling_mineral);
      }
      rep_.particles = engine.particles().size();
      rep_.neighbor_rebuilds = engine.neighbor_rebuilds();
      phase_ = Phase::done;
      return;
    case Phase::done:
      return;
  }
}

bool SampleBuilder::advance(DemEngine& engine, long steps, const BuildProgress& progress) {
  if (!started_) throw ModelError("SampleBuilder::advance before start");
  if (radii_.size() != engine.particles().size())  // a build state of another sample (a damaged checkpoint)
    throw InputError(fmt::format("sample build: the state holds {} grains, the engine {}; start the run again with "
                                 "--overwrite",
                                 radii_.size(), engine.particles().size()));
  long left = std::max(steps, kRelaxCheck);
  while (phase_ != Phase::done && left > 0) {
    if (relax_.active) {
      // A chunk of whole checks (or the relaxation's remainder): the checks fall where one
      // uninterrupted relax(tolerance, max_steps) puts them.
      const long remaining = relax_.max_steps - relax_.steps;
      const long n = remaining <= left ? remaining : std::max(kRelaxCheck, left - left % kRelaxCheck);
      const RelaxStats r = engine.relax(relax_.tolerance, n);
      relax_.steps += r.steps;
      rep_.steps += r.steps;
      left -= r.steps;
      if (r.converged || relax_.steps >= relax_.max_steps) {
        relax_.active = false;
        const bool probe = phase_ == Phase::seat_init_done || phase_ == Phase::seat_down_done ||
                           phase_ == Phase::seat_up_done || phase_ == Phase::seat_bisect_done;
        if (!r.converged && !probe) ++rep_.unconverged_relaxes;
      }
      continue;
    }
    const long before = engine.steps();
    step_phase(engine, progress);
    left -= engine.steps() - before;
  }
  return phase_ == Phase::done;
}

template <class A, class B> void io_build(A& a, B& b) {
  a.io("build.started", b.started_);
  a.io("build.phase", b.phase_);
  if constexpr (A::reading)
    if (b.phase_ > SampleBuilder::Phase::done) a.fail("build.phase", "an unknown build phase");
  a.io("build.radii", b.radii_);
  a.io("build.stage", b.stage_);
  a.io("build.k", b.k_);
  a.io("build.lo", b.lo_);
  a.io("build.hi", b.hi_);
  a.io("build.s_lo", b.s_lo_);
  a.io("build.s_hi", b.s_hi_);
  a.io("build.m", b.m_);
  a.io("build.used", b.used_);
  a.io("build.relax.active", b.relax_.active);
  a.io("build.relax.tolerance", b.relax_.tolerance);
  a.io("build.relax.max_steps", b.relax_.max_steps);
  a.io("build.relax.steps", b.relax_.steps);
  a.io("build.report.particles", b.rep_.particles);
  a.io("build.report.bonds", b.rep_.bonds);
  a.io("build.report.porosity_packed", b.rep_.porosity_packed);
  a.io("build.report.porosity_consolidated", b.rep_.porosity_consolidated);
  a.io("build.report.steps", b.rep_.steps);
  a.io("build.report.neighbor_rebuilds", b.rep_.neighbor_rebuilds);
  a.io("build.report.unconverged_relaxes", b.rep_.unconverged_relaxes);
  a.io("build.report.consolidated", b.rep_.consolidated);
  if constexpr (A::reading)
    if (b.stage_ < 0 || b.stage_ > static_cast<int>(kStages.size())) a.fail("build.stage", "an expansion stage out of range");
}

namespace {
constexpr const char* kBuildTag = "RDBUILD1";
}

std::vector<char> SampleBuilder::save() const {
  ArchiveWriter w;
  w.io("format", std::string(kBuildTag));
  io_build(w, *this);
  return std::move(w.out);
}

void SampleBuilder::load(const std::vector<char>& bytes) {
  ArchiveReader r(bytes, "reactdem sample-build state", "start the run again with --overwrite");
  std::string tag;
  r.io("format", tag);
  if (tag != kBuildTag) r.fail("format", fmt::format("'{}' where {} was expected", tag, kBuildTag));
  SampleBuilder b(spec_, law_);
  io_build(r, b);
  r.finish();
  *this = std::move(b);
}

BuildReport build_sample(DemEngine& engine, const SampleSpec& spec, std::mt19937_64& rng, const BuildProgress& progress) {
  SampleBuilder b(spec, engine.params().contact);
  b.start(engine, rng);
  while (!b.advance(engine, std::numeric_limits<long>::max() / 2, progress)) {
  }
  return b.report();
}

}  // namespace rd::dem
