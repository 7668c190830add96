// Pore network: geometry against closed forms, the tiling of the sample (pore + solid = sample),
// exposure sums against the closed-form grain and ring surfaces, and permeability against
// Zick & Homsy (1982) for a simple-cubic array and Kozeny-Carman for a random dense packing;
// linearity in the pressure drop and isotropy.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "pore/builder.hpp"
#include "pore/flow.hpp"
#include "pore/geometry.hpp"
#include "common/error.hpp"
#include "../pore_test_util.hpp"

using namespace rd::pore;
using Eigen::Vector3d;

namespace {
const std::string kPacking = std::string(REACTDEM_TEST_DIR) + "/data/packing8000/packing.txt";

}  // namespace

TEST(PoreGeometry, SolidAndDihedralAnglesOfACubeCorner) {
  // The corner tetrahedron of a cube: a right-angled corner subtends 1/8 of the sphere (pi/2 sr).
  const Vector3d o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  EXPECT_NEAR(solid_angle(o, x, y, z), std::numbers::pi / 2, 1e-14);
  EXPECT_NEAR(dihedral_angle(o, x, y, z), std::numbers::pi / 2, 1e-14);
  // Regular tetrahedron: dihedral acos(1/3), solid angle 3 acos(1/3) - pi.
  const Vector3d a(1, 1, 1), b(1, -1, -1), c(-1, 1, -1), d(-1, -1, 1);
  EXPECT_NEAR(dihedral_angle(a, b, c, d), std::acos(1.0 / 3.0), 1e-14);
  EXPECT_NEAR(solid_angle(a, b, c, d), 3 * std::acos(1.0 / 3.0) - std::numbers::pi, 1e-14);
}

TEST(PoreGeometry, ClippedTetrahedronAgainstAnalyticVolumes) {
  Box b;
  b.lo = Vector3d::Zero();
  b.hi = Vector3d::Ones();
  const Region box = Region::from_box(b);
  // Tetrahedron (0,0,0), (2,0,0), (0,2,0), (0,0,2): inside the unit cube is the cube minus the corner
  // tetrahedron x + y + z > 2 at (1,1,1): 1 - 1/6.
  ClippedCell c = clip_tet({Vector3d(0, 0, 0), Vector3d(2, 0, 0), Vector3d(0, 2, 0), Vector3d(0, 0, 2)}, box);
  EXPECT_NEAR(c.volume, 1.0 - 1.0 / 6.0, 1e-14);
  ASSERT_EQ(c.wall_area.size(), 3u);       // cuts on x = 1, y = 1, z = 1: triangles y + z <= 1 etc.
  for (const auto& [w, area] : c.wall_area) EXPECT_NEAR(area, 0.5, 1e-14) << w;
  // A tetrahedron wholly inside.
  c = clip_tet({Vector3d(0.1, 0.1, 0.1), Vector3d(0.9, 0.1, 0.1), Vector3d(0.1, 0.9, 0.1), Vector3d(0.1, 0.1, 0.9)}, box);
  EXPECT_NEAR(c.volume, std::pow(0.8, 3) / 6.0, 1e-15);
  // A triangle crossing x = 1: (0,0,.5), (2,0,.5), (0,2,.5) -> the part with x <= 1 inside y <= 1.
  const ClippedTriangle t = clip_triangle(Vector3d(0, 0, .5), Vector3d(2, 0, .5), Vector3d(0, 2, .5), box);
  EXPECT_NEAR(t.area, 1.0, 1e-14);  // the unit square (x + y <= 2 holds everywhere in it)
  EXPECT_NEAR(t.wall_edge, 4.0, 1e-12);   // all four edges of the square lie on walls
}

