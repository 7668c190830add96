#include "chem/transport.hpp"
#include "common/constants.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include "chem/brine.hpp"
#include "common/archive.hpp"
#include "common/error.hpp"

namespace rd::chem {

namespace {
}

double TransportTotals::relative_error() const {
  double worst = 0;
  for (int j = 1; j < stored.size(); ++j) {
    const double f = floored.size() == stored.size() ? floored[j] : 0.0;
    const double scale = std::max({std::abs(stored0[j]), std::abs(in[j]), std::abs(stored[j]), 1e-300});
    worst = std::max(worst, std::abs(stored[j] - stored0[j] - in[j] + out[j] - reacted[j] - f) / scale);
  }
  return worst;
}

TransportGraph chain_graph(int n, double dx, double w, double dt, double alpha, double de, bool correct) {
  if (n < 1 || !(dx > 0) || !(w > 0) || !(dt > 0) || alpha < 0 || de < 0)
    throw InputError(fmt::format("a chain needs cells >= 1 and positive length, water and time per shift (got {}, {}, {}, {})", n, dx, w, dt));
  TransportGraph g;
  const double q = w / dt, v = dx / dt;
  const double dl = alpha * (correct ? 1.0 + 1.0 / n : 1.0) * v + de;
  const double e = dl * w / (dx * dx);
  for (int i = 0; i + 1 < n; ++i) {
    g.a.push_back(i);
    g.b.push_back(i + 1);
  }
  g.flow = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(g.a.size()), q);
  g.exchange = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(g.a.size()), e);
  g.inflow = {{0, q}};
  g.outflow = {{n - 1, q}};
  g.inlet_exchange = {{0, e}};
  return g;
}

ReactiveTransport::ReactiveTransport(const TransportProblem& problem) : p_(problem) {
  if (!p_.sys) throw ModelError("reactive transport: no chemical system");
  const auto& g = p_.graph;
  const std::size_t nc = p_.cells.size();
  if (nc == 0) throw InputError("reactive transport: no cells");
  if (g.a.size() != g.b.size() || static_cast<std::size_t>(g.flow.size()) != g.a.size() ||
      static_cast<std::size_t>(g.exchange.size()) != g.a.size())
    throw ModelError("reactive transport: the connection arrays differ in length");
  if (!g.flow.allFinite() || !g.exchange.allFinite())
    throw ModelError("reactive transport: a connection's flow or exchange rate is not finite");
  for (std::size_t c = 0; c < g.a.size(); ++c)
    if (g.a[c] < 0 || g.b[c] < 0 || static_cast<std::size_t>(g.a[c]) >= nc || static_cast<std::size_t>(g.b[c]) >= nc)
      throw ModelError(fmt::format("reactive transport: connection {} joins cells outside 0..{}", c, nc - 1));
  // The cells are independent (each its own problem, solution and warm start; CVODE is leased per
  // advance from the thread's pool, batch.cpp): made on the team. An error is the first cell's in
  // cell order, whatever the thread count.
  cells_.resize(nc);
  std::vector<std::exception_ptr> failed(nc);
  const auto ncl = static_cast<long>(nc);
#pragma omp parallel for schedule(dynamic, 64)
  for (long i = 0; i < ncl; ++i) {
    try {
      cells_[static_cast<std::size_t>(i)] = std::make_unique<KineticCell>(p_.cells[static_cast<std::size_t>(i)]);
    } catch (...) {
      failed[static_cast<std::size_t>(i)] = std::current_exception();
    }
  }
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  reacted_.assign(nc, Eigen::VectorXd());
  for (std::size_t i = 0; i < nc; ++i) reacted_[i] = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p_.cells[i].reactions.size()));
  const int nb = p_.sys->n_basis();
  boundary_per_kg_.resize(nb + 3);
  boundary_per_kg_.head(nb) = p_.boundary.totals;
  boundary_per_kg_[nb] = p_.boundary.water_moles;
  boundary_per_kg_[nb + 1] = p_.boundary.charge;
  boundary_per_kg_[nb + 2] = p_.boundary_water_kg;
  boundary_per_kg_ /= p_.boundary_water_kg;
  effluent_ = Eigen::VectorXd::Zero(nb + 3);
  water_.resize(nc);
  for (std::size_t i = 0; i < nc; ++i)
    water_[i] = p_.cells[i].reactions.empty() ? cells_[i]->solution().water_moles / kWaterMolesPerKg : cells_[i]->state().water_kg;
  bal_.in = bal_.out = bal_.reacted = bal_.floored = Eigen::VectorXd::Zero(nb);
  bal_.stored0 = Eigen::VectorXd::Zero(nb);
  for (std::size_t i = 0; i < nc; ++i) bal_.stored0 += cells_[i]->solution().totals;
  bal_.stored = bal_.stored0;
}

