#include "pore/builder.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <unordered_map>

#include "common/buckets.hpp"
#include "common/error.hpp"
#include "pore/conductance.hpp"
#include "pore/geometry.hpp"

namespace rd::pore {

using Eigen::Vector3d;

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K, Vb0>;
// Hidden points are not kept (a grain hidden by its neighbours is counted from the vertices).
using Cb0 = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>, CGAL::Discard_hidden_points>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<int, K, Cb0>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Rt = CGAL::Regular_triangulation_3<K, Tds>;
using WPoint = K::Weighted_point_3;
using Cell = Rt::Cell_handle;

std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

// Overlapping grain pairs (i < j) by a sweep over x.
std::vector<std::pair<int, int>> overlapping_pairs(const Packing& p) {
  const int n = static_cast<int>(p.grains());
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return p.centre(0, a) < p.centre(0, b); });
  const double rmax = n > 0 ? p.radius.maxCoeff() : 0.0;
  std::vector<std::pair<int, int>> out;
  for (int a = 0; a < n; ++a) {
    const int i = order[static_cast<std::size_t>(a)];
    for (int b = a + 1; b < n; ++b) {
      const int j = order[static_cast<std::size_t>(b)];
      if (p.centre(0, j) - p.centre(0, i) > p.radius[i] + rmax) break;
      const double d = (p.centre.col(i) - p.centre.col(j)).norm();
      if (d < p.radius[i] + p.radius[j]) out.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct CellData {
  ClippedCell clip;
  Vector3d power_centre;
  double solid = 0;    // sectors - lenses (m^3)
  double cement = 0;   // m^3
  std::vector<std::pair<int, double>> grain_area;  // (grain, m^2)
  std::vector<std::pair<int, double>> bond_area;   // (bond, m^2)
  std::vector<std::pair<int, double>> bond_share;  // (bond, share of its ring in this cell)
  std::vector<std::pair<int, double>> wall_contact;  // (wall, m^2 of grain contact discs taken off its face)
};
// Throat area, perimeter, length and conductance from the facets with the cement of the bonds on
// their edges: each facet loses its bond's ring section (area), and the grain arcs under it give
// way to the cement's free edge (perimeter). The throat region's hydraulic radius scales with the
// facet's fluid area alone, R_h = R_h0 A / A0: contact cement fills the cusps at the grain
// contacts, which shortens the wetted perimeter too, and an A / P hydraulic radius would then rise
// - more conductance for less fluid - whereas Stokes flow's minimum-dissipation theorem says that
// solid added to the pore space can only lower the flow (Helmholtz-Korteweg). Holding the
// perimeter keeps the conductance monotone (g ~ A^3 for the Chareyre form); the region's own
// cement is not resolved in 3-D (an approximation, exact when the facet holds no cement). Facet
// conductances add up per throat; the throat length is the area-weighted mean of its facets'.
// Also the facets' section areas and the closed count.
void throats_from_facets(PoreNetwork& net, const Packing& p, ConductanceModel model) {
  const std::size_t nt = net.throat_a.size();
  const auto nf = static_cast<std::size_t>(net.facet_area0.size());
  std::vector<double> ta(nt, 0.0), tp(nt, 0.0), tl(nt, 0.0), tg(nt, 0.0);
  net.health.facets_closed = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const auto e = static_cast<Eigen::Index>(f);
    const double a0 = net.facet_area0[e], p0 = net.facet_perimeter0[e];
    double area = a0, perim = p0;
    for (auto k = net.facet_bond.offset[f]; k < net.facet_bond.offset[f + 1]; ++k) {
      const auto b = static_cast<std::size_t>(net.facet_bond.index[static_cast<std::size_t>(k)]);
      const int i = p.bond_i[b], j = p.bond_j[b];
      const CementSection c = cement_section(p.radius[i], p.radius[j], (p.centre.col(i) - p.centre.col(j)).norm(),
                                             p.bond_radius[static_cast<Eigen::Index>(b)]);
      net.facet_bond.value[static_cast<std::size_t>(k)] = c.area;
      area -= c.area;
      perim += c.free_edge - c.arc_i - c.arc_j;
    }
    if (a0 > 0 && !(area > 0)) ++net.health.facets_closed;
    area = std::max(area, 0.0);
    perim = std::max(perim, 0.0);
    ThroatGeometry g;
    g.area = area;
    g.perimeter = perim;
    g.hydraulic_radius = a0 > 0 ? net.facet_hydraulic_radius0[e] * (area / a0) : 0.0;
    g.length = net.facet_length[e];
    g.half_a = net.facet_half_a[e];
    g.half_b = net.facet_half_b[e];
    g.pore_volume_a = net.volume[net.facet_pore_a[f]];
    g.pore_volume_b = net.volume[net.facet_pore_b[f]];
    const auto t = static_cast<std::size_t>(net.facet_throat[f]);
    ta[t] += area;
    tp[t] += perim;
    tl[t] += area * g.length;
    tg[t] += area > 0 ? conductance(model, g, net.viscosity) : 0.0;
  }
  net.throat_area.resize(static_cast<Eigen::Index>(nt));
  net.throat_perimeter.resize(static_cast<Eigen::Index>(nt));
  net.throat_length.resize(static_cast<Eigen::Index>(nt));
  net.conductance.resize(static_cast<Eigen::Index>(nt));
  for (std::size_t t = 0; t < nt; ++t) {
    const auto e = static_cast<Eigen::Index>(t);
    net.throat_area[e] = ta[t];
    net.throat_perimeter[e] = tp[t];
    net.throat_length[e] = ta[t] > 0 ? tl[t] / ta[t] : 0.0;
    net.conductance[e] = tg[t];
  }
}
}  // namespace

