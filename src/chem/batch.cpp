#include "chem/batch.hpp"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <ctime>
#include <limits>
#include <map>

#include "chem/brine.hpp"
#include "chem/state_io.hpp"
#include "common/archive.hpp"
#include "common/constants.hpp"
#include "common/error.hpp"

namespace rd::chem {

namespace {
constexpr int kCvodeContinuations = 4;  // further allowances of max_steps after CV_TOO_MUCH_WORK (KineticCell::advance)

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Rhs {
  const BatchProblem& p;
  AqueousState ws;     // warm start, per reactor
  SpeciationInput in;  // work copy
  int co2g = -1;
  long speciations = 0, iterations = 0;
  std::string last_error;
  // Work space of rates_at (saturation indices, the basis activities, the minerals' amounts),
  // reused from one right-hand side to the next: written before every read.
  mutable Eigen::VectorXd si_work, la_work;
  mutable std::vector<double> moles_work;

  explicit Rhs(const BatchProblem& pr) : p(pr), in(pr.initial) {
    if (p.warm_start && p.warm_start->valid) {
      ws = *p.warm_start;
      if (p.warm_start_scale != 1.0) scale_state(ws, p.warm_start_scale);
    }
    co2g = p.sys->phase_index("CO2(g)");
    if (p.open_co2 && co2g < 0) throw InputError("an open system needs the phase CO2(g) in the chemical system");
    load(p.initial);
  }

  // The solution to work from, with CO2(g) held at its fugacity in an open system.
  void load(const SpeciationInput& s) {
    in = s;
    if (p.open_co2) in.constraints = {{co2g, std::log10(p.co2_fugacity_atm)}};
  }

  // A constant source of the solution's amounts during a step (KineticCell::advance with a
  // source): per second, (totals, H2O component, charge); `t` is the time into the step.
  const Eigen::VectorXd* source = nullptr;
  double t = 0.0;

  // Totals at extents y (and time t of a step with a source); false if a total would be negative.
  bool totals(const double* y) {
    in.totals = p.initial.totals;
    in.water_moles = p.initial.water_moles;
    if (source) {
      const Eigen::Index nb = in.totals.size();
      in.totals += t * source->head(nb);
      in.water_moles += t * (*source)[nb];
      in.charge = p.initial.charge + t * (*source)[nb + 1];
    }
    for (std::size_t k = 0; k < p.reactions.size(); ++k) {
      in.totals += p.reactions[k].nu * y[k];
      in.water_moles += p.reactions[k].nu_w * y[k];
    }
    // A total may undershoot zero by the integrator's absolute tolerance as a reactant runs out;
    // the rates are then evaluated at the trace amount (rate ~ 0). Larger deficits are errors that
    // make CVODE retry with a smaller step.
    const double allowed = 1e4 * p.atol;
    for (int j = 1; j < in.totals.size(); ++j)
      if (j != p.sys->electron && in.totals[j] < -allowed) return false;
    floor_totals(*p.sys, in.totals);
    return in.water_moles > 0.0;
  }

  void rates(const double* y, double* ydot, Eigen::VectorXd* si_out, double* fco2_out) {
    speciate(*p.sys, in, ws);
    ++speciations;
    iterations += ws.iterations;
    rates_at(y, ws, ydot, si_out, fco2_out);
  }

  // The rates at extents y with the solution in state `st` (already speciated).
  void rates_at(const double* y, const AqueousState& st, double* ydot, Eigen::VectorXd* si_out, double* fco2_out) const {
    Eigen::VectorXd& si = si_work;
    saturation_indices(*p.sys, st, la_work, si);
    RateInput ri;
    ri.sys = p.sys;
    ri.state = &st;
    ri.temperature = in.temperature;
    ri.f_co2_atm = co2g >= 0 ? std::pow(10.0, si[co2g]) : 0.0;
    ri.phi_co2 = p.phi_co2;
    std::vector<double>& moles = moles_work;
    moles.resize(p.minerals.size());
    for (std::size_t m = 0; m < p.minerals.size(); ++m) moles[m] = p.minerals[m].moles0;
    for (std::size_t k = 0; k < p.reactions.size(); ++k) moles[p.reactions[k].mineral] -= y[k];
    const double phi_ratio = porosity_ratio(p, moles);
    for (std::size_t k = 0; k < p.reactions.size(); ++k) {
      const auto& R = p.reactions[k];
      const auto& M = p.minerals[R.mineral];
      ri.log10_omega = si[M.phase];
      const double n = moles[R.mineral];
      double r = R.law->specific_rate(ri) * M.area(std::max(n, 0.0), phi_ratio);
      if (n <= 0.0 && r > 0.0) r = 0.0;  // nothing left to dissolve
      ydot[k] = r;
    }
    if (si_out) *si_out = si;
    if (fco2_out) *fco2_out = ri.f_co2_atm;
  }
};

int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* r = static_cast<Rhs*>(user);
  r->t = t;
  const double* yy = N_VGetArrayPointer(y);
  if (!r->totals(yy)) return 1;  // recoverable: CVODE retries with a smaller step
  try {
    r->rates(yy, N_VGetArrayPointer(ydot), nullptr, nullptr);
  } catch (const ModelError& e) {
    r->last_error = e.what();
    return 1;
  }
  return 0;
}

// CVODE's own difference quotient re-solves the speciation at y + h with h ~ 1/ewt, which for a tiny
// atol at y = 0 falls into the Newton solver's noise (a Jacobian 1 % off at 1e-6 mol of calcite, and
// a wrong solution with atol = 1e-22): hence fd_jacobian below.
// Column k of the Jacobian, d f/d y_k, by a forward difference in y_k with increment
// h = 1e-5 max(|y_k|, 1e-8 n_m0, 1e3 atol) (the rate change J h stays ~1e-8 of the rate or more, far
// above round-off). The solution at y + h e_k is the first-order response of the speciation
// (perturbed_state: no Newton solve, hence no solver noise in the difference) when that response is
// small (|d ln m| <= 1e-3 for every basis species: linearisation error ~5e-7); otherwise (a component at trace level,
// e.g. Ca at t = 0, where ln m is far from linear in the total) the speciation is solved again at
// y + h, with h first shrunk where it would more than double a total (below). f0 = f(y) with the solution speciated at y (r.ws). Returns 0, or 1 when a rate cannot be
// evaluated.
constexpr double kLinearResponse = 1e-3;  // largest |d ln m| of a basis species taken as the linear response

int fd_jacobian(Rhs& r, double* yy, const double* f0, double* f1, int n, double* J /* column-major n x n */) {
  AqueousState moved;
  const AqueousState at_y = r.ws;
  const SpeciationInput in_y = r.in;
  const int nb = r.p.sys->n_basis();
  for (int k = 0; k < n; ++k) {
    const auto& R = r.p.reactions[k];
    const double typ = std::max(1e-8 * r.p.minerals[R.mineral].moles0, 1e3 * r.p.atol);
    double h = 1e-5 * std::max(std::abs(yy[k]), typ);
    const double yk = yy[k];
    // Forward, or backward where the forward step would take a reactant's total below zero (a
    // reductant running out). Where both would (a reactant and a product both at trace level: a
    // reductive dissolution in a brine without its reductant, whose product Fe(2) is absent too),
    // the step is the larger of the two that leaves half of every total it draws on; before, the
    // Jacobian failed at every try and CVODE stopped at t = 0 with h ~ 1e-48 s
    // (RateLaws.AReductiveMechanismWithoutItsReductantRuns).
    yy[k] = yk + h;
    if (!r.totals(yy)) {
      h = -h;
      yy[k] = yk + h;
      if (!r.totals(yy)) {
        double fwd = std::numeric_limits<double>::infinity(), bwd = fwd;
        for (int j = 1; j < nb; ++j) {
          if (j == r.p.sys->electron || R.nu[j] == 0.0) continue;
          double& side = R.nu[j] < 0 ? fwd : bwd;  // forward consumes the reactants, backward the products
          side = std::min(side, std::max(in_y.totals[j], 0.0) / std::abs(R.nu[j]));
        }
        h = fwd >= bwd ? std::min(std::abs(h), 0.5 * fwd) : -std::min(std::abs(h), 0.5 * bwd);
        yy[k] = yk + h;
        if (!(h != 0.0) || !r.totals(yy)) {
          yy[k] = yk;
          return 1;
        }
      }
    }
    try {
      perturbed_state(*r.p.sys, in_y, at_y, R.nu, R.nu_w, h, moved);
      double change = 0.0;
      for (int j = 0; j < nb; ++j) change = std::max(change, std::abs(moved.ln_m[j] - at_y.ln_m[j]));
      if (change <= kLinearResponse) {
        r.rates_at(yy, moved, f1, nullptr, nullptr);
      } else {
        // Beyond the linear range the quotient is a secant. Where the increment would more than
        // e-fold a total (change > 1: a product held at trace level by its reaction's own
        // equilibrium, as Fe(3) of acid hematite dissolution at ~1e-13 mol/kg, where 1e-5 of the
        // mineral's typical extent is 15 times the Fe(3) total), that secant was 37-63 times
        // steeper than the slope near the equilibrium extent, and Newton converged too slowly to
        // pass: 20,988 convergence failures in 3 coupled steps of the paper chemistry on
        // computed_oedometric.yaml's box. The increment is then shrunk until its first-order
        // response is one unit of ln m (hs = h / change, that response being linear in h: the
        // total about doubles). The secant is then 1.5 times the slope (Omega ~ T^2 at trace
        // level; BatchReactor.TheJacobianOfATraceProductIsASlope): a little steeper, which keeps
        // Newton monotone on a rate concave in the extent. It is kept where it moves the
        // reaction's own rate by more than 1e-8 of it (above round-off and the speciation's
        // noise, as for h); else (a reactant at trace level far from equilibrium, whose rate
        // hardly moves: Ca at t = 0) the speciation is solved at the full increment as before.
        bool shrunk = false;
        if (change > 1.0) {
          yy[k] = yk + h / change;
          if (r.totals(yy)) {
            r.ws = at_y;
            r.rates(yy, f1, nullptr, nullptr);
            shrunk = std::abs(f1[k] - f0[k]) >= 1e-8 * std::abs(f0[k]);
          }
          if (shrunk) {
            h = h / change;
          } else {
            yy[k] = yk + h;
            r.totals(yy);  // back to the totals at yk + h (valid: checked above)
          }
        }
        if (!shrunk) {  // r.in holds the totals at yk + h
          r.ws = at_y;
          r.rates(yy, f1, nullptr, nullptr);
        }
      }
      yy[k] = yk;
    } catch (const ModelError& e) {
      yy[k] = yk;
      r.last_error = e.what();
      return 1;
    }
    for (int i = 0; i < n; ++i) J[static_cast<std::size_t>(k) * n + i] = (f1[i] - f0[i]) / h;
  }
  r.ws = at_y;
  r.in = in_y;
  return 0;
}

int cvode_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1, N_Vector, N_Vector) {
  auto* r = static_cast<Rhs*>(user);
  const int n = static_cast<int>(N_VGetLength(y));
  // The solution state at y (the last RHS call may have been elsewhere); fy is f(y) from CVODE.
  if (cvode_rhs(t, y, tmp1, user) != 0) return 1;
  std::vector<double> jac(static_cast<std::size_t>(n) * n);
  const int flag = fd_jacobian(*r, N_VGetArrayPointer(y), N_VGetArrayPointer(fy), N_VGetArrayPointer(tmp1), n, jac.data());
  if (flag != 0) return flag;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i) SM_ELEMENT_D(J, i, k) = jac[static_cast<std::size_t>(k) * n + i];
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw ModelError(fmt::format("CVODE: {} failed (flag {})", what, flag));
}

