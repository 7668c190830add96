#pragma once
// LU factorisation with partial (row) pivoting of a small dense matrix, for the speciation's
// Newton systems (n = basis + 3 + constraints, 8-20 unknowns), factorised 50-100 times per pore-step.
//
// Written here rather than using Eigen::PartialPivLU because Eigen's dynamic-size LU is built for
// large matrices: a blocked driver around an unblocked kernel of Block expressions, which on a
// 10 x 10 system spends about 3,000 instructions (callgrind on inputs/transport/column_kin.yaml:
// 10.7 % of the run in partial_lu_impl::unblocked_lu) against the ~n^3/3 = 330 multiply-adds the
// factorisation needs. The algorithm is LAPACK's dgetf2: right-looking (outer-product) elimination
// with row pivoting on the largest magnitude in the column (Golub & Van Loan 2013, Matrix
// Computations, 4th ed., sec. 3.4): the same pivots as Eigen's, so the same solution to rounding.
//
// A zero pivot column is left unscaled (as dgetf2 and Eigen do) and the solve then gives
// non-finite values, which the Newton callers test for (allFinite).

#include <Eigen/Dense>
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace rd::chem {

class SmallLU {
 public:
  /// Factorises a copy of the square matrix `a` (PA = LU, L unit lower, both stored in lu_).
  void compute(const Eigen::MatrixXd& a) {
    lu_ = a;
    const Eigen::Index n = lu_.rows();
    perm_.resize(static_cast<std::size_t>(n));
    dispatch(n, [&](auto size) { factor(lu_.data(), perm_.data(), size); });
  }
  /// x = A^-1 b with the last factorisation.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    Eigen::VectorXd x = b;
    solve_in_place(x);
    return x;
  }
  /// x <- A^-1 x.
  void solve_in_place(Eigen::VectorXd& x) const {
    dispatch(lu_.rows(), [&](auto size) { substitute(lu_.data(), perm_.data(), x.data(), size); });
  }

 private:
  // The sizes the speciation meets (basis + 3 + constraints) get loops of a compile-time length,
  // which the compiler unrolls; the others the same loops of a run-time length. Both execute the
  // same operations in the same order, so they give the same bits.
  template <class F> static void dispatch(Eigen::Index n, F&& f) {
    switch (n) {
#define RD_SMALL_LU_CASE(N) \
  case N:                   \
    f(std::integral_constant<Eigen::Index, N>{}); \
    return;
      RD_SMALL_LU_CASE(4) RD_SMALL_LU_CASE(5) RD_SMALL_LU_CASE(6) RD_SMALL_LU_CASE(7) RD_SMALL_LU_CASE(8)
      RD_SMALL_LU_CASE(9) RD_SMALL_LU_CASE(10) RD_SMALL_LU_CASE(11) RD_SMALL_LU_CASE(12)
#undef RD_SMALL_LU_CASE
      default:
        f(n);
    }
  }
  // dgetf2 on the column-major n x n matrix m (leading dimension n); perm[k]: the row swapped with k.
  template <class Size> static void factor(double* m, Eigen::Index* perm, Size size) {
    const Eigen::Index n = size;
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::Index p = k;
      double big = std::abs(m[k + k * n]);
      for (Eigen::Index i = k + 1; i < n; ++i) {
        const double v = std::abs(m[i + k * n]);
        if (v > big) {
          big = v;
          p = i;
        }
      }
      perm[k] = p;
      if (p != k)
        for (Eigen::Index j = 0; j < n; ++j) std::swap(m[k + j * n], m[p + j * n]);
      if (big == 0.0) continue;  // singular column: nothing to eliminate with
      const double inv = 1.0 / m[k + k * n];
      for (Eigen::Index i = k + 1; i < n; ++i) m[i + k * n] *= inv;
      for (Eigen::Index j = k + 1; j < n; ++j) {
        const double ukj = m[k + j * n];
        if (ukj == 0.0) continue;
        double* cj = m + j * n;
        const double* ck = m + k * n;
        for (Eigen::Index i = k + 1; i < n; ++i) cj[i] -= ck[i] * ukj;
      }
    }
  }
  template <class Size> static void substitute(const double* m, const Eigen::Index* perm, double* x, Size size) {
    const Eigen::Index n = size;
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Index p = perm[k];
      if (p != k) std::swap(x[k], x[p]);
    }
    for (Eigen::Index j = 0; j < n; ++j) {  // L y = P b (unit diagonal), column by column
      const double xj = x[j];
      if (xj == 0.0) continue;
      for (Eigen::Index i = j + 1; i < n; ++i) x[i] -= m[i + j * n] * xj;
    }
    for (Eigen::Index j = n - 1; j >= 0; --j) {  // U x = y
      x[j] /= m[j + j * n];
      const double xj = x[j];
      if (xj == 0.0) continue;
      for (Eigen::Index i = 0; i < j; ++i) x[i] -= m[i + j * n] * xj;
    }
  }

  Eigen::MatrixXd lu_;
  std::vector<Eigen::Index> perm_;
};

}  // namespace rd::chem