TEST(PoreGeometry, CementRingAgainstSmallRadiusLimitAndQuadrature) {
  const double ri = 1e-4, rj = 6e-5, d = ri + rj;
  const double rstar = ri * rj / (ri + rj);
  // Small Rb: V -> pi Rb^4 / (4 R*), A -> pi Rb^3 / R* (DESIGN.md s.3); relative error O((Rb/R)^2).
  const double rb = 1e-3 * rj;
  const CementRing small = cement_ring(ri, rj, d, rb);
  EXPECT_NEAR(small.volume / (std::numbers::pi * std::pow(rb, 4) / (4 * rstar)), 1.0, 1e-5);
  EXPECT_NEAR(small.wetted_area / (std::numbers::pi * std::pow(rb, 3) / rstar), 1.0, 1e-5);
  // Large Rb and an overlap: the closed form against a midpoint quadrature of 2 pi rho gap(rho).
  const double dd = 0.97 * d, rb2 = 0.8 * rj;
  const CementRing big = cement_ring(ri, rj, dd, rb2);
  const Overlap ov = sphere_overlap(ri, rj, dd);
  const int n = 200000;
  double v = 0;
  for (int k = 0; k < n; ++k) {
    const double rho = ov.radius + (rb2 - ov.radius) * (k + 0.5) / n;
    v += 2 * std::numbers::pi * rho * (dd - std::sqrt(ri * ri - rho * rho) - std::sqrt(rj * rj - rho * rho));
  }
  v *= (rb2 - ov.radius) / n;
  EXPECT_NEAR(big.volume / v, 1.0, 1e-8);  // midpoint rule error ~ (h/L)^2 = 2.5e-11
  // Lens volume of equal spheres at distance d: pi (4r + d)(2r - d)^2 / 12.
  const double r = 1.0, dl = 1.5;
  EXPECT_NEAR(sphere_overlap(r, r, dl).lens, std::numbers::pi * (4 * r + dl) * std::pow(2 * r - dl, 2) / 12, 1e-14);
}

TEST(PoreGeometry, CementSectionAgainstQuadrature) {
  // The ring's half-section S = int_{rho_0}^{Rb} gap(rho) drho against a midpoint quadrature of the
  // gap itself, for touching, separated and overlapping grains of unequal radii; the covered arcs
  // and the free edge against their definitions; the small-radius series and the closed form meet
  // at the switch (u = 0.01) to 1e-9 (the closed form's cancellation there is ~1e-11).
  const double ri = 1e-4, rj = 6e-5;
  for (double d : {ri + rj, 1.02 * (ri + rj), 0.97 * (ri + rj)}) {
    for (double rb : {0.05 * rj, 0.4 * rj, 0.9 * rj}) {
      const CementSection c = cement_section(ri, rj, d, rb);
      const double r0 = sphere_overlap(ri, rj, d).radius;
      if (rb <= r0) {
        EXPECT_EQ(c.area, 0.0);
        continue;
      }
      const int n = 200000;
      double q = 0;
      for (int k = 0; k < n; ++k) {
        const double rho = r0 + (rb - r0) * (k + 0.5) / n;
        q += d - std::sqrt(ri * ri - rho * rho) - std::sqrt(rj * rj - rho * rho);
      }
      q *= (rb - r0) / n;
      EXPECT_NEAR(c.area / q, 1.0, 1e-8) << d << " " << rb;  // midpoint error ~ (h/L)^2 = 2.5e-11
      EXPECT_NEAR(c.arc_i, ri * (std::asin(rb / ri) - std::asin(r0 / ri)), 1e-15);
      EXPECT_NEAR(c.free_edge, d - std::sqrt(ri * ri - rb * rb) - std::sqrt(rj * rj - rb * rb), 1e-16);
    }
  }
  // No cement, or cement inside the overlap circle, takes nothing.
  EXPECT_EQ(cement_section(ri, rj, ri + rj, 0.0).area, 0.0);
  EXPECT_EQ(cement_section(ri, rj, ri + rj, 0.0).free_edge, 0.0);
  const double at = 1e-2 * rj;  // the series / closed-form switch of the smaller grain
  const CementSection lo = cement_section(ri, rj, ri + rj, at * (1 - 1e-12)), hi = cement_section(ri, rj, ri + rj, at * (1 + 1e-12));
  EXPECT_NEAR(lo.area / hi.area, 1.0, 1e-9);
}

