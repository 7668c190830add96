#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/run_output.hpp"
#include "common/error.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/table.hpp"
#include "io/xdmf.hpp"

using namespace rd;
namespace fs = std::filesystem;

TEST(Hdf5, RoundTripDatasetsTextAndAttributes) {
  const fs::path f = fs::temp_directory_path() / "reactdem_test_io.h5";
  {
    io::H5Writer w(f.string());
    const std::vector<double> a{1.0, 2.5, -3.0, 4.0, 5.0, 6.0};
    w.write("/g/a", a, 3);
    w.write_text("/config", "{\"x\": 1}");
    w.attribute("/g", "columns", "a,b");
    w.close();
  }
  io::H5Reader r(f.string());
  std::vector<std::size_t> shape;
  const auto a = r.read_doubles("/g/a", &shape);
  EXPECT_EQ(shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(a[1], 2.5);
  EXPECT_EQ(r.read_text("/config"), "{\"x\": 1}");
  EXPECT_EQ(r.attribute("/g", "columns"), "a,b");
  EXPECT_TRUE(r.exists("/g/a"));
  EXPECT_FALSE(r.exists("/nope/a"));
  fs::remove(f);
}

TEST(Hdf5, NonHdf5FileGivesClearError) {
  const fs::path f = fs::temp_directory_path() / "reactdem_not_h5.h5";
  std::ofstream(f) << "hello";
  try {
    io::H5Reader r(f.string());
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos);
  }
  fs::remove(f);
}

TEST(Table, CsvKeepsFullPrecision) {
  io::Table t({"t_s", "x"});
  t.append({0.1, 1.0 / 3.0});
  const std::string csv = io::to_csv(t);
  EXPECT_EQ(csv, "t_s,x\n0.10000000000000001,0.33333333333333331\n");
  EXPECT_THROW(t.append({1.0}), IoError);
  EXPECT_THROW(t.column("y"), IoError);
}

TEST(AtomicFile, WritesViaTemporaryAndLeavesNoTemp) {
  const fs::path f = fs::temp_directory_path() / "reactdem_atomic.txt";
  io::write_text_atomic(f, "abc");
  EXPECT_TRUE(fs::exists(f));
  EXPECT_FALSE(fs::exists(io::temp_path(f)));
  fs::remove(f);
}

TEST(Xdmf, DescribesParticlesAndBondLines) {
  io::XdmfSnapshot s;
  s.group = "/snapshots/0000";
  s.particles = 10;
  s.bonds = 4;
  s.particle_attributes = {{"radius", "/snapshots/0000/particles/radius", 1, false}};
  const std::string x = io::xdmf_text("run.h5", {s});
  EXPECT_NE(x.find("TopologyType=\"Polyvertex\" NumberOfElements=\"10\""), std::string::npos);
  EXPECT_NE(x.find("TopologyType=\"Polyline\" NumberOfElements=\"4\" NodesPerElement=\"2\""), std::string::npos);
  EXPECT_NE(x.find("run.h5:/snapshots/0000/particles/radius"), std::string::npos);
}