double Csr::row_sum(std::size_t r) const {
  double s = 0;
  for (auto k = offset[r]; k < offset[r + 1]; ++k) s += value[static_cast<std::size_t>(k)];
  return s;
}

std::vector<std::string> NetworkHealth::problems() const {
  std::vector<std::string> out;
  if (volume_closure > 1e-9)
    out.push_back(fmt::format("pore + solid volume differs from the sample volume by {:.3g} (relative)", volume_closure));
  if (solid_closure > 1e-9)
    out.push_back(fmt::format("solid volume of the cells differs from the closed form by {:.3g} of the sample", solid_closure));
  if (hidden_grains > 0) out.push_back(fmt::format("{} grains are hidden in the regular triangulation", hidden_grains));
  if (nonpositive_pores > 0) out.push_back(fmt::format("{} pores have a non-positive fluid volume", nonpositive_pores));
  if (isolated_pores > 0) out.push_back(fmt::format("{} pores have no throat", isolated_pores));
  return out;
}

namespace {
// The wetted grain areas per pore from their raw sums (pore_grain_raw: sectors less the shares of
// caps under cement, overlaps and walls). The caps are shared among the cells around an edge by
// dihedral angle, which is exact for the grain's total but not cell by cell: a cap's share can
// exceed a thin cell's sector, and the entry comes out negative (51 entries on the 500-grain bonded
// sample of inputs/examples/triaxial_small.yaml, 18 before the wall caps were taken off). Per grain, the negative entries are set to 0 and the positive ones scaled down
// by the same factor, so that every grain's total stays its closed form (grain_free_area) and no
// pore holds a negative surface; health.negative_wetted counts the entries so corrected.
void grain_exposure_from_raw(PoreNetwork& net) {
  const Csr& raw = net.pore_grain_raw;
  std::size_t ng = 0;
  for (int g : raw.index) ng = std::max(ng, static_cast<std::size_t>(g) + 1);
  std::vector<double> pos(ng, 0.0), neg(ng, 0.0);
  net.health.negative_wetted = 0;
  for (std::size_t k = 0; k < raw.value.size(); ++k) {
    const auto g = static_cast<std::size_t>(raw.index[k]);
    const double a = raw.value[k];
    if (a < 0) {
      neg[g] += a;
      ++net.health.negative_wetted;
    } else {
      pos[g] += a;
    }
  }
  for (std::size_t k = 0; k < raw.value.size(); ++k) {
    const auto g = static_cast<std::size_t>(raw.index[k]);
    const double a = raw.value[k];
    net.pore_grain.value[k] = a <= 0 || pos[g] + neg[g] <= 0 ? 0.0 : a * (pos[g] + neg[g]) / pos[g];
  }
}
}  // namespace

void closed_form_exposure(const Packing& p, Eigen::VectorXd& grain_area, Eigen::VectorXd& ring_area,
                          Eigen::VectorXd& ring_volume, double& solid) {
  const std::size_t n = p.grains();
  grain_area.resize(static_cast<Eigen::Index>(n));
  solid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p.radius[static_cast<Eigen::Index>(i)];
    grain_area[static_cast<Eigen::Index>(i)] = 4 * std::numbers::pi * r * r;
    solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  std::unordered_map<std::uint64_t, int> bonded;
  ring_area.resize(static_cast<Eigen::Index>(p.bonds()));
  ring_volume.resize(static_cast<Eigen::Index>(p.bonds()));
  for (std::size_t b = 0; b < p.bonds(); ++b) {
    const int i = p.bond_i[b], j = p.bond_j[b];
    bonded[pair_key(i, j)] = static_cast<int>(b);
    const CementRing c = cement_ring(p.radius[i], p.radius[j], (p.centre.col(i) - p.centre.col(j)).norm(), p.bond_radius[static_cast<Eigen::Index>(b)]);
    ring_area[static_cast<Eigen::Index>(b)] = c.wetted_area;
    ring_volume[static_cast<Eigen::Index>(b)] = c.volume;
    grain_area[i] -= c.cap_i;
    grain_area[j] -= c.cap_j;
    solid += c.volume;
  }
  for (const auto& [i, j] : overlapping_pairs(p)) {
    const Overlap o = sphere_overlap(p.radius[i], p.radius[j], (p.centre.col(i) - p.centre.col(j)).norm());
    solid -= o.lens;
    if (bonded.count(pair_key(i, j))) continue;  // the caps are in the ring's (rho = max(Rb, rho_0))
    grain_area[i] -= o.cap_i;
    grain_area[j] -= o.cap_j;
  }
  // Grains pressed into a wall: their caps beyond it are outside the sample.
  for (std::size_t i = 0; i < n; ++i)
    for (const HalfSpace& h : p.region.planes) {
      const WallCap c = wall_cap(p.radius[static_cast<Eigen::Index>(i)], -h.distance(p.centre.col(static_cast<Eigen::Index>(i))));
      solid -= c.volume;
      grain_area[static_cast<Eigen::Index>(i)] -= c.area;
    }
}

