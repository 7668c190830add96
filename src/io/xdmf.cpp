#include "io/xdmf.hpp"

#include <fmt/format.h>

namespace rd::io {
namespace {
std::string item(const std::string& h5, const std::string& path, std::size_t rows, int cols, bool integer) {
  const std::string dims = cols > 1 ? fmt::format("{} {}", rows, cols) : fmt::format("{}", rows);
  return fmt::format(
      "          <DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:{}</DataItem>\n", dims,
      integer ? "Int" : "Float", integer ? 8 : 8, h5, path);
}
std::string attrs(const std::string& h5, const std::vector<XdmfAttribute>& list, std::size_t rows, const char* center) {
  std::string out;
  for (const auto& a : list) {
    out += fmt::format("        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n", a.name,
                       a.components == 3 ? "Vector" : "Scalar", center);
    out += item(h5, a.dataset, rows, a.components, a.integer);
    out += "        </Attribute>\n";
  }
  return out;
}
}  // namespace

std::string xdmf_text(const std::string& h5, const std::vector<XdmfSnapshot>& all, XdmfGrids grids) {
  // A snapshot at the same time as the next one (a test's last periodic snapshot and its "final"
  // one) is left out: two grids at one time are drawn on top of each other, and ParaView's Xdmf3
  // readers give an empty grid at that time. The later one (the final state) is kept.
  std::vector<XdmfSnapshot> snaps;
  for (std::size_t k = 0; k < all.size(); ++k)
    if (k + 1 == all.size() || all[k + 1].time != all[k].time) snaps.push_back(all[k]);
  std::string out =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  // One temporal collection of one kind of grid.
  auto collection = [&](const char* kind, auto&& topology, auto&& geometry, auto&& attributes) {
    out += fmt::format("    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n", kind);
    for (const auto& s : snaps) {
      out += fmt::format("      <Grid Name=\"{}_{}\" GridType=\"Uniform\">\n", kind, s.group);
      out += fmt::format("        <Time Value=\"{:.17g}\"/>\n", s.time);
      out += topology(s) + "        </Topology>\n";
      out += "        <Geometry GeometryType=\"XYZ\">\n" + geometry(s) + "        </Geometry>\n";
      out += attributes(s);
      out += "      </Grid>\n";
    }
    out += "    </Grid>\n";
  };
  const auto points = [&](const XdmfSnapshot& s) { return item(h5, s.group + "/particles/position", s.particles, 3, false); };
  if (grids == XdmfGrids::kAll || grids == XdmfGrids::kParticles)
    collection(
        "particles",
        [&](const XdmfSnapshot& s) {
          return fmt::format("        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\">\n",
                             s.particles) +
                 item(h5, s.group + "/particles/connectivity", s.particles, 1, true);
        },
        points, [&](const XdmfSnapshot& s) { return attrs(h5, s.particle_attributes, s.particles, "Node"); });
  if (grids == XdmfGrids::kAll || grids == XdmfGrids::kBonds)
    collection(
        "bonds",
        [&](const XdmfSnapshot& s) {
          return fmt::format("        <Topology TopologyType=\"Polyline\" NumberOfElements=\"{}\" NodesPerElement=\"2\">\n",
                             s.bonds) +
                 item(h5, s.group + "/bonds/connectivity", s.bonds, 2, true);
        },
        points, [&](const XdmfSnapshot& s) { return attrs(h5, s.bond_attributes, s.bonds, "Cell"); });
  if (grids == XdmfGrids::kAll || grids == XdmfGrids::kWalls)
    collection(
        "walls",
        [&](const XdmfSnapshot& s) {
          return fmt::format("        <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"{}\">\n", s.walls) +
                 item(h5, s.group + "/walls/connectivity", s.walls, 4, true);
        },
        [&](const XdmfSnapshot& s) { return item(h5, s.group + "/walls/position", 4 * s.walls, 3, false); },
        [&](const XdmfSnapshot& s) { return attrs(h5, s.wall_attributes, s.walls, "Cell"); });
  out += "  </Domain>\n</Xdmf>\n";
  return out;
}

std::string xdmf_points_text(const std::string& h5, const std::string& name, const std::string& group, std::size_t n,
                             double time, const std::vector<XdmfAttribute>& attributes) {
  std::string out =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  out += fmt::format("      <Grid Name=\"{}\" GridType=\"Uniform\">\n", name);
  out += fmt::format("        <Time Value=\"{:.17g}\"/>\n", time);
  out += fmt::format("        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\">\n", n);
  out += item(h5, group + "/connectivity", n, 1, true);
  out += "        </Topology>\n";
  out += "        <Geometry GeometryType=\"XYZ\">\n" + item(h5, group + "/position", n, 3, false) + "        </Geometry>\n";
  out += attrs(h5, attributes, n, "Node");
  out += "      </Grid>\n  </Domain>\n</Xdmf>\n";
  return out;
}

}  // namespace rd::io