// CVODE (BDF, Newton, dense direct solver, fd_jacobian) on the n extents of an Rhs, held by RAII.
struct Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  N_Vector abstol = nullptr;  ///< per-extent absolute tolerances (KineticCell::advance with a source)
  std::string message;  ///< CVODE's last error message (kept here instead of printed to stderr)
  /// CVODE's error handler: the message goes into the ModelError the caller throws, not to stderr
  /// (a diagnosis that tries thousands of parameter sets must not flood the terminal).
  static void keep_message(int, const char* module, const char* function, char* msg, void* self) {
    static_cast<Cvode*>(self)->message = fmt::format("{} {}: {}", module, function, msg);
  }
  int n = 0;                  ///< extents (the size CVODE was made for)
  Cvode(int n_extents, Rhs* rhs, double rtol, double atol, long max_steps) : n(n_extents) {
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = N_VNew_Serial(n, ctx);
    abstol = N_VNew_Serial(n, ctx);
    for (int k = 0; k < n; ++k) NV_Ith_S(y, k) = 0.0;
    mem = CVodeCreate(CV_BDF, ctx);
    A = SUNDenseMatrix(n, n, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
    try {
      check(CVodeSetErrHandlerFn(mem, &Cvode::keep_message, this), "CVodeSetErrHandlerFn");
      check(CVodeInit(mem, cvode_rhs, 0.0, y), "CVodeInit");
      check(CVodeSStolerances(mem, rtol, atol), "CVodeSStolerances");
      check(CVodeSetUserData(mem, rhs), "CVodeSetUserData");
      check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
      check(CVodeSetJacFn(mem, cvode_jac), "CVodeSetJacFn");
      check(CVodeSetMaxNumSteps(mem, max_steps), "CVodeSetMaxNumSteps");
      check(CVodeSetMaxErrTestFails(mem, 20), "CVodeSetMaxErrTestFails");
      check(CVodeSetMaxConvFails(mem, 50), "CVodeSetMaxConvFails");
    } catch (...) {
      release();
      throw;
    }
  }
  ~Cvode() { release(); }
  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;
  void release() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (abstol) N_VDestroy(abstol);
    if (ctx) SUNContext_Free(&ctx);
    mem = nullptr;
    LS = nullptr;
    A = nullptr;
    y = nullptr;
    abstol = nullptr;
    ctx = nullptr;
  }
  void add_stats(BatchStats& s) const {
    long v = 0;
    CVodeGetNumSteps(mem, &v);
    s.steps += v;
    CVodeGetNumRhsEvals(mem, &v);
    s.rhs_evals += v;
    CVodeGetNumJacEvals(mem, &v);
    s.jacobian_evals += v;
    s.rhs_evals_jacobian += v * n;
    CVodeGetNumNonlinSolvIters(mem, &v);
    s.newton_iters += v;
    CVodeGetNumErrTestFails(mem, &v);
    s.error_test_failures += v;
    CVodeGetNumNonlinSolvConvFails(mem, &v);
    s.convergence_failures += v;
  }
};

