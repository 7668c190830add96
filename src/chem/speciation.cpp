#include "chem/speciation.hpp"
#include "chem/small_lu.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <cmath>
#include <memory>

#include "common/error.hpp"
#include "common/text.hpp"

namespace rd::chem {

namespace {
constexpr double kMaxStep = 4.0;    // largest change of ln m per Newton step
constexpr double kTol = 1e-12;      // scaled residual at convergence
constexpr int kMaxIter = 200;
constexpr double kLnMin = -600.0, kLnMax = 7.0;  // the cold start keeps ln m within 1e-260..1100 mol/kg
// Pitzer outer iteration: ln gamma and ln a_w converged to 1e-12 (the Newton solve's own residual
// tolerance), at most 300 updates (the fixed point contracts by ~0.1 per update in 3 m NaCl at 20 MPa
// CO2, where 2 lambda m_CO2 is the largest self-term).
constexpr double kPitzerTol = 1e-12;
constexpr int kPitzerMaxIter = 300;
}  // namespace

namespace {
// s = sqrt(max(I, 1e-30)), given by the caller so that a loop over the species takes it once.
inline void model_activity_coefficient(const ChemicalSystem& sys, const Conditions& c, int i, double I, double s,
                                       double& lg, double& dlg) {
  const double z = sys.z[i];
  const double z2a = z * z * c.dh_a;
  switch (sys.gamma_kind[i]) {
    case 0: {  // extended Debye-Hueckel with b (WATEQ)
      const double d = 1.0 + c.dh_b * sys.gamma_a[i] * s;
      lg = -z2a * s / d + sys.gamma_b[i] * I;
      dlg = -z2a / (2.0 * s * d * d) + sys.gamma_b[i];
      return;
    }
    case 1: {  // Davies
      lg = -z2a * (s / (1.0 + s) - 0.3 * I);
      dlg = -z2a * (1.0 / (2.0 * s * (1.0 + s) * (1.0 + s)) - 0.3);
      return;
    }
    case 2:  // neutral, Setschenow b I
      lg = sys.gamma_b[i] * I;
      dlg = sys.gamma_b[i];
      return;
    case 4: {  // CO2, Drummond (1981): ln gamma = (c1 + c2 T + c3/T) I - (c4 + c5 T) I/(1 + I)
      const auto& k = sys.co2_coefs;
      const double T = c.temperature;
      const double a = k[0] + k[1] * T + k[2] / T, b = k[3] + k[4] * T;
      lg = (a * I - b * I / (1.0 + I)) / kLn10;
      dlg = (a - b / ((1.0 + I) * (1.0 + I))) / kLn10;
      return;
    }
    case 5: {  // B-dot (Helgeson 1969)
      const double d = 1.0 + c.dh_b * sys.gamma_a[i] * s;
      lg = -z2a * s / d + c.bdot * I;
      dlg = -z2a / (2.0 * s * d * d) + c.bdot;
      return;
    }
    default:
      lg = 0.0;
      dlg = 0.0;
  }
}
}  // namespace

namespace {
// Extra Setschenow (1889) salting-out term, log10 gamma += (b + b_T (T - 298.15 K)) I: the
// diagnosis' activity_model extension (ChemicalSystem::extra_b; empty when not in use).
inline void add_extra_salting_out(const ChemicalSystem& sys, const Conditions& c, int i, double I, double& lg, double& dlg) {
  const double b = sys.extra_b[i] + sys.extra_b_t[i] * (c.temperature - 298.15);
  lg += b * I;
  dlg += b;
}
// Every species' log10 gamma and its I derivative at I (the same values, bit for bit, as
// activity_coefficient species by species).
void activity_coefficients(const ChemicalSystem& sys, const Conditions& c, double I, Eigen::VectorXd& lg, Eigen::VectorXd& dlg) {
  const double s = std::sqrt(std::max(I, 1e-30));
  const int ns = static_cast<int>(lg.size());
  for (int i = 0; i < ns; ++i) model_activity_coefficient(sys, c, i, I, s, lg[i], dlg[i]);
  if (!sys.extra_b.empty())
    for (int i = 0; i < ns; ++i) add_extra_salting_out(sys, c, i, I, lg[i], dlg[i]);
}
}  // namespace

void activity_coefficient(const ChemicalSystem& sys, const Conditions& c, int i, double I, double& lg, double& dlg) {
  model_activity_coefficient(sys, c, i, I, std::sqrt(std::max(I, 1e-30)), lg, dlg);
  if (!sys.extra_b.empty()) add_extra_salting_out(sys, c, i, I, lg, dlg);
}

double AqueousState::ph() const { return -(ln_m[0] / kLn10 + log_gamma[0]); }
double AqueousState::pe(const ChemicalSystem& s) const {
  return s.electron < 0 ? std::nan("") : -ln_m[s.electron] / kLn10;
}
Eigen::VectorXd valence_totals(const ChemicalSystem& sys, const AqueousState& st) {
  if (sys.valences.empty()) return Eigen::VectorXd();
  Eigen::VectorXd m = st.ln_m.array().exp();
  if (sys.electron >= 0) m[sys.electron] = 0.0;
  return st.water_kg * (sys.valence_nu * m);
}
double AqueousState::activity_log10(int i) const { return ln_m[i] / kLn10 + log_gamma[i]; }
double AqueousState::molality(const ChemicalSystem& s, const std::string& sp) const {
  const int i = s.species_index(sp);
  return i < 0 ? 0.0 : std::exp(ln_m[i]);
}

void saturation_indices(const ChemicalSystem& sys, const AqueousState& st, Eigen::VectorXd& la, Eigen::VectorXd& si) {
  const int nb = sys.n_basis();
  la.resize(nb);
  for (int j = 0; j < nb; ++j) la[j] = st.activity_log10(j);
  si.noalias() = sys.phase_nu * la;
  si += sys.phase_nu_w * (st.ln_aw / kLn10);
  si -= st.cond.phase_log_k;
}
Eigen::VectorXd saturation_indices(const ChemicalSystem& sys, const AqueousState& st) {
  Eigen::VectorXd la, si;
  saturation_indices(sys, st, la, si);
  return si;
}

Eigen::VectorXd component_totals(const ChemicalSystem& sys, const AqueousState& st) {
  const Eigen::VectorXd m = st.ln_m.array().exp();
  return st.water_kg * (sys.nu.transpose() * m);
}
double water_component(const ChemicalSystem& sys, const AqueousState& st) {
  const Eigen::VectorXd m = st.ln_m.array().exp();
  return st.water_kg * (1.0 / kWaterMolarMass + sys.nu_w.dot(m));
}
double solution_charge(const ChemicalSystem& sys, const AqueousState& st) {
  double q = 0.0;
  for (int i = 0; i < static_cast<int>(sys.species.size()); ++i) q += sys.z[i] * std::exp(st.ln_m[i]);
  return q * st.water_kg;
}

namespace {

// The scratch of one solve: the species' log gamma and its derivative, d ln m / d(ln m_b, I, ln a_w)
// (D), A M D, the residuals, steps and unknowns, the LU of the Jacobian.
struct Scratch {
  Eigen::MatrixXd D, AMD, A;  // A: the balance matrix when the system has none of this size
  Eigen::VectorXd lg, dlg, F, Fn, dx, xn, x, pz_new, species_x, predictor_dT;
  SmallLU lu;
  std::vector<char> positive;
  std::vector<int> nu_start, nu_col;  // the sparsity of nu (ChemicalSystem's)
  std::vector<ChemicalSystem::JacobianTerm> terms, terms_i;  // ChemicalSystem::jacobian_terms(_i)
};

// The solve's views of its scratch and of what the state keeps for the next warm start (J, m, sums,
// the Pitzer terms); A and `positive` are the system's, or the scratch's copies for a system built
// without them (Newton::A, positive).
struct Workspace {
  Eigen::MatrixXd &D, &AMD, &J;
  Eigen::VectorXd &lg, &dlg, &m, &sums, &F, &Fn, &dx, &xn, &x, &pz_new;
  SmallLU& lu;
  Eigen::VectorXd& pz_lng;
  double& pz_ln_aw;
  Workspace(Scratch& sc, SpeciationWorkspace& k)
      : D(sc.D), AMD(sc.AMD), J(k.J), lg(sc.lg), dlg(sc.dlg), m(k.m), sums(k.sums), F(sc.F),
        Fn(sc.Fn), dx(sc.dx), xn(sc.xn), x(sc.x), pz_new(sc.pz_new), lu(sc.lu), pz_lng(k.pz_lng), pz_ln_aw(k.pz_ln_aw) {}
};

// The scratch of the solves running on this thread, reused from one solve to the next so that a
// solve allocates nothing once the sizes are set (the allocations were ~8 % of a reactive flow's
// time: perf, 2026-12-24). A lease takes the next free one (solves may nest: a start may speciate)
// and gives it back when the solve ends. Scratch holds nothing from one solve that the next reads:
// every field is written before it is read (as with a fresh one), so results are the same bits.
// Per thread, not per state: a network keeps one state per pore, and the scratch would double it.
struct ScratchPool {
  std::vector<std::unique_ptr<Scratch>> items;
  std::size_t used = 0;
};
thread_local ScratchPool t_scratch_pool;  // a cache of buffers, no state: see above
struct ScratchLease {
  Scratch* s;
  ScratchLease() {
    ScratchPool& p = t_scratch_pool;
    if (p.used == p.items.size()) p.items.push_back(std::make_unique<Scratch>());
    s = p.items[p.used++].get();
  }
  ~ScratchLease() { --t_scratch_pool.used; }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
};

struct Newton {
  const ChemicalSystem& sys;
  const SpeciationInput& in;
  AqueousState& st;
  ScratchLease lease;
  Scratch& scratch = *lease.s;
  Workspace w;
  int nb, ns, nc, n;
  int iI, iAw, iW, iXi;
  bool pitzer;