TEST(PoreNetwork, CementNarrowsTheThroatsItSitsIn) {
  // Simple-cubic array with bonds along x, flow along z: the faces across z are squares of side 2a
  // with a quarter disc at each corner and a bond on the two edges along x. Each face's fluid area
  // is 4a^2 - pi a^2 - 2 S(Rb) and its wetted perimeter 2 pi a - 4 a asin(Rb/a) + 2 gap(Rb), exactly
  // (touching grains: S = 2 [a Rb - (Rb sqrt(a^2 - Rb^2) + a^2 asin(Rb/a)) / 2]). Bonds of radius
  // 0 change nothing (bit for bit); the permeability falls as the cement grows; the update path
  // equals the rebuild.
  const double a = 5e-5;
  const Packing bare = rd::test::cubic_packing(5, a);
  const double k_bare = solve_flow(build_network(bare)).permeability;
  Packing zero = rd::test::cubic_packing(5, a, rd::test::LatticeBonds::along_x, 0.0);
  EXPECT_EQ(solve_flow(build_network(zero)).permeability, k_bare);
  double k_before = k_bare;
  for (double f : {0.2, 0.4, 0.6}) {
    const double rb = f * a;
    const Packing p = rd::test::cubic_packing(5, a, rd::test::LatticeBonds::along_x, rb);
    const PoreNetwork net = build_network(p);
    const double S = 2 * (a * rb - 0.5 * (rb * std::sqrt(a * a - rb * rb) + a * a * std::asin(rb / a)));
    const double gap = 2 * (a - std::sqrt(a * a - rb * rb));
    const double area = 4 * a * a - std::numbers::pi * a * a - 2 * S;
    const double perim = 2 * std::numbers::pi * a - 4 * a * std::asin(rb / a) + 2 * gap;
    int faces = 0;
    for (std::size_t t = 0; t < net.throats(); ++t) {
      const Vector3d dc = net.centroid.col(net.throat_b[t]) - net.centroid.col(net.throat_a[t]);
      const double cx = net.centroid(0, net.throat_a[t]), cy = net.centroid(1, net.throat_a[t]);
      // Interior faces across z (the pores away from the lateral walls).
      if (std::abs(dc[0]) > 1e-9 * a || std::abs(dc[1]) > 1e-9 * a || std::abs(std::abs(dc[2]) - 2 * a) > 1e-9 * a) continue;
      if (cx < 2 * a || cx > 8 * a || cy < 2 * a || cy > 8 * a) continue;
      ++faces;
      EXPECT_NEAR(net.throat_area[static_cast<Eigen::Index>(t)] / area, 1.0, 1e-12) << f;
      EXPECT_NEAR(net.throat_perimeter[static_cast<Eigen::Index>(t)] / perim, 1.0, 1e-12) << f;
    }
    EXPECT_GT(faces, 0);
    const double k = solve_flow(net).permeability;
    EXPECT_LT(k, k_before) << f;
    k_before = k;
    // From another radius by the update: the throats equal the rebuild's.
    Packing from = p;
    from.bond_radius *= 0.5;
    PoreNetwork upd = build_network(from);
    update_bond_radii(upd, p);
    ASSERT_EQ(upd.throats(), net.throats());
    const double gscale = net.conductance.maxCoeff();
    for (Eigen::Index t = 0; t < net.conductance.size(); ++t) {
      EXPECT_NEAR(upd.throat_area[t], net.throat_area[t], 1e-12 * 4 * a * a);
      EXPECT_NEAR(upd.conductance[t], net.conductance[t], 1e-12 * gscale);
    }
    EXPECT_EQ(upd.health.facets_closed, net.health.facets_closed);
  }
}