// The CVODE instances of the kinetic cells advanced on this thread, one per number of extents in
// use at a time. A cell's advance() re-initialises CVODE (CVodeReInit: every integrator quantity
// and counter starts afresh; only the optional inputs stay, and the lease sets those that differ
// between problems: user data, tolerances, step limit), so nothing of one advance reaches the
// next, and a cell needs CVODE only while it advances. One per cell held ~10 KB each (SUNDIALS'
// context, a dozen N_Vectors with their operation tables, the dense matrix and solver): 0.5 GB of
// the 48,606 pores of the paper-size sample flow. Like the speciation's scratch pool, a cache of
// buffers, not state: results are the same bits on any thread and with any pool history.
struct CvodePool {
  std::vector<std::unique_ptr<Cvode>> items;
  std::vector<char> busy;
};
thread_local CvodePool t_cvode_pool;  // a cache of CVODE instances, no state: see above
struct CvodeLease {
  Cvode* cv = nullptr;
  std::size_t slot = 0;
  CvodeLease(int n, Rhs* rhs, const BatchProblem& p) {
    CvodePool& pool = t_cvode_pool;
    for (slot = 0; slot < pool.items.size(); ++slot)
      if (!pool.busy[slot] && pool.items[slot]->n == n) break;
    if (slot == pool.items.size()) {
      pool.items.push_back(std::make_unique<Cvode>(n, rhs, p.rtol, p.atol, p.max_steps));
      pool.busy.push_back(0);
    }
    pool.busy[slot] = 1;
    cv = pool.items[slot].get();
    cv->message.clear();
    check(CVodeSetUserData(cv->mem, rhs), "CVodeSetUserData");
    check(CVodeSetMaxNumSteps(cv->mem, p.max_steps), "CVodeSetMaxNumSteps");
  }
  ~CvodeLease() { t_cvode_pool.busy[slot] = 0; }
  CvodeLease(const CvodeLease&) = delete;
  CvodeLease& operator=(const CvodeLease&) = delete;
};
}  // namespace