// The backward-Euler matrix is solved by BiCGSTAB preconditioned by an incomplete LU with
// threshold (Eigen's IncompleteLUT, Saad 1994, Numer. Linear Algebra Appl. 1, 387), from the
// cells' concentrations at the start of the step. The matrix is a diagonally dominant M-matrix
// (per row, W/dt + outflow + exchange against the same outflow + exchange off the diagonal, the
// network's flow being divergence-free); on the paper sample's 48,606 pores the iteration reaches
// kTransportTolerance in 5-6 iterations (a Jacobi preconditioner needed 400-700: the pore volumes
// span orders of magnitude). A sparse LU (Eigen's SparseLU, COLAMD) was the solver before: the
// fill of a 3-D network made each factorisation take 9.1 s there (KLU 8.1 s), and the coupler
// refactorises at every coupled step (the flow follows the cement). It stays as the fallback, per
// component, where the iteration does not reach kTransportTolerance.
constexpr double kTransportTolerance = 1e-13;  // true residual over the right-hand side, 1-norms: below the 1e-12 mass-balance checks
constexpr int kTransportRestarts = 3;

struct ReactiveTransport::Implicit {
  double dt = 0;
  std::vector<double> water;  // kg per cell, the carrier the matrix was built with
  Eigen::SparseMatrix<double> a;
  Eigen::BiCGSTAB<Eigen::SparseMatrix<double>, Eigen::IncompleteLUT<double>> iterative;
  std::unique_ptr<Eigen::SparseLU<Eigen::SparseMatrix<double>>> lu;  // the fallback, factorised when first needed
};

ReactiveTransport::~ReactiveTransport() = default;

// The backward-Euler matrix for step dt with the carrier water `water` (kg per cell), factorised.
void ReactiveTransport::factorise(double dt, const std::vector<double>& water) {
  const auto& g = p_.graph;
  const std::size_t nc = cells_.size();
  const auto n = static_cast<Eigen::Index>(nc);
  implicit_ = std::make_unique<Implicit>();
  implicit_->dt = dt;
  implicit_->water = water;
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t i = 0; i < nc; ++i) t.emplace_back(static_cast<int>(i), static_cast<int>(i), water[i] / dt);
  for (std::size_t c = 0; c < g.a.size(); ++c) {
    const double f = g.flow[static_cast<Eigen::Index>(c)], e = g.exchange[static_cast<Eigen::Index>(c)];
    const int from = f > 0 ? g.a[c] : g.b[c], to = f > 0 ? g.b[c] : g.a[c];
    if (f != 0) {
      t.emplace_back(from, from, std::abs(f));
      t.emplace_back(to, from, -std::abs(f));
    }
    if (e > 0) {
      t.emplace_back(g.a[c], g.a[c], e);
      t.emplace_back(g.b[c], g.b[c], e);
      t.emplace_back(g.a[c], g.b[c], -e);
      t.emplace_back(g.b[c], g.a[c], -e);
    }
  }
  for (const auto& [c, r] : g.outflow) t.emplace_back(c, c, r);
  for (const auto& [c, e] : g.inlet_exchange) t.emplace_back(c, c, e);
  Eigen::SparseMatrix<double>& A = implicit_->a;
  A.resize(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  for (std::size_t i = 0; i < nc; ++i)
    if (!(water[i] > 0)) throw ModelError(fmt::format("reactive transport: cell {} holds no water ({} kg)", i, water[i]));
  implicit_->iterative.setTolerance(0.1 * kTransportTolerance);  // its own estimate, in the 2-norm
  implicit_->iterative.compute(A);
}

