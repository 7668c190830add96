// reactdem pore network: smoothed-aggregation algebraic multigrid, a preconditioner for Eigen's
// ConjugateGradient on the pressure matrix of the pore network.
//
// Method: Vanek, Mandel & Brezina 1996 (Computing 56, 179-196), "Algebraic multigrid by smoothed
// aggregation for second and fourth order elliptic problems":
// - strength of connection |a_ij| >= theta sqrt(a_ii a_jj) (their strongly coupled neighbourhood),
//   theta halved per level as they do;
// - aggregates built in their three passes (whole strong neighbourhoods, then joining the strongest
//   neighbouring aggregate, then what is left);
// - tentative prolongator P0 = aggregate indicator (the constant, the kernel of the Laplacian);
// - prolongator P = (I - omega D_F^-1 A_F) P0 on the filtered matrix A_F (weak entries lumped into
//   the diagonal, so row sums are kept), omega = (4/3) / rho(D_F^-1 A_F), the damping of ML and PyAMG,
//   with rho bounded above by Gershgorin (an overestimate only damps less than the optimum);
// - Galerkin coarse matrices A_c = P^T A P down to <= kCoarsestSize unknowns, solved there by a
//   sparse LDL^T (Eigen's SimplicialLDLT).
// One application is one V-cycle with a forward Gauss-Seidel sweep before and a backward sweep after
// each coarse correction, from a zero start: a symmetric positive definite operator, as CG needs.
//
// Written here because no Debian package offers an AMG without MPI (hypre's libhypre-dev is built on
// MPI and needs MPI_Init in every process that calls it; amgcl is not packaged).
// Everything is sequential and in a fixed order: the result is bit-identical on any thread count.
// Interface: Eigen's preconditioner concept (analyzePattern / factorize / compute / solve / info),
// so `Eigen::ConjugateGradient<Matrix, Lower|Upper, SmoothedAggregationAmg>` uses it directly.
// The matrix must be symmetric with both triangles stored. Not safe for concurrent solves on one
// object (it keeps its level work vectors).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseCholesky>

#include <memory>
#include <vector>

namespace rd::pore {

class SmoothedAggregationAmg {
 public:
  using Matrix = Eigen::SparseMatrix<double>;  ///< column-major, symmetric, both triangles
  static constexpr Eigen::Index kCoarsestSize = 400;  ///< unknowns solved directly
  static constexpr int kMaxLevels = 12;
  /// Strength threshold on the finest level (Vanek et al. 1996 use 0.08 for 3-D problems).
  static constexpr double kTheta0 = 0.08;

  SmoothedAggregationAmg() = default;
  template <class M>
  SmoothedAggregationAmg& analyzePattern(const M&) { return *this; }
  template <class M>
  SmoothedAggregationAmg& factorize(const M& a) { setup(Matrix(a)); return *this; }
  template <class M>
  SmoothedAggregationAmg& compute(const M& a) { setup(Matrix(a)); return *this; }
  /// One V-cycle applied to b (the preconditioned residual for CG).
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  Eigen::ComputationInfo info() const { return info_; }

  /// Number of levels, the finest included.
  int levels() const { return static_cast<int>(levels_.size()); }
  /// Sum of the levels' non-zeros over the finest's (the operator complexity).
  double operator_complexity() const;

 private:
  struct Level {
    Matrix a;                  ///< this level's matrix
    Eigen::VectorXd inv_diag;  ///< 1 / a_ii
    Matrix p;                  ///< prolongator to this level from the next coarser one (empty on the coarsest)
    Matrix pt;                 ///< its transpose (restriction)
    mutable Eigen::VectorXd x, b, r;  ///< work vectors of one V-cycle
  };
  void setup(Matrix a);
  void cycle(std::size_t level) const;

  std::vector<Level> levels_;
  std::unique_ptr<Eigen::SimplicialLDLT<Matrix>> coarse_;
  Eigen::ComputationInfo info_ = Eigen::Success;
};

}  // namespace rd::pore
