#include "pore/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/constants.hpp"
#include "common/error.hpp"

namespace rd::pore {

namespace {
std::vector<std::vector<double>> read_numbers(const std::string& file, std::size_t columns, const char* layout) {
  std::ifstream in(file);
  if (!in) throw IoError(fmt::format("{}: cannot open the file", file));
  std::vector<std::vector<double>> rows;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ss(line);
    std::vector<double> v;
    std::string tok;
    while (ss >> tok) {
      try {
        std::size_t used = 0;
        const double x = std::stod(tok, &used);
        if (used != tok.size() || !std::isfinite(x)) throw std::invalid_argument(tok);
        v.push_back(x);
      } catch (const std::exception&) {
        throw InputError(fmt::format("{}:{}: '{}' is not a finite number (expected {})", file, lineno, tok, layout));
      }
    }
    if (v.empty()) continue;
    if (v.size() != columns)
      throw InputError(fmt::format("{}:{}: {} values, expected {} ({})", file, lineno, v.size(), columns, layout));
    rows.push_back(std::move(v));
  }
  return rows;
}
}  // namespace

Packing read_text_packing(const std::string& file) {
  const auto rows = read_numbers(file, 4, "x y z r in metres");
  const std::string box_file = (std::filesystem::path(file).parent_path() / "box.txt").string();
  if (!std::filesystem::exists(box_file))
    throw IoError(fmt::format("{}: no box.txt beside the packing (it holds the walls: xlo xhi ylo yhi zlo zhi, m)", box_file));
  const auto b = read_numbers(box_file, 6, "xlo xhi ylo yhi zlo zhi in metres");
  if (b.size() != 1) throw InputError(fmt::format("{}: expected one line 'xlo xhi ylo yhi zlo zhi', found {}", box_file, b.size()));
  Packing p;
  p.centre.resize(3, static_cast<Eigen::Index>(rows.size()));
  p.radius.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    for (int a = 0; a < 3; ++a) p.centre(a, static_cast<Eigen::Index>(k)) = rows[k][static_cast<std::size_t>(a)];
    p.radius[static_cast<Eigen::Index>(k)] = rows[k][3];
    p.id.push_back(static_cast<std::int64_t>(k));
  }
  for (int a = 0; a < 3; ++a) {
    p.box.lo[a] = b[0][static_cast<std::size_t>(2 * a)];
    p.box.hi[a] = b[0][static_cast<std::size_t>(2 * a + 1)];
  }
  p.bond_radius.resize(0);
  p.region = Region::from_box(p.box);
  validate(p, file);
  return p;
}

bool Region::contains(const Eigen::Vector3d& x) const {
  for (const auto& h : planes)
    if (h.distance(x) > 0) return false;
  return true;
}

Region Region::from_box(const Box& b) {
  Region r;
  const char* names[] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      HalfSpace h;
      h.normal = Eigen::Vector3d::Zero();
      h.normal[a] = side == 0 ? -1.0 : 1.0;
      h.offset = side == 0 ? -b.lo[a] : b.hi[a];
      h.name = names[2 * a + side];
      r.axis_plane[static_cast<std::size_t>(a)][static_cast<std::size_t>(side)] = static_cast<int>(r.planes.size());
      r.planes.push_back(h);
    }
  r.volume = b.volume();
  r.lo = b.lo;
  r.hi = b.hi;
  return r;
}

Region Region::cylinder(double cx, double cy, double rad, double z_lo, double z_hi, int sides) {
  Region r;
  HalfSpace lo, hi;
  lo.normal = -Eigen::Vector3d::UnitZ();
  lo.offset = -z_lo;
  lo.name = "zlo";
  hi.normal = Eigen::Vector3d::UnitZ();
  hi.offset = z_hi;
  hi.name = "zhi";
  r.axis_plane[2] = {0, 1};
  r.planes = {lo, hi};
  const double pi = kPi;
  for (int k = 0; k < sides; ++k) {
    const double th = 2 * pi * (k + 0.5) / sides;
    HalfSpace h;
    h.normal = Eigen::Vector3d(std::cos(th), std::sin(th), 0.0);
    h.offset = h.normal.dot(Eigen::Vector3d(cx, cy, 0)) + rad;
    h.name = fmt::format("lateral{}", k);
    r.planes.push_back(h);
  }
  r.volume = sides * rad * rad * std::tan(pi / sides) * (z_hi - z_lo);
  const double rc = rad / std::cos(pi / sides);
  r.lo = Eigen::Vector3d(cx - rc, cy - rc, z_lo);
  r.hi = Eigen::Vector3d(cx + rc, cy + rc, z_hi);
  return r;
}

