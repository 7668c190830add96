// reactdem: XDMF 3 sidecar so ParaView opens the particle and bond snapshots of a run HDF5 file
// (the Cabana HDF5ParticleOutput idea: heavy data in HDF5, light XML beside it).
#pragma once
#include <string>
#include <vector>

namespace rd::io {

struct XdmfAttribute {
  std::string name;
  std::string dataset;     ///< HDF5 path inside the run file
  int components = 1;      ///< 1 scalar, 3 vector
  bool integer = false;
};

struct XdmfSnapshot {
  double time = 0.0;
  std::string group;          ///< e.g. /snapshots/0003
  std::size_t particles = 0;
  std::size_t bonds = 0;
  std::size_t walls = 0;                           ///< quadrilaterals at `group`/walls
  std::vector<XdmfAttribute> particle_attributes;  ///< node data
  std::vector<XdmfAttribute> bond_attributes;      ///< cell data on line cells
  std::vector<XdmfAttribute> wall_attributes;      ///< cell data on the wall quadrilaterals
};

/// XML text of temporal collections with a "particles" (Polyvertex with explicit vertex
/// connectivity, `group`/particles/connectivity), "bonds" (Polyline, 2 nodes per cell) and "walls"
/// (Quadrilateral: platens, box walls, cylinder segments; `group`/walls/{position,connectivity})
/// grid per snapshot; `h5_name` is the run file's name relative to the XDMF. Of snapshots at the
/// same time as the next one only the later is written (no grid drawn twice); the snapshots must be
/// of one specimen, in time order. `grids` picks every collection (run.xdmf) or one
/// (particles.xdmf, bonds.xdmf, walls.xdmf: ParaView's Xdmf3ReaderS merges the collections of one
/// file into unnamed pieces; one per file keeps them apart in every reader).
enum class XdmfGrids { kAll, kParticles, kBonds, kWalls };
std::string xdmf_text(const std::string& h5_name, const std::vector<XdmfSnapshot>& snaps,
                      XdmfGrids grids = XdmfGrids::kAll);

/// XML text of one grid of points (Polyvertex with explicit vertex connectivity, so every XDMF
/// reader gives one vertex cell per point) named `name`, at `time`; the datasets are
/// `group`/position (n x 3), `group`/connectivity (n) and the attributes (node data).
std::string xdmf_points_text(const std::string& h5_name, const std::string& name, const std::string& group, std::size_t n,
                             double time, const std::vector<XdmfAttribute>& attributes);

}  // namespace rd::io