TEST(PoreNetwork, TwoBuildsOfOnePackingAreBitIdentical) {
  // CGAL's cells and edges come in an order (and with a vertex orientation) that follows its
  // internal history, which depends on memory addresses; the builder orders everything by input
  // index, so a second build in the same process - after other allocations - gives the same bits
  // (before it did not: 22 pore volumes differed in the last bit, which a resumed run, rebuilding
  // its network, then carried into every pore's chemistry).
  Packing p = read_text_packing(kPacking);
  // Cement on every pair closer than 1.01 (Ri + Rj): its ring volumes go to the cells around each
  // bond's edge, summed in the edges' order.
  for (std::size_t i = 0; i < p.grains(); ++i)
    for (std::size_t j = i + 1; j < p.grains(); ++j) {
      const auto a = static_cast<Eigen::Index>(i), b = static_cast<Eigen::Index>(j);
      if ((p.centre.col(a) - p.centre.col(b)).norm() < 1.01 * (p.radius[a] + p.radius[b])) {
        p.bond_id.push_back(static_cast<std::int64_t>(p.bond_id.size()));
        p.bond_i.push_back(static_cast<std::int32_t>(i));
        p.bond_j.push_back(static_cast<std::int32_t>(j));
      }
    }
  p.bond_radius = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(p.bond_id.size()), 0.3 * p.radius.minCoeff());
  ASSERT_GT(p.bonds(), 1000u);
  const PoreNetwork a = build_network(p);
  std::vector<std::vector<double>> churn;
  for (int k = 0; k < 50; ++k) churn.emplace_back(static_cast<std::size_t>(100 + 37 * k), 1.0);
  const PoreNetwork b = build_network(p);
  ASSERT_EQ(a.pores(), b.pores());
  EXPECT_TRUE(a.volume == b.volume);
  EXPECT_TRUE(a.cement_volume == b.cement_volume);
  EXPECT_TRUE(a.centroid == b.centroid);
  EXPECT_TRUE(a.throat_a == b.throat_a && a.throat_b == b.throat_b);
  EXPECT_TRUE(a.conductance == b.conductance);
  EXPECT_TRUE(a.pore_grain.value == b.pore_grain.value);
  EXPECT_TRUE(a.pore_bond.value == b.pore_bond.value);
}

TEST(PoreNetwork, RandomPackingTilesTheSampleAndExposureSumsAreExact) {
  const Packing p = read_text_packing(kPacking);
  const PoreNetwork net = build_network(p);
  const NetworkHealth& h = net.health;
  // The clipped cells tile the box; the grain sectors add up to the spheres (solid angles 4 pi per
  // grain, dihedral angles 2 pi per edge): both exact up to round-off.
  EXPECT_LT(h.volume_closure, 1e-9);
  EXPECT_LT(h.solid_closure, 1e-9);
  EXPECT_EQ(h.hidden_grains, 0u);
  EXPECT_EQ(h.isolated_pores, 0u);
  // Solid fraction of the packing: 0.630 (../shared/peers/dem/README.md).
  EXPECT_NEAR(1.0 - net.porosity(), 0.630, 0.005);
  std::vector<double> grain_sum(p.grains(), 0.0);
  for (std::size_t q = 0; q < net.pores(); ++q)
    for (auto k = net.pore_grain.offset[q]; k < net.pore_grain.offset[q + 1]; ++k)
      grain_sum[static_cast<std::size_t>(net.pore_grain.index[static_cast<std::size_t>(k)])] += net.pore_grain.value[static_cast<std::size_t>(k)];
  double worst = 0;
  for (std::size_t g = 0; g < p.grains(); ++g)
    worst = std::max(worst, std::abs(grain_sum[g] - net.grain_free_area[static_cast<Eigen::Index>(g)]) / net.grain_free_area[static_cast<Eigen::Index>(g)]);
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(h.nonpositive_pores, 0u);
  EXPECT_EQ(h.negative_wetted, 0u);
}

