#include "dem/dem_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace rd::dem {

MineralId parse_mineral(ConfigNode& node, const std::string& key, const std::string& def,
                        const std::vector<std::string>& table) {
  const std::string m = node.choice(key, table, def);
  return static_cast<MineralId>(std::find(table.begin(), table.end(), m) - table.begin());
}

namespace {
/// `dem.minerals`: a list of distinct names, 1 to kMaxMinerals of them.
std::vector<std::string> parse_mineral_table(ConfigNode& dem, const std::vector<std::string>& def) {
  std::vector<std::string> t = dem.strings("minerals", def);
  if (t.empty() || t.size() > kMaxMinerals)
    dem.fail("minerals", fmt::format("give 1 to {} mineral names (the grains' and cements' minerals), found {}", kMaxMinerals,
                                     t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i].empty()) dem.fail("minerals", "a mineral name is empty");
    for (std::size_t j = 0; j < i; ++j)
      if (t[i] == t[j]) dem.fail("minerals", fmt::format("'{}' is listed twice", t[i]));
  }
  return t;
}

/// The name of the default table's entry `id` if the table has it, else the table's first name.
std::string default_name(const std::vector<std::string>& table, MineralId id) {
  const std::string& n = default_mineral_names()[id];
  return std::find(table.begin(), table.end(), n) != table.end() ? n : table.front();
}
}  // namespace