struct KineticCell::Impl {
  BatchProblem p;
  Rhs rhs;
  Eigen::VectorXd step;
  BatchStats stats;
  bool state_current = false;
  explicit Impl(const BatchProblem& pr)
      : p(pr), rhs(p), step(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.reactions.size()))) {}
};

KineticCell::KineticCell(const BatchProblem& problem) {
  if (!problem.sys) throw ModelError("kinetic cell: no chemical system");
  BatchProblem p = problem;
  resolve_area_references(p);
  impl_ = std::make_unique<Impl>(p);
}
KineticCell::~KineticCell() = default;

BatchStats& BatchStats::operator+=(const BatchStats& o) {
  steps += o.steps;
  rhs_evals += o.rhs_evals;
  rhs_evals_jacobian += o.rhs_evals_jacobian;
  jacobian_evals += o.jacobian_evals;
  newton_iters += o.newton_iters;
  speciations += o.speciations;
  speciation_iterations += o.speciation_iterations;
  cpu_integration_s += o.cpu_integration_s;
  continuations += o.continuations;
  advances += o.advances;
  error_test_failures += o.error_test_failures;
  convergence_failures += o.convergence_failures;
  return *this;
}

const Eigen::VectorXd& KineticCell::advance(double dt, const Eigen::VectorXd* source) {
  Impl& m = *impl_;
  const int n = static_cast<int>(m.p.reactions.size());
  const Eigen::Index nb = m.p.initial.totals.size();
  if (source && source->size() != nb + 2) throw ModelError("kinetic cell: a source of another size than the components");
  // The source is added whole at the end: the solution is then what it would be without the
  // reactions, plus what they did.
  auto add_source = [&] {
    if (!source) return;
    m.p.initial.totals += dt * source->head(nb);
    m.p.initial.water_moles += dt * (*source)[nb];
    m.p.initial.charge += dt * (*source)[nb + 1];
    m.state_current = false;
  };
  if (n == 0) {
    add_source();
    return m.step;
  }
  ++m.stats.advances;
  m.rhs.source = source;
  m.rhs.t = 0.0;
  m.rhs.load(m.p.initial);
  CvodeLease lease(n, &m.rhs, m.p);
  Cvode* cv = lease.cv;
  for (int k = 0; k < n; ++k) NV_Ith_S(cv->y, k) = 0.0;
  check(CVodeReInit(cv->mem, 0.0, cv->y), "CVodeReInit");
  // With a source, each extent's absolute tolerance is rtol times the previous step's extent of
  // the same reaction (the source makes steps alike: its extent is the scale of this one), and at
  // least atol: the moles of a step are then accurate to rtol of a step's moles, and the start of
  // the step, where rtol |y| alone would ask for accuracy relative to the first microseconds'
  // extent, takes no more steps than that asks. Measured on inputs/examples/computed_oedometric.yaml
  // over 20 s at rtol 1e-6: 75 -> 48 CVODE steps per pore-step, the calcite dissolved changed by
  // 2e-8 relative. Without a source (Lie, Strang: every step a new relaxation of a closed cell)
  // the tolerances stay the problem's.
  if (source) {
    for (int k = 0; k < n; ++k) NV_Ith_S(cv->abstol, k) = std::max(m.p.atol, m.p.rtol * std::abs(m.step[k]));
    check(CVodeSVtolerances(cv->mem, m.p.rtol, cv->abstol), "CVodeSVtolerances");
  } else {
    check(CVodeSStolerances(cv->mem, m.p.rtol, m.p.atol), "CVodeSStolerances");
  }
  double t = 0.0;
  const double c0 = cpu_seconds();
  const long spec0 = m.rhs.speciations, it0 = m.rhs.iterations;
  // CV_TOO_MUCH_WORK is CVODE's work limit (max_steps), not a failed error test: what it reached
  // is accepted, and CVODE continues from there when called again (SUNDIALS 6 CVODE guide,
  // CVode return values). A pore near equilibrium whose rate carries the speciation's noise can
  // need more steps than one allowance; kCvodeContinuations more are given before the step fails.
  int flag = CVode(cv->mem, dt, cv->y, &t, CV_NORMAL);
  for (int k = 0; flag == CV_TOO_MUCH_WORK && k < kCvodeContinuations; ++k) {
    ++m.stats.continuations;
    flag = CVode(cv->mem, dt, cv->y, &t, CV_NORMAL);
  }
  m.stats.cpu_integration_s += cpu_seconds() - c0;
  cv->add_stats(m.stats);
  m.stats.speciations += m.rhs.speciations - spec0;
  m.stats.speciation_iterations += m.rhs.iterations - it0;
  m.rhs.source = nullptr;
  if (flag < 0) {
    // What the cell held, so that a failing pore of a network can be told apart.
    std::string held = fmt::format("; the cell: {:.4g} mol water, atol {:.3g}", m.p.initial.water_moles, m.p.atol);
    for (const auto& mn : m.p.minerals) held += fmt::format(", {} {:.4g} mol on {:.4g} m2", mn.name, mn.moles0, mn.area0);
    throw ModelError(fmt::format("CVODE failed at t = {:g} s of a {:g} s step (flag {}{}){}{}", t, dt, flag,
                                 cv->message.empty() ? "" : ", " + cv->message,
                                 m.rhs.last_error.empty() ? "" : ": " + m.rhs.last_error, held));
  }
  for (int k = 0; k < n; ++k) m.step[k] = NV_Ith_S(cv->y, k);
  add_source();
  for (int k = 0; k < n; ++k) {
    const auto& R = m.p.reactions[static_cast<std::size_t>(k)];
    m.p.initial.totals += R.nu * m.step[k];
    m.p.initial.water_moles += R.nu_w * m.step[k];
    m.p.minerals[static_cast<std::size_t>(R.mineral)].moles0 -= m.step[k];
  }
  floor_totals(*m.p.sys, m.p.initial.totals);
  m.state_current = false;
  return m.step;
}

