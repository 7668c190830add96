#include "dem/dem_config.hpp"

#include <fmt/format.h>

#include <cmath>

namespace rd::dem {

Mineral parse_mineral(ConfigNode& node, const std::string& key, const std::string& def) {
  const std::vector<std::string> names(std::begin(kMineralNames), std::end(kMineralNames));
  const std::string m = node.choice(key, names, def);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == m) return static_cast<Mineral>(i);
  return Mineral::quartz;
}

DemParams parse_dem_params(ConfigNode dem) {
  DemParams p;
  p.density = dem.quantity("density", Dim::density, 2650.0, Range::positive());
  p.wall_friction = dem.number("wall_friction", 0.0, Range::non_negative());
  p.local_damping = dem.number("local_damping", 0.7, Range::between(0.0, 0.99));
  p.density_scaling = dem.number("density_scaling", 1.0, Range::between(1.0, 1e12));
  p.time_step = dem.quantity("time_step", Dim::time, 0.0, Range::non_negative());
  p.time_step_safety = dem.number("time_step_safety", 0.5, {0.0, 1.0, true});
  p.limit_damping = dem.boolean("limit_damping", false);
  const auto g = dem.quantities("gravity", Dim::dimensionless, std::vector<double>{0.0, 0.0, 0.0});
  if (g.size() != 3) dem.fail("gravity", "expected three components [gx, gy, gz] in m/s^2");
  p.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
  {
    ConfigNode c = dem.section("contact");
    const std::string law = c.choice("law", {"linear", "hertz_mindlin"}, "linear");
    const double E = c.quantity("E", Dim::pressure, 1e9, Range::positive());
    const double mu = c.number("friction", 0.5, Range::non_negative());
    const double e = c.number("restitution", 1.0, {0.0, 1.0, true});
    const double mur = c.number("rolling_friction", 0.0, Range::non_negative());
    if (law == "linear") {
      LinearLaw l;
      l.E = E;
      l.mu = mu;
      l.kn_kt = c.number("kn_kt", 2.5, Range::positive());
      l.rc_mean = c.choice("rc", {"min", "mean"}, "min") == "mean";
      l.beta = damping_ratio_from_restitution(e);
      l.mu_roll = mur;
      p.contact = l;
    } else {
      HertzMindlinLaw h;
      h.E = E;
      h.mu = mu;
      h.nu = c.number("poisson", 0.3, Range::between(-0.99, 0.49));
      h.beta = damping_ratio_from_restitution(e);
      h.mu_roll = mur;
      p.contact = h;
    }
    c.finish();
  }
  {
    ConfigNode b = dem.section("bond");
    BondParams& bp = p.bond;
    bp.lambda = b.number("lambda", 0.5, Range::non_negative());
    bp.rule = b.choice("radius_rule", {"mean", "min"}, "mean") == "mean" ? BondRadiusRule::mean : BondRadiusRule::min;
    bp.E = b.quantity("E", Dim::pressure, 1e9, Range::positive());
    bp.kn_kt = b.number("kn_kt", 2.5, Range::positive());
    bp.sigma_c = b.quantity("tensile_strength", Dim::pressure, 20e6, Range::positive());
    bp.tau_c = b.quantity("shear_strength", Dim::pressure, 20e6, Range::positive());
    bp.strength_cv = b.number("strength_cv", 0.0, Range::between(0.0, 1.0));
    bp.gap_tolerance = b.number("gap_tolerance", 0.05, Range::between(0.0, 1.0));
    bp.removal_fraction = b.number("removal_fraction", 0.01, Range::between(0.0, 1.0));
    bp.bonded_fraction = b.number("bonded_fraction", BondParams{}.bonded_fraction, {0.0, 1.0, true});
    bp.area_cv = b.number("area_cv", BondParams{}.area_cv, Range::between(0.0, 10.0));
    bp.cement = parse_mineral(b, "cement", "calcite");
    if (b.has("cement_fractions")) {
      ConfigNode cf = b.section("cement_fractions");
      double total = 0.0;
      for (std::size_t m = 0; m < bp.cement_fraction.size(); ++m) {
        bp.cement_fraction[m] = cf.number(kMineralNames[m], 0.0, Range::unit_interval());
        total += bp.cement_fraction[m];
      }
      cf.finish();
      if (std::fabs(total - 1.0) > 1e-9)
        b.fail("cement_fractions", fmt::format("the fractions must add up to 1, they add up to {:g}", total));
    }
    b.finish();
  }
  {
    ConfigNode s = dem.section("servo");
    p.servo.alpha = s.number("gain_fraction", 0.5, {0.0, 1.0, true});
    p.servo.v_max = s.quantity("max_velocity", Dim::velocity, 0.5, Range::positive());
    s.finish();
  }
  {
    ConfigNode n = dem.section("neighbor");
    p.skin = n.quantity("skin", Dim::length, 0.0, Range::non_negative());
    p.max_cells_per_particle = n.number("max_cells_per_particle", 8.0, Range::between(1.0, 1e6));
    p.sort_particles = n.boolean("sort_particles", true);
    n.finish();
  }
  dem.finish();
  return p;
}

