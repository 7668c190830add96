#include "coupler/alteration.hpp"

#include "common/archive.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "common/error.hpp"
#include "coupler/cement.hpp"
#include "dem/boundary.hpp"

namespace rd::coupler {

namespace {

using dem::DemEngine;

/// One item (bond or grain) of a step: what it holds at the step's start and what the step books.
struct Item {
  std::int64_t id = 0;
  std::size_t mineral = 0;
  double ri = 0, rj = 0, d = 0;  ///< bond geometry at the step start (m); grains: ri = radius
  double v_before = 0;           ///< m^3
  double r_new = 0;              ///< new cement or grain radius (m); 0 = leaves
  double r_load = -1;            ///< bonds: the radius the stored loads scale to (m); < 0: r_new
  double dissolved = 0;          ///< moles x molar volume (m^3)
  double detached = 0;           ///< volume that leaves undissolved with the item (m^3)
  bool leaves = false;
};

struct Plan {
  std::vector<Item> bonds, grains;  ///< by slot at the step start
  double max_change = 0;            ///< largest |dR| / R0 of the items that stay (-)
  std::array<double, dem::kMaxMinerals> dissolved_mol{};
};

Plan make_plan(const DemEngine& e, const Dissolution& dis, const AlterationSpec& spec,
               const std::unordered_map<std::int64_t, double>& grain_r0) {
  const auto& P = e.particles();
  const auto& B = e.bonds();
  const double removal = e.params().bond.removal_fraction;
  Plan plan;
  plan.bonds.resize(B.size());
  for (std::size_t b = 0; b < B.size(); ++b) {
    Item& it = plan.bonds[b];
    const auto i = static_cast<Eigen::Index>(B.i[b]), j = static_cast<Eigen::Index>(B.j[b]);
    const auto bb = static_cast<Eigen::Index>(b);
    it.id = B.id[b];
    it.mineral = static_cast<std::size_t>(B.cement[b]);
    it.ri = P.radius[i];
    it.rj = P.radius[j];
    it.d = (P.x.col(j) - P.x.col(i)).norm();
    const double rb = B.radius[bb];
    it.r_new = rb;
    it.v_before = cement_volume(it.ri, it.rj, it.d, rb);
    if (it.v_before == 0.0) {
      // Rb inside the overlap circle (compaction pressed the grains together past the cement that
      // is left): no cement, no bond. It leaves as "dissolved" with nothing to book.
      it.leaves = true;
      it.r_new = 0.0;
      continue;
    }
    const double n = b < dis.bond_mol.size() ? dis.bond_mol[b] : 0.0;
    if (!(n > 0.0)) continue;
    const double vm = spec.molar_volume[it.mineral];
    if (!(vm > 0.0))
      throw ModelError(fmt::format("the chemistry dissolved {:g} mol of the cement of bond {} ({}), which has no molar volume", n,
                                   it.id, e.params().minerals[it.mineral]));
    it.dissolved = n * vm;
    plan.dissolved_mol[it.mineral] += n;
    const double target = it.v_before - it.dissolved;
    it.r_new = target > 0.0 ? cement_radius_for_volume(it.ri, it.rj, it.d, target, rb) : 0.0;
    if (target <= 0.0 || it.r_new < removal * B.radius0[bb]) {
      it.leaves = true;
      it.detached = std::fmax(target, 0.0);
      it.r_new = 0.0;
    } else {
      plan.max_change = std::fmax(plan.max_change, (rb - it.r_new) / B.radius0[bb]);
      // The part of the thinning whose load stays on the remaining section (stress corrosion).
      const double keep = b < dis.bond_kept_fraction.size() ? dis.bond_kept_fraction[b] : 0.0;
      if (keep > 0.0) it.r_load = rb - (1.0 - std::fmin(keep, 1.0)) * (rb - it.r_new);
    }
  }
  plan.grains.resize(P.size());
  for (std::size_t g = 0; g < P.size(); ++g) {
    Item& it = plan.grains[g];
    const auto gg = static_cast<Eigen::Index>(g);
    it.id = P.id[g];
    it.mineral = static_cast<std::size_t>(P.mineral[g]);
    it.ri = P.radius[gg];
    it.r_new = it.ri;
    const double n = g < dis.grain_mol.size() ? dis.grain_mol[g] : 0.0;
    if (!(n > 0.0)) continue;
    const double vm = spec.molar_volume[it.mineral];
    if (!(vm > 0.0))
      throw ModelError(fmt::format("the chemistry dissolved {:g} mol of grain {} ({}), which has no molar volume", n, it.id,
                                   e.params().minerals[it.mineral]));
    it.v_before = sphere_volume(it.ri);
    it.dissolved = n * vm;
    plan.dissolved_mol[it.mineral] += n;
    const double target = it.v_before - it.dissolved;
    const auto r0 = grain_r0.find(it.id);
    const double ref = r0 != grain_r0.end() ? r0->second : it.ri;
    it.r_new = sphere_radius(target);
    if (target <= 0.0 || it.r_new < spec.grain_min_radius_fraction * ref) {
      it.leaves = true;
      it.detached = std::fmax(target, 0.0);
      it.r_new = 0.0;
    } else {
      plan.max_change = std::fmax(plan.max_change, (it.ri - it.r_new) / ref);
    }
  }
  return plan;
}

/// Applies the plan; returns the largest relative conservation error over the minerals.
double apply_plan(DemEngine& e, Plan& plan, const AlterationSpec& spec, std::array<double, dem::kMaxMinerals>& detached_total) {
  // Bonds in descending slot order: a removal moves the last slot (already done) into its place.
  for (std::size_t b = plan.bonds.size(); b-- > 0;) {
    const Item& it = plan.bonds[b];
    if (it.dissolved > 0.0 || it.leaves) e.set_bond_radius(b, it.r_new, it.r_load);
  }
  // The bonds of grains that leave go with them: their cement is detached.
  {
    std::unordered_map<std::int64_t, std::size_t> slot;
    for (std::size_t b = 0; b < plan.bonds.size(); ++b) slot[plan.bonds[b].id] = b;
    const auto& B = e.bonds();
    for (std::size_t b = 0; b < B.size(); ++b) {
      const bool gone = plan.grains[static_cast<std::size_t>(B.i[b])].leaves || plan.grains[static_cast<std::size_t>(B.j[b])].leaves;
      if (!gone) continue;
      Item& it = plan.bonds[slot.at(B.id[b])];
      const double v = cement_volume(it.ri, it.rj, it.d, B.radius[static_cast<Eigen::Index>(b)]);
      it.detached += v;
      it.leaves = true;
    }
  }
  // Grains: new radii first (slots unchanged), then removals by id (a removal rebuilds the
  // neighbour list, which re-sorts the slots).
  for (std::size_t g = 0; g < plan.grains.size(); ++g)
    if (!plan.grains[g].leaves && plan.grains[g].dissolved > 0.0) e.set_particle_radius(g, plan.grains[g].r_new);
  std::vector<std::int64_t> leaving;
  for (const Item& it : plan.grains)
    if (it.leaves) leaving.push_back(it.id);
  e.remove_particles(leaving);  // one neighbour rebuild for all of them
  // Conservation: what the engine now holds against what was booked, per mineral.
  std::unordered_map<std::int64_t, double> bond_rb, grain_r;
  {
    const auto& B = e.bonds();
    for (std::size_t b = 0; b < B.size(); ++b) bond_rb[B.id[b]] = B.radius[static_cast<Eigen::Index>(b)];
    const auto& P = e.particles();
    for (std::size_t g = 0; g < P.size(); ++g) grain_r[P.id[g]] = P.radius[static_cast<Eigen::Index>(g)];
  }
  std::array<double, dem::kMaxMinerals> lost{}, booked{}, held{};
  double worst = -1.0;
  const Item* worst_item = nullptr;
  bool worst_is_bond = true;
  auto account = [&](const Item& it, double v_after, bool is_bond) {
    if (it.dissolved == 0.0 && !it.leaves) return;
    const double l = it.v_before - v_after, k = it.dissolved + it.detached;
    lost[it.mineral] += l;
    booked[it.mineral] += k;
    held[it.mineral] += it.v_before;
    detached_total[it.mineral] += it.detached;
    if (std::fabs(l - k) > worst) {
      worst = std::fabs(l - k);
      worst_item = &it;
      worst_is_bond = is_bond;
    }
  };
  for (const Item& it : plan.bonds) {
    const auto f = bond_rb.find(it.id);
    account(it, f == bond_rb.end() ? 0.0 : cement_volume(it.ri, it.rj, it.d, f->second), true);
  }
  for (const Item& it : plan.grains) {
    const auto f = grain_r.find(it.id);
    account(it, f == grain_r.end() ? 0.0 : sphere_volume(f->second), false);
  }
  double err = 0.0;
  for (std::size_t m = 0; m < lost.size(); ++m) {
    const double scale = std::fmax(std::fabs(lost[m]), std::fabs(booked[m]));
    if (scale == 0.0) continue;
    // Rounding floor: each volume is a difference of two O(V) numbers, good to a few ulps of V;
    // 64 eps of the volume the items held is that floor when a step removes very little of it.
    const double floor = 64.0 * std::numeric_limits<double>::epsilon() * held[m];
    // Reported: the relative error, with the rounding floor as the smallest denominator (so a step
    // that removes 1e-8 of a bond's cement is not reported at 1e-8 for its rounding alone).
    const double e_m = std::fabs(lost[m] - booked[m]) / std::fmax(scale, floor / spec.conservation_tolerance);
    err = std::fmax(err, e_m);
    if (e_m > spec.conservation_tolerance)
      throw ModelError(fmt::format(
          "conservation violated for {}: the solids lost {:.12g} m3 but {:.12g} m3 were dissolved or detached (relative error "
          "{:.3g} > {:g}, rounding floor included); worst: {} {} (lost {:.6g} m3, booked {:.6g} m3)",
          e.params().minerals[m], lost[m], booked[m], e_m, spec.conservation_tolerance, worst_is_bond ? "bond" : "grain",
          worst_item ? worst_item->id : -1, worst_item ? worst_item->v_before : 0.0,
          worst_item ? worst_item->dissolved + worst_item->detached : 0.0));
  }
  return err;
}

}  // namespace

std::array<double, dem::kMaxMinerals> cement_volumes(const DemEngine& e) {
  std::array<double, dem::kMaxMinerals> v{};
  const auto& P = e.particles();
  const auto& B = e.bonds();
  for (std::size_t b = 0; b < B.size(); ++b) {
    const auto i = static_cast<Eigen::Index>(B.i[b]), j = static_cast<Eigen::Index>(B.j[b]);
    v[static_cast<std::size_t>(B.cement[b])] +=
        cement_volume(P.radius[i], P.radius[j], (P.x.col(j) - P.x.col(i)).norm(), B.radius[static_cast<Eigen::Index>(b)]);
  }
  return v;
}

std::vector<std::string> alteration_columns(const std::array<std::string, dem::kMaxMinerals>& minerals) {
  std::vector<std::string> c{"t_s", "axial_strain", "lateral_strain", "volumetric_strain", "sigma_axial_Pa",
                             "sigma_lateral_Pa", "k0", "porosity", "permeability_m2", "bonds_intact",
                             "bonds_broken_tension", "bonds_broken_shear", "bonds_dissolved", "grains_removed"};
  for (const auto& m : minerals)
    if (!m.empty()) c.push_back(fmt::format("dissolved_{}_mol", m));
  for (const char* s : {"effluent_pH", "effluent_Ca_molal", "effluent_Fe_molal", "dt_s", "cement_volume_m3",
                        "relax_steps", "unbalanced_ratio", "stress_error", "conservation_error", "step"})
    c.emplace_back(s);
  return c;
}

std::vector<double> to_vector(const AlterationRow& r, const std::array<std::string, dem::kMaxMinerals>& minerals) {
  auto L = [](long v) { return static_cast<double>(v); };
  std::vector<double> v{r.t, r.axial_strain, r.lateral_strain, r.volumetric_strain, r.sigma_axial, r.sigma_lateral, r.k0,
                        r.porosity, r.permeability, L(r.bonds_intact), L(r.broken_tension), L(r.broken_shear),
                        L(r.bonds_dissolved), L(r.grains_removed)};
  for (std::size_t m = 0; m < minerals.size(); ++m)
    if (!minerals[m].empty()) v.push_back(r.dissolved_mol[m]);
  for (double x : {r.effluent.pH, r.effluent.Ca_molal, r.effluent.Fe_molal, r.dt, r.cement_volume, L(r.relax_steps),
                   r.unbalanced_ratio, r.stress_error, r.conservation_error, L(r.step)})
    v.push_back(x);
  return v;
}

namespace {

}  // namespace

AlterationRun::AlterationRun(const AlterationSpec& spec) : spec_(spec) {}

void AlterationRun::record(const DemEngine& engine, ChemistryModel& chem, double dt, const RelaxStats& rs, double cons_err,
                           const AlterationObserver& obs, const PermeabilityProbe& probe) {
  AlterationRow r;
  r.t = t_;
  r.dt = dt;
  r.step = step_;
  const dem::Strains eps = dem::strains(g0_, dem::sample_geometry(engine));
  r.axial_strain = eps.axial;
  r.lateral_strain = eps.lateral;
  r.volumetric_strain = eps.volumetric;
  r.sigma_axial = dem::axial_stress(engine);
  r.sigma_lateral = dem::lateral_stress(engine);
  r.k0 = r.sigma_axial != 0.0 ? r.sigma_lateral / r.sigma_axial : 0.0;
  const dem::Measurements m = engine.measure();
  double cement = 0.0;
  for (double v : cement_volumes(engine)) cement += v;
  r.cement_volume = cement;
  r.porosity = m.volume > 0.0 ? m.porosity - cement / m.volume : 0.0;
  r.bonds_intact = m.bonds_intact;
  r.broken_tension = m.bonds_broken[static_cast<std::size_t>(dem::BreakCause::tension)];
  r.broken_shear = m.bonds_broken[static_cast<std::size_t>(dem::BreakCause::shear)];
  r.bonds_dissolved = m.bonds_broken[static_cast<std::size_t>(dem::BreakCause::dissolved)];
  r.grains_removed = static_cast<long>(n_grains0_ - engine.particles().size());
  r.dissolved_mol = dissolved_;
  r.effluent = chem.effluent();
  const bool probe_now = probe && spec_.permeability_every > 0 &&
                         (res_.rows.empty() || static_cast<long>(res_.rows.size()) % spec_.permeability_every == 0);
  r.permeability = probe_now ? probe(engine) : chem.permeability();
  r.relax_steps = rs.steps;
  r.unbalanced_ratio = rs.unbalanced_ratio;
  r.stress_error = rs.stress_error;
  r.conservation_error = cons_err;
  res_.rows.push_back(r);
  if (obs) obs(engine, r);
}

void AlterationRun::begin(DemEngine& engine, ChemistryModel& chem, const RelaxStats& consolidation,
                          const AlterationObserver& obs, const PermeabilityProbe& probe) {
  res_.consolidation = consolidation;
  g0_ = dem::sample_geometry(engine);
  const auto& P = engine.particles();
  grain_r0_.clear();
  for (std::size_t g = 0; g < P.size(); ++g) grain_r0_[P.id[g]] = P.radius[static_cast<Eigen::Index>(g)];
  n_grains0_ = P.size();
  record(engine, chem, 0.0, res_.consolidation, 0.0, obs, probe);
  dt_ = spec_.dt_initial;
  res_.stop_reason = "duration";
  done_ = !(t_ < spec_.duration * (1.0 - 1e-12));
}

bool AlterationRun::advance(DemEngine& engine, ChemistryModel& chem, const AlterationObserver& obs,
                            const PermeabilityProbe& probe) {
  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a) { return std::chrono::duration<double>(clock::now() - a).count(); };
  if (done_) return false;
  if (step_ >= spec_.max_steps) {
    res_.stop_reason = "max_steps";
    done_ = true;
    return false;
  }
  const double dt_min = spec_.dt_min > 0.0 ? spec_.dt_min : spec_.duration * 1e-9;
  double dt = std::min({dt_, spec_.duration - t_, spec_.dt_max, chem.max_step()});
  Plan plan;
  while (true) {
    const auto c0 = clock::now();
    const Dissolution dis = chem.dissolve(engine, dt);
    res_.chemistry_s += secs(c0);
    plan = make_plan(engine, dis, spec_, grain_r0_);
    if (plan.max_change <= spec_.max_radius_change * (1.0 + 1e-9) || dt <= dt_min || !chem.can_redo()) break;
    dt = std::fmax(dt_min, dt * 0.9 * spec_.max_radius_change / plan.max_change);
    ++res_.rejected_steps;
  }
  chem.accept();
  const double cons = apply_plan(engine, plan, spec_, res_.detached_m3);
  res_.max_conservation_error = std::fmax(res_.max_conservation_error, cons);
  for (std::size_t m = 0; m < dissolved_.size(); ++m) dissolved_[m] += plan.dissolved_mol[m];
  t_ += dt;
  ++step_;
  res_.coupled_steps = step_;
  const auto r0 = clock::now();
  const RelaxStats rs = engine.relax(spec_.relax);
  res_.relax_s += secs(r0);
  res_.relax_steps_total += rs.steps;
  res_.relax_steps_max = std::max(res_.relax_steps_max, rs.steps);
  if (!rs.converged) ++res_.relax_unconverged;
  res_.max_stress_error = std::fmax(res_.max_stress_error, rs.stress_error);
  const auto s0 = clock::now();
  chem.sync(engine);
  res_.sync_s += secs(s0);
  record(engine, chem, dt, rs, cons, obs, probe);
  if (spec_.stop_when_cement_gone && chem.exhausted(engine, spec_.stop_cements)) {
    res_.stop_reason = "cement_gone";
    done_ = true;
    return false;
  }
  const double grow = plan.max_change > 0.0 ? 0.9 * spec_.max_radius_change / plan.max_change : 1.5;
  dt_ = dt * std::clamp(grow, 0.1, 1.5);
  done_ = !(t_ < spec_.duration * (1.0 - 1e-12));
  return !done_;
}