  Newton(const Newton&) = delete;  // w refers to this object's scratch
  Newton(const ChemicalSystem& s, const SpeciationInput& i, AqueousState& a)
      : sys(s), in(i), st(a), w(scratch, a.work), nb(s.n_basis()), ns(static_cast<int>(s.species.size())),
        nc(static_cast<int>(i.constraints.size())), pitzer(s.activity == ActivityModel::kPitzer), A(s.balance),
        positive(s.log_form_rows), nu_start(s.nu_nz_start),
        nu_col(s.nu_nz_col), terms(s.jacobian_terms), terms_i(s.jacobian_terms_i) {
    iI = nb;
    iAw = nb + 1;
    iW = nb + 2;
    iXi = nb + 3;
    n = nb + 3 + nc;
    if (sys.balance.rows() != nb + 3 || sys.balance.cols() != ns ||
        sys.log_form_rows.size() != static_cast<std::size_t>(nb) ||
        sys.balance_nz_start.size() != static_cast<std::size_t>(ns) + 1 ||
        sys.nu_nz_start.size() != static_cast<std::size_t>(ns) + 1 ||
        (ns > 0 && sys.jacobian_terms.empty())) {  // a system made without build_system
      ChemicalSystem copy = sys;
      build_balance(copy);
      scratch.A = std::move(copy.balance);
      scratch.positive = std::move(copy.log_form_rows);
      scratch.nu_start = std::move(copy.nu_nz_start);
      scratch.nu_col = std::move(copy.nu_nz_col);
      scratch.terms = std::move(copy.jacobian_terms);
      scratch.terms_i = std::move(copy.jacobian_terms_i);
      A = scratch.A;
      positive = scratch.positive;
      nu_start = scratch.nu_start;
      nu_col = scratch.nu_col;
      terms = scratch.terms;
      terms_i = scratch.terms_i;
    }
    w.lg.resize(ns);
    w.dlg.resize(ns);
    if (w.m.size() != ns) w.m.resize(ns);
    w.D.resize(ns, nb + 2);
    w.AMD.resize(nb + 3, nb + 2);
    if (w.sums.size() != nb + 3) w.sums.resize(nb + 3);
    if (pitzer && w.pz_lng.size() != ns) {
      w.pz_lng = Eigen::VectorXd::Zero(ns);
      w.pz_ln_aw = 0.0;
    }
    w.F.resize(n);
    w.Fn.resize(n);
    w.dx.resize(n);
    w.xn.resize(n);
    w.J.resize(n, n);
  }
  // The balance matrix, its log-form rows, the sparsity of nu and the terms of A M D
  // (ChemicalSystem::balance, log_form_rows, nu_nz_*, jacobian_terms*).
  std::reference_wrapper<const Eigen::MatrixXd> A;
  std::reference_wrapper<const std::vector<char>> positive;
  std::reference_wrapper<const std::vector<int>> nu_start, nu_col;
  std::reference_wrapper<const std::vector<ChemicalSystem::JacobianTerm>> terms, terms_i;