// Negative wetted areas (issue 8): cement caps shared among the cells around a bond's edge by
// dihedral angle can exceed a thin cell's grain sector. On the random packing bonded at every
// contact with thick cement some raw entries are negative; the network's entries are never
// negative and every grain's total is still its closed form (the grain's other entries absorb it).
TEST(PoreNetwork, NegativeWettedAreasAreRedistributedOverTheGrain) {
  Packing p = read_text_packing(kPacking);
  for (std::size_t i = 0; i < p.grains(); ++i)
    for (std::size_t j = i + 1; j < p.grains(); ++j) {
      const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
      if ((p.centre.col(ii) - p.centre.col(jj)).norm() > 1.02 * (p.radius[ii] + p.radius[jj])) continue;
      p.bond_id.push_back(static_cast<std::int64_t>(p.bond_id.size()));
      p.bond_i.push_back(static_cast<int>(i));
      p.bond_j.push_back(static_cast<int>(j));
    }
  ASSERT_GT(p.bond_id.size(), 1000u);
  p.bond_radius.resize(static_cast<Eigen::Index>(p.bond_id.size()));
  for (std::size_t b = 0; b < p.bond_id.size(); ++b)
    p.bond_radius[static_cast<Eigen::Index>(b)] = 0.6 * std::min(p.radius[p.bond_i[b]], p.radius[p.bond_j[b]]);
  p.bond_mineral.assign(p.bond_id.size(), 0);
  const PoreNetwork net = build_network(p);
  std::size_t raw_negative = 0;
  for (double v : net.pore_grain_raw.value) raw_negative += v < 0 ? 1 : 0;
  EXPECT_GT(raw_negative, 0u) << "the case this test is about did not arise";
  EXPECT_EQ(net.health.negative_wetted, raw_negative);
  std::vector<double> sum(p.grains(), 0.0);
  for (std::size_t k = 0; k < net.pore_grain.value.size(); ++k) {
    EXPECT_GE(net.pore_grain.value[k], 0.0);
    sum[static_cast<std::size_t>(net.pore_grain.index[k])] += net.pore_grain.value[k];
  }
  double worst = 0;
  for (std::size_t g = 0; g < p.grains(); ++g) {
    const double exact = net.grain_free_area[static_cast<Eigen::Index>(g)];
    if (exact > 0) worst = std::max(worst, std::abs(sum[g] - exact) / exact);
  }
  EXPECT_LT(worst, 1e-9);  // round-off of the sector and cap sums, as the unbonded test
}

TEST(PoreNetwork, BondExposureSumsToTheRingSurface) {
  const double a = 5e-5;
  const Packing p = rd::test::cubic_packing(4, a, rd::test::LatticeBonds::along_x, 0.3 * a);
  const PoreNetwork net = build_network(p);
  std::vector<double> sum(p.bonds(), 0.0);
  for (std::size_t q = 0; q < net.pores(); ++q)
    for (auto k = net.pore_bond.offset[q]; k < net.pore_bond.offset[q + 1]; ++k)
      sum[static_cast<std::size_t>(net.pore_bond.index[static_cast<std::size_t>(k)])] += net.pore_bond.value[static_cast<std::size_t>(k)];
  for (std::size_t b = 0; b < p.bonds(); ++b) EXPECT_NEAR(sum[b] / net.bond_ring_area[static_cast<Eigen::Index>(b)], 1.0, 1e-9);
  EXPECT_LT(net.health.volume_closure, 1e-9);
  EXPECT_LT(net.health.solid_closure, 1e-9);
  EXPECT_EQ(net.health.bonds_not_edges, 0u);
}

