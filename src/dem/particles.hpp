// reactdem DEM: particle storage, structure of arrays (DESIGN.md section 2).
// Index = storage slot (changes on removal, swap-and-pop); id = stable identity, never reused.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace rd::dem {

/// Mineral tag of a grain or a cement (the chemistry dissolves these later).
enum class Mineral : std::uint8_t { quartz = 0, calcite, dolomite, hematite, inert };
inline constexpr const char* kMineralNames[] = {"quartz", "calcite", "dolomite", "hematite", "inert"};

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
  std::vector<Mineral> mineral;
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