void ReactiveTransport::transport_implicit(double dt) {
  const auto& g = p_.graph;
  const std::size_t nc = cells_.size();
  const int nb = p_.sys->n_basis();
  const auto n = static_cast<Eigen::Index>(nc);
  // The matrix is kept while dt stays (with the water it was built with: part of the state).
  if (!implicit_ || implicit_->dt != dt) factorise(dt, water_);
  const auto& W = implicit_->water;
  const int nq = nb + 2;  // components, H2O component, charge (the carrier water stays)
  Eigen::MatrixXd rhs(n, nq);
  for (std::size_t i = 0; i < nc; ++i) rhs.row(static_cast<Eigen::Index>(i)) = amounts(i).head(nq).transpose() / dt;
  const Eigen::VectorXd cb = boundary_per_kg_.head(nq);
  double qin = 0;
  for (const auto& [c, r] : g.inflow) {
    rhs.row(c) += r * cb.transpose();
    qin += r;
  }
  for (const auto& [c, e] : g.inlet_exchange) rhs.row(c) += e * cb.transpose();
  Eigen::MatrixXd conc(n, nq);  // from the concentrations at the start of the step
  for (std::size_t i = 0; i < nc; ++i) conc.row(static_cast<Eigen::Index>(i)) = rhs.row(static_cast<Eigen::Index>(i)) * (dt / W[i]);
  for (int q = 0; q < nq; ++q) {
    // BiCGSTAB's own error estimate is its recursively updated residual, which can drift from the
    // true one: on a field spanning three decades (a component at the trace floor in pores of
    // very different water) it reported 1e-15 while the true residual broke the balance by 1.3 %.
    // So the true residual is checked in the 1-norm, which bounds the balance error (|sum r| <=
    // |r|_1), and the iteration restarted from its result, at most kTransportRestarts times.
    const Eigen::VectorXd b = rhs.col(q);
    const double b1 = b.lpNorm<1>();
    Eigen::VectorXd x = conc.col(q);
    bool ok = false;
    for (int round = 0; round <= kTransportRestarts && !ok; ++round) {
      x = implicit_->iterative.solveWithGuess(b, x);
      ok = x.allFinite() && (b - implicit_->a * x).lpNorm<1>() <= kTransportTolerance * b1;
    }
    if (ok) {
      conc.col(q) = x;
      continue;
    }
    auto& lu = implicit_->lu;
    if (!lu) {
      lu = std::make_unique<Eigen::SparseLU<Eigen::SparseMatrix<double>>>(implicit_->a);
      if (lu->info() != Eigen::Success)
        throw ModelError(fmt::format("reactive transport: the implicit transport matrix could not be factorised ({})", lu->lastErrorMessage()));
    }
    conc.col(q) = lu->solve(b);
    if (lu->info() != Eigen::Success) throw ModelError("reactive transport: the implicit transport solve failed");
  }
  Eigen::VectorXd out = Eigen::VectorXd::Zero(nq);
  double qout = 0;
  for (const auto& [c, r] : g.outflow) {
    out += r * dt * conc.row(c).transpose();
    qout += r;
  }
  Eigen::VectorXd in = qin * dt * cb;
  for (const auto& [c, e] : g.inlet_exchange) in += e * dt * (cb - conc.row(c).transpose());
  bal_.in += in.head(nb);
  bal_.out += out.head(nb);
  water_in_ += qin * dt;
  if (qout > 0) {
    effluent_.head(nq) = out / (qout * dt);
    effluent_[nq] = 1.0;
  }
  nadv_ = ndisp_ = 1;
  for (std::size_t i = 0; i < nc; ++i) {
    const Eigen::VectorXd u = W[i] * conc.row(static_cast<Eigen::Index>(i)).transpose();
    Eigen::VectorXd tot = u.head(nb);
    floor_totals(*p_.sys, tot);
    bal_.floored += tot - u.head(nb);
    cells_[i]->set_solution(tot, u[nb], u[nb + 1]);
    water_[i] = W[i];
  }
}

Eigen::VectorXd ReactiveTransport::amounts(std::size_t i) const {
  const SpeciationInput& s = cells_[i]->solution();
  const int nb = p_.sys->n_basis();
  Eigen::VectorXd u(nb + 3);
  u.head(nb) = s.totals;
  u[nb] = s.water_moles;
  u[nb + 1] = s.charge;
  u[nb + 2] = water_[i];
  return u;
}

BatchStats ReactiveTransport::stats() const {
  BatchStats s;
  for (const auto& c : cells_) s += c->stats();
  return s;
}

double ReactiveTransport::outflow_water_rate() const {
  double q = 0;
  for (const auto& [c, r] : p_.graph.outflow) q += r;
  return q;
}

double ReactiveTransport::water_stored_kg() const {
  double w = 0;
  for (double x : water_) w += x;
  return w;
}

