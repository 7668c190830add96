#include "pore/geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace rd::pore {

using Eigen::Vector3d;

double solid_angle(const Vector3d& apex, const Vector3d& b, const Vector3d& c, const Vector3d& d) {
  const Vector3d a1 = b - apex, b1 = c - apex, c1 = d - apex;
  const double la = a1.norm(), lb = b1.norm(), lc = c1.norm();
  const double num = std::abs(a1.dot(b1.cross(c1)));
  const double den = la * lb * lc + a1.dot(b1) * lc + a1.dot(c1) * lb + b1.dot(c1) * la;
  double w = 2.0 * std::atan2(num, den);
  if (w < 0) w += 2.0 * std::numbers::pi;
  return w;
}

double dihedral_angle(const Vector3d& p0, const Vector3d& p1, const Vector3d& p2, const Vector3d& p3) {
  const Vector3d e = (p1 - p0).normalized();
  Vector3d u = p2 - p0, v = p3 - p0;
  u -= e * e.dot(u);
  v -= e * e.dot(v);
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

double corner_angle(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d u = b - a, v = c - a;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

double tet_volume(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d) {
  return std::abs((b - a).dot((c - a).cross(d - a))) / 6.0;
}

namespace {
using Polygon = std::vector<Vector3d>;

// Keeps the part of a polygon with h.distance(x) <= 0; collects the points created on the plane.
Polygon clip_polygon(const Polygon& in, const HalfSpace& h, std::vector<Vector3d>* cut) {
  Polygon out;
  const std::size_t n = in.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vector3d& p = in[k];
    const Vector3d& q = in[(k + 1) % n];
    const double dp = h.distance(p), dq = h.distance(q);
    if (dp <= 0) out.push_back(p);
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) {
      const double t = dp / (dp - dq);
      const Vector3d x = p + t * (q - p);
      out.push_back(x);
      if (cut) cut->push_back(x);
    } else if (dp == 0 && cut) {
      cut->push_back(p);
    }
  }
  return out;
}

// Orders points lying on the plane of h around their mean, counter-clockwise about h.normal (the
// outward normal of the kept side), dropping duplicates.
Polygon close_cut(std::vector<Vector3d> pts, const HalfSpace& h) {
  Polygon out;
  if (pts.size() < 3) return out;
  Vector3d m = Vector3d::Zero();
  for (const auto& p : pts) m += p;
  m /= static_cast<double>(pts.size());
  const Vector3d u = h.normal.unitOrthogonal(), v = h.normal.cross(u);
  std::sort(pts.begin(), pts.end(), [&](const Vector3d& p, const Vector3d& q) {
    return std::atan2((p - m).dot(v), (p - m).dot(u)) < std::atan2((q - m).dot(v), (q - m).dot(u));
  });
  double scale = 0;
  for (const auto& p : pts) scale = std::max(scale, (p - m).norm());
  for (const auto& p : pts)
    if (out.empty() || (p - out.back()).norm() > 1e-12 * scale) out.push_back(p);
  if (out.size() > 1 && (out.front() - out.back()).norm() <= 1e-12 * scale) out.pop_back();
  if (out.size() < 3) out.clear();
  return out;
}

double polygon_area(const Polygon& p) {
  Vector3d a = Vector3d::Zero();
  for (std::size_t k = 1; k + 1 < p.size(); ++k) a += (p[k] - p[0]).cross(p[k + 1] - p[0]);
  return 0.5 * a.norm();
}
}  // namespace

