// reactdem DEM: particle storage, structure of arrays (DESIGN.md section 2).
// Index = storage slot (changes on removal, swap-and-pop); id = stable identity, never reused.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace rd::dem {

/// Mineral of a grain or a cement: an index into the scenario's mineral table (DemParams::minerals,
/// YAML `dem.minerals`). The DEM knows minerals by id only; the coupler maps their names to
/// chemistry phases.
using MineralId = std::uint8_t;
/// The largest mineral table (-): per-mineral sums are fixed-size arrays of this length.
inline constexpr std::size_t kMaxMinerals = 8;
/// The default mineral table (one source of truth: DemParams, the YAML reader and samples written
/// before tables existed use it), and the ids of its entries for code that builds engines with it.
inline const std::vector<std::string>& default_mineral_names() {
  static const std::vector<std::string> names{"quartz", "calcite", "dolomite", "hematite", "inert"};
  return names;
}
namespace default_minerals {
inline constexpr MineralId quartz = 0, calcite = 1, dolomite = 2, hematite = 3, inert = 4;
}
/// Grains are quartz and cement calcite unless a scenario says otherwise.
inline constexpr MineralId kDefaultGrainMineral = default_minerals::quartz;
inline constexpr MineralId kDefaultCementMineral = default_minerals::calcite;

/// Per-particle flag bits.
/// kFixed: the particle moves with its prescribed velocity and spin; forces do not change them.
enum ParticleFlag : std::uint8_t { kFixed = 1 };

struct ParticleStore {
  std::vector<std::int64_t> id;        ///< stable id (never reused)
  Eigen::Matrix3Xd x;                  ///< centre position (m)
  Eigen::Matrix3Xd v;                  ///< velocity at the half step t - dt/2 (m/s)
  Eigen::Matrix3Xd omega;              ///< angular velocity at the half step (rad/s)
  Eigen::Matrix3Xd f;                  ///< net force of the last step, before damping (N)
  Eigen::Matrix3Xd torque;             ///< net torque of the last step, before damping (N m)
  Eigen::Matrix4Xd q;                  ///< orientation quaternion (w, x, y, z), unit norm
  Eigen::VectorXd radius;              ///< (m)
  Eigen::VectorXd mass;                ///< physical mass rho 4/3 pi R^3 (kg)
  Eigen::VectorXd inertia;             ///< physical moment of inertia 2/5 m R^2 (kg m^2)
  std::vector<MineralId> mineral;     ///< index into DemParams::minerals
  std::vector<std::uint8_t> flags;

  std::size_t size() const { return id.size(); }
  /// Grows every array to n entries (new entries zero / identity).
  void resize(std::size_t n);
  /// Moves slot `from` into slot `to` (used by swap-and-pop removal).
  void move_slot(std::size_t from, std::size_t to);
  /// Reorders the slots: new slot k holds old slot order[k].
  void permute(const std::vector<std::size_t>& order);

  /// The field table: every per-particle array with its name, in one place. Storage (resize,
  /// move_slot, permute), checkpoints and the snapshot go through it, so a field added to the
  /// struct and to this list is carried everywhere, and one left out of the list is caught by the
  /// checkpoint round-trip test.
  template <class F> void for_each_field(F&& visit) {
    visit("id", id); visit("x", x); visit("v", v); visit("omega", omega); visit("f", f); visit("torque", torque); visit("q", q);
    visit("radius", radius); visit("mass", mass); visit("inertia", inertia); visit("mineral", mineral); visit("flags", flags);
  }
  template <class F> void for_each_field(F&& visit) const { const_cast<ParticleStore*>(this)->for_each_field(visit); }
};

}  // namespace rd::dem
