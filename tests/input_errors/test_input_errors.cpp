// Every bad scenario under tests/input_errors/*.yaml carries the message fragments it must produce,
// one per line as "# expect: <fragment>". Each must fail validation with an InputError holding them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/scenario.hpp"
#include "common/error.hpp"

namespace fs = std::filesystem;

namespace {
std::vector<fs::path> cases() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(REACTDEM_TEST_DIR) / "input_errors"))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

class InputErrors : public ::testing::TestWithParam<fs::path> {};

TEST_P(InputErrors, FailsWithTheExpectedMessage) {
  const fs::path file = GetParam();
  std::vector<std::string> expect, overrides;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# expect: ", 0) == 0) expect.push_back(line.substr(10));
    if (line.rfind("# set: ", 0) == 0) overrides.push_back(line.substr(7));
  }
  ASSERT_FALSE(expect.empty()) << file << " has no '# expect:' line";
  std::string msg = "<no error>";
  try {
    rd::app::RunOptions o;
    o.scenario_file = file.string();
    o.overrides = overrides;
    auto doc = rd::app::load_scenario(o);
    rd::app::check_scenario(*doc);
  } catch (const rd::InputError& e) {
    msg = e.what();
  }
  for (const auto& frag : expect) EXPECT_NE(msg.find(frag), std::string::npos) << "expected '" << frag << "' in: " << msg;
}

INSTANTIATE_TEST_SUITE_P(Files, InputErrors, ::testing::ValuesIn(cases()),
                         [](const auto& param_info) {
                           std::string n = param_info.param.stem().string();
                           for (auto& c : n) if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });
