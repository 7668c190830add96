#include "pore/flow.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "common/error.hpp"
#include "pore/amg.hpp"

namespace rd::pore {
namespace {

/// Eigen's CG with preconditioner P from `guess` to relative residual `tol`; throws when it fails.
template <class P>
Eigen::VectorXd conjugate_gradient(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess,
                                   double tol, int& iterations) {
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper, P> cg;
  cg.setTolerance(tol);
  cg.setMaxIterations(10 * a.rows() + 100);
  cg.compute(a);
  if (cg.info() != Eigen::Success) throw ModelError("flow: the preconditioner of the pressure matrix could not be built (not positive definite)");
  Eigen::VectorXd x = cg.solveWithGuess(rhs, guess);
  iterations = static_cast<int>(cg.iterations());
  if (cg.info() != Eigen::Success) throw ModelError(fmt::format("flow: CG did not converge ({} iterations)", cg.iterations()));
  return x;
}

}  // namespace

FlowResult solve_flow(const PoreNetwork& net, const FlowOptions& o) {
  if (o.axis < 0 || o.axis > 2) throw InputError(fmt::format("flow axis {} is not 0, 1 or 2", o.axis));
  if (o.solver != "ldlt" && o.solver != "cg" && o.solver != "amg")
    throw InputError(fmt::format("flow solver '{}' is not amg, cg or ldlt", o.solver));
  const int np = static_cast<int>(net.pores());
  const int in_plane = net.region.axis_plane[static_cast<std::size_t>(o.axis)][0];
  const int out_plane = net.region.axis_plane[static_cast<std::size_t>(o.axis)][1];
  if (in_plane < 0 || out_plane < 0)
    throw InputError(fmt::format("flow along {}: the sample has no walls across that axis (a cylinder has them along z)", "xyz"[o.axis]));
  // 0 free, 1 inlet, 2 outlet.
  std::vector<int> kind(static_cast<std::size_t>(np), 0);
  FlowResult r;
  double zin = 0, zout = 0, win = 0, wout = 0;
  for (int q = 0; q < np; ++q) {
    for (auto k = net.pore_wall.offset[static_cast<std::size_t>(q)]; k < net.pore_wall.offset[static_cast<std::size_t>(q) + 1]; ++k) {
      const int w = net.pore_wall.index[static_cast<std::size_t>(k)];
      const double a = net.pore_wall.value[static_cast<std::size_t>(k)];
      if (w == in_plane && kind[static_cast<std::size_t>(q)] == 0) {
        kind[static_cast<std::size_t>(q)] = 1;
        ++r.inlet_pores;
        zin += a * net.centroid(o.axis, q);
        win += a;
      } else if (w == out_plane && kind[static_cast<std::size_t>(q)] == 0) {
        kind[static_cast<std::size_t>(q)] = 2;
        ++r.outlet_pores;
        zout += a * net.centroid(o.axis, q);
        wout += a;
      }
    }
  }
  if (r.inlet_pores == 0 || r.outlet_pores == 0)
    throw ModelError(fmt::format("the network has no pores on the {} walls of axis {}", r.inlet_pores ? "outlet" : "inlet", "xyz"[o.axis]));
  // Adjacency, and the pores connected to a boundary.
  const std::size_t nt = net.throats();
  std::vector<std::vector<std::pair<int, std::size_t>>> adj(static_cast<std::size_t>(np));
  for (std::size_t t = 0; t < nt; ++t) {
    if (!(net.conductance[static_cast<Eigen::Index>(t)] > 0)) continue;
    adj[static_cast<std::size_t>(net.throat_a[t])].emplace_back(net.throat_b[t], t);
    adj[static_cast<std::size_t>(net.throat_b[t])].emplace_back(net.throat_a[t], t);
  }
  std::vector<char> reach(static_cast<std::size_t>(np), 0);
  std::deque<int> queue;
  for (int q = 0; q < np; ++q)
    if (kind[static_cast<std::size_t>(q)]) {
      reach[static_cast<std::size_t>(q)] = 1;
      queue.push_back(q);
    }
  while (!queue.empty()) {
    const int q = queue.front();
    queue.pop_front();
    for (const auto& [n, t] : adj[static_cast<std::size_t>(q)])
      if (!reach[static_cast<std::size_t>(n)]) {
        reach[static_cast<std::size_t>(n)] = 1;
        queue.push_back(n);
      }
  }
  std::vector<int> unk(static_cast<std::size_t>(np), -1);
  int nu = 0;
  for (int q = 0; q < np; ++q)
    if (!kind[static_cast<std::size_t>(q)] && reach[static_cast<std::size_t>(q)]) unk[static_cast<std::size_t>(q)] = nu++;
    else if (!reach[static_cast<std::size_t>(q)]) ++r.unconnected_pores;
  auto bc = [&](int q) { return kind[static_cast<std::size_t>(q)] == 1 ? o.pressure_drop : 0.0; };

  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nu);
  for (std::size_t t = 0; t < nt; ++t) {
    const double g = net.conductance[static_cast<Eigen::Index>(t)];
    if (!(g > 0)) continue;
    const int a = net.throat_a[t], b = net.throat_b[t];
    const int ua = unk[static_cast<std::size_t>(a)], ub = unk[static_cast<std::size_t>(b)];
    if (ua >= 0) trip.emplace_back(ua, ua, g);
    if (ub >= 0) trip.emplace_back(ub, ub, g);
    if (ua >= 0 && ub >= 0) {
      trip.emplace_back(ua, ub, -g);
      trip.emplace_back(ub, ua, -g);
    } else if (ua >= 0 && kind[static_cast<std::size_t>(b)]) {
      rhs[ua] += g * bc(b);
    } else if (ub >= 0 && kind[static_cast<std::size_t>(a)]) {
      rhs[ub] += g * bc(a);
    }
  }
  Eigen::SparseMatrix<double> A(nu, nu);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXd x(nu);
  if (nu > 0) {
    if (o.solver == "ldlt") {
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
      if (solver.info() != Eigen::Success) throw ModelError("flow: the pressure matrix could not be factorised");
      x = solver.solve(rhs);
    } else {
      // Start from the linear field between the walls: it carries the smooth part of the answer,
      // which is what Jacobi-CG resolves slowest (2,303 iterations instead of 2,619 on the 8000-grain packing).
      const auto& lo = net.region.planes[static_cast<std::size_t>(in_plane)];
      const double x0 = -lo.offset, len = net.region.planes[static_cast<std::size_t>(out_plane)].offset - x0;
      Eigen::VectorXd guess(nu);
      for (int q = 0; q < np; ++q)
        if (unk[static_cast<std::size_t>(q)] >= 0)
          guess[unk[static_cast<std::size_t>(q)]] = o.pressure_drop * std::clamp(1.0 - (net.centroid(o.axis, q) - x0) / len, 0.0, 1.0);
      if (o.initial && o.initial->size() == np)
        for (int q = 0; q < np; ++q)
          if (unk[static_cast<std::size_t>(q)] >= 0) guess[unk[static_cast<std::size_t>(q)]] = (*o.initial)[q];
      if (o.solver == "amg") {
        x = conjugate_gradient<SmoothedAggregationAmg>(A, rhs, guess, o.cg_tolerance, r.iterations);
      } else {
        x = conjugate_gradient<Eigen::DiagonalPreconditioner<double>>(A, rhs, guess, o.cg_tolerance, r.iterations);
      }
    }
  }
  r.pressure = Eigen::VectorXd::Zero(np);
  for (int q = 0; q < np; ++q) {
    if (kind[static_cast<std::size_t>(q)]) r.pressure[q] = bc(q);
    else if (unk[static_cast<std::size_t>(q)] >= 0) r.pressure[q] = x[unk[static_cast<std::size_t>(q)]];
  }
  r.boundary.assign(kind.begin(), kind.end());
  r.throat_flux = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nt));
  for (std::size_t t = 0; t < nt; ++t) {
    const int a = net.throat_a[t], b = net.throat_b[t];
    const double f = net.conductance[static_cast<Eigen::Index>(t)] * (r.pressure[a] - r.pressure[b]);
    r.throat_flux[static_cast<Eigen::Index>(t)] = f;
    const int ka = kind[static_cast<std::size_t>(a)], kb = kind[static_cast<std::size_t>(b)];
    if (ka == 1 && kb != 1) r.flow_rate += f;
    if (kb == 1 && ka != 1) r.flow_rate -= f;
    if (kb == 2 && ka != 2) r.outflow_rate += f;
    if (ka == 2 && kb != 2) r.outflow_rate -= f;
  }
  const auto& lo = net.region.planes[static_cast<std::size_t>(in_plane)];
  const auto& hi = net.region.planes[static_cast<std::size_t>(out_plane)];
  r.length_walls = hi.offset + lo.offset;  // lo's normal is -e_axis: offset = -x_lo
  r.area = net.region.volume / r.length_walls;
  r.length_layers = zout / wout - zin / win;
  r.permeability = r.flow_rate * net.viscosity * r.length_walls / (r.area * o.pressure_drop);
  r.permeability_layers = r.flow_rate * net.viscosity * r.length_layers / (r.area * o.pressure_drop);
  return r;
}

}  // namespace rd::pore
