// reactdem DEM: storage operations over the field tables of ParticleStore and BondStore, written
// once for every field kind (3 x n and 4 x n matrices, n-vectors, std::vector columns).
#include <string_view>
#include <type_traits>

#include "dem/bonds.hpp"
#include "dem/particles.hpp"

namespace rd::dem {
namespace {

template <class T> struct is_std_vector : std::false_type {};
template <class T, class A> struct is_std_vector<std::vector<T, A>> : std::true_type {};

/// Grows or shrinks a field to n entries; new entries are zero (std::vector: `fill`).
template <class M, class V>
void resize_field(M& m, std::size_t n, [[maybe_unused]] V fill) {
  const auto nn = static_cast<Eigen::Index>(n);
  if constexpr (is_std_vector<M>::value) {
    m.resize(n, static_cast<typename M::value_type>(fill));
  } else if constexpr (M::ColsAtCompileTime == 1) {
    const Eigen::Index old = m.size();
    m.conservativeResize(nn);
    if (nn > old) m.tail(nn - old).setZero();
  } else {
    const Eigen::Index old = m.cols();
    m.conservativeResize(Eigen::NoChange, nn);
    if (nn > old) m.rightCols(nn - old).setZero();
  }
}

/// dst[to] = src[from] (a column of a matrix field).
template <class M>
void copy_entry(M& dst, const M& src, std::size_t from, std::size_t to) {
  if constexpr (is_std_vector<M>::value) dst[to] = src[from];
  else if constexpr (M::ColsAtCompileTime == 1) dst[static_cast<Eigen::Index>(to)] = src[static_cast<Eigen::Index>(from)];
  else dst.col(static_cast<Eigen::Index>(to)) = src.col(static_cast<Eigen::Index>(from));
}

template <class M>
void move_entry(M& m, std::size_t from, std::size_t to) { copy_entry(m, m, from, to); }

template <class M>
void permute_field(M& m, const std::vector<std::size_t>& order) {
  M out = m;
  for (std::size_t k = 0; k < order.size(); ++k) copy_entry(out, m, order[k], k);
  m = std::move(out);
}

}  // namespace

void ParticleStore::resize(std::size_t n) {
  const std::size_t old = id.size();
  for_each_field([n](const char* name, auto& m) { resize_field(m, n, std::string_view(name) == "id" ? -1 : 0); });
  for (std::size_t k = old; k < n; ++k) q(0, static_cast<Eigen::Index>(k)) = 1.0;  // identity orientation
}

void ParticleStore::move_slot(std::size_t from, std::size_t to) {
  for_each_field([=](const char*, auto& m) { move_entry(m, from, to); });
}

void ParticleStore::permute(const std::vector<std::size_t>& order) {
  for_each_field([&](const char*, auto& m) { permute_field(m, order); });
}

void BondStore::resize(std::size_t n) {
  for_each_field([n](const char* name, auto& m) {
    const std::string_view s(name);
    const int fill = s == "id" || s == "i" || s == "j" ? -1 : s == "cement" ? static_cast<int>(kDefaultCementMineral) : 0;
    resize_field(m, n, fill);
  });
}

void BondStore::move_slot(std::size_t from, std::size_t to) {
  for_each_field([=](const char*, auto& m) { move_entry(m, from, to); });
}

void BondStore::permute(const std::vector<std::size_t>& order) {
  for_each_field([&](const char*, auto& m) { permute_field(m, order); });
}

}  // namespace rd::dem
