#include "analysis/diagnosis.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <exception>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <set>

#include "analysis/measured.hpp"
#include "analysis/statistics.hpp"
#include "common/error.hpp"

namespace rd::analysis {

void check_run_values(std::size_t run, std::size_t got, std::size_t points) {
  if (got != points) throw ModelError(fmt::format("forward model: run {} gave {} values for {} points", run, got, points));
}

namespace {
constexpr double kFailed = 1e30;  // objective of a parameter set the model cannot evaluate

/// Evaluates the model at the points of the runs in `use` (others stay NaN), remembering every
/// run it made. A forward model is a pure function of its overrides and run (the same bits on any
/// thread count and in any order: ForwardModel's contract, and each kind's bit-identity test), so
/// a run asked for again is read back rather than recomputed, its failure included. The fits of
/// the held-out folds scan the same grid as the fit on all points, and a time-split fold uses the
/// same runs: those scans cost nothing the second time.
class Evaluator {
 public:
  Evaluator(const std::vector<DataPoint>& pts, ForwardModel& m) : pts_(pts), model_(m), of_run_(m.runs()) {
    for (std::size_t i = 0; i < pts.size(); ++i) of_run_[static_cast<std::size_t>(pts[i].run)].push_back(i);
  }
  /// Values per point; false if the model failed on any run used.
  /// Runs are independent: with a thread-safe model they run on OpenMP threads, each writing only
  /// its own slot, so the values do not depend on the thread count. An exception other than a
  /// ModelError (bad input) is rethrown, the one of the lowest run first, and nothing of that call
  /// is remembered.
  /// Callable from several threads at once (the folds' fits) when the model is reentrant.
  bool values(const std::vector<std::string>& overrides, const std::vector<char>& use_run, std::vector<double>& out) {
    make({overrides}, use_run, model_.thread_safe());
    out.assign(pts_.size(), std::numeric_limits<double>::quiet_NaN());
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::vector<Made>& made = made_[key_of(overrides)];
    bool ok = true;
    for (std::size_t r = 0; r < of_run_.size(); ++r) {
      if (!use_run[r] || of_run_[r].empty()) continue;
      ok = ok && made[r].ok;
      for (std::size_t k = 0; k < made[r].values.size(); ++k) out[of_run_[r][k]] = made[r].values[k];
    }
    return ok;
  }
  /// Makes the runs in `use_run` of every overrides set in `sets` that were not made yet, all on
  /// OpenMP threads together when the model is reentrant (otherwise they are made when asked for):
  /// the points of a scan or a Jacobian, whose values are then read back in order.
  void prefetch(const std::vector<std::vector<std::string>>& sets, const std::vector<char>& use_run) {
    if (model_.reentrant()) make(sets, use_run, true);
  }
  std::size_t runs() const { return of_run_.size(); }
  /// How many runs the model has made (runs read back from memory not counted).
  long model_runs() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return model_runs_;
  }

 private:
  struct Made {
    bool done = false, ok = false;
    std::vector<double> values;  ///< as predict gave them (non-finite ones included: ok is false then)
  };
  static std::string key_of(const std::vector<std::string>& overrides) {
    std::string key;
    for (const auto& o : overrides) key += o + '\n';
    return key;
  }
  /// Makes the missing runs of `sets` (on threads when `parallel` and not inside a parallel
  /// region already), then remembers them. Nothing of a call that throws is remembered. Two
  /// threads that make the same run at once both make it; it is remembered (and counted) once,
  /// and both made the same bits.
  void make(const std::vector<std::vector<std::string>>& sets, const std::vector<char>& use_run, bool parallel) {
    struct Task {
      std::size_t set, run;
    };
    std::vector<Task> todo;
    std::vector<std::vector<Made>*> slots;
    std::unique_lock<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < sets.size(); ++i) {
      std::vector<Made>& made = made_[key_of(sets[i])];
      if (made.empty()) made.resize(of_run_.size());
      slots.push_back(&made);
      for (std::size_t r = 0; r < of_run_.size(); ++r)
        if (use_run[r] && !of_run_[r].empty() && !made[r].done &&
            std::none_of(todo.begin(), todo.end(), [&](const Task& t) { return t.run == r && slots[t.set] == &made; }))
          todo.push_back({i, r});
    }
    lock.unlock();
    std::vector<Made> fresh(todo.size());
    std::vector<std::exception_ptr> error(todo.size());
    const long nt = static_cast<long>(todo.size());
#pragma omp parallel for schedule(dynamic) if (parallel && nt > 1)
    for (long t = 0; t < nt; ++t) {
      const auto ut = static_cast<std::size_t>(t);
      const std::size_t r = todo[ut].run;
      try {
        std::vector<double> v = model_.predict(static_cast<int>(r), sets[todo[ut].set]);
        check_run_values(r, v.size(), of_run_[r].size());
        fresh[ut].ok = std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
        fresh[ut].values = std::move(v);
      } catch (const ModelError&) {
        fresh[ut].ok = false;
      } catch (...) {
        error[ut] = std::current_exception();
      }
    }
    for (const auto& e : error)
      if (e) std::rethrow_exception(e);
    lock.lock();
    for (std::size_t t = 0; t < todo.size(); ++t) {
      Made& slot = (*slots[todo[t].set])[todo[t].run];
      if (slot.done) continue;
      fresh[t].done = true;
      slot = std::move(fresh[t]);
      ++model_runs_;
    }
  }

