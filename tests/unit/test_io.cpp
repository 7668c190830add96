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
  io::Table t({"time_s", "x"});
  t.append({0.1, 1.0 / 3.0});
  const std::string csv = io::to_csv(t);
  EXPECT_EQ(csv, "time_s,x\n0.10000000000000001,0.33333333333333331\n");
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
  out.history("compression", {"time_s"}).append({1.0});
  out.write(true);
  EXPECT_EQ(app::read_history((dir / "run.h5").string(), "compression").column("time_s")[0], 1.0);
  try {
    app::read_history((dir / "run.h5").string(), "compresion");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'compression'"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