template <class A, class R> void io_alteration(A& a, R& run) {
  auto& r = run.res_;
  static_assert(sizeof(AlterationRow) % sizeof(double) == 0 && std::is_trivially_copyable_v<AlterationRow>,
                "AlterationRow is stored as bytes: doubles, longs and arrays of them only");
  a.io("rows", r.rows);
  a.io("consolidation.steps", r.consolidation.steps);
  a.io("consolidation.converged", r.consolidation.converged);
  a.io("consolidation.unbalanced_ratio", r.consolidation.unbalanced_ratio);
  a.io("consolidation.stress_error", r.consolidation.stress_error);
  a.io("consolidation.boundary_motion", r.consolidation.boundary_motion);
  a.io("coupled_steps", r.coupled_steps);
  a.io("rejected_steps", r.rejected_steps);
  a.io("relax_steps_total", r.relax_steps_total);
  a.io("relax_steps_max", r.relax_steps_max);
  a.io("relax_unconverged", r.relax_unconverged);
  a.io("max_conservation_error", r.max_conservation_error);
  a.io("max_stress_error", r.max_stress_error);
  a.io("detached_m3", r.detached_m3);
  a.io("stop_reason", r.stop_reason);
  a.io("chemistry_s", r.chemistry_s);
  a.io("relax_s", r.relax_s);
  a.io("sync_s", r.sync_s);
  dem::io_geometry(a, run.g0_);
  io_id_map(a, "grain_r0", run.grain_r0_);
  a.io("n_grains0", run.n_grains0_);
  a.io("dissolved", run.dissolved_);
  a.io("step", run.step_);
  a.io("t", run.t_);
  a.io("dt", run.dt_);
  a.io("done", run.done_);
}