  const std::vector<DataPoint>& pts_;
  ForwardModel& model_;
  std::vector<std::vector<std::size_t>> of_run_;
  std::map<std::string, std::vector<Made>> made_;  ///< by the overrides, one line each; per run
  long model_runs_ = 0;
  mutable std::mutex mutex_;  ///< guards made_ and model_runs_
};

double normalised(const DataPoint& p, double v) { return (v - p.measured) / p.sigma; }

/// chi2 over the points in `use` (by fold), and how many.
double chi2_of(const std::vector<DataPoint>& pts, const std::vector<double>& v, const std::vector<char>& in_fold,
               int& n) {
  double c = 0.0;
  n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!in_fold[static_cast<std::size_t>(pts[i].fold)]) continue;
    const double r = normalised(pts[i], v[i]);
    c += r * r;
    ++n;
  }
  return c;
}

/// The sigma of points without one: von Neumann's successive-difference estimate per data set and
/// observable (relative for relative observables), floored at 1e-6 of the values' scale so that an
/// exact match cannot divide by zero.
void estimate_sigmas(std::vector<DataPoint>& pts, const std::vector<double>& base) {
  std::map<std::pair<int, std::string>, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!pts[i].sigma_given) groups[{pts[i].dataset, pts[i].observable}].push_back(i);
  for (const auto& [key, idx] : groups) {
    std::vector<double> r;
    double scale = 0.0;
    for (std::size_t i : idx) {
      const double d = base[i] - pts[i].measured;
      r.push_back(pts[i].relative ? d / std::max(std::abs(pts[i].measured), 1e-300) : d);
      scale = std::max(scale, pts[i].relative ? 1.0 : std::abs(pts[i].measured));
    }
    double s2 = 0.0;
    for (std::size_t k = 1; k < r.size(); ++k) s2 += (r[k] - r[k - 1]) * (r[k] - r[k - 1]);
    double s = r.size() > 1 ? std::sqrt(s2 / (2.0 * static_cast<double>(r.size() - 1))) : 0.0;
    s = std::max(s, 1e-6 * std::max(scale, 1e-12));
    for (std::size_t i : idx) pts[i].sigma = pts[i].relative ? s * std::abs(pts[i].measured) : s;
  }
}

/// Uniform numbers in [0, 1) from a 64-bit Mersenne twister, the same on every platform.
double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

struct FitResult {
  std::vector<double> x;
  double chi2 = kFailed;
  int evaluations = 0, failed = 0;
};

/// A mechanism's parameters from the unit cube of their bounds: x_j = lo_j + u_j (hi_j - lo_j).
std::vector<double> physical(const MechanismInfo& m, const double* u) {
  std::vector<double> x(m.parameters.size());
  for (std::size_t j = 0; j < x.size(); ++j) x[j] = m.parameters[j].lo + u[j] * (m.parameters[j].hi - m.parameters[j].lo);
  return x;
}

/// The objective of a fit: chi2 on the training folds of the mechanism at parameters x (in the
/// unit cube of the bounds); it keeps the best point seen.
struct Objective {
  const MechanismInfo& m;
  const DiagnosisOptions& opt;
  const std::vector<DataPoint>& pts;
  Evaluator& ev;
  const std::vector<char>& train_fold;
  std::vector<char> use;
  FitResult best;

  double operator()(const double* u) {
    const std::vector<double> x = physical(m, u);
    std::vector<double> v;
    ++best.evaluations;
    if (!ev.values(mechanism_overrides(m, opt.shape, x), use, v)) {
      ++best.failed;
      return kFailed;
    }
    int n = 0;
    const double c = chi2_of(pts, v, train_fold, n);
    if (c < best.chi2) {
      best.chi2 = c;
      best.x = x;
    }
    return c;
  }
  static double thunk(unsigned, const double* u, double*, void* self) { return (*static_cast<Objective*>(self))(u); }
};

/// BOBYQA in the unit cube [0, 1]^k from u, at most `max_evaluations` calls of f (which keeps the
/// best point it saw: NLopt's own result is not read). A start on the roundoff limit or a
/// degenerate step ends quietly: the best point seen stands.
void bobyqa(std::vector<double> u, int max_evaluations, double xtol, nlopt::func f, void* data) {
  const auto k = static_cast<unsigned>(u.size());
  nlopt::opt solver(nlopt::LN_BOBYQA, k);
  solver.set_lower_bounds(std::vector<double>(k, 0.0));
  solver.set_upper_bounds(std::vector<double>(k, 1.0));
  solver.set_min_objective(f, data);
  solver.set_maxeval(max_evaluations);
  solver.set_xtol_abs(xtol);
  solver.set_ftol_abs(1e-4);  // of chi2: far below the 1-unit change that matters to a fit
  solver.set_initial_step(std::vector<double>(k, 0.15));
  double value = 0.0;
  try {
    solver.optimize(u, value);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const std::invalid_argument&) {
  }
}

