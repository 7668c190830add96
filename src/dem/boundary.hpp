// reactdem DEM: boundary measurements and roles over a const view of the engine, shared by the
// compression tests and the coupler's alteration paths. Platens are the walls with the bottom
// and top roles; the lateral boundary is the cylinder (segments) or the walls with x and y roles. Stresses are wall forces over wall areas, compression positive (Pa).
#pragma once
#include <string>

#include "dem/engine.hpp"

namespace rd::dem {

/// Current sample dimensions from the walls (m) and its volume (m^3).
struct SampleGeometry {
  double height = 0, width_x = 0, width_y = 0;
  double radius = 0;  ///< mean cylinder radius (m), 0 for a box
  double volume = 0;
};
SampleGeometry sample_geometry(const DemEngine& e);
/// Its fields for a checkpoint archive (common/archive.hpp; A writes or reads).
template <class A, class G> void io_geometry(A& a, G& g) {
  a.io("geometry.height", g.height);
  a.io("geometry.width_x", g.width_x);
  a.io("geometry.width_y", g.width_y);
  a.io("geometry.radius", g.radius);
  a.io("geometry.volume", g.volume);
}

/// Mean stress of the platens (Pa).
double axial_stress(const DemEngine& e);
/// Mean radial stress of the cylinder, or mean stress of the lateral planar walls (Pa).
double lateral_stress(const DemEngine& e);
/// Sets every lateral wall (and the cylinder) to `mode` with `stress` as servo target; a fixed
/// lateral boundary is a rigid cylinder (zero lateral strain).
void set_lateral(DemEngine& e, WallMode mode, double stress);
/// Sets both platens to `mode` with `stress` as servo target.
void set_platens(DemEngine& e, WallMode mode, double stress);
inline bool is_platen(WallRole r) { return r == WallRole::bottom || r == WallRole::top; }
inline bool is_lateral(WallRole r) { return axis_of(r) == 0 || axis_of(r) == 1; }

/// Strains of `now` against `ref` (compression positive, -): axial from the height, lateral from
/// the cylinder radius or the mean of the two widths, volumetric from the volume.
struct Strains {
  double axial = 0, lateral = 0, volumetric = 0;
};
Strains strains(const SampleGeometry& ref, const SampleGeometry& now);

}  // namespace rd::dem