  // The unknowns of the last species() call, whether it updated the phases' log K too, and whether
  // m, lg and log K are still those of that call (update_pitzer changes the activities it used).
  Eigen::VectorXd& species_x = scratch.species_x;
  bool species_phases = false, species_current = false;

  // Species from the unknowns x = (ln m_b, I, ln a_w, W, xi): molalities m, d ln m/d(ln m_b, I, ln a_w).
  void species(const Eigen::VectorXd& x, bool all_phases = false) {
    const double I = x[iI];
    species_x = x;
    species_phases = all_phases || nc > 0;
    species_current = true;
    update_log_k(sys, I, st.cond, species_phases);
    const Eigen::VectorXd& lk = st.cond.log_k;
    const Eigen::VectorXd& dlk = st.cond.dlog_k;
    activity_coefficients(sys, st.cond, I, w.lg, w.dlg);
    if (pitzer) w.lg += w.pz_lng / kLn10;  // held fixed in this solve (the outer iteration updates them)
    w.D.setZero();
    for (int i = 0; i < ns; ++i) {
      double lnm;
      if (i < nb) {
        lnm = x[i];
        w.D(i, i) = 1.0;
      } else {
        lnm = kLn10 * (lk[i] - w.lg[i]) + sys.nu_w[i] * x[iAw];
        double dI = kLn10 * (dlk[i] - w.dlg[i]);
        const std::vector<int>& cols = nu_col.get();
        for (int k = nu_start.get()[static_cast<std::size_t>(i)]; k < nu_start.get()[static_cast<std::size_t>(i) + 1]; ++k) {
          const int j = cols[static_cast<std::size_t>(k)];
          const double v = sys.nu(i, j);
          lnm += v * (x[j] + kLn10 * w.lg[j]);
          dI += v * kLn10 * w.dlg[j];
          w.D(i, j) = v;
        }
        w.D(i, nb) = dI;
        w.D(i, nb + 1) = sys.nu_w[i];
      }
      w.m[i] = std::exp(std::min(lnm, 300.0));
    }
    if (sys.electron >= 0) w.m[sys.electron] = 0.0;  // e-: a master variable, not a solute
  }

  // A M D = A diag(m) D, the derivative of the balance sums A m by (ln m_b, I, ln a_w), over the
  // nonzeros of A's columns and D's rows only (ChemicalSystem::jacobian_terms, built from the
  // system's sparsity): a species enters a few balances (charge, its components, I, a_w) and
  // depends on a few basis species (D's row: 1 at its own column for a basis species; nu's
  // nonzeros, then I and a_w for the others), where the dense product (Eigen's GEMM, 11 % of a
  // column run with its packing) took (nb + 3)(nb + 2) per species. A flat list, each entry's
  // terms in species order and each term (a m) d, as the nested loops over species, D's columns
  // and A's rows summed it: the same bits, at about half the cost of those loops.
  void assemble_amd() {
    w.AMD.setZero();
    double* out = w.AMD.data();
    const double* m = w.m.data();
    for (const auto& t : terms.get()) out[t.at] += t.a * m[t.species] * t.d;
    const Eigen::Index ld = w.D.rows();
    const double* dI = w.D.data() + static_cast<Eigen::Index>(nb) * ld;  // column nb of D: d ln m / dI
    for (const auto& t : terms_i.get()) out[t.at] += t.a * m[t.species] * dI[t.species];
  }