ClippedCell clip_tet(const std::array<Vector3d, 4>& v, const Region& region) {
  ClippedCell out;
  bool inside = true;
  for (const auto& p : v) inside = inside && region.contains(p);
  if (inside) {
    out.volume = tet_volume(v[0], v[1], v[2], v[3]);
    out.centroid = 0.25 * (v[0] + v[1] + v[2] + v[3]);
    return out;
  }
  // Every vertex strictly beyond one plane: nothing is left (what the clipping below returns then,
  // without building its polygons), as for the cells among the mirror images and far corners.
  for (const HalfSpace& h : region.planes)
    if (h.distance(v[0]) > 0 && h.distance(v[1]) > 0 && h.distance(v[2]) > 0 && h.distance(v[3]) > 0) return out;
  // Faces oriented outward.
  std::vector<Polygon> faces = {{v[0], v[2], v[1]}, {v[0], v[1], v[3]}, {v[1], v[2], v[3]}, {v[0], v[3], v[2]}};
  if ((v[1] - v[0]).dot((v[2] - v[0]).cross(v[3] - v[0])) < 0)
    for (auto& f : faces) std::reverse(f.begin(), f.end());
  for (std::size_t w = 0; w < region.planes.size(); ++w) {
    const HalfSpace& h = region.planes[w];
    bool any_out = false;
    for (const auto& f : faces)
      for (const auto& p : f) any_out = any_out || h.distance(p) > 0;
    if (!any_out) continue;
    std::vector<Polygon> next;
    std::vector<Vector3d> cut;
    for (const auto& f : faces) {
      Polygon g = clip_polygon(f, h, &cut);
      if (g.size() >= 3) next.push_back(std::move(g));
    }
    Polygon cap = close_cut(cut, h);
    if (!cap.empty()) {
      out.wall_area.emplace_back(static_cast<int>(w), polygon_area(cap));
      next.push_back(std::move(cap));
    }
    faces = std::move(next);
    if (faces.empty()) return out;
  }
  // A cut face can be clipped away again by a later plane (a corner): keep only areas that remain.
  for (auto& [w, a] : out.wall_area) {
    double remain = 0;
    const HalfSpace& h = region.planes[static_cast<std::size_t>(w)];
    for (const auto& f : faces) {
      bool on = true;
      for (const auto& p : f) on = on && std::abs(h.distance(p)) <= 1e-12 * (region.hi - region.lo).norm();
      if (on) remain += polygon_area(f);
    }
    a = remain;
  }
  // Volume and centroid by the divergence theorem, fanning every face from a reference point.
  const Vector3d o = faces[0][0];
  double vol = 0;
  Vector3d cen = Vector3d::Zero();
  for (const auto& f : faces)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) {
      const double t = (f[0] - o).dot((f[k] - o).cross(f[k + 1] - o)) / 6.0;
      vol += t;
      cen += t * 0.25 * (o + f[0] + f[k] + f[k + 1]);
    }
  out.volume = std::max(vol, 0.0);
  out.centroid = vol > 0 ? Vector3d(cen / vol) : o;
  return out;
}

ClippedTriangle clip_triangle(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Region& region) {
  ClippedTriangle out;
  if (region.contains(a) && region.contains(b) && region.contains(c)) {
    out.area = 0.5 * (b - a).cross(c - a).norm();
    return out;
  }
  Polygon p = {a, b, c};
  for (std::size_t w = 0; w < region.planes.size() && p.size() >= 3; ++w) p = clip_polygon(p, region.planes[w], nullptr);
  if (p.size() < 3) return out;
  out.area = polygon_area(p);
  const double tol = 1e-9 * (region.hi - region.lo).norm();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vector3d& x = p[k];
    const Vector3d& y = p[(k + 1) % p.size()];
    for (const auto& h : region.planes)
      if (std::abs(h.distance(x)) <= tol && std::abs(h.distance(y)) <= tol) {
        out.wall_edge += (y - x).norm();
        break;
      }
  }
  return out;
}

Overlap sphere_overlap(double ri, double rj, double d) {
  Overlap o;
  if (d >= ri + rj || d <= 0) return o;
  const double h = ri + rj - d;
  o.lens = std::numbers::pi * h * h * (d * d + 2 * d * rj - 3 * rj * rj + 2 * d * ri + 6 * ri * rj - 3 * ri * ri) / (12 * d);
  const double x = (d * d + ri * ri - rj * rj) / (2 * d);  // from centre i to the overlap plane
  o.radius = std::sqrt(std::max(ri * ri - x * x, 0.0));
  o.cap_i = 2 * std::numbers::pi * ri * (ri - x);
  o.cap_j = 2 * std::numbers::pi * rj * (rj - (d - x));
  return o;
}