void validate(const Packing& p, const std::string& what) {
  const std::size_t n = p.grains();
  if (static_cast<std::size_t>(p.centre.cols()) != n || p.id.size() != n)
    throw InputError(fmt::format("{}: {} centres, {} radii, {} ids: the arrays must agree", what, p.centre.cols(), n, p.id.size()));
  if (p.region.planes.size() < 4 || !(p.region.volume > 0))
    throw InputError(fmt::format("{}: the walls enclose no volume", what));
  for (int a = 0; a < 3; ++a)
    if (!(p.region.hi[a] > p.region.lo[a]))
      throw InputError(fmt::format("{}: wall {} must exceed wall {} ({} <= {})", what, "xyz"[a] + std::string("hi"),
                                   "xyz"[a] + std::string("lo"), p.region.hi[a], p.region.lo[a]));
  for (std::size_t k = 0; k < n; ++k) {
    const auto e = static_cast<Eigen::Index>(k);
    if (!(p.radius[e] > 0) || !std::isfinite(p.radius[e]))
      throw InputError(fmt::format("{}: grain {} (id {}) has radius {}; radii must be positive", what, k, p.id[k], p.radius[e]));
    if (!p.centre.col(e).allFinite() || !p.region.contains(p.centre.col(e)))
      throw InputError(fmt::format("{}: grain {} (id {}) at ({:g}, {:g}, {:g}) m lies outside the walls", what, k, p.id[k],
                                   p.centre(0, e), p.centre(1, e), p.centre(2, e)));
  }
  const auto ncodes = static_cast<std::int32_t>(std::max<std::size_t>(p.mineral_names.size(), 1));
  if (!p.grain_mineral.empty() && p.grain_mineral.size() != n)
    throw InputError(fmt::format("{}: {} grain mineral codes for {} grains", what, p.grain_mineral.size(), n));
  for (std::size_t k = 0; k < p.grain_mineral.size(); ++k)
    if (p.grain_mineral[k] < 0 || p.grain_mineral[k] >= ncodes)
      throw InputError(fmt::format("{}: grain {} has mineral code {}, not one of 0..{}", what, k, p.grain_mineral[k], ncodes - 1));
  const std::size_t nb = p.bonds();
  if (!p.bond_mineral.empty() && p.bond_mineral.size() != nb)
    throw InputError(fmt::format("{}: {} cement codes for {} bonds", what, p.bond_mineral.size(), nb));
  for (std::size_t k = 0; k < p.bond_mineral.size(); ++k)
    if (p.bond_mineral[k] < 0 || p.bond_mineral[k] >= ncodes)
      throw InputError(fmt::format("{}: bond {} has cement code {}, not one of 0..{}", what, k, p.bond_mineral[k], ncodes - 1));
  if (p.bond_i.size() != nb || p.bond_j.size() != nb || static_cast<std::size_t>(p.bond_radius.size()) != nb)
    throw InputError(fmt::format("{}: the bond arrays must agree in length", what));
  for (std::size_t b = 0; b < nb; ++b) {
    const auto i = p.bond_i[b], j = p.bond_j[b];
    if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= n || static_cast<std::size_t>(j) >= n || i == j)
      throw InputError(fmt::format("{}: bond {} joins grains {} and {}, not two distinct grains of {}", what, p.bond_id[b], i, j, n));
    if (!(p.bond_radius[static_cast<Eigen::Index>(b)] >= 0))
      throw InputError(fmt::format("{}: bond {} has cement radius {}", what, p.bond_id[b], p.bond_radius[static_cast<Eigen::Index>(b)]));
  }
}

}  // namespace rd::pore
