// The pack kernels (src/dem/simd.hpp) against the scalar ones, bit for bit: the pair loop and the
// bond loop evaluate kLanes contacts or bonds per pack, the walls and measurements one at a time,
// and the hit list's packs are grouped per thread. Each lane must therefore compute exactly what
// the scalar code computes, or results would depend on the thread count and differ between pair
// and wall contacts. Random inputs cover sticking and sliding contacts, rolling resistance on and
// off, both contact laws, and bonds under arbitrary motion.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

#include "dem/contact_kernel.hpp"
#include "dem/parallel_bond.hpp"

using namespace rd;
using namespace rd::dem;
using Eigen::Vector3d;

namespace {

struct Rand {
  std::mt19937_64 g{20261225};
  double u(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g); }
  Vector3d v(double s) { return {u(-s, s), u(-s, s), u(-s, s)}; }
  Vector3d unit() { return v(1.0).normalized(); }
};

void expect_same(const Vector3d& a, const Vec3P& p, int l, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_EQ(a[c], lane(p, l)[c]) << what << " lane " << l << " component " << c;
}

template <bool Rolling, class Law>
[[gnu::always_inline]] inline void check_contacts(const Law& full, Rand& r) {
  const typename Law::Prepared law = full.prepare();
  for (int round = 0; round < 200; ++round) {
    double ri[kLanes], rj[kLanes], reff[kLanes], meff[kLanes], delta[kLanes];
    Vector3d n[kLanes], vr[kLanes], wrel[kLanes], us[kLanes], ur[kLanes];
    Pack Pri, Prj, Preff, Pmeff, Pdelta;
    Vec3P Pn, Pvr, Pwrel, Pus, Pur;
    for (int l = 0; l < kLanes; ++l) {
      ri[l] = r.u(25e-6, 50e-6);
      rj[l] = r.u(25e-6, 50e-6);
      reff[l] = ri[l] * rj[l] / (ri[l] + rj[l]);
      meff[l] = r.u(1e-10, 1e-9);
      delta[l] = r.u(1e-9, 1e-6);
      n[l] = r.unit();
      vr[l] = r.v(1e-2);
      wrel[l] = r.v(10.0);
      // Half the histories far beyond the Coulomb limit (sliding), half small (sticking).
      us[l] = r.v(round % 2 ? 1e-5 : 1e-9);
      ur[l] = r.v(round % 2 ? 1e-1 : 1e-5);
      Pri[l] = ri[l];
      Prj[l] = rj[l];
      Preff[l] = reff[l];
      Pmeff[l] = meff[l];
      Pdelta[l] = delta[l];
      set_lane(Pn, l, n[l]);
      set_lane(Pvr, l, vr[l]);
      set_lane(Pwrel, l, wrel[l]);
      set_lane(Pus, l, us[l]);
      set_lane(Pur, l, ur[l]);
    }
    Vec3P PF, PM;
    Pack Pkn;
    contact_kernel<Rolling>(law, true, Pri, Prj, Preff, Pmeff, Pdelta, Pn, Pvr, Pwrel, 1e-8, Pus, Pur, PF, PM, Pkn);
    for (int l = 0; l < kLanes; ++l) {
      Vector3d F, M;
      double kn;
      contact_kernel<Rolling>(law, true, ri[l], rj[l], reff[l], meff[l], delta[l], n[l], vr[l], wrel[l], 1e-8, us[l], ur[l], F, M, kn);
      expect_same(F, PF, l, "force");
      expect_same(M, PM, l, "rolling moment");
      expect_same(us[l], Pus, l, "tangential history");
      if (Rolling) expect_same(ur[l], Pur, l, "rolling history");
      EXPECT_EQ(kn, Pkn[l]);
    }
  }
}

// The pair loop's AVX2 copy (pair_forces.cpp): the same checks compiled for AVX2.
template <bool Rolling, class Law>
REACTDEM_TARGET_AVX2 void check_contacts_avx2(const Law& full, Rand& r) { check_contacts<Rolling>(full, r); }

template <bool Rolling, class Law>
void check_contacts_both(const Law& full, Rand& r) {
  check_contacts<Rolling>(full, r);
  if (cpu_has_avx2()) check_contacts_avx2<Rolling>(full, r);
}

}  // namespace

TEST(SimdKernels, ContactLanesEqualTheScalarContactBitForBit) {
  Rand r;
  HertzMindlinLaw h;
  h.E = 1e9;
  h.mu = 0.5;
  h.beta = damping_ratio_from_restitution(0.5);
  h.mu_roll = 0.1;
  LinearLaw lin;
  lin.E = 3e9;
  lin.mu = 0.5;
  lin.beta = 0.1;
  lin.mu_roll = 0.1;
  check_contacts_both<false>(h, r);
  check_contacts_both<true>(h, r);
  check_contacts_both<false>(lin, r);
  check_contacts_both<true>(lin, r);
  lin.rc_mean = true;
  check_contacts_both<true>(lin, r);
}