  // Scaled residual F (and Jacobian w.J if `jac`).
  void residual(const Eigen::VectorXd& x, Eigen::VectorXd& F, bool jac) {
    species(x);
    const double W = x[iW];
    w.sums.noalias() = A.get() * w.m;
    if (jac) {
      assemble_amd();
      w.J.setZero();
    }
    // Charge (row 0) and component balances: W sum_i A_ji m_i = target_j.
    for (int j = 0; j < nb; ++j) {
      if (j == 0 && in.fixed_ph) {  // ln m_H + ln gamma_H = -pH ln 10
        F[0] = x[0] + kLn10 * w.lg[0] + kLn10 * *in.fixed_ph;
        if (jac) {
          w.J(0, 0) = 1.0;
          w.J(0, iI) = kLn10 * w.dlg[0];
        }
        continue;
      }
      double target = j == 0 ? in.charge : in.totals[j];
      double scale = std::abs(target);
      for (int k = 0; k < nc && j > 0; ++k) {
        const double c = sys.phase_nu(in.constraints[k].phase, j);
        target += c * x[iXi + k];
        scale = std::max(scale, std::abs(c * x[iXi + k]));
      }
      if (j == sys.electron) {
        electron_row(x, target, F, jac);
        continue;
      }
      // A component whose species all carry it with a positive coefficient is balanced in log form,
      // ln(W sum) - ln(target): well scaled over any number of orders of magnitude (a trace metal
      // that complexation hides), and the relative residual near the solution.
      if (j > 0 && positive.get()[j] && target > 0.0 && w.sums[j] > 0.0) {
        F[j] = std::log(W * w.sums[j]) - std::log(target);
        if (jac) {
          w.J.row(j).head(nb + 2) = w.AMD.row(j) / w.sums[j];
          w.J(j, iW) = 1.0 / W;
          for (int k = 0; k < nc; ++k) w.J(j, iXi + k) = -sys.phase_nu(in.constraints[k].phase, j) / target;
        }
        continue;
      }
      double abs_sum = 0.0;
      for (int i = 0; i < ns; ++i) abs_sum += std::abs(A.get()(j, i)) * w.m[i];
      const double sc = std::max({W * abs_sum, scale, 1e-30});
      F[j] = (W * w.sums[j] - target) / sc;
      if (jac) {
        w.J.row(j).head(nb + 2) = (W / sc) * w.AMD.row(j);
        w.J(j, iW) = w.sums[j] / sc;
        for (int k = 0; k < nc && j > 0; ++k) w.J(j, iXi + k) = -sys.phase_nu(in.constraints[k].phase, j) / sc;
      }
    }
    // Ionic strength.
    {
      const double sc = std::max(x[iI], 1e-12);
      F[iI] = (x[iI] - w.sums[nb + 1]) / sc;
      if (jac) {
        w.J.row(iI).head(nb + 2) = -w.AMD.row(nb + 1) / sc;
        w.J(iI, iI) += 1.0 / sc;
      }
    }
    // Water activity (Pitzer: the osmotic value held in this solve).
    if (pitzer) {
      F[iAw] = x[iAw] - w.pz_ln_aw;
      if (jac) w.J(iAw, iAw) = 1.0;
    } else {
      const double aw = std::max(1.0 - 0.017 * w.sums[nb + 2], 1e-3);
      F[iAw] = x[iAw] - std::log(aw);
      if (jac) {
        w.J.row(iAw).head(nb + 2) = (0.017 / aw) * w.AMD.row(nb + 2);
        w.J(iAw, iAw) += 1.0;
      }
    }
    // Water (H2O component).
    {
      double target = in.water_moles;
      for (int k = 0; k < nc; ++k) target += sys.phase_nu_w[in.constraints[k].phase] * x[iXi + k];
      const double sc = std::max(in.water_moles, 1e-30);
      F[iW] = (W * (1.0 / kWaterMolarMass + w.sums[nb]) - target) / sc;
      if (jac) {
        w.J.row(iW).head(nb + 2) = (W / sc) * w.AMD.row(nb);
        w.J(iW, iW) = (1.0 / kWaterMolarMass + w.sums[nb]) / sc;
        for (int k = 0; k < nc; ++k) w.J(iW, iXi + k) = -sys.phase_nu_w[in.constraints[k].phase] / sc;
      }
    }
    // Phase constraints.
    for (int k = 0; k < nc; ++k) {
      const int p = in.constraints[k].phase;
      double f = sys.phase_nu_w[p] * x[iAw] - kLn10 * (st.cond.phase_log_k[p] + in.constraints[k].log10_target);
      if (jac) w.J(iXi + k, iI) -= kLn10 * st.cond.phase_dlog_k[p];
      for (int j = 0; j < nb; ++j) {
        const double v = sys.phase_nu(p, j);
        if (v == 0.0) continue;
        f += v * (x[j] + kLn10 * w.lg[j]);
        if (jac) {
          w.J(iXi + k, j) += v;
          w.J(iXi + k, iI) += v * kLn10 * w.dlg[j];
        }
      }
      if (jac) w.J(iXi + k, iAw) += sys.phase_nu_w[p];
      F[iXi + k] = f;
    }
  }

  // The e- balance (redox): W (P - N) = target, with P and N the electrons carried by the reduced
  // (nu_e > 0: H2, CH4, ...) and the oxidised (nu_e < 0: O2, Fe+3, ...) species, written as the log
  // ratio  F = ln(W P + t-) - ln(W N + t+),  target = t+ - t-. Both sides are positive and move in
  // opposite directions with ln a(e-), so Newton crosses the tens of pe units between a crude start
  // and the solution in steps of the step limit (a linear row of exponentials moves by ~1/nu per step).
  // Electrons held by the reduced species (P) and missing in the oxidised ones (N), per kg (mol).
  void electron_sides(double& P, double& N) const {
    P = N = 0.0;
    for (int i = 0; i < ns; ++i) {
      const double a = A.get()(sys.electron, i) * w.m[i];
      (a > 0.0 ? P : N) += std::abs(a);
    }
  }

  void electron_row(const Eigen::VectorXd& x, double target, Eigen::VectorXd& F, bool jac) {
    const int e = sys.electron;
    const double W = x[iW];
    double P, N;
    electron_sides(P, N);
    const double tp = std::max(target, 0.0), tn = std::max(-target, 0.0);
    const double lp = W * P + tn, ln = W * N + tp;
    F[e] = std::log(lp) - std::log(ln);
    if (!jac) return;
    w.J.row(e).setZero();
    for (int i = 0; i < ns; ++i) {
      const double a = A.get()(e, i) * w.m[i];
      if (a == 0.0) continue;
      // d(A_ei m_i)/dx = A_ei m_i D_i (P collects a > 0, N collects -a for a < 0).
      const double f = a > 0.0 ? W / lp : W / ln;  // d ln(lp) = W dP/lp; -d ln(ln) = -W dN/ln = W d(a)/ln
      w.J.row(e).head(nb + 2) += (f * a) * w.D.row(i);
    }
    w.J(e, iW) = P / lp - N / ln;
    for (int k = 0; k < nc; ++k) {
      const double c = sys.phase_nu(in.constraints[k].phase, e);
      w.J(e, iXi + k) = target >= 0.0 ? -c / ln : -c / lp;  // t+ = target, or t- = -target
    }
  }