const SpeciationInput& KineticCell::solution() const { return impl_->p.initial; }

void KineticCell::set_solution(const Eigen::VectorXd& totals, double water_moles, double charge) {
  impl_->p.initial.totals = totals;
  impl_->p.initial.water_moles = water_moles;
  impl_->p.initial.charge = charge;
  impl_->state_current = false;
}

void KineticCell::set_mineral(std::size_t m, double moles, double area) {
  auto& M = impl_->p.minerals.at(m);
  M.moles0 = moles;
  M.area0 = area;
  M.area_moles = moles;  // the area is given at this amount
}

double KineticCell::moles(std::size_t m) const { return impl_->p.minerals.at(m).moles0; }

const AqueousState& KineticCell::state() {
  Impl& m = *impl_;
  if (!m.state_current) {
    m.rhs.load(m.p.initial);
    speciate(*m.p.sys, m.rhs.in, m.rhs.ws);
    m.state_current = true;
  }
  return m.rhs.ws;
}

const BatchProblem& KineticCell::problem() const { return impl_->p; }
const BatchStats& KineticCell::stats() const { return impl_->stats; }

namespace {
// The mutable fields of a cell (its problem's constants, the rate laws and reactions, are the
// owner's to rebuild); the mineral lists must have the problem's length.
template <class A, class M> void io_cell(A& a, M& m) {
  SpeciationInput& s = m.p.initial;
  a.io("cell.totals", s.totals);
  a.io("cell.water_moles", s.water_moles);
  a.io("cell.charge", s.charge);
  std::vector<double> moles, area, area_moles;
  if constexpr (!A::reading)
    for (const auto& mn : m.p.minerals) {
      moles.push_back(mn.moles0);
      area.push_back(mn.area0);
      area_moles.push_back(mn.area_moles);
    }
  a.io("cell.mineral_moles", moles);
  a.io("cell.mineral_area", area);
  a.io("cell.mineral_area_moles", area_moles);
  if constexpr (A::reading) {
    if (moles.size() != m.p.minerals.size() || area.size() != m.p.minerals.size() || area_moles.size() != moles.size())
      a.fail("cell.mineral_moles", fmt::format("{} minerals for a cell of {}", moles.size(), m.p.minerals.size()));
    for (std::size_t k = 0; k < moles.size(); ++k) {
      m.p.minerals[k].moles0 = moles[k];
      m.p.minerals[k].area0 = area[k];
      m.p.minerals[k].area_moles = area_moles[k];
    }
  }
  io_aqueous_state(a, m.rhs.ws);
  a.io("cell.step", m.step);
  a.io("cell.stats", m.stats);
  a.io("cell.state_current", m.state_current);
}
}  // namespace

