#include "pore/amg.hpp"

#include <algorithm>
#include <cmath>

namespace rd::pore {
namespace {

using Matrix = SmoothedAggregationAmg::Matrix;
using Index = Eigen::Index;

/// Strong neighbours per unknown (CSR), |a_ij| >= theta sqrt(a_ii a_jj), i != j.
struct Strength {
  std::vector<Index> offset, index;
};

Strength strong_couplings(const Matrix& a, const Eigen::VectorXd& diag, double theta) {
  Strength s;
  s.offset.assign(static_cast<std::size_t>(a.cols()) + 1, 0);
  for (Index j = 0; j < a.outerSize(); ++j) {
    for (Matrix::InnerIterator it(a, j); it; ++it)
      if (it.row() != j && std::abs(it.value()) >= theta * std::sqrt(std::abs(diag[j] * diag[it.row()])))
        s.index.push_back(it.row());
    s.offset[static_cast<std::size_t>(j) + 1] = static_cast<Index>(s.index.size());
  }
  return s;
}

/// Vanek et al. 1996's three aggregation passes; returns the aggregate of every unknown and their count.
std::vector<Index> aggregate(const Matrix& a, const Strength& s, Index& count) {
  const Index n = a.cols();
  std::vector<Index> agg(static_cast<std::size_t>(n), -1);
  auto nb = [&](Index i) {
    return std::pair{s.index.begin() + s.offset[static_cast<std::size_t>(i)], s.index.begin() + s.offset[static_cast<std::size_t>(i) + 1]};
  };
  count = 0;
  // 1: every unknown whose strong neighbourhood is still free takes it whole.
  for (Index i = 0; i < n; ++i) {
    if (agg[static_cast<std::size_t>(i)] >= 0) continue;
    const auto [b, e] = nb(i);
    if (b == e) continue;  // no strong coupling: left to pass 3
    if (std::any_of(b, e, [&](Index j) { return agg[static_cast<std::size_t>(j)] >= 0; })) continue;
    agg[static_cast<std::size_t>(i)] = count;
    for (auto it = b; it != e; ++it) agg[static_cast<std::size_t>(*it)] = count;
    ++count;
  }
  // 2: the rest join the aggregate of their strongest neighbour from pass 1.
  const std::vector<Index> first = agg;
  for (Index i = 0; i < n; ++i) {
    if (first[static_cast<std::size_t>(i)] >= 0) continue;
    double best = 0;
    const auto [b, e] = nb(i);
    for (Matrix::InnerIterator it(a, i); it; ++it) {
      const Index j = it.row();
      if (j == i || first[static_cast<std::size_t>(j)] < 0) continue;
      if (!std::binary_search(b, e, j)) continue;  // strong neighbours only (sorted: column order)
      if (std::abs(it.value()) > best) {
        best = std::abs(it.value());
        agg[static_cast<std::size_t>(i)] = first[static_cast<std::size_t>(j)];
      }
    }
  }
  // 3: what is left forms aggregates with its free strong neighbours (or alone).
  for (Index i = 0; i < n; ++i) {
    if (agg[static_cast<std::size_t>(i)] >= 0) continue;
    agg[static_cast<std::size_t>(i)] = count;
    const auto [b, e] = nb(i);
    for (auto it = b; it != e; ++it)
      if (agg[static_cast<std::size_t>(*it)] < 0) agg[static_cast<std::size_t>(*it)] = count;
    ++count;
  }
  return agg;
}

/// P = (I - omega D_F^-1 A_F) P0: A_F keeps the diagonal and the strong entries, weak ones lumped
/// into its diagonal; omega = (4/3) / rho with rho's Gershgorin bound.
Matrix smoothed_prolongator(const Matrix& a, const Strength& s, const std::vector<Index>& agg, Index nc) {
  const Index n = a.cols();
  Matrix af(n, n);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(a.nonZeros()));
  Eigen::VectorXd dfil = Eigen::VectorXd::Zero(n);
  for (Index j = 0; j < n; ++j) {
    const auto b = s.index.begin() + s.offset[static_cast<std::size_t>(j)];
    const auto e = s.index.begin() + s.offset[static_cast<std::size_t>(j) + 1];
    for (Matrix::InnerIterator it(a, j); it; ++it) {
      if (it.row() == j) dfil[j] += it.value();
      else if (std::binary_search(b, e, it.row())) trip.emplace_back(it.row(), j, it.value());
      else dfil[j] += it.value();  // lumped: the row sum is kept
    }
  }
  // Gershgorin bound of rho(D_F^-1 A_F): max_j sum_i |a_F,ij| / a_F,jj (symmetric: columns = rows).
  std::vector<double> offsum(static_cast<std::size_t>(n), 0.0);
  for (const auto& t : trip) offsum[static_cast<std::size_t>(t.col())] += std::abs(t.value());
  double rho = 1;
  for (Index j = 0; j < n; ++j)
    if (dfil[j] > 0) rho = std::max(rho, 1 + offsum[static_cast<std::size_t>(j)] / dfil[j]);
  const double omega = 4.0 / 3.0 / rho;
  for (Index j = 0; j < n; ++j) trip.emplace_back(j, j, dfil[j]);
  af.setFromTriplets(trip.begin(), trip.end());
  // P = P0 - omega D_F^-1 A_F P0, assembled entry by entry: (A_F P0)_{i,c} = sum over j in c of a_F,ij.
  std::vector<Eigen::Triplet<double>> pt;
  pt.reserve(static_cast<std::size_t>(af.nonZeros()) + static_cast<std::size_t>(n));
  for (Index j = 0; j < n; ++j) {
    const Index c = agg[static_cast<std::size_t>(j)];
    pt.emplace_back(j, c, 1.0);
    for (Matrix::InnerIterator it(af, j); it; ++it) {
      const Index i = it.row();
      if (dfil[i] > 0) pt.emplace_back(i, c, -omega * it.value() / dfil[i]);
    }
  }
  Matrix p(n, nc);
  p.setFromTriplets(pt.begin(), pt.end());
  p.prune(0.0);
  return p;
}

}  // namespace