TEST(SimdKernels, BondLanesEqualTheScalarBondBitForBit) {
  Rand r;
  BondParams bp;
  bp.E = 3e9;
  bp.kn_kt = 2.5;
  const ParallelBondLaw law(bp);
  for (int round = 0; round < 200; ++round) {
    BondKinematicsT<double> q[kLanes];
    BondStoredT<double> st[kLanes];
    double R[kLanes], sc[kLanes], tc[kLanes];
    BondKinematicsT<Pack> Pq;
    BondStoredT<Pack> Pst;
    Pack PR, Psc, Ptc;
    for (int l = 0; l < kLanes; ++l) {
      q[l].Ra = r.u(25e-6, 50e-6);
      q[l].Rb = r.u(25e-6, 50e-6);
      q[l].xa = r.v(1e-3);
      q[l].xb = q[l].xa + (q[l].Ra + q[l].Rb + r.u(-1e-6, 1e-6)) * r.unit();
      q[l].va = r.v(1e-2);
      q[l].vb = r.v(1e-2);
      q[l].wa = r.v(10.0);
      q[l].wb = r.v(10.0);
      st[l].fn = r.u(-1.0, 1.0);
      st[l].mt = r.u(-1e-5, 1e-5);
      st[l].n_prev = (q[l].xb - q[l].xa + r.v(1e-7)).normalized();
      st[l].fs = r.v(1.0);
      st[l].mb = r.v(1e-5);
      R[l] = 0.5 * std::min(q[l].Ra, q[l].Rb);
      // Strengths from far above the loads to below them: both outcomes of the break test.
      sc[l] = std::pow(10.0, r.u(5.0, 10.0));
      tc[l] = std::pow(10.0, r.u(5.0, 10.0));
      set_lane(Pq.xa, l, q[l].xa);
      set_lane(Pq.xb, l, q[l].xb);
      set_lane(Pq.va, l, q[l].va);
      set_lane(Pq.vb, l, q[l].vb);
      set_lane(Pq.wa, l, q[l].wa);
      set_lane(Pq.wb, l, q[l].wb);
      Pq.Ra[l] = q[l].Ra;
      Pq.Rb[l] = q[l].Rb;
      Pst.fn[l] = st[l].fn;
      Pst.mt[l] = st[l].mt;
      set_lane(Pst.fs, l, st[l].fs);
      set_lane(Pst.mb, l, st[l].mb);
      set_lane(Pst.n_prev, l, st[l].n_prev);
      PR[l] = R[l];
      Psc[l] = sc[l];
      Ptc[l] = tc[l];
    }
    const BondLoadT<Pack> Pload = law.advance(Pst, Pq, PR, 1e-8);
    const auto holds = ParallelBondLaw::surely_holds(Pst.fn, Pst.fs, Pst.mt, Pst.mb, PR, Psc, Ptc);
    for (int l = 0; l < kLanes; ++l) {
      const BondLoadT<double> load = law.advance(st[l], q[l], R[l], 1e-8);
      EXPECT_EQ(st[l].fn, Pst.fn[l]);
      EXPECT_EQ(st[l].mt, Pst.mt[l]);
      expect_same(st[l].fs, Pst.fs, l, "shear force");
      expect_same(st[l].mb, Pst.mb, l, "bending moment");
      expect_same(st[l].n_prev, Pst.n_prev, l, "normal");
      expect_same(load.force_b, Pload.force_b, l, "force on b");
      expect_same(load.torque_a, Pload.torque_a, l, "torque on a");
      expect_same(load.torque_b, Pload.torque_b, l, "torque on b");
      // The root-free test never passes a bond that the exact test breaks.
      const std::uint8_t mode = ParallelBondLaw::break_mode(st[l].fn, st[l].fs, st[l].mt, st[l].mb, R[l], sc[l], tc[l]);
      if (holds[l]) {
        EXPECT_EQ(mode, 0);
      }
      EXPECT_EQ(bool(ParallelBondLaw::surely_holds(st[l].fn, st[l].fs, st[l].mt, st[l].mb, R[l], sc[l], tc[l])), holds[l] != 0);
    }
  }
}

