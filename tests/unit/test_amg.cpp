// The smoothed-aggregation AMG preconditioner of the flow solve (src/pore/amg.hpp), on weighted
// graph Laplacians like the pore network's pressure matrix: conductances spread over four decades
// on a 3-D lattice, pressures imposed on two opposite faces. Checked against Eigen's sparse LDL^T
// (an independent direct solve), for the symmetry and definiteness CG needs, and for coarsening.
#include <gtest/gtest.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <random>

#include "pore/amg.hpp"

using rd::pore::SmoothedAggregationAmg;
using Matrix = Eigen::SparseMatrix<double>;

namespace {

struct System {
  Matrix a;
  Eigen::VectorXd b;
};

/// n^3 lattice, conductance 10^U(-4, 0) per edge, p = 1 beyond the z = 0 face and 0 beyond the
/// z = n-1 face (folded into b): the structure of solve_flow's matrix.
System lattice_laplacian(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-4.0, 0.0);
  auto id = [n](int i, int j, int k) { return (k * n + j) * n + i; };
  const int nu = n * n * n;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(nu);
  auto edge = [&](int p, int q, double g) {
    t.emplace_back(p, p, g);
    t.emplace_back(q, q, g);
    t.emplace_back(p, q, -g);
    t.emplace_back(q, p, -g);
  };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int p = id(i, j, k);
        if (i + 1 < n) edge(p, id(i + 1, j, k), std::pow(10.0, u(rng)));
        if (j + 1 < n) edge(p, id(i, j + 1, k), std::pow(10.0, u(rng)));
        if (k + 1 < n) edge(p, id(i, j, k + 1), std::pow(10.0, u(rng)));
        if (k == 0) {
          const double g = std::pow(10.0, u(rng));
          t.emplace_back(p, p, g);
          b[p] += g;
        }
        if (k == n - 1) t.emplace_back(p, p, std::pow(10.0, u(rng)));
      }
  Matrix a(nu, nu);
  a.setFromTriplets(t.begin(), t.end());
  return {a, b};
}

}  // namespace

TEST(Amg, PreconditionedCgMatchesTheDirectSolveInFarFewerIterations) {
  const System s = lattice_laplacian(24, 7);
  Eigen::SimplicialLDLT<Matrix> ldlt(s.a);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd exact = ldlt.solve(s.b);

  Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, SmoothedAggregationAmg> amg;
  amg.setTolerance(1e-12);
  amg.compute(s.a);
  ASSERT_EQ(amg.info(), Eigen::Success);
  const Eigen::VectorXd x = amg.solve(s.b);
  ASSERT_EQ(amg.info(), Eigen::Success);
  Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> jacobi;
  jacobi.setTolerance(1e-12);
  jacobi.setMaxIterations(100000);
  jacobi.compute(s.a);
  const Eigen::VectorXd xj = jacobi.solve(s.b);
  // Both stop at a relative residual of 1e-12; the error they leave is at most cond(A) times that.
  // Measured: 9e-13 (AMG) and 5e-12 (Jacobi) from the direct solve; 1e-8 leaves room for another lattice's
  // conditioning (conductances over four decades) while a preconditioner that changed the answer
  // (not symmetric, or a wrong coarse correction CG cannot undo) misses by far more.
  EXPECT_LT((x - exact).norm() / exact.norm(), 1e-8);
  EXPECT_LT((xj - exact).norm() / exact.norm(), 1e-8);
  // Measured: 30 iterations against 437 for Jacobi-CG (13,824 unknowns). A multigrid
  // preconditioner keeps the count nearly independent of size; Jacobi's grows with it.
  EXPECT_LT(amg.iterations() * 10, jacobi.iterations()) << amg.iterations() << " vs " << jacobi.iterations();
  EXPECT_GE(amg.preconditioner().levels(), 3);
  // Measured: 2.2 over 4 levels. Above 3 the coarse levels would cost more than the finest.
  EXPECT_LT(amg.preconditioner().operator_complexity(), 3.0);
}

TEST(Amg, TheVCycleIsSymmetricAndPositiveDefinite) {
  // CG needs a symmetric positive definite preconditioner: forward Gauss-Seidel before the coarse
  // correction and backward after, from a zero start, make the V-cycle symmetric in exact
  // arithmetic; its coarse matrices P^T A P are symmetric only to rounding, hence 1e-12.
  const System s = lattice_laplacian(12, 3);
  SmoothedAggregationAmg m;
  m.compute(s.a);
  ASSERT_EQ(m.info(), Eigen::Success);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd u(s.a.rows()), v(s.a.rows());
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      u[i] = nd(rng);
      v[i] = nd(rng);
    }
    const double umv = u.dot(m.solve(v)), vmu = v.dot(m.solve(u));
    EXPECT_NEAR(umv, vmu, 1e-12 * (std::abs(umv) + std::abs(vmu))) << trial;
    EXPECT_GT(u.dot(m.solve(u)), 0) << trial;
  }
  // The same matrix gives the same preconditioner, bit for bit.
  SmoothedAggregationAmg again;
  again.compute(s.a);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(s.a.rows());
  EXPECT_EQ(m.solve(one), again.solve(one));
}

TEST(Amg, AMatrixWithANonPositiveDiagonalIsReported) {
  System s = lattice_laplacian(6, 1);
  s.a.coeffRef(5, 5) = -1.0;
  SmoothedAggregationAmg m;
  m.compute(s.a);
  EXPECT_EQ(m.info(), Eigen::NumericalIssue);
}