std::vector<char> AlterationRun::save() const {
  return archive_bytes("RDALTERATION2", [&](ArchiveWriter& w) { io_alteration(w, *this); });
}

void AlterationRun::load(const std::vector<char>& bytes) {
  AlterationRun r(spec_);
  read_archive(bytes, "RDALTERATION2", "reactdem alteration checkpoint of format 2", "start the run again with --overwrite",
               [&](ArchiveReader& a) { io_alteration(a, r); });
  *this = std::move(r);
}

namespace {

void run_steps(DemEngine& engine, ChemistryModel& chem, const AlterationSpec& spec, const AlterationObserver& obs,
               const PermeabilityProbe& probe, AlterationResult& res) {
  AlterationRun run(spec);
  run.begin(engine, chem, res.consolidation, obs, probe);
  while (run.advance(engine, chem, obs, probe)) {
  }
  res = run.result();
}

void check(const AlterationSpec& spec) {
  if (!(spec.duration > 0.0)) throw InputError("the alteration needs a duration > 0 s");
  if (!(spec.dt_initial > 0.0)) throw InputError("the alteration needs an initial time step > 0 s");
}

}  // namespace

AlterationResult run_alteration(DemEngine& engine, ChemistryModel& chem, const AlterationSpec& spec,
                                const AlterationObserver& obs, const PermeabilityProbe& probe) {
  check(spec);
  AlterationResult res;
  res.consolidation = apply_path(engine, spec.path, spec.relax);
  run_steps(engine, chem, spec, obs, probe, res);
  return res;
}

AlterationResult run_alteration(DemEngine& engine, const ChemistryFactory& make, const AlterationSpec& spec,
                                const AlterationObserver& obs, const PermeabilityProbe& probe,
                                std::unique_ptr<ChemistryModel>* keep) {
  check(spec);
  AlterationResult res;
  res.consolidation = apply_path(engine, spec.path, spec.relax);
  std::unique_ptr<ChemistryModel> chem = make(engine);
  run_steps(engine, *chem, spec, obs, probe, res);
  if (keep) *keep = std::move(chem);
  return res;
}

}  // namespace rd::coupler
