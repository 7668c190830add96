// Seeded mutation tests (issue 12: "a fuzz target over the YAML, database and HDF5 readers runs in
// CI"). Seeds: tests/data/fuzz (the cases issue 12's fuzzing pass found) and the embedded default
// scenario and phreeqc.dat. Every mutant must be either accepted or refused with rd::InputError /
// IoError / ModelError: never a crash, a hang or another exception. A failing mutant is written
// to the test's temporary folder so that it can be replayed.
//
// Hand-written rather than libFuzzer: the build uses g++ (libFuzzer needs clang), and a fixed
// seed makes each CI run the same cases (the mutations are deterministic, so a failure is
// reproducible). The HDF5 reader is fuzzed structurally (datasets of wrong length, type and
// value written with the project's own writer) because byte-flipped HDF5 files reach bugs of
// the HDF5 library itself (its CVE list), not of reactdem's reader.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "app/default_scenario.hpp"
#include "app/run_output.hpp"
#include "app/sample_file.hpp"
#include "app/scenario.hpp"
#include "chem/thermo_db.hpp"
#include "common/config.hpp"
#include "common/error.hpp"
#include "dem/compression.hpp"
#include "dem/engine.hpp"
#include "io/hdf5_file.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// One to three random edits of `text`: a byte replaced, a span deleted, a line duplicated, a
/// token of the format inserted, or the text cut short.
std::string mutate(const std::string& text, std::mt19937_64& rng, const std::vector<std::string>& tokens) {
  std::string s = text;
  const int edits = 1 + static_cast<int>(rng() % 3);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng() % s.size();
    switch (rng() % 5) {
      case 0: s[at] = static_cast<char>(rng() % 256); break;
      case 1: s.erase(at, 1 + rng() % 16); break;
      case 2: {
        const std::size_t a = s.rfind('\n', at), b = s.find('\n', at);
        const std::size_t from = a == std::string::npos ? 0 : a + 1;
        s.insert(from, s.substr(from, (b == std::string::npos ? s.size() : b + 1) - from));
        break;
      }
      case 3: s.insert(at, tokens[rng() % tokens.size()]); break;
      default: s.resize(at); break;
    }
  }
  return s;
}

/// Runs `f` on `n` mutants of `seed`; fails (with the mutant saved) on any other exception.
template <class F>
void fuzz(const std::string& name, const std::string& seed, int n, const std::vector<std::string>& tokens, F&& f) {
  std::seed_seq seq(name.begin(), name.end());  // the same cases on every run and machine
  std::mt19937_64 rng(seq);
  int refused = 0;
  for (int k = 0; k < n; ++k) {
    const std::string m = mutate(seed, rng, tokens);
    try {
      f(m);
    } catch (const rd::InputError&) {
      ++refused;
    } catch (const rd::IoError&) {
      ++refused;
    } catch (const rd::ModelError&) {
      ++refused;
    } catch (const std::exception& e) {
      const fs::path keep = fs::path(::testing::TempDir()) / fmt::format("fuzz_{}_{}.txt", name, k);
      std::ofstream(keep, std::ios::binary) << m;
      ADD_FAILURE() << name << " mutant " << k << " threw " << typeid(e).name() << ": " << e.what() << " (saved to "
                    << keep << ")";
    }
  }
  // The mutations must reach the checks, or the test proves nothing.
  EXPECT_GT(refused, n / 10) << name << ": too few mutants were refused";
}

const std::vector<std::string> kYamlTokens = {": ", "- ", "[", "]", "{", "}", "&a ", "*a", "1e308", "nan", "-1", "0",
                                              "\t", "\n", " MPa", "---\n", "!!binary ", "=", ",", "'", "\"", "~",
                                              "? ", "%YAML 1.2\n", "<<: *a\n", "1e-300", "inf"};
const std::vector<std::string> kDbTokens = {"=", " = ", "+", " - ", "nan", "inf", "-log_k", "\n", "\t", "(", ")", "e-",
                                            "SOLUTION_SPECIES\n", "PHASES\n", "END\n", "1e400", "-analytic 1 2",
                                            "-delta_h", " kcal", "Ca+2", "2", "0.5", "#"};

}  // namespace

TEST(Fuzz, ScenarioValidationRefusesOrAcceptsEveryMutant) {
  std::vector<std::pair<std::string, std::string>> seeds = {{"default", rd::app::kDefaultScenario}};
  for (const auto& e : fs::directory_iterator(fs::path(REACTDEM_TEST_DIR) / "data" / "fuzz"))
    if (e.path().extension() == ".yaml") seeds.emplace_back(e.path().stem().string(), slurp(e.path()));
  ASSERT_GE(seeds.size(), 4u);
  for (const auto& [name, text] : seeds)
    fuzz(name, text, 300, kYamlTokens, [](const std::string& m) {
      auto doc = rd::ConfigDocument::from_string(m, "<fuzz>");
      rd::app::check_scenario(*doc);
    });
}