TEST(SimdKernels, TheRootFreeBreakFilterAgreesWithTheExactTestAtItsThreshold) {
  // Bonds loaded to within 1e-9 .. 1e-3 of their strength on either side: the filter may only
  // pass those the exact test (P&C 2004 eqs. 12-13) finds intact, and it must pass most of the
  // intact ones more than 1e-9 below the strength (else it gains nothing).
  const double R = 20e-6, A = kPi * R * R, sc = 1e7, tc = 2e7;
  int passed_below = 0, below = 0;
  for (double rel : {1e-3, 1e-6, 1e-9}) {
    for (double sgn : {-1.0, 1.0}) {
      const double f = (1.0 + sgn * rel);
      // Tension: sigma A = -Fn = f sc A; shear: tau A = |Fs| = f tc A; bending: 4 |Mb| / R = f sc A.
      const std::pair<double, Vector3d> cases[] = {{-f * sc * A, Vector3d::Zero()}, {0.0, Vector3d(f * tc * A, 0, 0)}};
      for (const auto& [fn, fs] : cases) {
        const std::uint8_t mode = ParallelBondLaw::break_mode(fn, fs, 0.0, Vector3d::Zero(), R, sc, tc);
        const bool pass = ParallelBondLaw::surely_holds(fn, fs, 0.0, Vector3d::Zero(), R, sc, tc);
        EXPECT_EQ(mode != 0, sgn > 0) << "rel " << rel;
        if (pass) {
          EXPECT_EQ(mode, 0) << "rel " << rel;
        }
        if (sgn < 0) {
          ++below;
          passed_below += pass;
        }
      }
      const Vector3d mb(0, f * sc * A * R / 4.0, 0);
      const std::uint8_t mode = ParallelBondLaw::break_mode(0.0, Vector3d::Zero(), 0.0, mb, R, sc, tc);
      if (ParallelBondLaw::surely_holds(0.0, Vector3d::Zero(), 0.0, mb, R, sc, tc)) {
        EXPECT_EQ(mode, 0);
      }
    }
  }
  EXPECT_GE(passed_below, 4) << "of " << below;  // all but the 1e-9 cases
}

TEST(SimdKernels, PackLoadsAndStoresMoveTheColumnsUnchanged) {
  // The bond loop loads four consecutive columns of a 3 x N matrix as a pack vector; it must hold
  // what four lane loads hold, and the store must put every value back where it came from.
  Rand r;
  Eigen::Matrix3Xd m(3, 9);
  for (Eigen::Index c = 0; c < m.cols(); ++c) m.col(c) = r.v(1.0);
  for (Eigen::Index k0 = 0; k0 + kLanes <= m.cols(); ++k0) {
    const Vec3P v = load_vec3_pack(m.data() + 3 * k0);
    for (int l = 0; l < kLanes; ++l) expect_same(m.col(k0 + l), v, l, "load");
    Eigen::Matrix3Xd out = Eigen::Matrix3Xd::Zero(3, m.cols());
    store_vec3_pack(out.data() + 3 * k0, v);
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (int a = 0; a < 3; ++a) EXPECT_EQ(out(a, c), c >= k0 && c < k0 + kLanes ? m(a, c) : 0.0) << "column " << c;
  }
  const Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(6, 1.0, 6.0);
  const Pack p = load_pack(s.data() + 1);
  for (int l = 0; l < kLanes; ++l) EXPECT_EQ(p[l], s[1 + l]);
}

TEST(SimdKernels, TheMotionRowsGatherEachLanesParticle) {
  // The pair and bond loops gather a pack's particles from the motion rows (x, R, v, m, omega per
  // slot): every lane must hold its own slot's values, whatever the slots' order or repeats (the
  // last pack of a loop repeats its last entry).
  Rand r;
  const int n = 7;
  std::vector<double> rows(kMotionRow * n);
  for (double& x : rows) x = r.u(-1.0, 1.0);
  for (const std::array<std::int32_t, kLanes> slot : {std::array<std::int32_t, kLanes>{0, 1, 2, 3},
                                                       std::array<std::int32_t, kLanes>{6, 2, 5, 2},
                                                       std::array<std::int32_t, kLanes>{4, 4, 4, 4}}) {
    const MotionPack g = gather_motion(rows.data(), slot.data());
    for (int l = 0; l < kLanes; ++l) {
      const double* row = rows.data() + kMotionRow * slot[static_cast<std::size_t>(l)];
      expect_same(Vector3d(row[0], row[1], row[2]), g.x, l, "x");
      EXPECT_EQ(g.r[l], row[3]) << "radius, lane " << l;
      expect_same(Vector3d(row[4], row[5], row[6]), g.v, l, "v");
      EXPECT_EQ(g.m[l], row[7]) << "mass, lane " << l;
      expect_same(Vector3d(row[8], row[9], row[10]), g.w, l, "omega");
    }
  }
}