  // Crude start: H+ at 1e-7, constrained components from their constraint, the others from their
  // totals, then a few Gauss-Seidel sweeps of one-dimensional mass balances and a bisection of the
  // charge balance on ln m_H+.
  void cold_start(Eigen::VectorXd& x) {
    x = Eigen::VectorXd::Zero(n);
    if (x.size() == 0) return;
    x[0] = std::log(1e-7);
    x[iW] = in.water_moles * kWaterMolarMass;
    std::vector<int> fixed_by(nb, -1);
    std::vector<int> corder(nc);
    for (int k = 0; k < nc; ++k) corder[k] = k;
    auto candidates = [&](int k) {
      int c = 0;
      for (int j = 1; j < nb; ++j) c += sys.phase_nu(in.constraints[k].phase, j) != 0.0;
      return c;
    };
    // Constraints with the fewest candidate components choose first.
    std::stable_sort(corder.begin(), corder.end(), [&](int a, int b) { return candidates(a) < candidates(b); });
    for (int k : corder) {
      const int p = in.constraints[k].phase;
      int best = -1;
      for (int j = 1; j < nb; ++j)
        if (sys.phase_nu(p, j) != 0.0 && fixed_by[j] < 0 &&
            (best < 0 || std::abs(sys.phase_nu(p, j)) > std::abs(sys.phase_nu(p, best))))
          best = j;
      if (best >= 0) fixed_by[best] = k;
    }
    double I0 = 0.0;
    for (int j = 1; j < nb; ++j) {
      x[j] = std::log(std::max(in.totals[j] / x[iW], 1e-20));
      I0 += 0.5 * sys.z[j] * sys.z[j] * std::exp(x[j]);
    }
    if (sys.electron >= 0) x[sys.electron] = -4.0 * kLn10;  // pe 4, PHREEQC's default start
    x[iI] = std::max(I0, 1e-7);
    auto from_constraints = [&]() {
      for (int j = 1; j < nb; ++j) {
        if (fixed_by[j] < 0) continue;
        const int k = fixed_by[j], p = in.constraints[k].phase;
        double f = sys.phase_nu_w[p] * x[iAw] - kLn10 * (st.cond.phase_log_k[p] + in.constraints[k].log10_target);
        for (int l = 0; l < nb; ++l)
          if (sys.phase_nu(p, l) != 0.0 && l != j) f += sys.phase_nu(p, l) * (x[l] + kLn10 * w.lg[l]);
        x[j] = std::clamp(-(f + sys.phase_nu(p, j) * kLn10 * w.lg[j]) / sys.phase_nu(p, j), kLnMin, kLnMax);
      }
    };
    auto balance_components = [&]() {
      for (int j = 1; j < nb; ++j) {
        if (fixed_by[j] >= 0 || in.totals[j] <= 0.0 || j == sys.electron) continue;
        for (int it = 0; it < 20; ++it) {  // 1-D Newton on ln m_j, the other basis species held
          species(x);
          double sum = 0.0, dsum = 0.0;
          for (int i = 0; i < ns; ++i) {
            const double v = sys.nu(i, j);
            if (v == 0.0) continue;
            sum += v * w.m[i];
            dsum += v * v * w.m[i];
          }
          const double g = std::log(std::max(sum, 1e-300)) - std::log(in.totals[j] / x[iW]);
          const double step = std::clamp(-g * sum / std::max(dsum, 1e-300), -kMaxStep, kMaxStep);
          x[j] = std::clamp(x[j] + step, kLnMin, kLnMax);
          if (std::abs(step) < 1e-6) break;
        }
      }
    };
    for (int sweep = 0; sweep < 8; ++sweep) {
      species(x);
      from_constraints();
      balance_components();
      // Charge balance on H+ by bisection in ln m_H (or the given pH).
      double lo = std::log(1e-15), hi = std::log(10.0);
      if (in.fixed_ph) lo = hi = -kLn10 * (*in.fixed_ph + w.lg[0]);
      for (int it = 0; it < (in.fixed_ph ? 1 : 60); ++it) {
        x[0] = 0.5 * (lo + hi);
        from_constraints();
        balance_components();
        from_constraints();
        species(x);
        double q = 0.0;
        for (int i = 0; i < ns; ++i) q += sys.z[i] * w.m[i];
        (q * x[iW] > in.charge ? hi : lo) = x[0];
      }
      double I = 0.0, sm = 0.0;
      for (int i = 0; i < ns; ++i) {
        I += 0.5 * sys.z[i] * sys.z[i] * w.m[i];
        sm += w.m[i];
      }
      x[iI] = std::clamp(I, 1e-12, 20.0);
      x[iAw] = std::log(std::clamp(1.0 - 0.017 * sm, 1e-3, 1.0));
    }
    // xi from the mass balance of the component each constraint fixes.
    species(x);
    for (int j = 1; j < nb; ++j) {
      if (fixed_by[j] < 0) continue;
      double sum = 0.0;
      for (int i = 0; i < ns; ++i) sum += sys.nu(i, j) * w.m[i];
      x[iXi + fixed_by[j]] = (x[iW] * sum - in.totals[j]) / sys.phase_nu(in.constraints[fixed_by[j]].phase, j);
    }
  }