// Grains pressed into the walls (a DEM sample's boundary grains overlap their platens): a cubic
// array whose six walls are moved in by h, so that each of the 6 n^2 boundary contacts cuts a cap
// of height h off a grain. The solid inside the box is then N 4/3 pi a^3 - 6 n^2 V_cap(h) exactly,
// the grains' wetted area N 4 pi a^2 - 6 n^2 2 pi a h, and the walls' wetted area their faces less
// 6 n^2 contact discs pi (2 a h - h^2) (spherical caps). Before the correction the pores lost the
// caps (the sectors counted them beyond the walls).
TEST(PoreNetwork, GrainWallOverlapsLeaveTheSample) {
  const double a = 5e-5, h = 0.02 * a;
  const int n = 3;
  Packing p = rd::test::cubic_packing(n, a);
  p.box.lo = Eigen::Vector3d::Constant(h);
  p.box.hi = Eigen::Vector3d::Constant(2 * a * n - h);
  p.region = Region::from_box(p.box);
  const PoreNetwork net = build_network(p);
  const double pi = std::numbers::pi, side = 2 * a * n - 2 * h;
  const double contacts = 6.0 * n * n, grains = static_cast<double>(n * n * n);
  const WallCap cap = wall_cap(a, a - h);
  EXPECT_NEAR(cap.volume, pi * h * h * (3 * a - h) / 3, 1e-15 * a * a * a);
  EXPECT_EQ(net.health.wall_overlaps, static_cast<std::size_t>(contacts));
  const double solid = grains * 4.0 / 3.0 * pi * a * a * a - contacts * cap.volume;
  // Round-off of the clipping and angle sums: 1e-9 of the sample, as the other tiling tests.
  EXPECT_NEAR(net.health.pore_volume, side * side * side - solid, 1e-9 * side * side * side);
  EXPECT_NEAR(net.health.solid_volume_exact, solid, 1e-12 * solid);
  EXPECT_LT(net.health.volume_closure, 1e-9);
  EXPECT_LT(net.health.solid_closure, 1e-9);
  double grain_area = 0, wall_area = 0;
  for (double v : net.pore_grain.value) grain_area += v;
  for (double v : net.pore_wall.value) wall_area += v;
  const double grains_exact = grains * 4 * pi * a * a - contacts * 2 * pi * a * h;
  EXPECT_NEAR(grain_area / grains_exact, 1.0, 1e-9);
  EXPECT_NEAR(wall_area / (6 * side * side - contacts * pi * (2 * a * h - h * h)), 1.0, 1e-9);
  EXPECT_EQ(net.health.negative_wetted, 0u);
}

TEST(PoreNetwork, SimpleCubicPermeabilityAgainstZickHomsy) {
  const double a = 5e-5;
  // Zick & Homsy (1982), J. Fluid Mech. 115:13: touching spheres in a simple-cubic array, drag
  // coefficient K = 42.1 at solid fraction pi/6, so k = 2 a^2 / (9 c K) = 0.0101 a^2.
  const double k_zh = 2 * a * a / (9 * (std::numbers::pi / 6) * 42.1);
  for (int n : {4, 6}) {
    const Packing p = rd::test::cubic_packing(n, a);
    const PoreNetwork net = build_network(p);
    const FlowResult f = solve_flow(net);
    // Measured: 0.979 k_ZH for every n (the walls are mirror planes of the array, so there is no
    // size effect). The deviation is the model's (Chareyre et al. 2012: a Poiseuille form with the
    // throat region's hydraulic radius, alpha = 1/2); 5 % holds it while a wrong sector, area or
    // length (each moves k by 10 % or more) fails.
    EXPECT_NEAR(f.permeability / k_zh, 1.0, 0.05) << n;
    EXPECT_NEAR(f.outflow_rate / f.flow_rate, 1.0, 1e-9);
  }
}