/// The scan's grid: `per` cell centres per parameter in the unit cube, parameter 0 fastest.
std::vector<std::vector<double>> scan_grid(std::size_t k, int per) {
  std::size_t cells = 1;
  for (std::size_t j = 0; j < k; ++j) cells *= static_cast<std::size_t>(per);
  std::vector<std::vector<double>> grid(cells, std::vector<double>(k));
  for (std::size_t c = 0; c < cells; ++c)
    for (std::size_t j = 0, r = c; j < k; ++j, r /= static_cast<std::size_t>(per))
      grid[c][j] = (static_cast<double>(r % static_cast<std::size_t>(per)) + 0.5) / per;
  return grid;
}

/// Fits a mechanism's parameters on the training folds: BOBYQA in the unit cube of the bounds,
/// from the start values and from opt.starts - 1 seeded random points; the best point seen wins.
FitResult fit(const MechanismInfo& m, const DiagnosisOptions& opt, const std::vector<DataPoint>& pts, Evaluator& ev,
              const std::vector<char>& train_fold, unsigned long seed) {
  Objective obj{m, opt, pts, ev, train_fold, std::vector<char>(ev.runs(), 0), {}};
  for (const auto& p : pts)
    if (train_fold[static_cast<std::size_t>(p.fold)]) obj.use[static_cast<std::size_t>(p.run)] = 1;
  const std::size_t k = m.parameters.size();
  if (k == 0) {
    obj(nullptr);
    return obj.best;
  }
  std::mt19937_64 gen(seed);
  // The scan: a grid of opt.scan points per parameter at the cell centres of the unit cube.
  std::vector<double> scan_best;
  if (opt.scan > 0) {
    double best = kFailed;
    const std::vector<std::vector<double>> grid = scan_grid(k, opt.scan);
    std::vector<std::vector<std::string>> sets;
    for (const auto& u : grid) sets.push_back(mechanism_overrides(m, opt.shape, physical(m, u.data())));
    ev.prefetch(sets, obj.use);
    for (const auto& u : grid) {
      const double f = obj(u.data());
      if (f < best) {
        best = f;
        scan_best = u;
      }
    }
  }
  for (int s = 0; s < std::max(opt.starts, 1); ++s) {
    std::vector<double> u(k);
    for (std::size_t j = 0; j < k; ++j) {
      const auto& p = m.parameters[j];
      u[j] = s == 0 ? (scan_best.empty() ? (p.start - p.lo) / (p.hi - p.lo) : scan_best[j]) : uniform(gen);
    }
    // xtol 1e-5 of the unit cube: 1e-5 of every parameter's range.
    bobyqa(u, opt.max_evaluations * static_cast<int>(k), 1e-5, &Objective::thunk, &obj);
  }
  return obj.best;
}

/// The 1-sigma uncertainties sqrt(diag (J^T J)^-1) of a Jacobian J of normalised residuals (one
/// row per point, one column per parameter, in the parameters' units); NaN where J^T J is singular.
std::vector<double> gauss_newton_sigma(const Eigen::MatrixXd& J) {
  const auto k = static_cast<std::size_t>(J.cols());
  std::vector<double> out(k, std::numeric_limits<double>::quiet_NaN());
  const Eigen::MatrixXd H = J.transpose() * J;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(H);
  if (!lu.isInvertible()) return out;
  const Eigen::MatrixXd C = lu.inverse();
  for (std::size_t j = 0; j < k; ++j) out[j] = std::sqrt(std::max(C(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)), 0.0));
  return out;
}

/// 1-sigma parameter uncertainties from the Gauss-Newton covariance (J^T J)^-1 of the normalised
/// residuals at the optimum. Column j of J is the least-squares slope of the values at x_j -+ h,
/// -+ 2h, h = opt.jacobian_step of the parameter's range (points beyond a bound are clamped to it,
/// the repeats dropped, and the optimum itself added, which symmetric points give no weight). For a smooth model this is the central
/// difference to O(h^2); for a rough one (a DEM history that steps where bonds break) a step
/// between two of the five points enters the slope at a fifth of its height over 4h rather than at
/// its full height over 2h, so the sigma measures the trend the data constrain more than the
/// wiggle.
std::vector<double> parameter_sigma(const MechanismInfo& m, const DiagnosisOptions& opt,
                                    const std::vector<DataPoint>& pts, Evaluator& ev, const std::vector<double>& x) {
  const std::size_t k = m.parameters.size();
  std::vector<double> out(k, std::numeric_limits<double>::quiet_NaN());
  if (k == 0) return out;
  const std::vector<char> all(ev.runs(), 1);
  std::vector<double> v0;  // the optimum's values, evaluated only where a bound breaks the symmetry
  Eigen::MatrixXd J(static_cast<Eigen::Index>(pts.size()), static_cast<Eigen::Index>(k));
  for (std::size_t j = 0; j < k; ++j) {
    const auto& p = m.parameters[j];
    const double h = opt.jacobian_step * (p.hi - p.lo);
    // Points symmetric about the optimum give the centre no weight in the slope: it is needed
    // only when a bound clamps one side.
    const bool clamped = x[j] - 2.0 * h < p.lo || x[j] + 2.0 * h > p.hi;
    std::vector<double> xs;
    std::vector<std::vector<double>> vs;
    std::vector<std::vector<std::string>> sets;
    if (clamped) sets.push_back(mechanism_overrides(m, opt.shape, x));
    for (double step : {-2.0 * h, -h, h, 2.0 * h}) {
      std::vector<double> xp = x;
      xp[j] = std::clamp(x[j] + step, p.lo, p.hi);
      sets.push_back(mechanism_overrides(m, opt.shape, xp));
    }
    ev.prefetch(sets, all);
    if (clamped) {
      if (v0.empty() && !ev.values(mechanism_overrides(m, opt.shape, x), all, v0)) return out;
      xs.push_back(x[j]);
      vs.push_back(v0);
    }
    for (double step : {-2.0 * h, -h, h, 2.0 * h}) {
      const double xj = std::clamp(x[j] + step, p.lo, p.hi);
      if (std::find(xs.begin(), xs.end(), xj) != xs.end()) continue;
      std::vector<double> xp = x, v;
      xp[j] = xj;
      if (!ev.values(mechanism_overrides(m, opt.shape, xp), all, v)) return out;
      xs.push_back(xj);
      vs.push_back(std::move(v));
    }
    if (xs.size() < 2) return out;
    double mean = 0.0;
    for (double xi : xs) mean += xi / static_cast<double>(xs.size());
    double sxx = 0.0;
    for (double xi : xs) sxx += (xi - mean) * (xi - mean);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double vm = 0.0, sxy = 0.0;
      for (const auto& v : vs) vm += v[i] / static_cast<double>(vs.size());
      for (std::size_t q = 0; q < xs.size(); ++q) sxy += (xs[q] - mean) * (vs[q][i] - vm);
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = sxy / sxx / pts[i].sigma;
    }
  }
  return gauss_newton_sigma(J);
}