void SmoothedAggregationAmg::setup(Matrix a) {
  levels_.clear();
  coarse_.reset();
  info_ = Eigen::Success;
  double theta = kTheta0;
  for (int l = 0; l < kMaxLevels; ++l) {
    Level lev;
    lev.a = std::move(a);
    lev.a.makeCompressed();
    const Index n = lev.a.cols();
    Eigen::VectorXd diag = lev.a.diagonal();
    if ((diag.array() <= 0).any()) {
      info_ = Eigen::NumericalIssue;  // not positive definite: CG reports it
      return;
    }
    lev.inv_diag = diag.cwiseInverse();
    lev.x.setZero(n);
    lev.b.setZero(n);
    lev.r.setZero(n);
    if (n <= kCoarsestSize || l + 1 == kMaxLevels) {
      levels_.push_back(std::move(lev));
      break;
    }
    const Strength s = strong_couplings(lev.a, diag, theta);
    Index nc = 0;
    const std::vector<Index> agg = aggregate(lev.a, s, nc);
    if (nc >= n) {  // nothing coarsens: stop here, solved directly
      levels_.push_back(std::move(lev));
      break;
    }
    lev.p = smoothed_prolongator(lev.a, s, agg, nc);
    lev.pt = lev.p.transpose();
    a = Matrix(lev.pt * (lev.a * lev.p));
    a.prune(0.0);
    levels_.push_back(std::move(lev));
    theta *= 0.5;
  }
  coarse_ = std::make_unique<Eigen::SimplicialLDLT<Matrix>>(levels_.back().a);
  if (coarse_->info() != Eigen::Success) info_ = Eigen::NumericalIssue;
}

double SmoothedAggregationAmg::operator_complexity() const {
  if (levels_.empty()) return 0;
  double nnz = 0;
  for (const auto& l : levels_) nnz += static_cast<double>(l.a.nonZeros());
  return nnz / static_cast<double>(levels_.front().a.nonZeros());
}

namespace {

/// One Gauss-Seidel sweep on A x = b, forward or backward (A symmetric: column j is row j).
void gauss_seidel(const Matrix& a, const Eigen::VectorXd& inv_diag, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool forward) {
  const Index n = a.cols();
  for (Index k = 0; k < n; ++k) {
    const Index j = forward ? k : n - 1 - k;
    double sum = b[j];
    for (Matrix::InnerIterator it(a, j); it; ++it)
      if (it.row() != j) sum -= it.value() * x[it.row()];
    x[j] = sum * inv_diag[j];
  }
}

}  // namespace

void SmoothedAggregationAmg::cycle(std::size_t l) const {
  const Level& lev = levels_[l];
  if (l + 1 == levels_.size()) {
    lev.x = coarse_->solve(lev.b);
    return;
  }
  lev.x.setZero();
  gauss_seidel(lev.a, lev.inv_diag, lev.b, lev.x, true);
  lev.r.noalias() = lev.b - lev.a * lev.x;
  const Level& next = levels_[l + 1];
  next.b.noalias() = lev.pt * lev.r;
  cycle(l + 1);
  lev.x.noalias() += lev.p * next.x;
  gauss_seidel(lev.a, lev.inv_diag, lev.b, lev.x, false);
}

Eigen::VectorXd SmoothedAggregationAmg::solve(const Eigen::VectorXd& b) const {
  if (levels_.empty() || !coarse_ || info_ != Eigen::Success) return b;  // no hierarchy: the identity
  levels_.front().b = b;
  cycle(0);
  return levels_.front().x;
}

}  // namespace rd::pore