WallCap wall_cap(double r, double distance) {
  WallCap c;
  const double h = std::min(r - distance, 2 * r);
  if (!(h > 0)) return c;
  c.volume = std::numbers::pi * h * h * (3 * r - h) / 3;
  c.area = 2 * std::numbers::pi * r * h;
  c.disc = std::numbers::pi * std::max(2 * r * h - h * h, 0.0);
  return c;
}

CementSection cement_section(double ri, double rj, double d, double rb) {
  CementSection c;
  rb = std::min(rb, std::min(ri, rj));
  const double r0 = sphere_overlap(ri, rj, d).radius;
  if (!(rb > r0)) return c;
  auto D = [](double r, double rho) {
    const double u = rho / r;
    if (u < 1e-2) return rho * rho * rho / (6.0 * r) * (1.0 + u * u * (3.0 / 20.0 + u * u * (3.0 / 56.0)));
    return r * rho - 0.5 * (rho * std::sqrt(std::max(r * r - rho * rho, 0.0)) + r * r * std::asin(std::min(u, 1.0)));
  };
  const double sep = d - ri - rj;
  c.area = std::max(sep * (rb - r0) + D(ri, rb) - D(ri, r0) + D(rj, rb) - D(rj, r0), 0.0);
  auto arc = [&](double r) { return r * (std::asin(std::min(rb / r, 1.0)) - std::asin(std::min(r0 / r, 1.0))); };
  c.arc_i = arc(ri);
  c.arc_j = arc(rj);
  auto drop = [](double r, double rho) { return rho * rho / (r + std::sqrt(std::max(r * r - rho * rho, 0.0))); };
  c.free_edge = std::max(sep + drop(ri, rb) + drop(rj, rb), 0.0);
  return c;
}

CementRing cement_ring(double ri, double rj, double d, double rb) {
  CementRing c;
  const double rmin = std::min(ri, rj);
  if (rb > rmin) {
    rb = rmin;
    c.clamped = true;
  }
  const Overlap ov = sphere_overlap(ri, rj, d);
  const double r0 = ov.radius;
  const double rc = std::max(rb, r0);
  auto cap = [](double r, double rho) { return 2 * std::numbers::pi * r * (r - std::sqrt(std::max(r * r - rho * rho, 0.0))); };
  c.cap_i = cap(ri, rc);
  c.cap_j = cap(rj, rc);
  if (rb <= r0) return c;
  // Written without cancellation: with s = sqrt(R^2 - rho^2), R - s = rho^2 / (R + s) and
  // int_0^rho 2 pi x (R - sqrt(R^2 - x^2)) dx = pi g(R, rho), g = rho^4 (R + 2 s) / (3 (R + s)^2).
  const double pi = std::numbers::pi;
  auto s_of = [](double r, double rho) { return std::sqrt(std::max(r * r - rho * rho, 0.0)); };
  auto g = [&](double r, double rho) {
    const double s = s_of(r, rho);
    return std::pow(rho, 4) * (r + 2 * s) / (3 * (r + s) * (r + s));
  };
  const double sep = d - ri - rj;  // surface separation on the axis (< 0 when overlapping)
  c.volume = pi * sep * (rb * rb - r0 * r0) + pi * (g(ri, rb) - g(ri, r0) + g(rj, rb) - g(rj, r0));
  c.volume = std::max(c.volume, 0.0);
  auto drop = [&](double r, double rho) { return rho * rho / (r + s_of(r, rho)); };  // R - s
  const double gap = sep + drop(ri, rb) + drop(rj, rb);
  c.wetted_area = 2 * pi * rb * std::max(gap, 0.0);
  return c;
}

}  // namespace rd::pore
