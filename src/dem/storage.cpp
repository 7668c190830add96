#include "dem/bonds.hpp"
#include "dem/particles.hpp"

namespace rd::dem {
namespace {
template <class M>
void grow_cols(M& m, std::size_t n) {
  const Eigen::Index old = m.cols();
  m.conservativeResize(Eigen::NoChange, static_cast<Eigen::Index>(n));
  if (static_cast<Eigen::Index>(n) > old) m.rightCols(static_cast<Eigen::Index>(n) - old).setZero();
}
template <class V>
void grow_vec(V& m, std::size_t n) {
  const Eigen::Index old = m.size();
  m.conservativeResize(static_cast<Eigen::Index>(n));
  if (static_cast<Eigen::Index>(n) > old) m.tail(static_cast<Eigen::Index>(n) - old).setZero();
}
}  // namespace

void ParticleStore::resize(std::size_t n) {
  const std::size_t old = id.size();
  id.resize(n, -1);
  grow_cols(x, n);
  grow_cols(v, n);
  grow_cols(omega, n);
  grow_cols(f, n);
  grow_cols(torque, n);
  grow_cols(q, n);
  for (std::size_t k = old; k < n; ++k) q(0, static_cast<Eigen::Index>(k)) = 1.0;
  grow_vec(radius, n);
  grow_vec(mass, n);
  grow_vec(inertia, n);
  mineral.resize(n, Mineral::quartz);
  flags.resize(n, 0);
}

void ParticleStore::move_slot(std::size_t from, std::size_t to) {
  const auto a = static_cast<Eigen::Index>(from), b = static_cast<Eigen::Index>(to);
  id[to] = id[from];
  x.col(b) = x.col(a);
  v.col(b) = v.col(a);
  omega.col(b) = omega.col(a);
  f.col(b) = f.col(a);
  torque.col(b) = torque.col(a);
  q.col(b) = q.col(a);
  radius[b] = radius[a];
  mass[b] = mass[a];
  inertia[b] = inertia[a];
  mineral[to] = mineral[from];
  flags[to] = flags[from];
}

void BondStore::resize(std::size_t n) {
  id.resize(n, -1);
  i.resize(n, -1);
  j.resize(n, -1);
  grow_vec(radius, n);
  grow_vec(radius0, n);
  grow_vec(length0, n);
  grow_vec(fn, n);
  grow_cols(fs, n);
  grow_vec(mt, n);
  grow_cols(mb, n);
  grow_cols(n_prev, n);
  grow_vec(sigma_c, n);
  grow_vec(tau_c, n);
  cement.resize(n, Mineral::calcite);
}

void BondStore::move_slot(std::size_t from, std::size_t to) {
  const auto a = static_cast<Eigen::Index>(from), b = static_cast<Eigen::Index>(to);
  id[to] = id[from];
  i[to] = i[from];
  j[to] = j[from];
  radius[b] = radius[a];
  radius0[b] = radius0[a];
  length0[b] = length0[a];
  fn[b] = fn[a];
  fs.col(b) = fs.col(a);
  mt[b] = mt[a];
  mb.col(b) = mb.col(a);
  n_prev.col(b) = n_prev.col(a);
  sigma_c[b] = sigma_c[a];
  tau_c[b] = tau_c[a];
  cement[to] = cement[from];
}

}  // namespace rd::dem