void ReactiveTransport::transport(double dt) {
  if (p_.graph.implicit) {
    transport_implicit(dt);
    return;
  }
  const auto& g = p_.graph;
  const std::size_t nc = cells_.size();
  const int nb = p_.sys->n_basis();
  std::vector<Eigen::VectorXd> u(nc);
  for (std::size_t i = 0; i < nc; ++i) u[i] = amounts(i);
  auto water_kg = [&](std::size_t i) { return u[i][nb + 2]; };

  // Advection: Courant number <= 1 per sub-step (1e-3 slack: a cell whose water changed by the
  // reactions by less than that still takes one exact shift).
  std::vector<double> out(nc, 0.0);
  for (std::size_t c = 0; c < g.a.size(); ++c) out[static_cast<std::size_t>(g.flow[static_cast<Eigen::Index>(c)] > 0 ? g.a[c] : g.b[c])] += std::abs(g.flow[static_cast<Eigen::Index>(c)]);
  for (const auto& [c, r] : g.outflow) out[static_cast<std::size_t>(c)] += r;
  double courant = 0;
  for (std::size_t i = 0; i < nc; ++i) courant = std::max(courant, out[i] * dt / water_kg(i));
  nadv_ = courant > 0 ? std::max(1, static_cast<int>(std::ceil(courant - 1e-3))) : 0;
  Eigen::VectorXd eff = Eigen::VectorXd::Zero(nb + 3);
  std::vector<Eigen::VectorXd> du(nc, Eigen::VectorXd::Zero(nb + 3));
  for (int s = 0; s < nadv_; ++s) {
    const double h = dt / nadv_;
    for (auto& d : du) d.setZero();
    for (std::size_t c = 0; c < g.a.size(); ++c) {
      const double f = g.flow[static_cast<Eigen::Index>(c)];
      if (f == 0) continue;
      const auto from = static_cast<std::size_t>(f > 0 ? g.a[c] : g.b[c]), to = static_cast<std::size_t>(f > 0 ? g.b[c] : g.a[c]);
      const Eigen::VectorXd m = (std::abs(f) * h / water_kg(from)) * u[from];
      du[from] -= m;
      du[to] += m;
    }
    for (const auto& [c, r] : g.inflow) {
      const Eigen::VectorXd m = r * h * boundary_per_kg_;
      du[static_cast<std::size_t>(c)] += m;
      bal_.in += m.head(nb);
      water_in_ += r * h;
    }
    for (const auto& [c, r] : g.outflow) {
      const Eigen::VectorXd m = (r * h / water_kg(static_cast<std::size_t>(c))) * u[static_cast<std::size_t>(c)];
      du[static_cast<std::size_t>(c)] -= m;
      bal_.out += m.head(nb);
      eff += m;
    }
    for (std::size_t i = 0; i < nc; ++i) u[i] += du[i];
  }
  if (eff[nb + 2] > 0) effluent_ = eff / eff[nb + 2];

  // Dispersion / diffusion: sum e h / W <= 1/3 per cell and sub-step.
  std::vector<double> ex(nc, 0.0);
  for (std::size_t c = 0; c < g.a.size(); ++c) {
    ex[static_cast<std::size_t>(g.a[c])] += g.exchange[static_cast<Eigen::Index>(c)];
    ex[static_cast<std::size_t>(g.b[c])] += g.exchange[static_cast<Eigen::Index>(c)];
  }
  for (const auto& [c, e] : g.inlet_exchange) ex[static_cast<std::size_t>(c)] += e;
  double mix = 0;
  for (std::size_t i = 0; i < nc; ++i) mix = std::max(mix, ex[i] * dt / water_kg(i));
  ndisp_ = mix > 0 ? static_cast<int>(std::ceil(3.0 * mix)) : 0;
  for (int s = 0; s < ndisp_; ++s) {
    const double h = dt / ndisp_;
    for (auto& d : du) d.setZero();
    for (std::size_t c = 0; c < g.a.size(); ++c) {
      const double e = g.exchange[static_cast<Eigen::Index>(c)];
      if (e <= 0) continue;
      const auto a = static_cast<std::size_t>(g.a[c]), b = static_cast<std::size_t>(g.b[c]);
      // Exchange of water masses e h in both directions: the water stays, the solutes mix.
      Eigen::VectorXd m = e * h * (u[b] / water_kg(b) - u[a] / water_kg(a));
      m[nb + 2] = 0;
      du[a] += m;
      du[b] -= m;
    }
    for (const auto& [c, e] : g.inlet_exchange) {
      const auto i = static_cast<std::size_t>(c);
      Eigen::VectorXd m = e * h * (boundary_per_kg_ - u[i] / water_kg(i));
      m[nb + 2] = 0;
      du[i] += m;
      bal_.in += m.head(nb);
    }
    for (std::size_t i = 0; i < nc; ++i) u[i] += du[i];
  }
  for (std::size_t i = 0; i < nc; ++i) {
    Eigen::VectorXd tot = u[i].head(nb);
    floor_totals(*p_.sys, tot);
    bal_.floored += tot - u[i].head(nb);
    cells_[i]->set_solution(tot, u[i][nb], u[i][nb + 1]);
    water_[i] = u[i][nb + 2];
  }
}

