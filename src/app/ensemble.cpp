#include "app/ensemble.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <fcntl.h>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "common/error.hpp"
#include "common/text.hpp"

extern char** environ;

namespace rd::app {

namespace fs = std::filesystem;

namespace {

pid_t spawn_run(const std::string& exe, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw IoError(fmt::format("cannot start '{}': {}", exe, std::strerror(rc)));
  return pid;
}

std::string tail_of(const fs::path& f, std::size_t max_chars = 600) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  if (s.size() > max_chars) s = "..." + s.substr(s.size() - max_chars);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::vector<EnsembleResult> run_ensemble(const std::string& scenario_file, const std::vector<std::string>& base,
                                         const std::vector<EnsemblePoint>& points, int jobs, int threads_per_run) {
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  const int threads = threads_per_run > 0 ? threads_per_run : (jobs > 1 ? 1 : 0);
  std::vector<EnsembleResult> res(points.size());
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  auto finish_one = [&]() {
    int status = 0;
    const pid_t pid = wait(&status);
    if (pid <= 0) throw IoError("ensemble: lost track of a run process");
    const std::size_t k = running.at(pid);
    running.erase(pid);
    const fs::path sfile = points[k].out / "summary.json";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(sfile)) {
      std::ifstream in(sfile);
      res[k].summary = nlohmann::json::parse(in);
      res[k].ok = true;
    } else {
      res[k].error = tail_of(points[k].out / "log.txt");
    }
  };
  while (next < points.size() || !running.empty()) {
    while (next < points.size() && static_cast<int>(running.size()) < std::max(1, jobs)) {
      const EnsemblePoint& p = points[next];
      fs::create_directories(p.out);
      std::vector<std::string> args{"run"};
      if (!p.scenario.empty()) args.push_back(p.scenario);
      else if (!scenario_file.empty()) args.push_back(scenario_file);
      for (const std::string& s : {std::string("--out"), p.out.string(), std::string("--quiet")}) args.push_back(s);
      if (threads > 0) {
        args.push_back("--threads");
        args.push_back(std::to_string(threads));
      }
      for (const auto& o : base) {
        args.push_back("--set");
        args.push_back(o);
      }
      for (const auto& o : p.overrides) {
        args.push_back("--set");
        args.push_back(o);
      }
      running[spawn_run(exe, args, p.out / "log.txt")] = next;
      ++next;
    }
    finish_one();
  }
  return res;
}

std::vector<std::string> parse_range(const std::string& text, const std::string& what) {
  // A list "a,b,c" (names or quantities) is taken as given: scenarios to compare.
  if (text.find(',') != std::string::npos) {
    std::vector<std::string> out;
    for (auto v : split(text, ',')) {
      while (!v.empty() && v.front() == ' ') v.erase(v.begin());
      while (!v.empty() && v.back() == ' ') v.pop_back();
      if (v.empty()) throw InputError(fmt::format("{}: an empty item in the list '{}'", what, text));
      out.push_back(v);
    }
    return out;
  }
  const auto parts = split(text, ':');
  if (parts.size() != 3)
    throw InputError(fmt::format("{}: expected LO:HI:N (e.g. 0.3:1.0:5 or \"5 MPa:20 MPa:4\") or a list A,B,C, found '{}'",
                                 what, text));
  auto number_unit = [&](const std::string& s, double& v, std::string& unit) {
    std::size_t a = 0;
    while (a < s.size() && s[a] == ' ') ++a;
    const auto r = std::from_chars(s.data() + a, s.data() + s.size(), v);
    if (r.ec != std::errc{}) throw InputError(fmt::format("{}: '{}' is not a number (with an optional unit)", what, s));
    unit = std::string(r.ptr, s.data() + s.size());
    while (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
  };
  double lo = 0, hi = 0, nd = 0;
  std::string ulo, uhi, un;
  number_unit(parts[0], lo, ulo);
  number_unit(parts[1], hi, uhi);
  number_unit(parts[2], nd, un);
  if (ulo != uhi) throw InputError(fmt::format("{}: LO and HI must have the same unit, found '{}' and '{}'", what, ulo, uhi));
  const long n = std::lround(nd);
  if (n < 1 || n > 1000 || !un.empty() || static_cast<double>(n) != nd)
    throw InputError(fmt::format("{}: N must be an integer between 1 and 1000, found '{}'", what, parts[2]));
  std::vector<std::string> out;
  for (long k = 0; k < n; ++k) {
    const double v = n == 1 ? lo : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(n - 1);
    out.push_back(ulo.empty() ? fmt::format("{:.10g}", v) : fmt::format("{:.10g} {}", v, ulo));
  }
  return out;
}

double summary_value(const nlohmann::json& s, const std::string& path) {
  const nlohmann::json* cur = &s;
  for (const auto& part : split(path, '.')) {
    if (cur->is_array()) {
      std::size_t idx = 0;
      const auto r = std::from_chars(part.data(), part.data() + part.size(), idx);
      if (r.ec != std::errc{} || idx >= cur->size()) return std::numeric_limits<double>::quiet_NaN();
      cur = &(*cur)[idx];
    } else if (cur->is_object() && cur->contains(part)) {
      cur = &(*cur)[part];
    } else {
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
  return cur->is_number() ? cur->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace rd::app