/// A response surface of the model over a mechanism's parameters (Box & Wilson 1951, J. R. Stat.
/// Soc. B 13:1; for the calibration of bonded-particle models, Yoon 2007, IJRMMS 44:871): for
/// every point, the least-squares polynomial of total degree <= d in the centred unit-cube
/// parameters u - 1/2 through the model's values at the scan's cells (the design). A DEM's peaks
/// and compaction histories are rough in the micro-parameters (a failure mode changes between
/// close values, a bond breaks a step earlier): the surface follows the trend the data constrain,
/// and the fits then cost no model runs but one at each optimum.
class ResponseSurface {
 public:
  /// Fits the surface to `values` (per cell, per point) at `cells` (unit cube). False, and
  /// nothing fitted, when there are fewer cells than the polynomial's terms + 1 (no degree of
  /// freedom left to measure the misfit).
  bool fit(int degree, std::size_t k, const std::vector<std::vector<double>>& cells,
           const std::vector<std::vector<double>>& values) {
    exps_.clear();
    std::vector<int> e(k, 0);
    monomials(degree, 0, e);
    if (cells.empty() || cells.size() < exps_.size() + 1) return false;
    const auto nc = static_cast<Eigen::Index>(cells.size()), nt = static_cast<Eigen::Index>(exps_.size()),
               np = static_cast<Eigen::Index>(values[0].size());
    Eigen::MatrixXd A(nc, nt), B(nc, np);
    for (Eigen::Index r = 0; r < nc; ++r) {
      A.row(r) = basis(cells[static_cast<std::size_t>(r)].data()).transpose();
      for (Eigen::Index i = 0; i < np; ++i) B(r, i) = values[static_cast<std::size_t>(r)][static_cast<std::size_t>(i)];
    }
    // The polynomial fits the deviations from each point's value at the first design point: a
    // point the parameters do not move gets a flat surface exactly (zero slope, not one at
    // rounding, which a mean over the design would leave).
    ref_ = B.row(0).transpose();
    B.rowwise() -= ref_.transpose();
    coef_ = A.colPivHouseholderQr().solve(B);  // terms x points
    return true;
  }
  /// The surface's value at every point.
  void values(const double* u, std::vector<double>& out) const {
    const Eigen::VectorXd v = ref_ + coef_.transpose() * basis(u);
    out.assign(v.data(), v.data() + v.size());
  }
  /// d value / d u_j at every point.
  std::vector<double> slope(const double* u, std::size_t j) const {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(exps_.size()));
    for (std::size_t t = 0; t < exps_.size(); ++t) {
      if (exps_[t][j] == 0) continue;
      double x = exps_[t][j];
      for (std::size_t q = 0; q < exps_[t].size(); ++q)
        x *= std::pow(u[q] - 0.5, exps_[t][q] - (q == j ? 1 : 0));
      b(static_cast<Eigen::Index>(t)) = x;
    }
    const Eigen::VectorXd d = coef_.transpose() * b;
    return {d.data(), d.data() + d.size()};
  }

 private:
  /// Every exponent vector of total degree <= left over parameters j.. (parameter 0 slowest).
  void monomials(int left, std::size_t j, std::vector<int>& e) {
    if (j == e.size()) {
      exps_.push_back(e);
      return;
    }
    for (int p = 0; p <= left; ++p) {
      e[j] = p;
      monomials(left - p, j + 1, e);
    }
    e[j] = 0;
  }
  Eigen::VectorXd basis(const double* u) const {
    Eigen::VectorXd b(static_cast<Eigen::Index>(exps_.size()));
    for (std::size_t t = 0; t < exps_.size(); ++t) {
      double x = 1.0;
      for (std::size_t q = 0; q < exps_[t].size(); ++q) x *= std::pow(u[q] - 0.5, exps_[t][q]);
      b(static_cast<Eigen::Index>(t)) = x;
    }
    return b;
  }
  std::vector<std::vector<int>> exps_;
  Eigen::VectorXd ref_;   ///< per point, its value at the first design point
  Eigen::MatrixXd coef_;  ///< terms x points, of the deviations from ref_
};