TEST(RunOutput, HistoryMissingNamesTheAvailableOnes) {
  const fs::path dir = fs::temp_directory_path() / "reactdem_runout";
  app::RunOutput out(dir, {{"a", 1}}, {{"git_commit", "x"}});
  out.history("compression", {"t_s"}).append({1.0});
  out.set_events(0, {});
  out.write(true);
  EXPECT_EQ(app::read_history((dir / "run.h5").string(), "compression").column("t_s")[0], 1.0);
  try {
    app::read_history((dir / "run.h5").string(), "compresion");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'compression'"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

#include <random>

#include "../test_util.hpp"
#include "app/sample_file.hpp"
#include "dem/sample_builder.hpp"

TEST(SampleFile, RoundTripKeepsGrainsWallsAndBonds) {
  dem::DemParams p;
  p.bond.cement_fraction = {0.0, 0.5, 0.2, 0.3, 0.0};
  dem::DemEngine a(p);
  std::mt19937_64 rng(1);
  dem::SampleSpec s = test::small_cylinder(0.35e-3, 0.5e-3, 2, 4);
  s.calcite_grain_fraction = 0.2;
  dem::build_sample(a, s, rng);
  a.install_bonds(rng);
  a.set_bond_radius(0, 0.5 * a.bonds().radius[0]);  // a dissolved bond keeps its radii
  const fs::path f = fs::temp_directory_path() / "reactdem_sample_rt.h5";
  app::save_sample(a, f.string(), {{"x", 1}}, {{"git_commit", "test"}});
  dem::DemEngine b(p);
  EXPECT_EQ(app::load_sample(b, f.string(), true), a.bonds().size());
  ASSERT_EQ(b.particles().size(), a.particles().size());
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    EXPECT_EQ(b.particles().x.col(ii), a.particles().x.col(ii));
    EXPECT_EQ(b.particles().radius[ii], a.particles().radius[ii]);
    EXPECT_EQ(b.particles().mineral[i], a.particles().mineral[i]);
  }
  ASSERT_EQ(b.bonds().size(), a.bonds().size());
  for (std::size_t k = 0; k < a.bonds().size(); ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    // Same two grains (ids are renumbered on reading; compare positions, in either order).
    const Eigen::Vector3d ai = a.particles().x.col(a.bonds().i[k]), aj = a.particles().x.col(a.bonds().j[k]);
    const Eigen::Vector3d bi = b.particles().x.col(b.bonds().i[k]), bj = b.particles().x.col(b.bonds().j[k]);
    EXPECT_TRUE((ai == bi && aj == bj) || (ai == bj && aj == bi)) << "bond " << k;
    EXPECT_EQ(b.bonds().radius[kk], a.bonds().radius[kk]);
    EXPECT_EQ(b.bonds().radius0[kk], a.bonds().radius0[kk]);
    EXPECT_EQ(b.bonds().sigma_c[kk], a.bonds().sigma_c[kk]);
    EXPECT_EQ(b.bonds().cement[k], a.bonds().cement[k]);
  }
  EXPECT_EQ(b.walls().size(), a.walls().size());
  const dem::CylinderWall* cb = b.cylinder();
  const dem::CylinderWall* ca = a.cylinder();
  ASSERT_TRUE(ca != nullptr && cb != nullptr);
  ASSERT_EQ(cb->radius.size(), ca->radius.size());
  for (std::size_t k = 0; k < ca->radius.size(); ++k) EXPECT_EQ(cb->radius[k], ca->radius[k]);
  // Cement fractions drawn per bond: all three minerals present, none of the zero-fraction ones.
  std::array<int, 5> count{};
  for (auto m : a.bonds().cement) ++count[static_cast<std::size_t>(m)];
  EXPECT_GT(count[1], 0);
  EXPECT_GT(count[2], 0);
  EXPECT_GT(count[3], 0);
  EXPECT_EQ(count[0] + count[4], 0);
  dem::DemEngine c(p);
  EXPECT_EQ(app::load_sample(c, f.string(), false), 0u);
  EXPECT_EQ(c.bonds().size(), 0u);
  fs::remove(f);
}

// The unit of a history column follows from its name (one rule for CSV, HDF5 and plots).
TEST(Table, UnitsAndCountsFromColumnNames) {
  EXPECT_EQ(rd::io::unit_of_column("t_s"), "s");
  EXPECT_EQ(rd::io::unit_of_column("axial_stress_Pa"), "Pa");
  EXPECT_EQ(rd::io::unit_of_column("Ca_molal"), "mol/kg");
  EXPECT_EQ(rd::io::unit_of_column("rate_Calcite_mol_s"), "mol/s");
  EXPECT_EQ(rd::io::unit_of_column("dissolved_Calcite_mol"), "mol");
  EXPECT_EQ(rd::io::unit_of_column("permeability_m2"), "m2");
  EXPECT_EQ(rd::io::unit_of_column("kinetic_energy_J"), "J");
  EXPECT_EQ(rd::io::unit_of_column("axial_strain"), "-");
  EXPECT_EQ(rd::io::unit_of_column("pH"), "-");
  EXPECT_TRUE(rd::io::is_count_column("bonds_broken_shear"));
  EXPECT_TRUE(rd::io::is_count_column("step"));
  EXPECT_FALSE(rd::io::is_count_column("porosity"));
}