const std::vector<std::string>& split_names() {
  static const std::vector<std::string> names{"lie", "strang", "source"};
  return names;
}

void ReactiveTransport::step(double dt, Split split) {
  if (!(dt > 0)) throw ModelError(fmt::format("reactive transport: step {} s is not positive", dt));
  switch (split) {
    case Split::strang:
      react(0.5 * dt);
      transport(dt);
      react(0.5 * dt);
      break;
    case Split::lie:
      transport(dt);
      react(dt);
      break;
    case Split::source: {
      // Each reacting cell's amounts before the transport; after it, the difference over dt is the
      // cell's source and the cell goes back to where it was, to react and receive it together.
      const std::size_t nc = cells_.size();
      const int nb = p_.sys->n_basis();
      std::vector<Eigen::VectorXd> before(nc), sources(nc);
      for (std::size_t i = 0; i < nc; ++i)
        if (!p_.cells[i].reactions.empty()) before[i] = amounts(i).head(nb + 2);
      transport(dt);
      for (std::size_t i = 0; i < nc; ++i) {
        if (before[i].size() == 0) continue;
        sources[i] = (amounts(i).head(nb + 2) - before[i]) / dt;
        cells_[i]->set_solution(before[i].head(nb), before[i][nb], before[i][nb + 1]);
      }
      react(dt, &sources);
      break;
    }
  }
  t_ += dt;
}

namespace {
// A list of (cell, rate) as two lists (a std::pair is not trivially copyable).
template <class A, class L> void io_cell_rates(A& a, const std::string& name, L& list) {
  std::vector<int> cell;
  std::vector<double> rate;
  if constexpr (!A::reading)
    for (const auto& [c, r] : list) {
      cell.push_back(c);
      rate.push_back(r);
    }
  io_paired(a, name, ".cell", ".rate", cell, rate);
  if constexpr (A::reading) {
    list.clear();
    for (std::size_t k = 0; k < cell.size(); ++k) list.emplace_back(cell[k], rate[k]);
  }
}
template <class A, class G> void io_rates(A& a, G& g) {
  a.io("graph.flow", g.flow);
  a.io("graph.exchange", g.exchange);
  io_cell_rates(a, "graph.inflow", g.inflow);
  io_cell_rates(a, "graph.outflow", g.outflow);
  io_cell_rates(a, "graph.inlet_exchange", g.inlet_exchange);
}
template <class A, class T> void io_totals(A& a, T& b) {
  a.io("balance.in", b.in);
  a.io("balance.out", b.out);
  a.io("balance.reacted", b.reacted);
  a.io("balance.stored", b.stored);
  a.io("balance.stored0", b.stored0);
  a.io("balance.floored", b.floored);
}
}  // namespace

void ReactiveTransport::set_rates(const TransportGraph& g) {
  if (g.a != p_.graph.a || g.b != p_.graph.b || g.flow.size() != p_.graph.flow.size() ||
      g.exchange.size() != p_.graph.exchange.size())
    throw ModelError("reactive transport: new rates for other connections");
  if (!g.flow.allFinite() || !g.exchange.allFinite())
    throw ModelError("reactive transport: a connection's flow or exchange rate is not finite");
  p_.graph.flow = g.flow;
  p_.graph.exchange = g.exchange;
  p_.graph.inflow = g.inflow;
  p_.graph.outflow = g.outflow;
  p_.graph.inlet_exchange = g.inlet_exchange;
  implicit_.reset();  // the matrix holds the old rates
}

