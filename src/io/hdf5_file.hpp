// reactdem: RAII over the HDF5 C API (Debian 12 ships 1.10.8 serial and no HighFive).
// Datasets are written whole; a file is written under a temporary name and renamed into place
// by AtomicFile (atomic_file.hpp), so a reader never sees a half-written file.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rd::io {

/// Writes groups, numeric datasets (1-D, or 2-D row-major), string datasets and attributes.
class H5Writer {
 public:
  explicit H5Writer(const std::string& filename);  ///< creates (truncates) the file
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  /// Creates a group and any missing parents ("/a/b/c").
  void group(const std::string& path);
  /// Writes `data` as a dataset of shape {rows} (cols == 0) or {rows, cols} (row-major).
  void write(const std::string& path, std::span<const double> data, std::size_t cols = 0);
  void write(const std::string& path, std::span<const std::int64_t> data, std::size_t cols = 0);
  void write(const std::string& path, std::span<const std::int32_t> data, std::size_t cols = 0);
  /// A scalar dataset holding text (configuration JSON, provenance).
  void write_text(const std::string& path, const std::string& text);
  /// An opaque byte image (a checkpoint) as a 1-D dataset of unsigned 8-bit integers.
  void write_bytes(const std::string& path, std::span<const char> bytes);
  /// String / number attribute on an existing group or dataset.
  void attribute(const std::string& obj_path, const std::string& name, const std::string& value);
  void attribute(const std::string& obj_path, const std::string& name, double value);
  void close();

 private:
  long long file_ = -1;  // hid_t, kept opaque so callers need no HDF5 headers
  std::string filename_;
};

/// Reads what H5Writer writes.
class H5Reader {
 public:
  explicit H5Reader(const std::string& filename);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  bool exists(const std::string& path) const;
  /// Names of the members of a group, in HDF5's name order.
  std::vector<std::string> members(const std::string& group) const;
  /// Reads a numeric dataset as doubles; `shape` receives its dimensions.
  std::vector<double> read_doubles(const std::string& path, std::vector<std::size_t>* shape = nullptr) const;
  std::string read_text(const std::string& path) const;
  /// What write_bytes wrote; IoError when the dataset is not 1-D unsigned 8-bit.
  std::vector<char> read_bytes(const std::string& path) const;
  std::string attribute(const std::string& obj_path, const std::string& name) const;

 private:
  long long file_ = -1;
  std::string filename_;
};

}  // namespace rd::io

namespace rd::io {
/// "1.10.8" etc.: the HDF5 library version linked.
std::string hdf5_version();
}  // namespace rd::io