/// The surface's chi2 on the training folds; keeps the best point seen.
struct SurfaceObjective {
  const ResponseSurface& surface;
  const std::vector<DataPoint>& pts;
  const std::vector<char>& train_fold;
  std::vector<double> best_u;
  double best = kFailed;
  std::vector<double> v;
  double operator()(const double* u) {
    surface.values(u, v);
    int n = 0;
    const double c = chi2_of(pts, v, train_fold, n);
    if (c < best) {
      best = c;
      best_u.assign(u, u + best_u.size());
    }
    return c;
  }
  static double thunk(unsigned, const double* u, double*, void* self) { return (*static_cast<SurfaceObjective*>(self))(u); }
};

/// A candidate's design and surface: the scan's cells, run on every run, and the surface through
/// those the model could evaluate.
struct Design {
  bool used = false;
  std::string note;                          ///< why the surface was not used ("" when it was)
  std::vector<std::vector<double>> cells;    ///< unit cube, the evaluated ones
  std::vector<double> chi2;                  ///< of the model at each, on all points
  ResponseSurface surface;
  double misfit_rms = std::numeric_limits<double>::quiet_NaN();  ///< RMS of (model - surface)/sigma over cells and points
  int evaluations = 0, failed = 0;
};

/// Runs the scan's grid on every run (on threads for a reentrant model) and fits the surface of
/// degree opt.response_surface through it.
Design design_of(const MechanismInfo& m, const DiagnosisOptions& opt, const std::vector<DataPoint>& pts, Evaluator& ev,
                 const std::vector<char>& all_folds) {
  Design d;
  const std::size_t k = m.parameters.size();
  const std::vector<char> all_runs(ev.runs(), 1);
  const std::vector<std::vector<double>> grid = scan_grid(k, opt.scan);
  std::vector<std::vector<std::string>> sets;
  for (const auto& u : grid) sets.push_back(mechanism_overrides(m, opt.shape, physical(m, u.data())));
  ev.prefetch(sets, all_runs);
  std::vector<std::vector<double>> values;
  for (std::size_t c = 0; c < grid.size(); ++c) {
    std::vector<double> v;
    ++d.evaluations;
    if (!ev.values(sets[c], all_runs, v)) {
      ++d.failed;
      continue;
    }
    int n = 0;
    d.cells.push_back(grid[c]);
    d.chi2.push_back(chi2_of(pts, v, all_folds, n));
    values.push_back(std::move(v));
  }
  if (!d.surface.fit(opt.response_surface, k, d.cells, values)) {
    d.note = fmt::format("response surface not used: {} of the {} design points ran, a degree-{} surface in {} "
                         "parameter(s) needs more", d.cells.size(), grid.size(), opt.response_surface, k);
    return d;
  }
  d.used = true;
  double s = 0.0;
  std::vector<double> sv;
  for (std::size_t c = 0; c < d.cells.size(); ++c) {
    d.surface.values(d.cells[c].data(), sv);
    for (std::size_t i = 0; i < pts.size(); ++i) s += std::pow((values[c][i] - sv[i]) / pts[i].sigma, 2);
  }
  d.misfit_rms = std::sqrt(s / static_cast<double>(d.cells.size() * pts.size()));
  return d;
}

/// The surface's optimum on the training folds: BOBYQA from every design cell (cheap: a
/// polynomial; a quadratic per point makes chi2 a quartic, with up to two minima per parameter).
std::vector<double> surface_optimum(const Design& d, const std::vector<DataPoint>& pts, const std::vector<char>& train_fold) {
  const std::size_t k = d.cells[0].size();
  SurfaceObjective o{d.surface, pts, train_fold, std::vector<double>(k), kFailed, {}};
  // The design points first (BOBYQA moves a start that lies within its first step of a bound):
  // where the surface is flat the first of them stands, and its runs are read back.
  for (const auto& u : d.cells) o(u.data());
  // xtol 1e-7 of the unit cube: the surface is smooth and costs nothing.
  for (const auto& u : d.cells) bobyqa(u, 200 * static_cast<int>(k), 1e-7, &SurfaceObjective::thunk, &o);
  return o.best_u;
}

/// The Gauss-Newton sigmas of the parameters at u from the surface's slopes.
std::vector<double> surface_sigma(const MechanismInfo& m, const Design& d, const std::vector<DataPoint>& pts,
                                  const std::vector<double>& u) {
  const std::size_t k = m.parameters.size();
  Eigen::MatrixXd J(static_cast<Eigen::Index>(pts.size()), static_cast<Eigen::Index>(k));
  for (std::size_t j = 0; j < k; ++j) {
    const std::vector<double> g = d.surface.slope(u.data(), j);
    for (std::size_t i = 0; i < pts.size(); ++i)
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          g[i] / (m.parameters[j].hi - m.parameters[j].lo) / pts[i].sigma;
  }
  return gauss_newton_sigma(J);
}

std::string unit_of(const std::string& name) {
  if (const ColumnSpec* c = find_column(name)) return c->unit;
  return "-";
}

