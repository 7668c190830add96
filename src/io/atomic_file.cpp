#include "io/atomic_file.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "common/error.hpp"

namespace rd::io {

std::filesystem::path temp_path(const std::filesystem::path& target) {
  std::filesystem::path t = target;
  t += fmt::format(".tmp.{}", static_cast<long>(getpid()));
  return t;
}

void commit(const std::filesystem::path& temp, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw IoError(fmt::format("{}: cannot move the finished file into place: {}", target.string(), ec.message()));
  }
}

void ensure_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw IoError(fmt::format("{}: cannot create the output folder: {} (choose another --out)", dir.string(), ec.message()));
}

namespace {
void write_atomic(const std::filesystem::path& target, const char* data, std::size_t n) {
  const auto tmp = temp_path(target);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(fmt::format("{}: cannot write (check that the folder exists and is writable)", tmp.string()));
    out.write(data, static_cast<std::streamsize>(n));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw IoError(fmt::format("{}: write failed (disk full?)", tmp.string()));
    }
  }
  commit(tmp, target);
}
}  // namespace

void write_text_atomic(const std::filesystem::path& target, const std::string& text) {
  write_atomic(target, text.data(), text.size());
}

void write_bytes_atomic(const std::filesystem::path& target, const std::vector<char>& bytes) {
  write_atomic(target, bytes.data(), bytes.size());
}

std::vector<char> read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(fmt::format("{}: cannot read", file.string()));
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(fmt::format("{}: read failed", file.string()));
  return bytes;
}

FolderLock::FolderLock(const std::filesystem::path& dir) {
  const std::string file = (dir / ".reactdem.lock").string();
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw IoError(fmt::format("{}: cannot create the folder lock: {} (is the folder writable? choose another --out)",
                              file, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = {0};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw IoError(fmt::format("{}: the folder is in use by another reactdem run (process {}); wait for it or choose "
                              "another --out",
                              dir.string(), n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "unknown"));
  }
  const std::string pid = std::to_string(static_cast<long>(getpid()));
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the process id in it; only the message of a refused run is poorer.
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace rd::io
