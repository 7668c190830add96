#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/config.hpp"
#include "common/error.hpp"
#include "common/text.hpp"
#include "common/units.hpp"

using namespace rd;

namespace {
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}
}  // namespace

TEST(Units, ParsesQuantitiesToSI) {
  EXPECT_DOUBLE_EQ(*parse_quantity("6.9 MPa", Dim::pressure, nullptr), 6.9e6);
  EXPECT_DOUBLE_EQ(*parse_quantity("50 um", Dim::length, nullptr), 50e-6);
  EXPECT_DOUBLE_EQ(*parse_quantity("50 degC", Dim::temperature, nullptr), 323.15);
  EXPECT_DOUBLE_EQ(*parse_quantity("2.65 g/cm3", Dim::density, nullptr), 2650.0);
  EXPECT_DOUBLE_EQ(*parse_quantity("1000 psi", Dim::pressure, nullptr), 6894757.293168);
  EXPECT_DOUBLE_EQ(*parse_quantity("1e-3", Dim::length, nullptr), 1e-3);
  std::string why;
  EXPECT_FALSE(parse_quantity("5 mm", Dim::pressure, &why));
  EXPECT_NE(why.find("MPa"), std::string::npos);
  EXPECT_FALSE(parse_quantity("5 Mpa", Dim::pressure, &why));
  EXPECT_NE(why.find("did you mean 'MPa'"), std::string::npos);
  EXPECT_FALSE(parse_quantity("abc", Dim::length, &why));
}

TEST(Text, EditDistanceAndSuggestion) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(closest_match("tensil_strength", {"tensile_strength", "shear_strength"}), "tensile_strength");
  EXPECT_EQ(closest_match("zzzzzz", {"lambda", "E"}), "");
}

TEST(Config, ReadsValuesWithDefaultsAndRecordsEffectiveConfig) {
  auto doc = ConfigDocument::from_string("dem:\n  bond:\n    tensile_strength: 6.9 MPa\n", "t.yaml");
  ConfigNode root = doc->root();
  ConfigNode dem = root.section("dem");
  ConfigNode bond = dem.section("bond");
  EXPECT_DOUBLE_EQ(bond.quantity("tensile_strength", Dim::pressure, 1.0, Range::positive()), 6.9e6);
  EXPECT_DOUBLE_EQ(bond.number("lambda", 0.5), 0.5);
  bond.finish();
  EXPECT_DOUBLE_EQ(doc->effective()["dem"]["bond"]["tensile_strength"].get<double>(), 6.9e6);
  EXPECT_DOUBLE_EQ(doc->effective()["dem"]["bond"]["lambda"].get<double>(), 0.5);
}

TEST(Config, ErrorsNameFileLineColumnKeyAndFix) {
  auto doc = ConfigDocument::from_string("dem:\n  bond:\n    tensile_strength: -3 MPa\n", "rock.yaml");
  ConfigNode bond = doc->root().section("dem").section("bond");
  const std::string m = message_of([&] { bond.quantity("tensile_strength", Dim::pressure, 1.0, Range::positive()); });
  EXPECT_NE(m.find("rock.yaml:3:23"), std::string::npos) << m;
  EXPECT_NE(m.find("dem.bond.tensile_strength"), std::string::npos) << m;
  EXPECT_NE(m.find("> 0 Pa"), std::string::npos) << m;
  EXPECT_NE(m.find("-3e+06"), std::string::npos) << m;
}

TEST(Config, UnknownKeyGetsDidYouMean) {
  auto doc = ConfigDocument::from_string("bond:\n  tensil_strength: 1 MPa\n", "x.yaml");
  ConfigNode bond = doc->root().section("bond");
  bond.quantity("tensile_strength", Dim::pressure, 1.0);
  const std::string m = message_of([&] { bond.finish(); });
  EXPECT_NE(m.find("x.yaml:2:3"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'tensile_strength'"), std::string::npos) << m;
}

TEST(Config, OverrideFromCommandLineIsValidatedAndNamed) {
  auto doc = ConfigDocument::from_string("dem:\n  bond:\n    lambda: 0.5\n", "x.yaml");
  doc->apply_override("dem.bond.lambda=0.8");
  doc->apply_override("dem.bond.E=\"2 GPa\"");
  ConfigNode bond = doc->root().section("dem").section("bond");
  EXPECT_DOUBLE_EQ(bond.number("lambda", 0.5), 0.8);
  EXPECT_DOUBLE_EQ(bond.quantity("E", Dim::pressure, 1.0), 2e9);
  doc->apply_override("dem.bond.kn_kt=-1");
  const std::string m = message_of([&] { bond.number("kn_kt", 2.5, Range::positive()); });
  EXPECT_NE(m.find("--set dem.bond.kn_kt=-1"), std::string::npos) << m;
  EXPECT_NE(message_of([&] { doc->apply_override("nonsense"); }).find("KEY.PATH=VALUE"), std::string::npos);
}

TEST(Config, SyntaxErrorNamesLine) {
  const std::string m = message_of([] { ConfigDocument::from_string("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(m.find("bad.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("YAML syntax error"), std::string::npos) << m;
}

TEST(Config, ChoiceListsOptions) {
  auto doc = ConfigDocument::from_string("law: hertz\n", "c.yaml");
  ConfigNode r = doc->root();
  const std::string m = message_of([&] { r.choice("law", {"linear", "hertz_mindlin"}, "linear"); });
  EXPECT_NE(m.find("linear, hertz_mindlin"), std::string::npos) << m;
  EXPECT_NE(m.find("c.yaml:1:6"), std::string::npos) << m;
}

// What yaml-cpp accepts silently is refused with the place: a key twice, an empty value, a second
// document, an empty file; and a quantity that overflows once scaled to SI.
TEST(Config, RefusesDuplicateKeysEmptyValuesAndSecondDocuments) {
  auto msg = [](const std::string& text) {
    try {
      rd::ConfigDocument::from_string(text, "s.yaml");
    } catch (const rd::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(msg("dem:\n  density: 2650\n  density: 2700\n"),
            "s.yaml:3:3: dem.density: the key appears twice in this map; keep one");
  EXPECT_EQ(msg("dem:\n  density:\n"),
            "s.yaml:2:3: dem.density: the value is empty; give a value, or remove the key to take the default");
  EXPECT_EQ(msg("scenario: batch\n---\nfoo: 1\n"),
            "s.yaml:3:1: a second YAML document ('---'); a scenario file holds one document");
  EXPECT_EQ(msg("list:\n  - {a: 1, a: 2}\n"), "s.yaml:2:12: list[0].a: the key appears twice in this map; keep one");
  const auto f = std::filesystem::temp_directory_path() / ("reactdem_empty_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(f) << "# only a comment\n";
  try {
    rd::ConfigDocument::from_file(f.string());
    ADD_FAILURE() << "an empty scenario file was accepted";
  } catch (const rd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no keys"), std::string::npos) << e.what();
  }
  std::string why;
  EXPECT_FALSE(rd::parse_quantity("1e308 GPa", rd::Dim::pressure, &why).has_value());
  EXPECT_NE(why.find("overflows"), std::string::npos) << why;
}