DemParams parse_dem_params(ConfigNode dem) {
  // The struct defaults are the one source of truth: the reader passes them as its defaults, so
  // parameters built in code (tests, benchmarks) and scenarios run the same physics.
  const DemParams d;
  const LinearLaw dl;
  const HertzMindlinLaw dh;
  DemParams p;
  p.density = dem.quantity("density", Dim::density, d.density, Range::positive());
  p.wall_friction = dem.number("wall_friction", d.wall_friction, Range::non_negative());
  p.local_damping = dem.number("local_damping", d.local_damping, Range::between(0.0, 0.99));
  p.density_scaling = dem.number("density_scaling", d.density_scaling, Range::between(1.0, 1e12));
  p.time_step = dem.quantity("time_step", Dim::time, d.time_step, Range::non_negative());
  p.time_step_safety = dem.number("time_step_safety", d.time_step_safety, {0.0, 1.0, true});
  p.limit_damping = dem.boolean("limit_damping", d.limit_damping);
  p.track_orientation = dem.boolean("track_orientation", d.track_orientation);
  p.minerals = parse_mineral_table(dem, d.minerals);
  const auto g = dem.quantities("gravity", Dim::dimensionless, std::vector<double>{d.gravity.x(), d.gravity.y(), d.gravity.z()});
  if (g.size() != 3) dem.fail("gravity", "expected three components [gx, gy, gz] in m/s^2");
  p.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
  {
    ConfigNode c = dem.section("contact");
    const std::string law = c.choice("law", std::vector<std::string>(std::begin(kContactLawNames), std::end(kContactLawNames)),
                                     name_of(d.contact));
    const double E = c.quantity("E", Dim::pressure, dl.E, Range::positive());
    const double mu = c.number("friction", dl.mu, Range::non_negative());
    const double e = c.number("restitution", 1.0, {0.0, 1.0, true});
    const double mur = c.number("rolling_friction", dl.mu_roll, Range::non_negative());
    if (law == LinearLaw::kName) {
      LinearLaw l;
      l.E = E;
      l.mu = mu;
      l.kn_kt = c.number("kn_kt", dl.kn_kt, Range::positive());
      l.rc_mean = c.choice("rc", {"min", "mean"}, dl.rc_mean ? "mean" : "min") == "mean";
      l.beta = damping_ratio_from_restitution(e);
      l.mu_roll = mur;
      p.contact = l;
    } else {
      HertzMindlinLaw h;
      h.E = E;
      h.mu = mu;
      h.nu = c.number("poisson", dh.nu, Range::between(-0.99, 0.49));
      h.beta = damping_ratio_from_restitution(e);
      h.mu_roll = mur;
      p.contact = h;
    }
    c.finish();
  }
  {
    ConfigNode b = dem.section("bond");
    BondParams& bp = p.bond;
    const BondParams& db = d.bond;
    bp.lambda = b.number("lambda", db.lambda, Range::non_negative());
    bp.rule = b.choice("radius_rule", {"mean", "min"}, db.rule == BondRadiusRule::mean ? "mean" : "min") == "mean" ? BondRadiusRule::mean : BondRadiusRule::min;
    bp.E = b.quantity("E", Dim::pressure, db.E, Range::positive());
    bp.kn_kt = b.number("kn_kt", db.kn_kt, Range::positive());
    bp.sigma_c = b.quantity("tensile_strength", Dim::pressure, db.sigma_c, Range::positive());
    bp.tau_c = b.quantity("shear_strength", Dim::pressure, db.tau_c, Range::positive());
    bp.strength_cv = b.number("strength_cv", db.strength_cv, Range::between(0.0, 1.0));
    bp.gap_tolerance = b.number("gap_tolerance", db.gap_tolerance, Range::between(0.0, 1.0));
    bp.removal_fraction = b.number("removal_fraction", db.removal_fraction, Range::between(0.0, 1.0));
    bp.bonded_fraction = b.number("bonded_fraction", db.bonded_fraction, {0.0, 1.0, true});
    bp.area_cv = b.number("area_cv", db.area_cv, Range::between(0.0, 10.0));
    bp.cement = parse_mineral(b, "cement", default_name(p.minerals, db.cement), p.minerals);
    if (b.has("cement_fractions")) {
      ConfigNode cf = b.section("cement_fractions");
      double total = 0.0;
      for (std::size_t m = 0; m < p.minerals.size(); ++m) {
        bp.cement_fraction[m] = cf.number(p.minerals[m], 0.0, Range::unit_interval());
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
    p.servo.alpha = s.number("gain_fraction", d.servo.alpha, {0.0, 1.0, true});
    p.servo.v_max = s.quantity("max_velocity", Dim::velocity, d.servo.v_max, Range::positive());
    s.finish();
  }
  {
    ConfigNode n = dem.section("neighbor");
    p.skin = n.quantity("skin", Dim::length, d.skin, Range::non_negative());
    p.max_cells_per_particle = n.number("max_cells_per_particle", d.max_cells_per_particle, Range::between(1.0, 1e6));
    p.sort_particles = n.boolean("sort_particles", d.sort_particles);
    p.parallel_min_items = n.integer("parallel_min_items", d.parallel_min_items, 0, 1'000'000'000);
    n.finish();
  }
  dem.finish();
  return p;
}

SampleSpec parse_sample_spec(ConfigNode s, const std::vector<std::string>& minerals) {
  const SampleSpec d;
  SampleSpec sp;
  sp.shape = s.choice("shape", {"box", "cylinder"}, d.shape == SampleShape::box ? "box" : "cylinder") == "box" ? SampleShape::box : SampleShape::cylinder;
  if (sp.shape == SampleShape::box) {
    const auto b = s.quantities("size", Dim::length, std::vector<double>{d.box.x(), d.box.y(), d.box.z()}, Range::positive());
    if (b.size() != 3) s.fail("size", "expected three edge lengths [lx, ly, lz]");
    sp.box = Eigen::Vector3d(b[0], b[1], b[2]);
  } else {
    sp.diameter = s.quantity("diameter", Dim::length, d.diameter, Range::positive());
    sp.height = s.quantity("height", Dim::length, d.height, Range::positive());
    sp.n_z = static_cast<int>(s.integer("segments_z", d.n_z, 1, 1000));
    sp.n_theta = static_cast<int>(s.integer("segments_theta", d.n_theta, 3, 1000));
  }
  const std::string dist = s.choice("distribution", {"uniform", "lognormal"}, d.distribution == SizeDistribution::uniform_diameter ? "uniform" : "lognormal");
  sp.distribution = dist == "uniform" ? SizeDistribution::uniform_diameter : SizeDistribution::lognormal;
  if (sp.distribution == SizeDistribution::uniform_diameter) {
    sp.d_min = s.quantity("diameter_min", Dim::length, d.d_min, Range::positive());
    sp.d_max = s.quantity("diameter_max", Dim::length, d.d_max, Range::positive());
    if (sp.d_max < sp.d_min) s.fail("diameter_max", "must be >= sample.diameter_min");
  } else {
    sp.d_median = s.quantity("diameter_median", Dim::length, d.d_median, Range::positive());
    sp.sigma_ln = s.number("sigma_ln", d.sigma_ln, Range::between(0.0, 2.0));
    sp.d_min = sp.d_median * std::exp(-3.0 * sp.sigma_ln);
    sp.d_max = sp.d_median * std::exp(3.0 * sp.sigma_ln);
  }
  sp.porosity = s.number("porosity", d.porosity, Range::between(0.26, 0.7));
  sp.seating_stress = s.quantity("seating_stress", Dim::pressure, d.seating_stress, Range::positive());
  sp.seat_by_radius = s.choice("seating", {"servo", "radius"}, d.seat_by_radius ? "radius" : "servo") == "radius";
  sp.relax_tolerance = s.number("relax_tolerance", d.relax_tolerance, Range::positive());
  sp.max_steps_per_stage = s.integer("max_steps_per_stage", d.max_steps_per_stage, 10, 100'000'000);
  sp.calcite_grain_fraction = s.number("calcite_grain_fraction", d.calcite_grain_fraction, Range::unit_interval());
  sp.calcite_in_largest_pores = s.choice("calcite_placement", {"random", "largest_pores"}, d.calcite_in_largest_pores ? "largest_pores" : "random") == "largest_pores";
  sp.pore_filling_mineral = parse_mineral(s, "pore_filling_mineral", default_name(minerals, d.pore_filling_mineral), minerals);
  const double extent = sp.shape == SampleShape::box ? sp.box.minCoeff() : std::min(sp.diameter, sp.height);
  if (extent < 2.0 * sp.d_max)
    s.fail(sp.shape == SampleShape::box ? "size" : "diameter",
           "the sample must be at least two of the largest grains across; enlarge it or reduce diameter_max");
  s.finish();
  return sp;
}

}  // namespace rd::dem