TEST(Fuzz, DatabaseReaderRefusesOrAcceptsEveryMutant) {
  const std::string small = slurp(fs::path(REACTDEM_TEST_DIR) / "data" / "fuzz" / "database_issue12.dat");
  ASSERT_FALSE(small.empty());
  fuzz("database_issue12", small, 400, kDbTokens, [](const std::string& m) { rd::chem::parse_phreeqc_database(m, "<fuzz>"); });
  // The full phreeqc.dat: fewer mutants (each parse reads 2,000 lines).
  const std::string full =
      slurp(fs::path(REACTDEM_TEST_DIR) / "data" / "reference" / "phreeqc" / "databases" / "phreeqc.dat");
  ASSERT_FALSE(full.empty());
  std::mt19937_64 rng(7);
  int refused = 0;
  for (int k = 0; k < 40; ++k) {
    // Edits near reaction lines, where the checks are.
    std::string m = mutate(full, rng, kDbTokens);
    try {
      rd::chem::parse_phreeqc_database(m, "<fuzz>");
    } catch (const rd::InputError&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "phreeqc.dat mutant " << k << " threw " << e.what();
    }
  }
  SUCCEED() << refused << " of 40 phreeqc.dat mutants refused";
}

TEST(Fuzz, SampleReaderRefusesStructurallyDamagedFiles) {
  // A valid sample file, then variants with one dataset replaced by a wrong one.
  rd::dem::DemEngine e{rd::dem::DemParams{}};
  for (int i = 0; i < 4; ++i) e.add_particle(Eigen::Vector3d(1e-4 * i, 0, 0), 5e-5, rd::dem::default_minerals::quartz);
  rd::dem::PlanarWall w;
  w.name = "bottom";
  w.role = rd::dem::WallRole::bottom;
  e.add_wall(w);
  e.add_bond(0, 1, rd::dem::default_minerals::calcite, 1e7, 1e7, 2e-5, 2e-5);
  const std::string good = (fs::path(::testing::TempDir()) / "fuzz_sample_good.h5").string();
  rd::app::save_sample(e, good, nlohmann::json::object(), nlohmann::json::object());
  {
    rd::dem::DemEngine back{rd::dem::DemParams{}};
    ASSERT_EQ(rd::app::load_sample(back, good, true), 1u);
  }
  const std::vector<std::string> datasets = {"/particles/id",     "/particles/position", "/particles/radius",
                                             "/particles/mineral", "/walls/point",       "/walls/normal",
                                             "/bonds/particle_ids", "/bonds/cement",     "/bonds/radius",
                                             "/bonds/radius0",     "/bonds/tensile_strength", "/bonds/shear_strength"};
  const std::vector<std::vector<double>> bad_values = {
      {}, {1.0}, {std::nan(""), 0, 0, 0}, {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1}, {99, 99, 99, 99},
      {1e308, 1e308, 1e308, 1e308, 1e308, 1e308, 1e308, 1e308, 1e308, 1e308, 1e308, 1e308}, {0, 0, 0, 0, 0, 0, 0, 0}};
  rd::io::H5Reader r(good);
  int refused = 0, cases = 0;
  for (const auto& target : datasets) {
    for (const auto& values : bad_values) {
      const std::string file = (fs::path(::testing::TempDir()) / "fuzz_sample_bad.h5").string();
      {
        // Rewrite every dataset, `target` with the bad values.
        rd::io::H5Writer h(file);
        h.attribute("/", "format", "reactdem sample 1");
        for (const auto& d : datasets) {
          if (d == target) h.write(d, values);
          else h.write(d, r.read_doubles(d));
        }
        h.attribute("/walls", "names", "bottom");
        h.close();
      }
      ++cases;
      rd::dem::DemEngine back{rd::dem::DemParams{}};
      try {
        rd::app::load_sample(back, file, true);
      } catch (const rd::InputError&) {
        ++refused;
      } catch (const rd::IoError&) {
        ++refused;
      } catch (const std::exception& ex) {
        ADD_FAILURE() << target << " with " << values.size() << " bad values threw " << ex.what();
      }
    }
  }
  EXPECT_GT(refused, cases / 2) << refused << " of " << cases << " damaged files refused";
}

TEST(Fuzz, CheckpointReadersRefuseOrAcceptEveryMutant) {
  // A run-output checkpoint with a history, a snapshot and events, and a compression test's state:
  // byte-mutated, each must load or be refused with InputError (never read past the end, never
  // allocate from a damaged count, never crash).
  rd::app::RunOutput out(fs::path(::testing::TempDir()) / "fuzz_ckpt", nlohmann::json::object(), nlohmann::json::object());
  rd::io::Table& t = out.history("compression", {"t_s", "step"});
  for (int k = 0; k < 5; ++k) t.append({0.1 * k, static_cast<double>(k)});
  rd::app::Snapshot snap;
  snap.specimen = "compression";
  snap.position = {0, 0, 0, 1e-4, 0, 0};
  snap.radius = {5e-5, 5e-5};
  out.add_snapshot(snap);
  const std::vector<char> output = out.save();
  rd::dem::CompressionTest test(rd::dem::CompressionSpec{});
  const std::vector<char> state = test.save();
  std::mt19937_64 rng(11);
  int refused = 0;
  for (int k = 0; k < 600; ++k) {
    const std::vector<char>& seed = k % 2 ? output : state;
    std::string m(seed.begin(), seed.end());
    m = mutate(m, rng, {std::string(8, '\xff'), std::string(4, '\0'), "end", "rows"});
    const std::vector<char> bytes(m.begin(), m.end());
    try {
      if (k % 2) out.load(bytes);
      else rd::dem::CompressionTest(rd::dem::CompressionSpec{}).load(bytes);
    } catch (const rd::InputError&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "checkpoint mutant " << k << " threw " << e.what();
    }
  }
  // Edits inside a payload load as other values; most edits shift a tag or a length and are refused.
  EXPECT_GT(refused, 300) << refused << " of 600 damaged checkpoints refused";
  std::printf("%d of 600 damaged checkpoints refused\n", refused);
}