void KineticCell::save(ArchiveWriter& a) const { io_cell(a, *impl_); }

void KineticCell::load(ArchiveReader& a) {
  Impl& m = *impl_;
  const Eigen::Index n = m.step.size();
  io_cell(a, m);
  if (m.step.size() != n) a.fail("cell.step", fmt::format("{} reactions for a cell of {}", m.step.size(), n));
}

BatchProblem single_mineral_problem(const ChemicalSystem& sys, const SpeciationInput& initial, double phi_co2,
                                    const std::string& phase, double moles, double area,
                                    std::shared_ptr<const RateLaw> law) {
  BatchProblem p;
  p.sys = &sys;
  p.initial = initial;
  p.phi_co2 = phi_co2;
  KineticMineral m;
  m.name = phase;
  m.phase = sys.phase_index(phase);
  if (m.phase < 0) throw InputError(fmt::format("phase {} is not in the chemical system", phase));
  m.moles0 = moles;
  m.area0 = area;
  p.minerals.push_back(m);
  KineticReaction k;
  k.name = phase;
  phase_reaction(sys, m.phase, k.nu, k.nu_w);
  k.law = std::move(law);
  p.reactions.push_back(k);
  return p;
}

Eigen::VectorXd batch_rates(const BatchProblem& p, const Eigen::VectorXd& y) {
  Rhs r(p);
  Eigen::VectorXd f(y.size());
  if (!r.totals(y.data())) throw ModelError("batch_rates: a component total is negative at these extents");
  r.rates(y.data(), f.data(), nullptr, nullptr);
  return f;
}