/// A value with its unit for the findings in words ("0.000338" for a dimensionless strain).
std::string with_unit(double v, const std::string& unit) {
  return unit == "-" ? fmt::format("{:.3g}", v) : fmt::format("{:.3g} {}", v, unit);
}

/// "over-predicts"/"under-predicts" with the size in the observable's natural terms.
std::string size_words(double bias, bool relative, const std::string& unit) {
  const std::string dir = bias > 0 ? "over-predicts" : "under-predicts";
  return relative ? fmt::format("{} it by {:.1f} %", dir, 100.0 * std::abs(bias))
                  : fmt::format("{} it by {}", dir, with_unit(std::abs(bias), unit));
}
}  // namespace

nlohmann::json characterise(const std::vector<DataPoint>& pts, const std::vector<double>& v, double p_crit) {
  std::map<std::string, std::vector<std::size_t>> by_obs;
  for (std::size_t i = 0; i < pts.size(); ++i) by_obs[pts[i].observable].push_back(i);
  nlohmann::json per = nlohmann::json::object();
  nlohmann::json all_trends = nlohmann::json::array();
  std::vector<double> z_all;
  std::vector<std::string> findings;
  for (const auto& [obs, idx] : by_obs) {
    const bool rel = pts[idx[0]].relative;
    const std::string unit = unit_of(obs);
    std::vector<double> r, rr, z;
    bool estimated = false;
    for (std::size_t i : idx) {
      r.push_back(v[i] - pts[i].measured);
      rr.push_back((v[i] - pts[i].measured) / std::max(std::abs(pts[i].measured), 1e-300));
      z.push_back(normalised(pts[i], v[i]));
      estimated = estimated || !pts[i].sigma_given;
    }
    z_all.insert(z_all.end(), z.begin(), z.end());
    const std::vector<double>& d = rel ? rr : r;  // the residual the trends and words speak of
    nlohmann::json o{{"n", idx.size()},
                     {"bias", mean(r)},
                     {"rmse", rms(r)},
                     {"relative_bias", mean(rr)},
                     {"relative_rmse", rms(rr)},
                     {"chi2_per_dof", rms(z) * rms(z)},
                     {"unit", unit},
                     {"residual", rel ? "relative (model - measured)/measured" : "model - measured"},
                     {"sigma", estimated ? "estimated from the residual scatter (successive differences)" : "given"}};
    std::string finding = fmt::format("the baseline {} (RMSE {}, chi2/dof {:.3g})", size_words(mean(d), rel, unit),
                                      rel ? fmt::format("{:.1f} %", 100.0 * rms(rr)) : with_unit(rms(r), unit),
                                      rms(z) * rms(z));
    // Trends with every condition that varies among this observable's points.
    std::set<std::string> names;
    for (std::size_t i : idx)
      for (const auto& [c, x] : pts[i].conditions) names.insert(c);
    nlohmann::json trends = nlohmann::json::array();
    for (const auto& c : names) {
      std::vector<double> x, y;
      for (std::size_t k = 0; k < idx.size(); ++k) {
        const auto it = pts[idx[k]].conditions.find(c);
        if (it == pts[idx[k]].conditions.end()) continue;
        // Time series span decades: the trend in time is taken against log10 t.
        if (c == "t_s") {
          if (it->second <= 0.0) continue;
          x.push_back(std::log10(it->second));
        } else {
          x.push_back(it->second);
        }
        y.push_back(d[k]);
      }
      const LineFit f = fit_line(x, y);
      if (f.slope_se == 0.0 && f.p_value == 1.0) continue;  // the condition does not vary
      const std::string against = c == "t_s" ? "log10_t_s" : c;
      const bool sig = f.p_value < p_crit;
      nlohmann::json t{{"observable", obs},        {"against", against}, {"slope", f.slope},
                       {"slope_se", f.slope_se},   {"p_value", f.p_value}, {"significant", sig},
                       {"slope_unit", fmt::format("{} per {}", rel ? "1" : unit, c == "t_s" ? "decade of t" : unit_of(c))}};
      trends.push_back(t);
      all_trends.push_back(t);
      if (sig)
        finding += fmt::format(", {} with {} at {} per {} (p = {:.2g})", f.slope > 0 ? "growing" : "falling", against,
                               rel ? fmt::format("{:.2g} %", 100.0 * f.slope) : with_unit(f.slope, unit),
                               c == "t_s" ? "decade" : unit_of(c), f.p_value);
    }
    o["trends"] = trends;
    // Runs test in data order (time order within a data set).
    const RunsTest rt = runs_test(d);
    o["runs_test"] = {{"runs", rt.runs}, {"expected", rt.expected}, {"z", rt.z}, {"p_value", rt.p_value},
                      {"significant", rt.p_value < p_crit}};
    if (rt.p_value < p_crit)
      finding += fmt::format("; its residuals are systematic ({} runs of sign where noise gives {:.1f}, p = {:.2g})",
                             rt.runs, rt.expected, rt.p_value);
    o["finding"] = fmt::format("{}: {}", obs, finding);
    findings.push_back(o["finding"].get<std::string>());
    per[obs] = o;
  }
  return {{"rmse", rms(z_all)},
          {"bias", mean(z_all)},
          {"chi2_per_dof", rms(z_all) * rms(z_all)},
          {"normalisation", "rmse and bias of (model - measured)/sigma over every point"},
          {"trends", all_trends},
          {"observables", per},
          {"findings", findings}};
}

