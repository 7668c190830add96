// reactdem: atomic output. Everything is written under "<name>.tmp.<pid>" and renamed into place only
// when complete, so an interrupted run never leaves a truncated file that looks complete.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace rd::io {

/// Temporary name for `target`: "<name>.tmp.<pid>" in the same directory (rename is atomic on
/// POSIX; the process id keeps two writers of one name apart).
std::filesystem::path temp_path(const std::filesystem::path& target);
/// Renames `temp` onto `target` (atomic replace). On failure removes `temp` and throws IoError.
void commit(const std::filesystem::path& temp, const std::filesystem::path& target);
/// Creates a folder (and its parents); IoError naming it and the fix when that fails.
void ensure_dir(const std::filesystem::path& dir);
/// Writes `text` to `target` atomically.
void write_text_atomic(const std::filesystem::path& target, const std::string& text);
/// Writes `bytes` to `target` atomically.
void write_bytes_atomic(const std::filesystem::path& target, const std::vector<char>& bytes);
/// The whole file; IoError naming it when it cannot be read.
std::vector<char> read_bytes(const std::filesystem::path& file);

/// An exclusive lock on an output folder (flock on DIR/.reactdem.lock, released when the object
/// dies, also when the process is killed): a second run into the same folder is refused with
/// IoError naming the holder's process id, instead of the two runs overwriting each other.
class FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace rd::io