TEST(PoreNetwork, RandomPackingPermeabilityLinearIsotropicAndNearKozenyCarman) {
  const Packing p = read_text_packing(kPacking);
  const PoreNetwork net = build_network(p);
  FlowOptions o;
  const FlowResult z1 = solve_flow(net, o);
  o.pressure_drop = 7.5e4;
  const FlowResult z2 = solve_flow(net, o);
  EXPECT_NEAR(z2.permeability / z1.permeability, 1.0, 1e-9);
  EXPECT_NEAR(z1.outflow_rate / z1.flow_rate, 1.0, 1e-9);
  o.pressure_drop = 1e3;
  o.axis = 0;
  const FlowResult x = solve_flow(net, o);
  o.axis = 1;
  const FlowResult y = solve_flow(net, o);
  const double phi = net.porosity();
  double d2 = 0, d3 = 0;
  for (Eigen::Index g = 0; g < p.radius.size(); ++g) {
    d2 += std::pow(2 * p.radius[g], 2);
    d3 += std::pow(2 * p.radius[g], 3);
  }
  const double dsauter = d3 / d2;
  const double kc = dsauter * dsauter * phi * phi * phi / (180 * (1 - phi) * (1 - phi));
  // Measured: k_z / KC = 1.27 (Sauter diameter, Carman's constant 180). Kozeny-Carman itself is an
  // empirical fit with a constant between 150 and 180 and a factor-2 scatter for random packings
  // (Carman 1937; Bear 1972, s.5.10): the network must land within that factor.
  EXPECT_GT(z1.permeability / kc, 0.5);
  EXPECT_LT(z1.permeability / kc, 2.0);
  // Isotropy: the packing was compacted along z, the three directions measured within 3.1 %; the
  // statistical spread of an 8000-grain sample's pore network permeability is a few per cent.
  EXPECT_NEAR(x.permeability / z1.permeability, 1.0, 0.06);
  EXPECT_NEAR(y.permeability / z1.permeability, 1.0, 0.06);
}

TEST(PoreNetwork, TheThreeFlowSolversGiveOnePermeability) {
  // AMG-preconditioned CG (the default), Jacobi CG and the sparse LDL^T on the 46,264 pores of the
  // dense packing. The iterative ones stop at a relative residual of 1e-12; measured, all three
  // agree to 2.2e-11 in k and AMG's pressures lie 1.0e-11 from LDL^T's. 1e-9 is the linearity
  // test's bound above: an AMG cycle that were not symmetric or lost the coarse correction would
  // converge to a wrong answer or not at all.
  const PoreNetwork net = build_network(read_text_packing(kPacking));
  FlowOptions o;
  const FlowResult amg = solve_flow(net, o);
  o.solver = "cg";
  const FlowResult cg = solve_flow(net, o);
  o.solver = "ldlt";
  const FlowResult ldlt = solve_flow(net, o);
  EXPECT_NEAR(amg.permeability / ldlt.permeability, 1.0, 1e-9);
  EXPECT_NEAR(cg.permeability / ldlt.permeability, 1.0, 1e-9);
  EXPECT_LT((amg.pressure - ldlt.pressure).norm() / ldlt.pressure.norm(), 1e-9);
  // Measured: 43 iterations against 2,306.
  EXPECT_LT(amg.iterations * 20, cg.iterations) << amg.iterations << " vs " << cg.iterations;
  o.solver = "multigrid";
  EXPECT_THROW(solve_flow(net, o), rd::InputError);
}