Eigen::MatrixXd batch_jacobian(const BatchProblem& p, const Eigen::VectorXd& y) {
  Rhs r(p);
  const int n = static_cast<int>(y.size());
  Eigen::VectorXd yy = y, f0(n), f1(n);  // rates() leaves the state at y in r.ws
  if (!r.totals(yy.data())) throw ModelError("batch_jacobian: a component total is negative at these extents");
  r.rates(yy.data(), f0.data(), nullptr, nullptr);
  Eigen::MatrixXd J(n, n);
  if (fd_jacobian(r, yy.data(), f0.data(), f1.data(), n, J.data()) != 0)
    throw ModelError("batch_jacobian: the rates could not be evaluated near these extents");
  return J;
}

double KineticMineral::area(double n, double porosity_ratio) const {
  const double n0 = area_moles >= 0 ? area_moles : moles0;
  const double by_amount = n0 > 0 ? std::pow(std::max(n, 0.0) / n0, area_exponent) : 0.0;
  switch (area_model) {
    case AreaModel::kConstant: return area0;
    case AreaModel::kGrain: return area0 * by_amount;
    case AreaModel::kSpecific: return specific_area * molar_mass * std::max(n, 0.0);
    case AreaModel::kPorosity: return area0 * std::pow(std::max(porosity_ratio, 0.0), porosity_exponent) * by_amount;
  }
  return area0;
}

double porosity_ratio(const BatchProblem& p, const std::vector<double>& moles) {
  bool used = false;
  double change = 0.0;  // m^3 of solid dissolved since the reference amounts
  for (std::size_t m = 0; m < p.minerals.size(); ++m) {
    const KineticMineral& M = p.minerals[m];
    used = used || M.area_model == AreaModel::kPorosity;
    change += M.molar_volume * ((M.area_moles >= 0 ? M.area_moles : M.moles0) - moles[m]);
  }
  if (!used || !(p.porosity0 > 0) || !(p.bulk_volume > 0)) return 1.0;
  return std::max(p.porosity0 + change / p.bulk_volume, 0.0) / p.porosity0;
}

void resolve_area_references(BatchProblem& p) {
  bool porosity = false;
  for (auto& M : p.minerals) {
    if (M.area_moles < 0) M.area_moles = M.moles0;
    if (M.area_model != AreaModel::kPorosity) continue;
    porosity = true;
    if (!(M.molar_volume > 0))
      throw InputError(fmt::format("kinetic mineral {}: the porosity area model needs its molar volume (the database's -Vm)",
                                   M.name));
  }
  if (!porosity) return;
  if (!(p.porosity0 > 0 && p.porosity0 <= 1))
    throw InputError(fmt::format("the porosity area model needs the cell's initial porosity in (0, 1], not {:g}", p.porosity0));
  // The water fills the pores: V_b = V_water / phi0, the water at kWaterDensity (its density at the
  // cell's conditions differs by ~1 %, which scales the porosity change alone).
  if (!(p.bulk_volume > 0)) p.bulk_volume = p.initial.water_moles * kWaterMolarMass / kWaterDensity / p.porosity0;
}