PoreNetwork build_network(const Packing& p, const BuildOptions& opt) {
  validate(p, "packing");
  const ConductanceModel model = conductance_model(opt.conductance);
  const Region& box = p.region;
  const int ng = static_cast<int>(p.grains());
  if (ng < 4) throw InputError("a pore network needs at least 4 grains");
  const double rmax = p.radius.maxCoeff();
  const double rmean = p.radius.mean();

  // Vertices: grains, their mirror images across nearby walls, eight far corners.
  std::vector<Vector3d> pos;
  std::vector<double> rad;
  std::vector<int> grain_of;  // grain index or -1
  std::map<std::size_t, std::pair<int, int>> wall_image;  // vertex -> (grain, wall) of a single reflection
  for (int i = 0; i < ng; ++i) {
    pos.push_back(p.centre.col(i));
    rad.push_back(p.radius[i]);
    grain_of.push_back(i);
  }
  const double delta = opt.mirror_distance * rmax;
  for (int i = 0; i < ng; ++i) {
    // Reflections across every wall within delta, and their compositions across mutually
    // orthogonal walls (box edges and corners, platen and lateral wall).
    std::vector<std::pair<Vector3d, std::vector<std::size_t>>> images = {{p.centre.col(i), {}}};
    for (std::size_t w = 0; w < box.planes.size(); ++w) {
      const HalfSpace& h = box.planes[w];
      if (-h.distance(p.centre.col(i)) >= delta) continue;
      const std::size_t n0 = images.size();
      for (std::size_t k = 0; k < n0; ++k) {
        bool orthogonal = true;
        for (std::size_t u : images[k].second) orthogonal = orthogonal && std::abs(box.planes[u].normal.dot(h.normal)) < 1e-12;
        if (!orthogonal) continue;
        const Vector3d& y = images[k].first;
        auto used = images[k].second;
        used.push_back(w);
        images.emplace_back(y - 2 * h.distance(y) * h.normal, std::move(used));
      }
    }
    for (std::size_t k = 1; k < images.size(); ++k) {
      pos.push_back(images[k].first);
      rad.push_back(p.radius[i]);
      grain_of.push_back(-1);
      // A reflection across one wall: the grain-mirror edge carries the grain's cap beyond that wall.
      if (images[k].second.size() == 1) wall_image[pos.size() - 1] = {i, static_cast<int>(images[k].second[0])};
    }
  }
  const Vector3d pad = Vector3d::Constant(2 * delta) + 0.5 * (box.hi - box.lo);
  for (int c = 0; c < 8; ++c) {
    Vector3d x;
    for (int a = 0; a < 3; ++a) x[a] = (c >> a) & 1 ? box.hi[a] + pad[a] : box.lo[a] - pad[a];
    pos.push_back(x);
    rad.push_back(0.0);
    grain_of.push_back(-1);
  }

  Rt rt;
  {
    std::vector<std::pair<WPoint, int>> pts;
    pts.reserve(pos.size());
    for (std::size_t k = 0; k < pos.size(); ++k)
      pts.emplace_back(WPoint(K::Point_3(pos[k][0], pos[k][1], pos[k][2]), rad[k] * rad[k]), static_cast<int>(k));
    rt.insert(pts.begin(), pts.end());
  }

  PoreNetwork net;
  net.region = box;
  net.viscosity = opt.viscosity;
  net.conductance_model = opt.conductance;
  double solid_exact = 0;
  closed_form_exposure(p, net.grain_free_area, net.bond_ring_area, net.bond_ring_volume, solid_exact);
  net.health.sample_volume = box.volume;
  net.health.solid_volume_exact = solid_exact;

  {
    std::vector<char> present(static_cast<std::size_t>(ng), 0);
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
      const int g = grain_of[static_cast<std::size_t>(v->info())];
      if (g >= 0) present[static_cast<std::size_t>(g)] = 1;
    }
    net.health.hidden_grains = static_cast<std::size_t>(std::count(present.begin(), present.end(), 0));
  }
  auto P = [&](Rt::Vertex_handle v) -> const Vector3d& { return pos[static_cast<std::size_t>(v->info())]; };
  auto G = [&](Rt::Vertex_handle v) { return grain_of[static_cast<std::size_t>(v->info())]; };

  // One order for everything built from the triangulation, whatever order and orientation CGAL
  // gave its cells and edges (they follow its internal history, which depends on memory
  // addresses: two builds of one packing in one process differed in the last bit of 22 pore
  // volumes): cells by their vertices' input indices, each cell's vertices and each edge's ends
  // by input index, every construction (clipping, power centre, angles) from points in that order.
  auto sorted_vertices = [](Cell c) {
    std::array<Rt::Vertex_handle, 4> v = {c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3)};
    std::sort(v.begin(), v.end(), [](Rt::Vertex_handle a, Rt::Vertex_handle b) { return a->info() < b->info(); });
    return v;
  };
  std::vector<std::pair<std::array<int, 4>, Cell>> cell_order;
  for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) {
    c->info() = -1;
    const auto sv = sorted_vertices(c);
    cell_order.push_back({{sv[0]->info(), sv[1]->info(), sv[2]->info(), sv[3]->info()}, c});
  }
  std::sort(cell_order.begin(), cell_order.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  const auto power_centre = rt.geom_traits().construct_weighted_circumcenter_3_object();

  // Cells inside the box.
  std::vector<CellData> cells;
  std::vector<Cell> handles;
  cells.reserve(cell_order.size());
  handles.reserve(cell_order.size());
  for (const auto& [key, c] : cell_order) {
    const auto sv = sorted_vertices(c);
    const std::array<Vector3d, 4> v = {P(sv[0]), P(sv[1]), P(sv[2]), P(sv[3])};
    ClippedCell cl = clip_tet(v, box);
    if (!(cl.volume > 0)) continue;
    CellData d;
    d.clip = std::move(cl);
    d.grain_area.reserve(12);  // its 4 grains' sectors and the caps of the lenses on its 6 edges
    const auto pc = power_centre(sv[0]->point(), sv[1]->point(), sv[2]->point(), sv[3]->point());
    d.power_centre = Vector3d(pc.x(), pc.y(), pc.z());
    // A flat (sliver) cell's power centre is at infinity in floating point: use its centroid.
    if (!d.power_centre.allFinite() || (d.power_centre - d.clip.centroid).norm() > 1e3 * rmax) {
      d.power_centre = d.clip.centroid;
      ++net.health.sliver_cells;
    }
    for (int k = 0; k < 4; ++k) {
      const int g = G(sv[static_cast<std::size_t>(k)]);
      if (g < 0) continue;
      const double om = solid_angle(v[static_cast<std::size_t>(k)], v[static_cast<std::size_t>((k + 1) % 4)],
                                    v[static_cast<std::size_t>((k + 2) % 4)], v[static_cast<std::size_t>((k + 3) % 4)]);
      const double r = p.radius[g];
      d.solid += om * r * r * r / 3.0;
      d.grain_area.emplace_back(g, om * r * r);
    }
    c->info() = static_cast<int>(cells.size());
    cells.push_back(std::move(d));
    handles.push_back(c);
  }
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c)
    if (rt.is_infinite(c)) c->info() = -1;

  // Edges between grains: bonds and overlaps, shared among the cells around them.
  std::unordered_map<std::uint64_t, int> bond_of;
  for (std::size_t b = 0; b < p.bonds(); ++b) bond_of[pair_key(p.bond_i[b], p.bond_j[b])] = static_cast<int>(b);
  std::vector<char> bond_seen(p.bonds(), 0);
  std::vector<CementRing> rings(p.bonds());
  for (std::size_t b = 0; b < p.bonds(); ++b) {
    const int i = p.bond_i[b], j = p.bond_j[b];
    rings[b] = cement_ring(p.radius[i], p.radius[j], (p.centre.col(i) - p.centre.col(j)).norm(), p.bond_radius[static_cast<Eigen::Index>(b)]);
    if (rings[b].clamped) ++net.health.bonds_clamped;
  }
  const double two_pi = 2 * std::numbers::pi;
  // A grain pressed into a wall (DEM overlap): the sectors of the cells around the grain-mirror
  // edge count the grain's cap beyond the wall, which is outside the sample. That cap's volume and
  // curved area come off those cells and the contact disc off their wall faces, shared by dihedral
  // angle / 2 pi as a lens is. `seen` marks the (grain, wall) pairs done.
  std::set<std::pair<int, int>> wall_seen;
  // Calls f(cell, dihedral angle / 2 pi) for every kept cell around edge (va, vb): the share of
  // anything that sits on the edge (a lens, a bond's ring, a wall cap) that each cell takes.
  auto around_edge = [&](const Rt::Edge& e, Rt::Vertex_handle va, Rt::Vertex_handle vb, const auto& f) {
    auto circ = rt.incident_cells(e), done = circ;
    do {
      const Cell c = circ;
      const int ci = rt.is_infinite(c) ? -1 : c->info();
      if (ci >= 0) {
        std::array<Rt::Vertex_handle, 2> others;
        std::size_t n = 0;
        for (const auto& v : sorted_vertices(c))
          if (v != va && v != vb) others[n++] = v;
        f(cells[static_cast<std::size_t>(ci)], dihedral_angle(P(va), P(vb), P(others[0]), P(others[1])) / two_pi);
      }
      ++circ;
    } while (circ != done);
  };
  auto share_wall_cap = [&](CellData& d, int g, int w, double frac) {
    const WallCap c = wall_cap(p.radius[g], -box.planes[static_cast<std::size_t>(w)].distance(p.centre.col(g)));
    d.solid -= frac * c.volume;
    d.grain_area.emplace_back(g, -frac * c.area);
    d.wall_contact.emplace_back(w, -frac * c.disc);
  };
  auto add_wall_cap = [&](const Rt::Edge& e, Rt::Vertex_handle va, Rt::Vertex_handle vb) {
    if (G(va) < 0) std::swap(va, vb);
    const int g = G(va);
    const auto img = wall_image.find(static_cast<std::size_t>(vb->info()));
    if (g < 0 || img == wall_image.end() || img->second.first != g) return;
    const int w = img->second.second;
    if (wall_cap(p.radius[g], -box.planes[static_cast<std::size_t>(w)].distance(p.centre.col(g))).volume <= 0) return;
    wall_seen.insert({g, w});
    around_edge(e, va, vb, [&](CellData& d, double frac) { share_wall_cap(d, g, w, frac); });
  };
  // The edges that carry something: a bond, a lens (overlapping grains) or a wall cap (a grain
  // and its single mirror image), each once, in the order of their ends' input indices. Found from
  // the finite cells' six edges each, filtered before sorting, rather than by CGAL's finite-edge
  // iterator, which visits every edge and circulates around it to keep it at one cell only: on the
  // 8000-grain packing the edge phase (listing and the loop below) went from about a quarter of
  // the extraction to a fifth, the network bit for bit the same. The edges the iterator gave
  // beyond these contributed nothing (the loop skips them).
  std::vector<int> image_grain(pos.size(), -1);  // vertex -> the grain it mirrors once, else -1
  for (const auto& [v, gw] : wall_image) image_grain[v] = gw.first;
  auto carries = [&](int ia, int ib) {
    const int ga = grain_of[static_cast<std::size_t>(ia)], gb = grain_of[static_cast<std::size_t>(ib)];
    if (ga >= 0 && gb >= 0)
      return bond_of.count(pair_key(ga, gb)) > 0 ||
             sphere_overlap(p.radius[ga], p.radius[gb], (p.centre.col(ga) - p.centre.col(gb)).norm()).lens > 0;
    if (ga >= 0) return image_grain[static_cast<std::size_t>(ib)] == ga;
    if (gb >= 0) return image_grain[static_cast<std::size_t>(ia)] == gb;
    return false;
  };
  std::vector<std::pair<std::pair<int, int>, Rt::Edge>> edge_order;
  for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c)
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const int ia = c->vertex(i)->info(), ib = c->vertex(j)->info();
        if (carries(ia, ib)) edge_order.push_back({{std::min(ia, ib), std::max(ia, ib)}, Rt::Edge(c, i, j)});
      }
  std::sort(edge_order.begin(), edge_order.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  edge_order.erase(std::unique(edge_order.begin(), edge_order.end(), [](const auto& x, const auto& y) { return x.first == y.first; }),
                   edge_order.end());
  for (const auto& [key, e] : edge_order) {
    auto va = e.first->vertex(e.second), vb = e.first->vertex(e.third);
    if (va->info() > vb->info()) std::swap(va, vb);
    const int gi = G(va), gj = G(vb);
    if (gi < 0 || gj < 0) {
      add_wall_cap(e, va, vb);
      continue;
    }
    const double dist = (p.centre.col(gi) - p.centre.col(gj)).norm();
    const auto it = bond_of.find(pair_key(gi, gj));
    const int bond = it == bond_of.end() ? -1 : it->second;
    const Overlap ov = sphere_overlap(p.radius[gi], p.radius[gj], dist);
    if (bond < 0 && ov.lens <= 0) continue;
    double cap_i = ov.cap_i, cap_j = ov.cap_j;
    if (bond >= 0) {
      bond_seen[static_cast<std::size_t>(bond)] = 1;
      cap_i = rings[static_cast<std::size_t>(bond)].cap_i;
      cap_j = rings[static_cast<std::size_t>(bond)].cap_j;
    }
    around_edge(e, va, vb, [&](CellData& d, double frac) {
      d.solid -= frac * ov.lens;
      d.grain_area.emplace_back(gi, -frac * cap_i);
      d.grain_area.emplace_back(gj, -frac * cap_j);
      if (bond >= 0) {
        d.cement += frac * rings[static_cast<std::size_t>(bond)].volume;
        d.bond_area.emplace_back(bond, frac * rings[static_cast<std::size_t>(bond)].wetted_area);
        d.bond_share.emplace_back(bond, frac);
      }
    });
  }
  // Bonds whose grains are not joined by an edge: all of the ring goes to the cell holding the
  // bond's centre; the grains' caps come off the grains' entries in that cell (made if absent).
  for (std::size_t b = 0; b < p.bonds(); ++b) {
    if (bond_seen[b]) continue;
    ++net.health.bonds_not_edges;
    const int i = p.bond_i[b], j = p.bond_j[b];
    const Vector3d mid = 0.5 * (p.centre.col(i) + p.centre.col(j));
    const Cell c = rt.locate(WPoint(K::Point_3(mid[0], mid[1], mid[2]), 0.0));
    if (rt.is_infinite(c) || c->info() < 0)
      throw ModelError(fmt::format("bond {} lies outside the pore network", p.bond_id[b]));
    CellData& d = cells[static_cast<std::size_t>(c->info())];
    const Overlap ov = sphere_overlap(p.radius[i], p.radius[j], (p.centre.col(i) - p.centre.col(j)).norm());
    d.solid -= ov.lens;
    d.cement += rings[b].volume;
    d.bond_area.emplace_back(static_cast<int>(b), rings[b].wetted_area);
    d.bond_share.emplace_back(static_cast<int>(b), 1.0);
    d.grain_area.emplace_back(i, -rings[b].cap_i);
    d.grain_area.emplace_back(j, -rings[b].cap_j);
  }

  // Wall overlaps whose grain and mirror are not joined by an edge: all of the cap goes to the cell
  // holding the point half-way into the cap's depth, on the sample's side of the contact disc.
  for (int g = 0; g < ng; ++g)
    for (std::size_t w = 0; w < box.planes.size(); ++w) {
      const HalfSpace& h = box.planes[w];
      const double inside = -h.distance(p.centre.col(g));
      if (wall_cap(p.radius[g], inside).volume <= 0) continue;
      ++net.health.wall_overlaps;
      if (wall_seen.count({g, static_cast<int>(w)})) continue;
      ++net.health.wall_overlaps_not_edges;
      const Vector3d x = p.centre.col(g) + (inside - 0.5 * (p.radius[g] - inside)) * h.normal;
      const Cell c = rt.locate(WPoint(K::Point_3(x[0], x[1], x[2]), 0.0));
      if (rt.is_infinite(c) || c->info() < 0) continue;  // the solid closure reports what is lost
      share_wall_cap(cells[static_cast<std::size_t>(c->info())], g, static_cast<int>(w), 1.0);
    }

  // Facets between kept cells: throats, and the merging of cells that share a power centre.
  struct Facet {
    int a, b;
    ThroatGeometry geo;
    std::array<int, 3> bonds{-1, -1, -1};  // bonds on the facet's edges
  };
  std::vector<Facet> facets;
  const int nc = static_cast<int>(cells.size());
  facets.reserve(2 * cells.size());  // about two facets per cell
  UnionFind uf(nc);
  // Per cell, the neighbour across its largest facet (where a cell too small to hold fluid goes).
  std::vector<std::pair<double, int>> widest(static_cast<std::size_t>(nc), {-1.0, -1});
  for (int ci = 0; ci < nc; ++ci) {
    const Cell c = handles[static_cast<std::size_t>(ci)];
    const auto sv = sorted_vertices(c);
    for (std::size_t opposite = 0; opposite < 4; ++opposite) {  // facets in the order of their opposite vertex
      const Cell nbh = c->neighbor(c->index(sv[opposite]));
      const int cj = rt.is_infinite(nbh) ? -1 : nbh->info();
      if (cj <= ci) continue;  // each facet once; facets to dropped cells are not throats
      const CellData& A = cells[static_cast<std::size_t>(ci)];
      const CellData& B = cells[static_cast<std::size_t>(cj)];
      std::array<Rt::Vertex_handle, 3> fv;
      for (std::size_t k = 0, n = 0; k < 4; ++k)
        if (k != opposite) fv[n++] = sv[k];
      const Vector3d &x0 = P(fv[0]), &x1 = P(fv[1]), &x2 = P(fv[2]);
      const ClippedTriangle tri = clip_triangle(x0, x1, x2, box);
      for (const auto& [me, other] : {std::pair{ci, cj}, std::pair{cj, ci}})
        if (tri.area > widest[static_cast<std::size_t>(me)].first) widest[static_cast<std::size_t>(me)] = {tri.area, other};
      const double len = (A.power_centre - B.power_centre).norm();
      if (len < opt.merge_tolerance * rmean) {
        uf.unite(ci, cj);
        continue;
      }
      if (!(tri.area > 0)) continue;
      double area = tri.area, perim = tri.wall_edge;
      const std::array<const Vector3d*, 3> xs = {&x0, &x1, &x2};
      for (int k = 0; k < 3; ++k) {
        const int g = G(fv[static_cast<std::size_t>(k)]);
        if (g < 0) continue;
        const double th = corner_angle(*xs[static_cast<std::size_t>(k)], *xs[static_cast<std::size_t>((k + 1) % 3)], *xs[static_cast<std::size_t>((k + 2) % 3)]);
        area -= 0.5 * th * p.radius[g] * p.radius[g];
        perim += th * p.radius[g];
      }
      // Hydraulic radius of the throat region: tetrahedra (facet, power centre) on both sides; every
      // vertex with a radius is solid there (mirror grains too: the wall acts as a symmetry plane).
      double vreg = 0, vsol = 0, ssol = 0;
      for (const Vector3d* pc : {&A.power_centre, &B.power_centre}) {
        vreg += tet_volume(x0, x1, x2, *pc);
        for (int k = 0; k < 3; ++k) {
          const double r = rad[static_cast<std::size_t>(fv[static_cast<std::size_t>(k)]->info())];
          if (r <= 0) continue;
          const double om = solid_angle(*xs[static_cast<std::size_t>(k)], *xs[static_cast<std::size_t>((k + 1) % 3)],
                                        *xs[static_cast<std::size_t>((k + 2) % 3)], *pc);
          vsol += om * r * r * r / 3;
          ssol += om * r * r;
        }
      }
      Facet fc{ci, cj, {}};
      for (int k = 0, n = 0; k < 3; ++k) {
        const int g = G(fv[static_cast<std::size_t>(k)]), h = G(fv[static_cast<std::size_t>((k + 1) % 3)]);
        if (g < 0 || h < 0) continue;
        if (const auto it = bond_of.find(pair_key(g, h)); it != bond_of.end()) fc.bonds[static_cast<std::size_t>(n++)] = it->second;
      }
      fc.geo.hydraulic_radius = ssol > 0 ? std::max(vreg - vsol, 0.0) / ssol : 0.0;
      fc.geo.area = std::max(area, 0.0);
      fc.geo.perimeter = perim;
      fc.geo.length = len;
      const Vector3d nrm = (x1 - x0).cross(x2 - x0).normalized();
      fc.geo.half_a = std::abs(nrm.dot(A.power_centre - x0));
      fc.geo.half_b = std::abs(nrm.dot(B.power_centre - x0));
      facets.push_back(fc);
    }
  }

  // Cells whose fluid is below `small_cell_fraction` of their volume (a grain sector reaching past
  // the cell's far face, or cement filling it) join the neighbour across their widest facet.
  for (int ci = 0; ci < nc; ++ci) {
    const CellData& d = cells[static_cast<std::size_t>(ci)];
    const double fluid = d.clip.volume - d.solid - d.cement;
    const int to = widest[static_cast<std::size_t>(ci)].second;
    if (fluid <= opt.small_cell_fraction * d.clip.volume && to >= 0) {
      uf.unite(ci, to);
      ++net.health.small_cells_merged;
    }
  }

  // Pores = merged cells.
  std::vector<int> pore_of(static_cast<std::size_t>(nc));
  int np = 0;
  {
    std::vector<int> root_id(static_cast<std::size_t>(nc), -1);
    for (int ci = 0; ci < nc; ++ci) {
      const int r = uf.find(ci);
      if (root_id[static_cast<std::size_t>(r)] < 0) root_id[static_cast<std::size_t>(r)] = np++;
      pore_of[static_cast<std::size_t>(ci)] = root_id[static_cast<std::size_t>(r)];
    }
  }
  net.health.merged_cells = static_cast<std::size_t>(nc - np);
  net.centroid = Eigen::Matrix3Xd::Zero(3, np);
  net.cell_volume = Eigen::VectorXd::Zero(np);
  net.volume = Eigen::VectorXd::Zero(np);
  net.cement_volume = Eigen::VectorXd::Zero(np);
  Eigen::VectorXd solid = Eigen::VectorXd::Zero(np);
  net.grain_solid_volume = Eigen::VectorXd::Zero(np);
  for (int ci = 0; ci < nc; ++ci) {
    const int q = pore_of[static_cast<std::size_t>(ci)];
    const CellData& d = cells[static_cast<std::size_t>(ci)];
    net.cell_volume[q] += d.clip.volume;
    net.centroid.col(q) += d.clip.volume * d.clip.centroid;
    solid[q] += d.solid + d.cement;
    net.grain_solid_volume[q] += d.solid;
    net.cement_volume[q] += d.cement;
  }
  double sum_cell = 0, sum_solid = 0, sum_pore = 0;
  const double vol_floor = 1e-12 * net.health.sample_volume / std::max(np, 1);
  for (int q = 0; q < np; ++q) {
    net.centroid.col(q) /= net.cell_volume[q];
    double v = net.cell_volume[q] - solid[q];
    if (v <= 0) {
      ++net.health.nonpositive_pores;
      v = vol_floor;
    }
    net.volume[q] = v;
    sum_cell += net.cell_volume[q];
    sum_solid += solid[q];
    sum_pore += net.cell_volume[q] - solid[q];
  }
  // Per pore, the sums by grain, bond or wall of its cells' entries: the cells of a pore in
  // ascending order, each cell's entries in the order it got them, summed per index from 0 in that
  // order (a stable sort by index keeps it), rows by ascending index. Flat scratch arrays instead
  // of a map per pore: the same sums bit for bit, without a tree node per (pore, index).
  const Buckets cells_of_pore = bucket_items(static_cast<std::size_t>(nc), static_cast<std::size_t>(np),
                                             [&](std::size_t ci) { return pore_of[ci]; });
  const std::vector<std::int32_t>& cell_start = cells_of_pore.offset;
  const std::vector<std::int32_t>& cell_list = cells_of_pore.item;
  std::vector<std::pair<int, double>> items;
  auto to_csr = [&](Csr& out, const auto& entries_of_cell) {
    out = Csr{};
    for (int q = 0; q < np; ++q) {
      items.clear();
      for (auto k = cell_start[static_cast<std::size_t>(q)]; k < cell_start[static_cast<std::size_t>(q) + 1]; ++k)
        entries_of_cell(cells[static_cast<std::size_t>(cell_list[static_cast<std::size_t>(k)])], items);
      std::stable_sort(items.begin(), items.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (std::size_t k = 0; k < items.size();) {
        const int idx = items[k].first;
        double sum = 0.0;
        for (; k < items.size() && items[k].first == idx; ++k) sum += items[k].second;
        out.index.push_back(idx);
        out.value.push_back(sum);
      }
      out.offset.push_back(static_cast<std::int64_t>(out.index.size()));
    }
  };
  auto append = [](const std::vector<std::pair<int, double>>& from, std::vector<std::pair<int, double>>& to) {
    to.insert(to.end(), from.begin(), from.end());
  };
  to_csr(net.pore_grain_raw, [&](const CellData& d, auto& to) { append(d.grain_area, to); });
  net.pore_grain = net.pore_grain_raw;
  grain_exposure_from_raw(net);
  to_csr(net.pore_bond, [&](const CellData& d, auto& to) { append(d.bond_area, to); });
  to_csr(net.pore_bond_share, [&](const CellData& d, auto& to) { append(d.bond_share, to); });
  net.bond_radius = p.bond_radius;
  to_csr(net.pore_wall, [&](const CellData& d, auto& to) {
    for (const auto& [w, a] : d.clip.wall_area)
      if (a > 0) to.emplace_back(w, a);
    append(d.wall_contact, to);
  });
  for (double& a : net.pore_wall.value) a = std::max(a, 0.0);  // a contact disc's share may exceed a small face: no negative wall area
  net.health.cell_volume = sum_cell;
  net.health.solid_volume = sum_solid;
  net.health.pore_volume = sum_pore;
  net.health.volume_closure = std::abs(sum_pore + sum_solid - net.health.sample_volume) / net.health.sample_volume;
  net.health.solid_closure = std::abs(sum_solid - solid_exact) / net.health.sample_volume;
  if (std::abs(sum_cell - net.health.sample_volume) > 1e-6 * net.health.sample_volume)
    throw ModelError(fmt::format("the triangulation covers {:.6g} of the sample volume {:.6g} m3 (mirror_distance too small?)",
                                 sum_cell, net.health.sample_volume));

  // Throats: facets between distinct pores, parallel facets of one pair combined.
  std::unordered_map<std::uint64_t, std::size_t> throat_of;  // throats numbered in facet order
  std::vector<Eigen::Index> kept;
  for (std::size_t k = 0; k < facets.size(); ++k) {
    const Facet& f = facets[k];
    const int a = pore_of[static_cast<std::size_t>(f.a)], b = pore_of[static_cast<std::size_t>(f.b)];
    if (a == b) continue;
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto [it, fresh] = throat_of.try_emplace(static_cast<std::uint64_t>(key.first) << 32 | static_cast<std::uint32_t>(key.second),
                                             net.throat_a.size());
    if (fresh) {
      net.throat_a.push_back(key.first);
      net.throat_b.push_back(key.second);
    }
    net.facet_throat.push_back(static_cast<std::int32_t>(it->second));
    net.facet_pore_a.push_back(a);
    net.facet_pore_b.push_back(b);
    kept.push_back(static_cast<Eigen::Index>(k));
  }
  const auto nf = static_cast<Eigen::Index>(kept.size());
  for (Eigen::VectorXd* v : {&net.facet_area0, &net.facet_perimeter0, &net.facet_hydraulic_radius0, &net.facet_length,
                             &net.facet_half_a, &net.facet_half_b})
    v->resize(nf);
  net.facet_bond = Csr{};
  for (Eigen::Index k = 0; k < nf; ++k) {
    const Facet& f = facets[static_cast<std::size_t>(kept[static_cast<std::size_t>(k)])];
    net.facet_area0[k] = f.geo.area;
    net.facet_perimeter0[k] = f.geo.perimeter;
    net.facet_hydraulic_radius0[k] = f.geo.hydraulic_radius;
    net.facet_length[k] = f.geo.length;
    net.facet_half_a[k] = f.geo.half_a;
    net.facet_half_b[k] = f.geo.half_b;
    for (int b : f.bonds)
      if (b >= 0) {
        net.facet_bond.index.push_back(b);
        net.facet_bond.value.push_back(0.0);
      }
    net.facet_bond.offset.push_back(static_cast<std::int64_t>(net.facet_bond.index.size()));
  }
  const std::size_t nt = net.throat_a.size();
  throats_from_facets(net, p, model);
  std::vector<int> degree(static_cast<std::size_t>(np), 0);
  for (std::size_t t = 0; t < nt; ++t) {
    ++degree[static_cast<std::size_t>(net.throat_a[t])];
    ++degree[static_cast<std::size_t>(net.throat_b[t])];
  }
  net.health.isolated_pores = static_cast<std::size_t>(std::count(degree.begin(), degree.end(), 0));
  return net;
}

void update_bond_radii(PoreNetwork& net, const Packing& p) {
  validate(p, "packing");
  const std::size_t nb = p.bonds();
  if (nb != static_cast<std::size_t>(net.bond_radius.size()) || p.grains() != static_cast<std::size_t>(net.grain_free_area.size()))
    throw ModelError(fmt::format("the network was built for {} grains and {} bonds, the packing has {} and {}: rebuild it",
                                 net.grain_free_area.size(), net.bond_radius.size(), p.grains(), nb));
  std::vector<CementRing> before(nb), after(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const int i = p.bond_i[b], j = p.bond_j[b];
    const double d = (p.centre.col(i) - p.centre.col(j)).norm();
    before[b] = cement_ring(p.radius[i], p.radius[j], d, net.bond_radius[static_cast<Eigen::Index>(b)]);
    after[b] = cement_ring(p.radius[i], p.radius[j], d, p.bond_radius[static_cast<Eigen::Index>(b)]);
  }
  auto add_to_grain = [&](std::size_t q, int g, double delta) {
    for (auto k = net.pore_grain_raw.offset[q]; k < net.pore_grain_raw.offset[q + 1]; ++k)
      if (net.pore_grain_raw.index[static_cast<std::size_t>(k)] == g) {
        net.pore_grain_raw.value[static_cast<std::size_t>(k)] += delta;
        return;
      }
    throw ModelError(fmt::format("pore {} has no entry for grain {} of one of its bonds: rebuild the network", q, g));
  };
  const std::size_t np = net.pores();
  const double vol_floor = 1e-12 * net.health.sample_volume / static_cast<double>(std::max<std::size_t>(np, 1));
  net.health.nonpositive_pores = 0;
  double sum_solid = 0, sum_pore = 0;
  for (std::size_t q = 0; q < np; ++q) {
    const auto e = static_cast<Eigen::Index>(q);
    for (auto k = net.pore_bond_share.offset[q]; k < net.pore_bond_share.offset[q + 1]; ++k) {
      const auto b = static_cast<std::size_t>(net.pore_bond_share.index[static_cast<std::size_t>(k)]);
      const double share = net.pore_bond_share.value[static_cast<std::size_t>(k)];
      net.cement_volume[e] += share * (after[b].volume - before[b].volume);
      net.pore_bond.value[static_cast<std::size_t>(k)] = share * after[b].wetted_area;
      add_to_grain(q, p.bond_i[b], share * (before[b].cap_i - after[b].cap_i));
      add_to_grain(q, p.bond_j[b], share * (before[b].cap_j - after[b].cap_j));
    }
    const double solid = net.grain_solid_volume[e] + net.cement_volume[e];
    double v = net.cell_volume[e] - solid;
    sum_solid += solid;
    sum_pore += v;
    if (v <= 0) {
      ++net.health.nonpositive_pores;
      v = vol_floor;
    }
    net.volume[e] = v;
  }
  grain_exposure_from_raw(net);
  double solid_exact = 0;
  closed_form_exposure(p, net.grain_free_area, net.bond_ring_area, net.bond_ring_volume, solid_exact);
  net.bond_radius = p.bond_radius;
  net.health.solid_volume = sum_solid;
  net.health.pore_volume = sum_pore;
  net.health.solid_volume_exact = solid_exact;
  net.health.volume_closure = std::abs(sum_pore + sum_solid - net.health.sample_volume) / net.health.sample_volume;
  net.health.solid_closure = std::abs(sum_solid - solid_exact) / net.health.sample_volume;
  throats_from_facets(net, p, conductance_model(net.conductance_model));
}

}  // namespace rd::pore
