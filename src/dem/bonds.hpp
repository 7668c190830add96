// reactdem DEM: parallel-bond storage, one global structure of arrays (DESIGN.md section 2).
// Physics: Potyondy & Cundall (2004), IJRMMS 41:1329, parallel bond, section 2.2 (eqs. 5-14 there);
// equations restated in ../shared/reference/published.md. Section properties are derived from the
// current radius, never cached: A = pi R^2, I = pi R^4 / 4, J = pi R^4 / 2.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/particles.hpp"

namespace rd::dem {

/// Why a bond left the model.
enum class BreakCause : std::uint8_t { tension = 0, shear, dissolved, removed };
inline constexpr const char* kBreakCauseNames[] = {"tension", "shear", "dissolved", "removed"};

struct BondStore {
  std::vector<std::int64_t> id;        ///< stable bond id
  std::vector<std::int32_t> i, j;      ///< particle slots; id of i < id of j
  Eigen::VectorXd radius;              ///< current cement radius Rb (m); shrinks with dissolution
  Eigen::VectorXd radius0;             ///< radius at installation (m)
  Eigen::VectorXd length0;             ///< centre distance at installation (m)
  Eigen::VectorXd fn;                  ///< normal force, compression positive (N)
  Eigen::Matrix3Xd fs;                 ///< shear force acting on particle j (N)
  Eigen::VectorXd mt;                  ///< twisting moment on j about n (N m)
  Eigen::Matrix3Xd mb;                 ///< bending moment on j (N m)
  Eigen::Matrix3Xd n_prev;             ///< unit normal of the previous step (rotates fs, mb)
  Eigen::VectorXd sigma_c;             ///< tensile strength (Pa)
  Eigen::VectorXd tau_c;               ///< shear strength (Pa)
  std::vector<MineralId> cement;       ///< cement mineral (index into DemParams::minerals)

  std::size_t size() const { return id.size(); }
  /// Grows or shrinks every array to n entries (new entries zero, cement kDefaultCementMineral, slots -1).
  void resize(std::size_t n);
  void move_slot(std::size_t from, std::size_t to);
  /// Reorders the slots: new slot k holds old slot order[k].
  void permute(const std::vector<std::size_t>& order);

  /// The field table (as ParticleStore::for_each_field): every per-bond array with its name.
  template <class F> void for_each_field(F&& visit) {
    visit("id", id); visit("i", i); visit("j", j); visit("radius", radius); visit("radius0", radius0); visit("length0", length0);
    visit("fn", fn); visit("fs", fs); visit("mt", mt); visit("mb", mb); visit("n_prev", n_prev); visit("sigma_c", sigma_c);
    visit("tau_c", tau_c); visit("cement", cement);
  }
  template <class F> void for_each_field(F&& visit) const { const_cast<BondStore*>(this)->for_each_field(visit); }
};

/// A bond that left the model (bond-break event).
struct BondEvent {
  std::int64_t bond_id;
  std::int64_t particle_i, particle_j;  ///< stable particle ids
  double time;                          ///< (s)
  Eigen::Vector3d position;             ///< bond centre (m)
  BreakCause cause;
};

}  // namespace rd::dem