Eigen::VectorXd element_totals(const ChemicalSystem& sys, const AqueousState& st) {
  Eigen::VectorXd c(sys.n_basis() + 1);
  c.head(sys.n_basis()) = component_totals(sys, st);
  c[sys.n_basis()] = water_component(sys, st);
  return sys.basis_composition * c;
}

void phase_reaction(const ChemicalSystem& sys, int phase, Eigen::VectorXd& nu, double& nu_w) {
  nu = sys.phase_nu.row(phase).transpose();
  nu_w = sys.phase_nu_w[phase];
}

void parse_kinetic_reaction(const ChemicalSystem& sys, const std::string& mineral_formula, const std::string& text,
                            Eigen::VectorXd& nu, double& nu_w) {
  const ThermoDatabase tmp = parse_phreeqc_database("PHASES\nX\n" + text + "\n", "reaction", false);  // balance checked below
  const auto& terms = tmp.phases.at(0).reaction;
  if (terms.empty() || terms[0].species != mineral_formula)
    throw InputError(fmt::format("reaction '{}' must start with the mineral formula {}", text, mineral_formula));
  nu = Eigen::VectorXd::Zero(sys.n_basis());
  nu_w = 0.0;
  std::map<std::string, double> balance;
  double charge = 0.0;
  for (const auto& [e, c] : parse_formula(mineral_formula)) balance[e] += c;
  for (std::size_t k = 1; k < terms.size(); ++k) {
    const double c = -terms[k].coef;  // products positive
    const std::string& sp = terms[k].species;
    for (const auto& [e, n] : parse_formula(sp)) balance[e] -= c * n;
    charge += c * charge_of(sp);
    if (sp == "H2O") {
      nu_w += c;
      continue;
    }
    const int i = sys.species_index(sp);
    if (i < 0) throw InputError(fmt::format("reaction '{}': species {} is not in the chemical system", text, sp));
    nu += c * sys.nu.row(i).transpose();
    nu_w += c * sys.nu_w[i];
  }
  for (const auto& [e, v] : balance)
    if (std::abs(v) > 1e-9)
      throw InputError(fmt::format("reaction '{}' does not balance element {} (off by {:g})", text, e, v));
  if (std::abs(charge) > 1e-9)
    throw InputError(fmt::format("reaction '{}' does not balance charge (off by {:g})", text, charge));
}

BatchResult run_batch(const BatchProblem& problem) {
  if (!problem.sys) throw ModelError("batch: no chemical system");
  BatchProblem p = problem;
  resolve_area_references(p);
  const int n = static_cast<int>(p.reactions.size());
  if (n == 0) throw InputError("batch: no kinetic reactions (kinetics.minerals is empty)");
  Rhs rhs(p);
  BatchResult res;
  auto record = [&](double t, const double* y) {
    BatchRecord rec;
    rec.t = t;
    if (!rhs.totals(y)) throw ModelError(fmt::format("batch: a component total became negative at t = {:g} s", t));
    rec.rates.resize(n);
    rhs.rates(y, rec.rates.data(), &rec.si, &rec.f_co2_atm);
    rec.state = rhs.ws;
    rec.extents = Eigen::Map<const Eigen::VectorXd>(y, n);
    res.records.push_back(std::move(rec));
  };
  std::vector<double> y0(n, 0.0);
  record(0.0, y0.data());

  Cvode cv(n, &rhs, p.rtol, p.atol, p.max_steps);
  {
    double t = 0.0;
    for (double tout : p.times) {
      if (tout <= t) continue;
      const double c0 = cpu_seconds();
      const int flag = CVode(cv.mem, tout, cv.y, &t, CV_NORMAL);
      res.stats.cpu_integration_s += cpu_seconds() - c0;
      if (flag < 0)
        throw ModelError(fmt::format("CVODE failed at t = {:g} s (flag {}{}){}", t, flag,
                                     cv.message.empty() ? "" : ", " + cv.message,
                                     rhs.last_error.empty() ? "" : ": " + rhs.last_error));
      const long spec = rhs.speciations, its = rhs.iterations;
      record(t, N_VGetArrayPointer(cv.y));
      rhs.speciations = spec;  // output speciations are not part of the integration's cost
      rhs.iterations = its;
    }
    cv.add_stats(res.stats);
    res.stats.speciations = rhs.speciations;
    res.stats.speciation_iterations = rhs.iterations;
  }
  return res;
}

}  // namespace rd::chem