DiagnosisResult diagnose(std::vector<DataPoint>& pts, ForwardModel& model, const DiagnosisOptions& opt) {
  if (pts.empty()) throw InputError("diagnose: the measured data hold no points to compare with");
  auto say = [&](const std::string& s) {
    if (opt.progress) opt.progress(s);
  };
  Evaluator ev(pts, model);
  DiagnosisResult res;
  int folds = 0;
  for (const auto& p : pts) folds = std::max(folds, p.fold + 1);
  res.folds = folds;
  const std::vector<char> all_runs(ev.runs(), 1), all_folds(static_cast<std::size_t>(folds), 1);
  say("baseline");
  if (!ev.values({}, all_runs, res.baseline_values))
    throw ModelError("diagnose: the baseline scenario fails at the measured conditions");
  estimate_sigmas(pts, res.baseline_values);
  for (auto& p : pts)
    if (p.systematic > 0) p.sigma = std::hypot(p.sigma, p.relative ? p.systematic * std::abs(p.measured) : p.systematic);
  res.baseline = characterise(pts, res.baseline_values, opt.trend_p_value);
  int n_all = 0;
  const double chi2_base = chi2_of(pts, res.baseline_values, all_folds, n_all);
  // The baseline's held-out residuals are its residuals (it has nothing fitted).
  {
    double s = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) s += std::pow(normalised(pts[i], res.baseline_values[i]), 2);
    res.rmse_test_baseline = std::sqrt(s / static_cast<double>(pts.size()));
  }

  const std::vector<std::string> ids = opt.mechanisms.empty() ? mechanism_ids() : opt.mechanisms;
  for (std::size_t c = 0; c < ids.size(); ++c) {
    Candidate cand;
    cand.mechanism = ids[c];
    const MechanismInfo* m = find_mechanism(ids[c]);
    if (!m) throw InputError(fmt::format("diagnose: no mechanism '{}'", ids[c]));
    cand.skipped = not_applicable(*m, opt.shape, opt.kind);
    if (!cand.skipped.empty()) {
      res.candidates.push_back(cand);
      continue;
    }
    say("fit " + m->id);
    const auto c0 = std::chrono::steady_clock::now();
    const long runs0 = ev.model_runs();
    const unsigned long seed = opt.seed * 1000003ul + c;
    // With a response surface (opt.response_surface > 0, a scan and parameters to fit): the scan
    // is the design, run on every run once; every fit minimises the surface's chi2, and the model
    // runs only at the optima (the full fit's on every run, each fold's on its held-out runs).
    Design design;
    if (opt.response_surface > 0 && opt.scan > 0 && !m->parameters.empty()) {
      design = design_of(*m, opt, pts, ev, all_folds);
      cand.evaluations += design.evaluations;
      cand.failed_evaluations += design.failed;
      cand.surface_note = design.note;
      if (design.used) {
        cand.surface_degree = opt.response_surface;
        cand.surface_design_points = static_cast<int>(design.cells.size());
        cand.surface_misfit_rms = design.misfit_rms;
      }
    }
    FitResult full;
    std::vector<double> u_full;
    if (design.used) {
      u_full = surface_optimum(design, pts, all_folds);
      full.x = physical(*m, u_full.data());
      std::vector<double> v;
      ++full.evaluations;
      if (ev.values(mechanism_overrides(*m, opt.shape, full.x), all_runs, v)) {
        int n = 0;
        full.chi2 = chi2_of(pts, v, all_folds, n);
      } else {
        // The model fails at the surface's optimum: the best design point stands (said in the note).
        ++full.failed;
        const auto b = static_cast<std::size_t>(std::min_element(design.chi2.begin(), design.chi2.end()) - design.chi2.begin());
        u_full = design.cells[b];
        full.x = physical(*m, u_full.data());
        full.chi2 = design.chi2[b];
        cand.surface_note = "the model failed at the response surface's optimum: the best design point stands";
      }
    } else {
      full = fit(*m, opt, pts, ev, all_folds, seed);
    }
    cand.evaluations += full.evaluations;
    cand.failed_evaluations += full.failed;
    if (full.chi2 >= kFailed) {
      cand.skipped = "the model could not be evaluated anywhere in the mechanism's bounds";
      res.candidates.push_back(cand);
      continue;
    }
    cand.parameters = full.x;
    cand.chi2_train = full.chi2;
    cand.rmse_train = std::sqrt(full.chi2 / n_all);
    cand.delta_bic = bic(full.chi2, static_cast<int>(m->parameters.size()), n_all) - bic(chi2_base, 0, n_all);
    cand.overrides = mechanism_overrides(*m, opt.shape, full.x);
    cand.parameter_sigma = design.used ? surface_sigma(*m, design, pts, u_full) : parameter_sigma(*m, opt, pts, ev, full.x);
    // Held-out score: each fold predicted by the fit on the others (one fold: no held-out data).
    double s = 0.0;
    int n_test = 0;
    bool failed = false;
    cand.held_out_values.assign(pts.size(), std::numeric_limits<double>::quiet_NaN());
    if (folds > 1) {
      // The folds' fits are independent: with a reentrant model they run on OpenMP threads
      // together (each evaluation's runs then on that thread), and are read back in fold order,
      // the counts of folds after a failed one left out as when they ran one after the other.
      struct Fold {
        FitResult part;
        bool ok = false;
        std::vector<double> v;
        std::exception_ptr error;
      };
      std::vector<Fold> fo(static_cast<std::size_t>(folds));
      say(folds == 2 ? fmt::format("fit {} without fold 0, without fold 1", m->id)
                     : fmt::format("fit {} without each of its {} folds", m->id, folds));
#pragma omp parallel for schedule(dynamic) if (model.reentrant())
      for (int f = 0; f < folds; ++f) {
        Fold& o = fo[static_cast<std::size_t>(f)];
        try {
          std::vector<char> train(static_cast<std::size_t>(folds), 1);
          train[static_cast<std::size_t>(f)] = 0;
          if (design.used) {
            o.part.x = physical(*m, surface_optimum(design, pts, train).data());
            o.part.chi2 = 0.0;  // the surface's; what is scored is the model on the held-out runs
          } else {
            o.part = fit(*m, opt, pts, ev, train, seed + 7919ul * static_cast<unsigned long>(f + 1));
          }
          std::vector<char> use(ev.runs(), 0);
          for (const auto& p : pts)
            if (p.fold == f) use[static_cast<std::size_t>(p.run)] = 1;
          o.ok = o.part.chi2 < kFailed && ev.values(mechanism_overrides(*m, opt.shape, o.part.x), use, o.v);
        } catch (...) {
          o.error = std::current_exception();
        }
      }
      for (int f = 0; f < folds && !failed; ++f) {
        const Fold& o = fo[static_cast<std::size_t>(f)];
        if (o.error) std::rethrow_exception(o.error);
        cand.evaluations += o.part.evaluations;
        cand.failed_evaluations += o.part.failed;
        if (!o.ok) {
          failed = true;
          break;
        }
        std::vector<char> test(static_cast<std::size_t>(folds), 0);
        test[static_cast<std::size_t>(f)] = 1;
        int n = 0;
        const double chi2_fold = chi2_of(pts, o.v, test, n);
        s += chi2_fold;
        n_test += n;
        cand.rmse_test_by_fold.push_back(std::sqrt(chi2_fold / std::max(n, 1)));
        for (std::size_t i = 0; i < pts.size(); ++i)
          if (pts[i].fold == f) cand.held_out_values[i] = o.v[i];
      }
    }
    cand.rmse_test = folds > 1 && !failed ? std::sqrt(s / std::max(n_test, 1)) : std::numeric_limits<double>::quiet_NaN();
    // Significant: very strong evidence on the training data AND a gain on data the fit did not see.
    const bool test_gain = folds > 1 ? (!failed && cand.rmse_test < res.rmse_test_baseline) : true;
    cand.significant = cand.delta_bic <= opt.significance_delta_bic && test_gain;
    cand.model_runs = ev.model_runs() - runs0;
    cand.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    res.candidates.push_back(cand);
  }

  // The named cause: the significant candidate of lowest BIC, unless another explains the data
  // equally well (confounded). A nested extension (mechanism_extends) that does not beat the
  // mechanism it extends by more than confounded_delta_bic has not earned its extra parameters
  // (its chi2 can only be lower, by about one per parameter on pure noise): it steps aside and
  // the simpler one stands for both.
  auto stands = [&](const Candidate& c) {
    if (!c.skipped.empty() || !c.significant) return false;
    const std::string simpler = mechanism_extends(c.mechanism);
    if (simpler.empty()) return true;
    for (const auto& o : res.candidates)
      if (o.mechanism == simpler && o.skipped.empty() && o.significant &&
          c.delta_bic > o.delta_bic - opt.confounded_delta_bic)
        return false;
    return true;
  };
  const Candidate* best = nullptr;
  for (const auto& c : res.candidates)
    if (stands(c) && (!best || c.delta_bic < best->delta_bic)) best = &c;
  if (best) {
    for (const auto& c : res.candidates)
      if (stands(c) && &c != best && c.delta_bic - best->delta_bic < opt.confounded_delta_bic)
        res.confounded.push_back(c.mechanism);
    if (!res.confounded.empty()) res.confounded.insert(res.confounded.begin(), best->mechanism);
    else res.named_cause = best->mechanism;
  }
  const Candidate* shown = best;
  if (!shown)
    for (const auto& c : res.candidates)
      if (c.skipped.empty() && (!shown || c.delta_bic < shown->delta_bic)) shown = &c;
  if (shown) {
    res.shown = static_cast<int>(shown - res.candidates.data());
    std::vector<double> v;
    if (ev.values(shown->overrides, all_runs, v)) res.extended_values = v;
  }
  if (!res.named_cause.empty()) {
    res.verdict = fmt::format("named cause: {} (delta BIC {:.1f} on training data, held-out RMSE {:.3g} against the "
                              "baseline's {:.3g}, in units of sigma)",
                              best->mechanism, best->delta_bic, best->rmse_test, res.rmse_test_baseline);
  } else if (!res.confounded.empty()) {
    res.verdict = fmt::format("confounded: {} explain the data equally well (within {} of BIC); the data cannot tell "
                              "them apart",
                              fmt::join(res.confounded, ", "), opt.confounded_delta_bic);
  } else {
    res.verdict = "no mechanism explains the residuals (none reaches the significance criterion)";
  }
  return res;
}

}  // namespace rd::analysis
