#include "app/provenance.hpp"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <fmt/format.h>
#include <omp.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>

#include "common/process.hpp"
#include "io/hdf5_file.hpp"

#include "git_commit.hpp"  // REACTDEM_GIT_COMMIT, stamped at build time (cmake/GitStamp.cmake)

namespace rd::app {

std::string sha256_hex(const std::string& text) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_Digest(text.data(), text.size(), md, &n, EVP_sha256(), nullptr) != 1) return "unavailable";
  std::string hex;
  for (unsigned int k = 0; k < n; ++k) hex += fmt::format("{:02x}", md[k]);
  return hex;
}

nlohmann::json provenance(int threads, const std::vector<std::string>& command_line, const std::string& scenario_text) {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[64];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  nlohmann::json p = {
      {"program", "reactdem"},
      {"version", REACTDEM_VERSION},
      {"git_commit", REACTDEM_GIT_COMMIT},
      {"compiler", fmt::format("g++ {}", __VERSION__)},
      {"build_type", REACTDEM_BUILD_TYPE},
      {"libraries",
       {{"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
        {"hdf5", io::hdf5_version()},
        {"fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100)},
        {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                      NLOHMANN_JSON_VERSION_PATCH)},
        {"cli11", CLI11_VERSION},
        {"openmp", _OPENMP}}},
      {"threads", threads},
      {"host", host},
      {"date_utc", date},
      {"dirty_tree", std::string(REACTDEM_GIT_COMMIT).ends_with("-dirty")},
  };
  // The process settings that change speed but no number (common/process.hpp), null when unset.
  nlohmann::json env = nlohmann::json::object();
  for (const ProcessSetting& s : kProcessEnvironment) {
    const char* v = std::getenv(s.name);
    env[s.name] = v ? nlohmann::json(v) : nlohmann::json(nullptr);
  }
  p["environment"] = env;
  if (!command_line.empty()) p["command_line"] = command_line;
  if (!scenario_text.empty()) p["scenario_sha256"] = sha256_hex(scenario_text);
  return p;
}

}  // namespace rd::app
