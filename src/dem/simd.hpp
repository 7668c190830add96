// reactdem DEM: a pack of kLanes contacts or bonds evaluated side by side (GCC vector extensions:
// each lane does the same IEEE operations in the same order as the scalar code, so a lane's
// result equals the scalar result bit for bit; no fused multiply-add is formed, as none is enabled).
// The kernels (contact_laws.hpp, contact_kernel.hpp) are templates on the scalar type: `double`
// for one contact (walls, measurements), `Pack` for kLanes contacts or bonds (the pair and bond
// loops). The helpers
// below give both types the same spelling: root, pick (a select), and a 3-vector of packs whose
// dot product and squared norm associate as Eigen 3.4's fixed-size ones do with SSE2 (one packet
// of two, then the third): (x0 y0 + x1 y1) + x2 y2, checked on 1e5 random pairs (the other order
// differed in 31 % of them); the cross product is the textbook formula, as Eigen's.
#pragma once
// Packs pass between always_inline functions only, so the ABI of passing a 32-byte vector
// without AVX, which GCC warns about, never applies.
#pragma GCC diagnostic ignored "-Wpsabi"
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace rd::dem {

/// The pair and bond loops are compiled twice, for the baseline and for AVX2 without FMA (the
/// same operations, so the same bits), and choose at run time; other architectures run the
/// baseline copy.
#if defined(__x86_64__) || defined(__i386__)
#define REACTDEM_TARGET_AVX2 [[gnu::target("avx2")]]
inline bool cpu_has_avx2() { return __builtin_cpu_supports("avx2"); }
#else
#define REACTDEM_TARGET_AVX2
inline bool cpu_has_avx2() { return false; }
#endif

/// Lanes per pack: four doubles, one AVX2 register (two SSE2 registers on the x86-64 baseline).
inline constexpr int kLanes = 4;
using Pack = double __attribute__((vector_size(8 * kLanes)));
using PackMask = decltype(Pack{} < Pack{});  ///< the lanes' comparison result: all bits set where true

[[gnu::always_inline]] inline double root(double x) { return std::sqrt(x); }
[[gnu::always_inline]] inline Pack root(Pack x) {
  Pack r;
  for (int l = 0; l < kLanes; ++l) r[l] = __builtin_sqrt(x[l]);
  return r;
}
/// c ? a : b, per lane for packs.
[[gnu::always_inline]] inline double pick(bool c, double a, double b) { return c ? a : b; }
[[gnu::always_inline]] inline Pack pick(PackMask c, Pack a, Pack b) { return c ? a : b; }
[[gnu::always_inline]] inline bool any(bool c) { return c; }
[[gnu::always_inline]] inline bool any(PackMask c) {
  std::int64_t a = 0;
  for (int l = 0; l < kLanes; ++l) a |= c[l];
  return a != 0;
}

/// Three packs: the x, y, z components of kLanes vectors.
struct Vec3P {
  Pack x, y, z;
};
[[gnu::always_inline]] inline Vec3P operator+(const Vec3P& a, const Vec3P& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
[[gnu::always_inline]] inline Vec3P operator-(const Vec3P& a, const Vec3P& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
[[gnu::always_inline]] inline Vec3P operator-(const Vec3P& a) { return {-a.x, -a.y, -a.z}; }
template <class S>
[[gnu::always_inline]] inline Vec3P operator*(S s, const Vec3P& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class S>
[[gnu::always_inline]] inline Vec3P operator/(const Vec3P& a, S s) { return {a.x / s, a.y / s, a.z / s}; }
[[gnu::always_inline]] inline Vec3P& operator+=(Vec3P& a, const Vec3P& b) { return a = a + b; }
[[gnu::always_inline]] inline Vec3P& operator-=(Vec3P& a, const Vec3P& b) { return a = a - b; }
[[gnu::always_inline]] inline Pack dot(const Vec3P& a, const Vec3P& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
[[gnu::always_inline]] inline Pack squared_norm(const Vec3P& a) { return (a.x * a.x + a.y * a.y) + a.z * a.z; }
[[gnu::always_inline]] inline Vec3P cross(const Vec3P& a, const Vec3P& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[gnu::always_inline]] inline Vec3P pick(PackMask c, const Vec3P& a, const Vec3P& b) { return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z}; }
[[gnu::always_inline]] inline Vec3P zero_vec3(Pack) { return {Pack{}, Pack{}, Pack{}}; }

// The same spelling for one Eigen vector.
[[gnu::always_inline]] inline double dot(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.dot(b); }
[[gnu::always_inline]] inline double squared_norm(const Eigen::Vector3d& a) { return a.squaredNorm(); }
[[gnu::always_inline]] inline Eigen::Vector3d cross(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.cross(b); }
[[gnu::always_inline]] inline Eigen::Vector3d pick(bool c, const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return c ? a : b; }
[[gnu::always_inline]] inline Eigen::Vector3d zero_vec3(double) { return Eigen::Vector3d::Zero(); }

/// The 3-vector type of a scalar type: Eigen's for double, Vec3P for a pack.
template <class T> struct Vec3Of;
template <> struct Vec3Of<double> { using type = Eigen::Vector3d; };
template <> struct Vec3Of<Pack> { using type = Vec3P; };
template <class T> using Vec3T = typename Vec3Of<T>::type;

/// Lane l of a pack vector as an Eigen vector, and the reverse.
[[gnu::always_inline]] inline Eigen::Vector3d lane(const Vec3P& a, int l) { return {a.x[l], a.y[l], a.z[l]}; }
[[gnu::always_inline]] inline void set_lane(Vec3P& a, int l, const Eigen::Vector3d& v) {
  a.x[l] = v.x();
  a.y[l] = v.y();
  a.z[l] = v.z();
}

/// Four consecutive doubles from `src` (unaligned), and back.
[[gnu::always_inline]] inline Pack load_pack(const double* src) {
  Pack v;
  __builtin_memcpy(&v, src, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store_pack(double* dst, Pack v) { __builtin_memcpy(dst, &v, sizeof v); }

/// The columns k .. k + 3 of a 3 x N column-major matrix (12 consecutive doubles, x0 y0 z0 x1 ...)
/// as a pack vector: three loads and a de-interleave, and back. The values are moved, not
/// computed: the same bits as four lane loads.
[[gnu::always_inline]] inline Vec3P load_vec3_pack(const double* src) {
  using Idx = std::int64_t __attribute__((vector_size(8 * kLanes)));
  const Pack a = load_pack(src), b = load_pack(src + 4), c = load_pack(src + 8);  // x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3
  const Pack x = __builtin_shuffle(__builtin_shuffle(a, b, Idx{0, 3, 6, 0}), c, Idx{0, 1, 2, 5});
  const Pack y = __builtin_shuffle(__builtin_shuffle(a, b, Idx{1, 4, 7, 1}), c, Idx{0, 1, 2, 6});
  const Pack z = __builtin_shuffle(__builtin_shuffle(a, b, Idx{2, 5, 2, 2}), c, Idx{0, 1, 4, 7});
  return {x, y, z};
}
[[gnu::always_inline]] inline void store_vec3_pack(double* dst, const Vec3P& v) {
  using Idx = std::int64_t __attribute__((vector_size(8 * kLanes)));
  store_pack(dst, __builtin_shuffle(__builtin_shuffle(v.x, v.y, Idx{0, 4, 0, 1}), v.z, Idx{0, 1, 4, 3}));
  store_pack(dst + 4, __builtin_shuffle(__builtin_shuffle(v.y, v.z, Idx{1, 5, 1, 2}), v.x, Idx{0, 1, 6, 3}));
  store_pack(dst + 8, __builtin_shuffle(__builtin_shuffle(v.z, v.x, Idx{2, 7, 2, 3}), v.y, Idx{0, 1, 7, 3}));
}

/// The motion rows (DemState::motion_rows): per particle slot 12 doubles, x y z R | vx vy vz m |
/// wx wy wz 0 (m, m, m/s, kg, rad/s; m the physical mass). A pack's gather reads each lane's row as
/// three 4-double loads and transposes them: the values are moved, not computed (the same bits as
/// loading the particle arrays), and a lane touches two cache lines instead of five arrays'.
inline constexpr int kMotionRow = 12;
struct MotionPack {
  Vec3P x, v, w;  ///< positions (m), velocities (m/s), spins (rad/s)
  Pack r, m;      ///< radii (m), physical masses (kg)
};
/// Rows a, b, c, d (one per lane) of four doubles as four packs, X = (a0 b0 c0 d0) ... W = (a3 ...).
[[gnu::always_inline]] inline void transpose4(Pack a, Pack b, Pack c, Pack d, Pack& X, Pack& Y, Pack& Z, Pack& W) {
  using Idx = std::int64_t __attribute__((vector_size(8 * kLanes)));
  const Pack t0 = __builtin_shuffle(a, b, Idx{0, 4, 2, 6}), t1 = __builtin_shuffle(a, b, Idx{1, 5, 3, 7});
  const Pack t2 = __builtin_shuffle(c, d, Idx{0, 4, 2, 6}), t3 = __builtin_shuffle(c, d, Idx{1, 5, 3, 7});
  X = __builtin_shuffle(t0, t2, Idx{0, 1, 4, 5});
  Z = __builtin_shuffle(t0, t2, Idx{2, 3, 6, 7});
  Y = __builtin_shuffle(t1, t3, Idx{0, 1, 4, 5});
  W = __builtin_shuffle(t1, t3, Idx{2, 3, 6, 7});
}
/// The motion of the particles slot[0 .. kLanes) from the rows.
[[gnu::always_inline]] inline MotionPack gather_motion(const double* rows, const std::int32_t* slot) {
  static_assert(kLanes == 4, "the transpose is 4 x 4");
  const double* r0 = rows + kMotionRow * static_cast<std::int64_t>(slot[0]);
  const double* r1 = rows + kMotionRow * static_cast<std::int64_t>(slot[1]);
  const double* r2 = rows + kMotionRow * static_cast<std::int64_t>(slot[2]);
  const double* r3 = rows + kMotionRow * static_cast<std::int64_t>(slot[3]);
  MotionPack g;
  Pack pad;
  transpose4(load_pack(r0), load_pack(r1), load_pack(r2), load_pack(r3), g.x.x, g.x.y, g.x.z, g.r);
  transpose4(load_pack(r0 + 4), load_pack(r1 + 4), load_pack(r2 + 4), load_pack(r3 + 4), g.v.x, g.v.y, g.v.z, g.m);
  transpose4(load_pack(r0 + 8), load_pack(r1 + 8), load_pack(r2 + 8), load_pack(r3 + 8), g.w.x, g.w.y, g.w.z, pad);
  return g;
}

}  // namespace rd::dem
