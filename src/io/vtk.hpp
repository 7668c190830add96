// reactdem: VTK XML particle dumps for users of LIGGGHTS and LAMMPS workflows (ParaView's own
// formats, no HDF5 reader needed): one PolyData file (.vtp) per snapshot with one vertex cell per
// particle and its point arrays, and a ParaView collection (.pvd) with their times.
// Written by hand (ASCII, about 40 lines): VTK itself is not a dependency of the build.
#pragma once
#include <string>
#include <vector>

namespace rd::io {

struct VtkArray {
  std::string name;
  int components = 1;            ///< 1 scalar, 3 vector
  std::vector<double> values;    ///< n x components, row-major
};

/// The .vtp text of `n` points (`position` n x 3, m) with one vertex cell each and `arrays`.
std::string vtp_points_text(std::size_t n, const std::vector<double>& position, const std::vector<VtkArray>& arrays);

struct PvdEntry {
  double time = 0.0;   ///< s
  std::string file;    ///< relative to the .pvd
};
/// The .pvd text of a time series.
std::string pvd_text(const std::vector<PvdEntry>& entries);

}  // namespace rd::io
