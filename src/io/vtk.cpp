#include "io/vtk.hpp"

#include <fmt/format.h>

namespace rd::io {

std::string vtp_points_text(std::size_t n, const std::vector<double>& position, const std::vector<VtkArray>& arrays) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                    "  <PolyData>\n";
  out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                     "NumberOfPolys=\"0\">\n",
                     n, n);
  out += "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < 3 * n; ++k) out += fmt::format("{:.17g}{}", position[k], k % 3 == 2 ? "\n" : " ");
  out += "        </DataArray>\n      </Points>\n      <PointData>\n";
  for (const auto& a : arrays) {
    out += fmt::format("        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n",
                       a.name, a.components);
    for (std::size_t k = 0; k < a.values.size(); ++k)
      out += fmt::format("{:.17g}{}", a.values[k], (k + 1) % static_cast<std::size_t>(a.components) == 0 ? "\n" : " ");
    out += "        </DataArray>\n";
  }
  out += "      </PointData>\n      <Verts>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) out += fmt::format("{}\n", k);
  out += "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) out += fmt::format("{}\n", k + 1);
  out += "        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

std::string pvd_text(const std::vector<PvdEntry>& entries) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& e : entries)
    out += fmt::format("    <DataSet timestep=\"{:.17g}\" part=\"0\" file=\"{}\"/>\n", e.time, e.file);
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace rd::io