// One field list for save and load (common/archive.hpp); the lengths are checked on reading.
template <class A, class Self> void ReactiveTransport::io_state(A& a, Self& self) {
  std::uint64_t n = self.cells_.size();
  a.io("transport.cells", n);
  if constexpr (A::reading)
    if (n != self.cells_.size()) a.fail("transport.cells", fmt::format("{} cells for a transport of {}", n, self.cells_.size()));
  for (auto& c : self.cells_) {
    if constexpr (A::reading) c->load(a);
    else c->save(a);
  }
  for (std::size_t i = 0; i < self.reacted_.size(); ++i) {
    const Eigen::Index k = self.reacted_[i].size();
    a.io("transport.reacted", self.reacted_[i]);
    if constexpr (A::reading)
      if (self.reacted_[i].size() != k)
        a.fail("transport.reacted", fmt::format("cell {}: {} reactions, not {}", i, self.reacted_[i].size(), k));
  }
  a.io("transport.water", self.water_);
  if constexpr (A::reading)
    if (self.water_.size() != self.cells_.size()) a.fail("transport.water", "a list of another length than the cells");
  a.io("transport.effluent", self.effluent_);
  a.io("transport.t", self.t_);
  a.io("transport.water_in", self.water_in_);
  a.io("transport.nadv", self.nadv_);
  a.io("transport.ndisp", self.ndisp_);
  io_totals(a, self.bal_);
  const Eigen::Index n_connections = self.p_.graph.flow.size();
  io_rates(a, self.p_.graph);
  if constexpr (A::reading) {
    if (self.p_.graph.flow.size() != n_connections || self.p_.graph.exchange.size() != n_connections)
      a.fail("graph.flow", "rates for another number of connections");
    for (const auto* list : {&self.p_.graph.inflow, &self.p_.graph.outflow, &self.p_.graph.inlet_exchange})
      for (const auto& [c, r] : *list)
        if (c < 0 || static_cast<std::size_t>(c) >= self.cells_.size()) a.fail("graph.inflow", fmt::format("a boundary rate at cell {}", c));
  }
  // The backward-Euler matrix: its step and the carrier water it was built with (refactorised).
  double dt = self.implicit_ ? self.implicit_->dt : 0.0;
  std::vector<double> water = self.implicit_ ? self.implicit_->water : std::vector<double>{};
  a.io("transport.implicit_dt", dt);
  a.io("transport.implicit_water", water);
  if constexpr (A::reading) {
    self.implicit_.reset();
    if (dt > 0.0) {
      if (water.size() != self.cells_.size()) a.fail("transport.implicit_water", "a list of another length than the cells");
      self.factorise(dt, water);
    }
  }
}

void ReactiveTransport::save(ArchiveWriter& a) const { io_state(a, *this); }
void ReactiveTransport::load(ArchiveReader& a) { io_state(a, *this); }

void ReactiveTransport::react(double dt, const std::vector<Eigen::VectorXd>* sources) {
  const std::size_t nc = cells_.size();
  const int nb = p_.sys->n_basis();
  std::vector<std::string> errors(nc);
  std::vector<Eigen::VectorXd> moved(nc, Eigen::VectorXd::Zero(nb)), floored(nc, Eigen::VectorXd::Zero(nb));
#pragma omp parallel for schedule(dynamic, 4)
  for (std::size_t i = 0; i < nc; ++i) {
    try {
      if (p_.cells[i].reactions.empty()) continue;
      const Eigen::VectorXd* src = sources && (*sources)[i].size() > 0 ? &(*sources)[i] : nullptr;
      // What the cell holds without the reactions at the end of the step (its source included).
      Eigen::VectorXd before = cells_[i]->solution().totals;
      if (src) before += dt * src->head(nb);
      const Eigen::VectorXd& s = cells_[i]->advance(dt, src);
      water_[i] = cells_[i]->state().water_kg;
      reacted_[i] += s;
      for (std::size_t k = 0; k < p_.cells[i].reactions.size(); ++k) moved[i] += p_.cells[i].reactions[k].nu * s[static_cast<Eigen::Index>(k)];
      floored[i] = cells_[i]->solution().totals - before - moved[i];  // what the cell's floor added
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  }
  for (std::size_t i = 0; i < nc; ++i)
    if (!errors[i].empty()) throw ModelError(fmt::format("cell {} at t = {:g} s: {}", i, t_, errors[i]));
  for (std::size_t i = 0; i < nc; ++i) {  // fixed order: thread-count independent
    bal_.reacted += moved[i];
    bal_.floored += floored[i];
  }
  bal_.stored.setZero();
  for (std::size_t i = 0; i < nc; ++i) bal_.stored += cells_[i]->solution().totals;
}

}  // namespace rd::chem
