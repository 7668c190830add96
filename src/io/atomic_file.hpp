// reactdem: atomic output. Everything is written under "<name>.tmp" and renamed into place only
// when complete, so an interrupted run never leaves a truncated file that looks complete.
#pragma once
#include <filesystem>
#include <string>

namespace rd::io {

/// Temporary name for `target` (same directory, so rename is atomic on POSIX).
std::filesystem::path temp_path(const std::filesystem::path& target);
/// Renames `temp` onto `target` (atomic replace). Throws IoError on failure.
void commit(const std::filesystem::path& temp, const std::filesystem::path& target);
/// Creates a folder (and its parents); IoError naming it and the fix when that fails.
void ensure_dir(const std::filesystem::path& dir);
/// Writes `text` to `target` atomically.
void write_text_atomic(const std::filesystem::path& target, const std::string& text);

}  // namespace rd::io
