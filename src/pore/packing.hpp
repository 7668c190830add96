// reactdem pore network: the packing it is built from, as plain geometry. Whoever owns the
// particles (the DEM, a sample file, a text packing) fills this; no DEM type crosses into src/pore.
// Units: metres.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rd::pore {

/// An axis-aligned box: the sample's six walls (platens and lateral walls), m.
struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Ones();
  double volume() const { return (hi - lo).prod(); }
  bool contains(const Eigen::Vector3d& x) const { return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all(); }
};

/// One wall as a half-space: the sample is where normal . x <= offset (normal: unit, outward).
struct HalfSpace {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;  ///< m
  std::string name;   ///< "xlo", "zhi", "lateral7", ...
  double distance(const Eigen::Vector3d& x) const { return normal.dot(x) - offset; }  ///< > 0 outside (m)
};

/// The sample: a convex region bounded by walls. A box has six; a cylinder is held as a prism of
/// `lateral` planes circumscribing it (and its two platens).
struct Region {
  std::vector<HalfSpace> planes;
  std::array<std::array<int, 2>, 3> axis_plane{{{-1, -1}, {-1, -1}, {-1, -1}}};  ///< [axis][lo, hi] plane index, -1 if none
  double volume = 0;             ///< m^3 (exact for the polygonal prism)
  Eigen::Vector3d lo, hi;        ///< bounding box (m)
  bool contains(const Eigen::Vector3d& x) const;
  static Region from_box(const Box& b);
  /// Prism about the z axis through (cx, cy): a regular polygon of `sides` sides circumscribing
  /// the circle of radius r, between z_lo and z_hi.
  static Region cylinder(double cx, double cy, double r, double z_lo, double z_hi, int sides);
};

struct Packing {
  Eigen::Matrix3Xd centre;           ///< grain centres (m)
  Eigen::VectorXd radius;            ///< grain radii (m)
  std::vector<std::int64_t> id;      ///< stable grain ids (any order)
  /// Cement bonds: the two grains (as indices into the arrays above) and the cement radius Rb (m).
  std::vector<std::int64_t> bond_id;
  std::vector<std::int32_t> bond_i, bond_j;
  Eigen::VectorXd bond_radius;
  /// Mineral codes of the grains and of the bond cements, indices into `mineral_names` (the
  /// owner's table, e.g. the DEM's); empty: every grain and cement has code 0.
  std::vector<std::int32_t> grain_mineral, bond_mineral;
  std::vector<std::string> mineral_names;
  Box box;                           ///< the bounding box of the walls
  Region region;                     ///< the walls (a box: Region::from_box(box))

  std::size_t grains() const { return static_cast<std::size_t>(radius.size()); }
  std::size_t bonds() const { return bond_id.size(); }
};

/// Reads a text packing: one grain per line `x y z r` (m; '#' comments), and the walls from a
/// `box.txt` beside it (`xlo xhi ylo yhi zlo zhi`, m). Errors name the file and line.
Packing read_text_packing(const std::string& packing_file);

/// Checks sizes, finiteness, positive radii, centres inside the box and bond indices; throws
/// InputError naming `what` and the offending entry.
void validate(const Packing& p, const std::string& what);

}  // namespace rd::pore
