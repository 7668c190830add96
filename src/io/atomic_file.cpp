#include "io/atomic_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <system_error>

#include "common/error.hpp"

namespace rd::io {

std::filesystem::path temp_path(const std::filesystem::path& target) {
  std::filesystem::path t = target;
  t += ".tmp";
  return t;
}

void commit(const std::filesystem::path& temp, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) throw IoError(fmt::format("{}: cannot move the finished file into place: {}", target.string(), ec.message()));
}

void ensure_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw IoError(fmt::format("{}: cannot create the output folder: {} (choose another --out)", dir.string(), ec.message()));
}

void write_text_atomic(const std::filesystem::path& target, const std::string& text) {
  const auto tmp = temp_path(target);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(fmt::format("{}: cannot write (check that the folder exists and is writable)", tmp.string()));
    out << text;
    out.flush();
    if (!out) throw IoError(fmt::format("{}: write failed (disk full?)", tmp.string()));
  }
  commit(tmp, target);
}

}  // namespace rd::io