  // -dF/dT (dT, dTw, dQ): the change of the scaled residual when the totals move, with the species
  // of the last species() call (at x). At F = 0 the scales' own change is second order.
  // Written into `rhs` (resized to the unknowns).
  void total_change(const Eigen::VectorXd& x, const Eigen::VectorXd& dT, double dTw, double dQ, Eigen::VectorXd& rhs) const {
    rhs.setZero(n);
    const double W = x[iW];
    for (int j = 0; j < nb; ++j) {
      if (j == 0 && in.fixed_ph) continue;
      double abs_sum = 0.0;
      for (int i = 0; i < ns; ++i) abs_sum += std::abs(A.get()(j, i)) * w.m[i];
      double scale = j == 0 ? std::abs(in.charge) : std::abs(in.totals[j]);
      double target = j == 0 ? in.charge : in.totals[j];
      for (int k = 0; k < nc && j > 0; ++k) {
        scale = std::max(scale, std::abs(sys.phase_nu(in.constraints[k].phase, j) * x[iXi + k]));
        target += sys.phase_nu(in.constraints[k].phase, j) * x[iXi + k];
      }
      if (j > 0 && positive.get()[static_cast<std::size_t>(j)] && target > 0.0 && w.sums[j] > 0.0) {
        rhs[j] = dT[j] / target;  // the log-form row
        continue;
      }
      if (j == sys.electron) {  // the log-ratio row: dF/dT = -1/(W N + t+) or -1/(W P + t-)
        double P, N;
        electron_sides(P, N);
        rhs[j] = dT[j] / (target >= 0.0 ? W * N + target : W * P - target);
        continue;
      }
      rhs[j] = (j == 0 ? dQ : dT[j]) / std::max({W * abs_sum, scale, 1e-30});
    }
    rhs[iW] = dTw / std::max(in.water_moles, 1e-30);
  }

  void to_state(const Eigen::VectorXd& x) {
    // The accepted Newton iterate is where the last residual was evaluated: its species are
    // reused (the same function of the same x, so the same bits) and only the phases' log K, if
    // that call left them out, are brought to x's ionic strength.
    if (species_current && species_x.size() == x.size() && species_x == x) {
      if (!species_phases) {
        update_log_k(sys, x[iI], st.cond, true);
        species_phases = true;
      }
    } else {
      species(x, true);
    }
    st.ln_m.resize(ns);
    for (int i = 0; i < ns; ++i) st.ln_m[i] = std::log(std::max(w.m[i], 1e-300));
    if (sys.electron >= 0) st.ln_m[sys.electron] = x[sys.electron];  // ln a(e-) = -pe ln 10
    st.log_gamma = w.lg;
    st.ionic_strength = x[iI];
    st.ln_aw = x[iAw];
    st.water_kg = x[iW];
    st.xi = x.tail(nc);
  }

  // Pitzer: ln gamma and ln a_w from the molalities at x; returns the largest change.
  double update_pitzer(const Eigen::VectorXd& x) {
    species(x);
    Eigen::VectorXd& lng = w.pz_new;
    lng.resize(ns);
    const double ln_aw = pitzer_activity(sys.pitzer, st.cond.pitzer, st.cond.a_phi, w.m.data(), lng.data());
    const double change = std::max((lng - w.pz_lng).lpNorm<Eigen::Infinity>(), std::abs(ln_aw - w.pz_ln_aw));
    w.pz_lng = lng;
    w.pz_ln_aw = ln_aw;
    species_current = false;  // lg = log K terms + pz_lng / ln 10 has changed
    return change;
  }

  void from_state(Eigen::VectorXd& x) const {
    x.resize(n);
    x.head(nb) = st.ln_m.head(nb);
    x[iI] = st.ionic_strength;
    x[iAw] = st.ln_aw;
    x[iW] = st.water_kg;
    for (int k = 0; k < nc; ++k) x[iXi + k] = k < st.xi.size() ? st.xi[k] : 0.0;
  }

