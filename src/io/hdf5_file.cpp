#include "io/hdf5_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include "common/error.hpp"

namespace rd::io {
namespace {

// Silences HDF5's own error stack printing: every failure becomes an IoError with our message.
struct QuietHdf5 {
  QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const QuietHdf5& quiet() {
  static const QuietHdf5 q;  // NOLINT: process-wide HDF5 setting, not program state
  return q;
}

hid_t check_id(hid_t id, const std::string& what, const std::string& file) {
  if (id < 0) throw IoError(fmt::format("{}: HDF5 failed to {}", file, what));
  return id;
}
void check_st(herr_t st, const char* what, const std::string& file) {
  if (st < 0) throw IoError(fmt::format("{}: HDF5 failed to {}", file, what));
}

struct Handle {  // closes any HDF5 object id
  hid_t id;
  herr_t (*closer)(hid_t);
  ~Handle() {
    if (id >= 0) closer(id);
  }
};

template <class T>
void write_numeric(hid_t file, const std::string& fname, const std::string& path, std::span<const T> data,
                   std::size_t cols, hid_t type) {
  hsize_t dims[2];
  int rank = 1;
  if (cols == 0) {
    dims[0] = data.size();
  } else {
    if (data.size() % cols != 0)
      throw IoError(fmt::format("{}: {}: {} values do not fill rows of {}", fname, path, data.size(), cols));
    dims[0] = data.size() / cols;
    dims[1] = cols;
    rank = 2;
  }
  Handle space{check_id(H5Screate_simple(rank, dims, nullptr), "create a dataspace", fname), H5Sclose};
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle ds{check_id(H5Dcreate2(file, path.c_str(), type, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT),
                  "create dataset " + path, fname),
            H5Dclose};
  if (!data.empty()) check_st(H5Dwrite(ds.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write a dataset", fname);
}

}  // namespace

H5Writer::H5Writer(const std::string& filename) : filename_(filename) {
  quiet();
  file_ = check_id(H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create the file", filename);
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

void H5Writer::close() {
  if (file_ >= 0) check_st(H5Fclose(static_cast<hid_t>(file_)), "close the file", filename_);
  file_ = -1;
}

void H5Writer::group(const std::string& path) {
  const hid_t f = static_cast<hid_t>(file_);
  if (H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0) return;
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle g{check_id(H5Gcreate2(f, path.c_str(), lcpl.id, H5P_DEFAULT, H5P_DEFAULT), "create group " + path, filename_),
           H5Gclose};
}

void H5Writer::write(const std::string& path, std::span<const double> data, std::size_t cols) {
  write_numeric(static_cast<hid_t>(file_), filename_, path, data, cols, H5T_NATIVE_DOUBLE);
}
void H5Writer::write(const std::string& path, std::span<const std::int64_t> data, std::size_t cols) {
  write_numeric(static_cast<hid_t>(file_), filename_, path, data, cols, H5T_NATIVE_INT64);
}
void H5Writer::write_bytes(const std::string& path, std::span<const char> bytes) {
  const std::span<const std::uint8_t> u(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  write_numeric(static_cast<hid_t>(file_), filename_, path, u, 0, H5T_NATIVE_UINT8);
}
void H5Writer::write(const std::string& path, std::span<const std::int32_t> data, std::size_t cols) {
  write_numeric(static_cast<hid_t>(file_), filename_, path, data, cols, H5T_NATIVE_INT32);
}

void H5Writer::write_text(const std::string& path, const std::string& text) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, std::max<std::size_t>(1, text.size()));
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle ds{check_id(H5Dcreate2(static_cast<hid_t>(file_), path.c_str(), type.id, space.id, lcpl.id, H5P_DEFAULT,
                             H5P_DEFAULT),
                  "create text dataset " + path, filename_),
            H5Dclose};
  const std::string buf = text.empty() ? std::string(1, '\0') : text;
  check_st(H5Dwrite(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "write text", filename_);
}

void H5Writer::attribute(const std::string& obj_path, const std::string& name, const std::string& value) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, std::max<std::size_t>(1, value.size()));
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle a{check_id(H5Acreate_by_name(static_cast<hid_t>(file_), obj_path.c_str(), name.c_str(), type.id, space.id,
                                   H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 "create attribute " + obj_path + "@" + name, filename_),
           H5Aclose};
  const std::string buf = value.empty() ? std::string(1, '\0') : value;
  check_st(H5Awrite(a.id, type.id, buf.data()), "write an attribute", filename_);
}

void H5Writer::attribute(const std::string& obj_path, const std::string& name, double value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle a{check_id(H5Acreate_by_name(static_cast<hid_t>(file_), obj_path.c_str(), name.c_str(), H5T_NATIVE_DOUBLE,
                                   space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 "create attribute " + obj_path + "@" + name, filename_),
           H5Aclose};
  check_st(H5Awrite(a.id, H5T_NATIVE_DOUBLE, &value), "write an attribute", filename_);
}

// ---------------------------------------------------------------- reader

H5Reader::H5Reader(const std::string& filename) : filename_(filename) {
  quiet();
  if (H5Fis_hdf5(filename.c_str()) <= 0)
    throw IoError(fmt::format("{}: not an HDF5 file (or it does not exist); give a run file written by reactdem",
                              filename));
  file_ = check_id(H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open the file", filename);
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

bool H5Reader::exists(const std::string& path) const {
  // Check each prefix: H5Lexists fails on a missing intermediate group.
  const hid_t f = static_cast<hid_t>(file_);
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    if (!prefix.empty() && prefix != "/" && H5Lexists(f, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

std::vector<std::string> H5Reader::members(const std::string& group) const {
  std::vector<std::string> out;
  Handle g{check_id(H5Gopen2(static_cast<hid_t>(file_), group.c_str(), H5P_DEFAULT), "open group " + group, filename_),
           H5Gclose};
  H5G_info_t info;
  check_st(H5Gget_info(g.id, &info), "read group info", filename_);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n = H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    std::string name(static_cast<std::size_t>(n), '\0');
    H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), static_cast<std::size_t>(n) + 1,
                       H5P_DEFAULT);
    out.push_back(name);
  }
  return out;
}

std::vector<double> H5Reader::read_doubles(const std::string& path, std::vector<std::size_t>* shape) const {
  Handle ds{check_id(H5Dopen2(static_cast<hid_t>(file_), path.c_str(), H5P_DEFAULT), "open dataset " + path, filename_),
            H5Dclose};
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  if (shape) shape->assign(dims.begin(), dims.end());
  std::vector<double> out(n);
  if (n) check_st(H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read a dataset", filename_);
  return out;
}

namespace {
/// A fixed-length string of one element, or an IoError naming what the file holds instead (a
/// variable-length string, an array of strings, a number): such files are not reactdem's.
void check_text_type(hid_t type, hid_t space, const std::string& what, const std::string& file) {
  const bool text = H5Tget_class(type) == H5T_STRING;
  const bool variable = text && H5Tis_variable_str(type) > 0;
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (!text || variable || n != 1)
    throw IoError(fmt::format("{}: {} is {}, not one fixed-length string (not a file reactdem wrote)", file, what,
                              !text ? "not text" : variable ? "a variable-length string" : fmt::format("{} strings", n)));
}
}  // namespace

std::vector<char> H5Reader::read_bytes(const std::string& path) const {
  Handle ds{check_id(H5Dopen2(static_cast<hid_t>(file_), path.c_str(), H5P_DEFAULT), "open dataset " + path, filename_),
            H5Dclose};
  Handle type{H5Dget_type(ds.id), H5Tclose};
  Handle space{H5Dget_space(ds.id), H5Sclose};
  if (H5Tget_class(type.id) != H5T_INTEGER || H5Tget_size(type.id) != 1 || H5Sget_simple_extent_ndims(space.id) != 1)
    throw IoError(fmt::format("{}: dataset {} is not a 1-D array of bytes (not a file reactdem wrote)", filename_, path));
  std::vector<char> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id)));
  if (!out.empty())
    check_st(H5Dread(ds.id, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read a dataset", filename_);
  return out;
}

std::string H5Reader::read_text(const std::string& path) const {
  Handle ds{check_id(H5Dopen2(static_cast<hid_t>(file_), path.c_str(), H5P_DEFAULT), "open dataset " + path, filename_),
            H5Dclose};
  Handle type{H5Dget_type(ds.id), H5Tclose};
  Handle space{H5Dget_space(ds.id), H5Sclose};
  check_text_type(type.id, space.id, "dataset " + path, filename_);
  std::string buf(H5Tget_size(type.id), '\0');
  check_st(H5Dread(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "read text", filename_);
  while (!buf.empty() && buf.back() == '\0') buf.pop_back();
  return buf;
}

std::string H5Reader::attribute(const std::string& obj_path, const std::string& name) const {
  Handle a{check_id(H5Aopen_by_name(static_cast<hid_t>(file_), obj_path.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                 "open attribute " + obj_path + "@" + name, filename_),
           H5Aclose};
  Handle type{H5Aget_type(a.id), H5Tclose};
  Handle space{H5Aget_space(a.id), H5Sclose};
  check_text_type(type.id, space.id, "attribute " + obj_path + "@" + name, filename_);
  std::string buf(H5Tget_size(type.id), '\0');
  check_st(H5Aread(a.id, type.id, buf.data()), "read an attribute", filename_);
  while (!buf.empty() && buf.back() == '\0') buf.pop_back();
  return buf;
}

}  // namespace rd::io

namespace rd::io {
std::string hdf5_version() {
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  return fmt::format("{}.{}.{}", maj, min, rel);
}
}  // namespace rd::io