TEST(PoreNetwork, CylindricalSampleTilesThePrismAndFlowsAlongItsAxis) {
  // The grains of the dense packing that lie wholly inside a cylinder (a 48-sided prism) of radius
  // 0.7 mm about the box axis, between its platens.
  const Packing full = read_text_packing(kPacking);
  const Vector3d c = 0.5 * (full.box.lo + full.box.hi);
  const double rc = 7e-4;
  const Region region = Region::cylinder(c[0], c[1], rc, full.box.lo[2], full.box.hi[2], 48);
  Packing p;
  std::vector<int> keep;
  for (int g = 0; g < static_cast<int>(full.grains()); ++g) {
    const Vector3d x = full.centre.col(g);
    bool inside = true;
    for (const auto& h : region.planes) inside = inside && h.distance(x) + full.radius[g] <= 0;
    if (inside) keep.push_back(g);
  }
  p.centre.resize(3, static_cast<Eigen::Index>(keep.size()));
  p.radius.resize(static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) {
    p.centre.col(static_cast<Eigen::Index>(k)) = full.centre.col(keep[k]);
    p.radius[static_cast<Eigen::Index>(k)] = full.radius[keep[k]];
    p.id.push_back(static_cast<std::int64_t>(k));
  }
  p.box.lo = region.lo;
  p.box.hi = region.hi;
  p.region = region;
  const PoreNetwork net = build_network(p);
  EXPECT_LT(net.health.volume_closure, 1e-9);
  EXPECT_LT(net.health.solid_closure, 1e-9);
  EXPECT_EQ(net.health.hidden_grains, 0u);
  const FlowResult f = solve_flow(net);
  EXPECT_GT(f.permeability, 0);
  EXPECT_NEAR(f.outflow_rate / f.flow_rate, 1.0, 1e-9);
  EXPECT_THROW(solve_flow(net, FlowOptions{0, 1e3, "cg", 1e-12, nullptr}), rd::InputError);  // no walls across x
}

TEST(PoreNetwork, BondRadiusUpdateEqualsARebuild) {
  // Cement dissolves: every bond's radius drops by 20 %. The update (no triangulation) must give
  // what a rebuild gives: fluid and cement volumes per pore, ring areas per (pore, bond), grain
  // wetted areas per (pore, grain), the closed forms and the closures, to round-off (1e-12).
  const double a = 5e-5;
  Packing p = rd::test::cubic_packing(5, a, rd::test::LatticeBonds::along_x, 0.3 * a);
  PoreNetwork net = build_network(p);
  ASSERT_EQ(net.health.small_cells_merged, 0u);  // the pore partition does not depend on the cement here
  p.bond_radius *= 0.8;
  update_bond_radii(net, p);
  const PoreNetwork ref = build_network(p);
  ASSERT_EQ(net.pores(), ref.pores());
  const double vscale = ref.volume.maxCoeff(), ascale = ref.grain_free_area.maxCoeff();
  EXPECT_LT((net.volume - ref.volume).cwiseAbs().maxCoeff() / vscale, 1e-12);
  EXPECT_LT((net.cement_volume - ref.cement_volume).cwiseAbs().maxCoeff() / vscale, 1e-12);
  ASSERT_EQ(net.pore_bond.value.size(), ref.pore_bond.value.size());
  for (std::size_t k = 0; k < ref.pore_bond.value.size(); ++k) EXPECT_NEAR(net.pore_bond.value[k], ref.pore_bond.value[k], 1e-12 * ascale);
  ASSERT_EQ(net.pore_grain.value.size(), ref.pore_grain.value.size());
  for (std::size_t k = 0; k < ref.pore_grain.value.size(); ++k) EXPECT_NEAR(net.pore_grain.value[k], ref.pore_grain.value[k], 1e-12 * ascale);
  EXPECT_LT(net.health.solid_closure, 1e-9);
  EXPECT_LT(net.health.volume_closure, 1e-9);
  // A packing with another bond count is refused with the advice to rebuild.
  Packing fewer = p;
  fewer.bond_id.pop_back();
  fewer.bond_i.pop_back();
  fewer.bond_j.pop_back();
  fewer.bond_radius.conservativeResize(fewer.bond_radius.size() - 1);
  fewer.bond_mineral.pop_back();
  EXPECT_THROW(update_bond_radii(net, fewer), rd::ModelError);
}