  // Damped Newton; returns the iterations or -1.
  int solve(Eigen::VectorXd& x) {
    Eigen::VectorXd& F = w.F;
    residual(x, F, true);
    if (F.lpNorm<Eigen::Infinity>() < kTol) return 0;
    for (int it = 1; it <= kMaxIter; ++it) {
      w.lu.compute(w.J);
      w.dx = -F;
      w.lu.solve_in_place(w.dx);
      if (!w.dx.allFinite()) return -1;
      double lim = 1.0;
      for (int j = 0; j < nb; ++j) lim = std::min(lim, kMaxStep / std::max(std::abs(w.dx[j]), 1e-300));
      if (x[iI] + lim * w.dx[iI] <= 0.0) lim = std::min(lim, 0.5 * x[iI] / std::abs(w.dx[iI]));
      if (x[iW] + lim * w.dx[iW] <= 0.0) lim = std::min(lim, 0.5 * x[iW] / std::abs(w.dx[iW]));
      const double f0 = F.squaredNorm();
      double t = lim;
      // Full steps near the solution (quadratic convergence); backtracking otherwise. The first
      // trial also assembles the Jacobian, which is then the next iteration's when it is accepted.
      bool have_jac = false;
      for (int ls = 0; ls < 12; ++ls) {
        w.xn = x + t * w.dx;
        residual(w.xn, w.Fn, ls == 0);
        have_jac = ls == 0;
        if (w.Fn.allFinite() && (w.Fn.squaredNorm() < (1.0 - 1e-4 * t) * f0 || w.Fn.lpNorm<Eigen::Infinity>() < kTol))
          break;
        t *= 0.5;
      }
      x = w.xn;
      F = w.Fn;
      const double fmax = F.lpNorm<Eigen::Infinity>();
      if (fmax < kTol) return it;
      if (!have_jac) residual(x, F, true);
      if ((t * w.dx).head(nb + 2).lpNorm<Eigen::Infinity>() < 1e-15 && fmax < 1e-9) return it;
    }
    return -1;
  }
};

}  // namespace

namespace {
// A mineral held at equilibrium whose components are absent (pure water + calcite) has no good crude
// start. Each such mineral's dissolved amount xi is found first by bisection in log xi on its
// saturation index (monotone: SI rises with the amount dissolved), solving the solution with the
// mineral dissolved and its constraint dropped (the other absent minerals at their amounts so far);
// that state starts the full Newton problem. Returns false when no constraint is of that kind.
bool start_from_dissolved_minerals(const ChemicalSystem& sys, const SpeciationInput& in, Newton& nw, Eigen::VectorXd& x) {
  const int nb = sys.n_basis(), nc = static_cast<int>(in.constraints.size());
  std::vector<char> absent(static_cast<std::size_t>(nc), 0);
  bool any = false;
  for (int k = 0; k < nc; ++k) {
    const int p = in.constraints[k].phase;
    const std::string& name = sys.phase[p];
    if (name.size() > 3 && name.compare(name.size() - 3, 3, "(g)") == 0) continue;  // a gas
    for (int j = 1; j < nb; ++j)
      if (sys.phase_nu(p, j) > 0.0 && in.totals[j] < 1e-20) absent[static_cast<std::size_t>(k)] = 1;
    any = any || absent[static_cast<std::size_t>(k)];
  }
  if (!any) return false;
  std::vector<double> xi(static_cast<std::size_t>(nc), 0.0);
  std::vector<int> kept;
  SpeciationInput pre = in;
  pre.constraints.clear();
  for (int k = 0; k < nc; ++k)
    if (!absent[static_cast<std::size_t>(k)]) {
      pre.constraints.push_back(in.constraints[k]);
      kept.push_back(k);
    }
  const double kg = in.water_moles * kWaterMolarMass;
  AqueousState ps;
  auto solve_with = [&](void) {
    pre.totals = in.totals;
    pre.water_moles = in.water_moles;
    for (int k = 0; k < nc; ++k) {
      if (!absent[static_cast<std::size_t>(k)]) continue;
      const int p = in.constraints[k].phase;
      pre.totals += sys.phase_nu.row(p).transpose() * xi[static_cast<std::size_t>(k)];
      pre.water_moles += sys.phase_nu_w[p] * xi[static_cast<std::size_t>(k)];
    }
    for (int j = 1; j < nb; ++j)
      if (pre.totals[j] <= 0.0) return false;
    try {
      speciate(sys, pre, ps);
    } catch (const ModelError&) {
      ps.valid = false;
      return false;
    }
    return true;
  };
  for (int k = 0; k < nc; ++k) {
    if (!absent[static_cast<std::size_t>(k)]) continue;
    const int p = in.constraints[k].phase;
    double lo = std::log10(1e-25 * kg), hi = std::log10(10.0 * kg);
    for (int it = 0; it < 60 && hi - lo > 1e-3; ++it) {
      const double mid = 0.5 * (lo + hi);
      xi[static_cast<std::size_t>(k)] = std::pow(10.0, mid);
      const bool ok = solve_with();
      const double si = ok ? saturation_indices(sys, ps)[p] - in.constraints[k].log10_target : 1.0;
      (si > 0.0 ? hi : lo) = mid;
    }
    xi[static_cast<std::size_t>(k)] = std::pow(10.0, lo);
  }
  if (!solve_with()) return false;
  if (nw.pitzer) {  // that solution's activities start the outer iteration
    nw.w.pz_lng = ps.work.pz_lng;
    nw.w.pz_ln_aw = ps.work.pz_ln_aw;
  }
  x.resize(nw.n);
  x.head(nb) = ps.ln_m.head(nb);
  x[nw.iI] = ps.ionic_strength;
  x[nw.iAw] = ps.ln_aw;
  x[nw.iW] = ps.water_kg;
  for (int k = 0; k < nc; ++k) x[nw.iXi + k] = xi[static_cast<std::size_t>(k)];
  for (std::size_t q = 0; q < kept.size(); ++q) x[nw.iXi + kept[q]] = ps.xi[static_cast<Eigen::Index>(q)];
  return true;
}
}  // namespace

namespace {
/// One speciation attempt (warm, dissolved-mineral or crude start, then the crude start again);
/// false when Newton does not converge (st.valid is then false).
bool speciate_once(const ChemicalSystem& sys, const SpeciationInput& in, AqueousState& st) {
  if (in.totals.size() != sys.n_basis())
    throw ModelError(fmt::format("speciation: {} totals given for {} components", in.totals.size(), sys.n_basis()));
  const bool warm = st.valid && st.ln_m.size() == static_cast<Eigen::Index>(sys.species.size()) &&
                    st.xi.size() == static_cast<Eigen::Index>(in.constraints.size());
  if (st.cond.temperature != in.temperature || st.cond.pressure != in.pressure ||
      st.cond.log_k0.size() != static_cast<Eigen::Index>(sys.species.size()))
    evaluate_conditions(sys, in.temperature, in.pressure, st.cond);
  // The stored Jacobian belongs to the previous solve only if it has this problem's size; Newton's
  // constructor resizes the workspace (uninitialised) otherwise, so decide before it runs. (A
  // predictor on a freshly resized matrix read uninitialised memory: results then depended on
  // the heap, e.g. on which thread speciated a cell.)
  const Eigen::Index n_unknowns = sys.n_basis() + 3 + static_cast<Eigen::Index>(in.constraints.size());
  const bool have_jacobian = warm && st.work.J.rows() == n_unknowns && st.work.J.cols() == n_unknowns;
  Newton nw(sys, in, st);
  Eigen::VectorXd& x = nw.w.x;
  bool dissolved_start = false;
  if (warm) {
    nw.from_state(x);
    // Predictor: the first-order response of the previous state to the change of the totals, with
    // that state's Jacobian (what a right-hand side of the kinetics needs: 1-2 iterations fewer).
    if (have_jacobian && st.solved_totals.size() == in.totals.size()) {
      // In the scratch's vectors (dx is Newton's step, which its solve writes before it reads it).
      Eigen::VectorXd& dT = nw.scratch.predictor_dT;
      dT = in.totals - st.solved_totals;
      const double dTw = in.water_moles - st.solved_water, dQ = in.charge - st.solved_charge;
      if (dT.lpNorm<Eigen::Infinity>() > 0.0 || dTw != 0.0 || dQ != 0.0) {
        nw.w.lu.compute(st.work.J);
        Eigen::VectorXd& dx = nw.w.dx;
        nw.total_change(x, dT, dTw, dQ, dx);
        nw.w.lu.solve_in_place(dx);
        const double big = dx.head(nw.nb).lpNorm<Eigen::Infinity>();
        if (dx.allFinite() && big < 1.0 && x[nw.iI] + dx[nw.iI] > 0.0 && x[nw.iW] + dx[nw.iW] > 0.0) x += dx;
      }
    }
  } else if (!(dissolved_start = start_from_dissolved_minerals(sys, in, nw, x))) {
    nw.cold_start(x);
  }
  // Newton, and under the Pitzer model the outer iteration on ln gamma and ln a_w around it.
  auto solve_model = [&]() {
    int it = nw.solve(x);
    if (!nw.pitzer || it < 0) return it;
    for (int k = 1; k <= kPitzerMaxIter; ++k) {
      if (nw.update_pitzer(x) < kPitzerTol) return it;
      const int more = nw.solve(x);
      if (more < 0) return -1;
      it += more;
    }
    return -1;
  };
  int it = solve_model();
  if (it < 0 && (warm || dissolved_start)) {  // a start that fails gets the crude one
    nw.cold_start(x);
    it = solve_model();
  }
  if (it < 0) {
    st.valid = false;
    return false;
  }
  nw.to_state(x);
  st.iterations = it;
  st.valid = true;
  st.solved_totals = in.totals;
  st.solved_water = in.water_moles;
  st.solved_charge = in.charge;
  return true;
}

}  // namespace

void speciate(const ChemicalSystem& sys, const SpeciationInput& in, AqueousState& st) {
  if (speciate_once(sys, in, st)) return;
  // Continuation in temperature: a state that no start reaches at T (llnl.dat, CO2-saturated
  // brine with Fe(3) among the components at 70-90 C: the crude start puts the hydrolysed Fe far
  // from its solution and Newton wanders) is reached from 25 C in steps of at most 5 K, each
  // warm-started from the last. Only on failure, so converging solves cost nothing extra.
  constexpr double kFrom = 298.15, kStep = 5.0;
  if (in.temperature > kFrom + kStep) {
    SpeciationInput path_in = in;
    AqueousState path;
    path_in.temperature = kFrom;
    bool ok = speciate_once(sys, path_in, path);
    const int n = static_cast<int>(std::ceil((in.temperature - kFrom) / kStep));
    for (int k = 1; ok && k <= n; ++k) {
      path_in.temperature = k == n ? in.temperature : kFrom + k * (in.temperature - kFrom) / n;
      evaluate_conditions(sys, path_in.temperature, path_in.pressure, path.cond);
      ok = speciate_once(sys, path_in, path);
    }
    if (ok) {
      st = std::move(path);
      return;
    }
  }
  std::vector<std::string> comps(sys.basis.begin() + 1, sys.basis.end());
  throw ModelError(fmt::format("speciation did not converge (T = {:.2f} K, P = {:.4g} Pa, components {}); "
                               "check that the totals are positive and the constraints compatible",
                               in.temperature, in.pressure, join(comps, ", ")));
}

void perturbed_state(const ChemicalSystem& sys, const SpeciationInput& in, const AqueousState& st,
                     const Eigen::VectorXd& dT, double dTw, double eps, AqueousState& out) {
  out = st;
  Newton nw(sys, in, out);
  Eigen::VectorXd x;
  nw.from_state(x);
  nw.residual(x, nw.w.F, true);
  Eigen::VectorXd rhs;
  nw.total_change(x, dT, dTw, 0.0, rhs);
  nw.w.lu.compute(out.work.J);
  const Eigen::VectorXd dx = nw.w.lu.solve(rhs);
  x += eps * dx;
  nw.to_state(x);
}

void floor_totals(const ChemicalSystem& sys, Eigen::VectorXd& totals) {
  for (int j = 1; j < totals.size(); ++j)
    if (j != sys.electron) totals[j] = std::max(totals[j], kTraceTotal);
}

void scale_state(AqueousState& st, double f) {
  st.water_kg *= f;
  st.xi *= f;
  st.solved_totals *= f;
  st.solved_water *= f;
  st.solved_charge *= f;
  st.work.J.resize(0, 0);
}

void speciate_cells(const ChemicalSystem& sys, const std::vector<SpeciationInput>& in, std::vector<AqueousState>& st) {
  const long n = static_cast<long>(in.size());
  st.resize(in.size());
  std::vector<std::string> errors(in.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (long c = 0; c < n; ++c) {
    try {
      speciate(sys, in[static_cast<std::size_t>(c)], st[static_cast<std::size_t>(c)]);
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(c)] = e.what();
    }
  }
  for (std::size_t c = 0; c < errors.size(); ++c)
    if (!errors[c].empty()) throw ModelError(fmt::format("cell {}: {}", c, errors[c]));
}

}  // namespace rd::chem