SampleSpec parse_sample_spec(ConfigNode s) {
  SampleSpec sp;
  sp.shape = s.choice("shape", {"box", "cylinder"}, "cylinder") == "box" ? SampleShape::box : SampleShape::cylinder;
  if (sp.shape == SampleShape::box) {
    const auto b = s.quantities("size", Dim::length, std::vector<double>{0.6e-3, 0.6e-3, 1.2e-3}, Range::positive());
    if (b.size() != 3) s.fail("size", "expected three edge lengths [lx, ly, lz]");
    sp.box = Eigen::Vector3d(b[0], b[1], b[2]);
  } else {
    sp.diameter = s.quantity("diameter", Dim::length, 1.27e-3, Range::positive());
    sp.height = s.quantity("height", Dim::length, 2.54e-3, Range::positive());
    sp.n_z = static_cast<int>(s.integer("segments_z", 10, 1, 1000));
    sp.n_theta = static_cast<int>(s.integer("segments_theta", 12, 3, 1000));
  }
  const std::string dist = s.choice("distribution", {"uniform", "lognormal"}, "uniform");
  sp.distribution = dist == "uniform" ? SizeDistribution::uniform_diameter : SizeDistribution::lognormal;
  if (sp.distribution == SizeDistribution::uniform_diameter) {
    sp.d_min = s.quantity("diameter_min", Dim::length, 50e-6, Range::positive());
    sp.d_max = s.quantity("diameter_max", Dim::length, 100e-6, Range::positive());
    if (sp.d_max < sp.d_min) s.fail("diameter_max", "must be >= sample.diameter_min");
  } else {
    sp.d_median = s.quantity("diameter_median", Dim::length, 75e-6, Range::positive());
    sp.sigma_ln = s.number("sigma_ln", 0.2, Range::between(0.0, 2.0));
    sp.d_min = sp.d_median * std::exp(-3.0 * sp.sigma_ln);
    sp.d_max = sp.d_median * std::exp(3.0 * sp.sigma_ln);
  }
  sp.porosity = s.number("porosity", 0.39, Range::between(0.26, 0.7));
  sp.seating_stress = s.quantity("seating_stress", Dim::pressure, 0.5e6, Range::positive());
  sp.seat_by_radius = s.choice("seating", {"servo", "radius"}, "servo") == "radius";
  sp.relax_tolerance = s.number("relax_tolerance", 1e-3, Range::positive());
  sp.max_steps_per_stage = s.integer("max_steps_per_stage", 20000, 10, 100'000'000);
  sp.calcite_grain_fraction = s.number("calcite_grain_fraction", 0.0, Range::unit_interval());
  sp.calcite_in_largest_pores = s.choice("calcite_placement", {"random", "largest_pores"}, "random") == "largest_pores";
  const double extent = sp.shape == SampleShape::box ? sp.box.minCoeff() : std::min(sp.diameter, sp.height);
  if (extent < 2.0 * sp.d_max)
    s.fail(sp.shape == SampleShape::box ? "size" : "diameter",
           "the sample must be at least two of the largest grains across; enlarge it or reduce diameter_max");
  s.finish();
  return sp;
}

}  // namespace rd::dem
