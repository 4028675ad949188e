// H5Reader: read-only access to columns and attributes.
#include <algorithm>
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>

#include "io/h5_attributes.hpp"
#include "io/h5_guarded_driver.hpp"
#include "io/h5_header_check.hpp"

namespace fs = std::filesystem;

namespace huauv::io {

using namespace detail;

H5Reader::H5Reader(const std::string& path) : path_(path) {
  reading([&] {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw IoError("cannot open " + path + ": no such file");
    if (const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC); fd >= 0) {
      const std::string why = root_header_problem(fd);
      ::close(fd);
      if (!why.empty()) throw IoError(path + ": /: corrupt object header (" + why + ")");
    }
    // The guarded driver reads as sec2 does, and refuses global heaps HDF5 would hang on.
    hid_t driver = -1;
    Plist fapl(guarded_fapl(nullptr, &driver));
    driver_ = driver;
    if (!fapl.ok()) fail("cannot create file access property list for " + path);
    fid_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
    if (fid_ < 0) {
      // HDF5's stack first: unregistering the driver, an API call, clears it.
      const std::string d = h5_detail();
      release_guarded_driver(std::exchange(driver_, -1));
      const std::string what = "cannot open " + path + " for reading";
      throw IoError(d.empty() ? what : what + " (HDF5: " + d + ")");
    }
  });
}
H5Reader::H5Reader(H5Reader&& o) noexcept
    : path_(std::move(o.path_)), fid_(std::exchange(o.fid_, -1)), driver_(std::exchange(o.driver_, -1)) {}
H5Reader& H5Reader::operator=(H5Reader&& o) noexcept {
  if (this != &o) {
    close();
    path_ = std::move(o.path_);
    fid_ = std::exchange(o.fid_, -1);
    driver_ = std::exchange(o.driver_, -1);
  }
  return *this;
}
H5Reader::~H5Reader() { close(); }
void H5Reader::close() noexcept {
  ErrGuard g;
  if (fid_ >= 0) H5Fclose(std::exchange(fid_, -1));
  release_guarded_driver(std::exchange(driver_, -1));
}

bool H5Reader::exists(const std::string& path) const {
  return reading([&] { return path_exists(fid_, path); });
}

namespace {
void find_tables(hid_t fid, const std::string& file, const std::string& group,
                 std::vector<std::string>& out) {
  if (!list_children(fid, file, group, H5I_DATASET).empty()) out.push_back(group);
  for (const auto& c : list_children(fid, file, group, H5I_GROUP))
    find_tables(fid, file, join(group, c), out);
}

struct DsInfo {
  int rank = 0;
  hsize_t dims[2] = {0, 1};
};
DsInfo ds_info(hid_t ds, const std::string& where) {
  Space sp(H5Dget_space(ds));
  DsInfo d;
  d.rank = sp.ok() ? H5Sget_simple_extent_ndims(sp.get()) : -1;
  if (d.rank < 0) fail("cannot read dataspace of " + where);
  if (d.rank > 2) throw IoError(where + " has rank " + std::to_string(d.rank) + " (expected 1 or 2)");
  if (d.rank == 0) throw IoError(where + " is a scalar dataset, not a column");
  H5Sget_simple_extent_dims(sp.get(), d.dims, nullptr);
  if (d.rank == 1) d.dims[1] = 1;
  // huauv writes every value of its columns, deflated, and deflate packs at most 1032 bytes into
  // one: a column that claims more values than that is a damaged dataspace (format 1 has no
  // checksums), not one to allocate for.
  constexpr hsize_t kDeflateMaxRatio = 1032;
  Type t(H5Dget_type(ds));
  Hid<H5Fclose> f(H5Iget_file_id(ds));
  hsize_t bytes = 0;
  const hsize_t es = t.ok() ? std::max<hsize_t>(H5Tget_size(t.get()), 1) : 1;
  if (f.ok() && H5Fget_filesize(f.get(), &bytes) >= 0 && d.dims[1] > 0 &&
      d.dims[0] > bytes * kDeflateMaxRatio / es / d.dims[1])
    throw IoError(where + " claims " + std::to_string(d.dims[0]) + " x " + std::to_string(d.dims[1]) +
                  " values, more than a file of " + std::to_string(bytes) + " bytes can hold (damaged)");
  return d;
}

Dset open_dataset(hid_t fid, const std::string& file, const std::string& path) {
  std::string p = norm_path(path);
  if (!path_exists(fid, p)) throw IoError(file + ": no dataset " + p);
  if (!check_object_header(fid, p.c_str(), file, p)) fail(file + ": cannot open dataset " + p);
  Dset d(H5Dopen2(fid, p.c_str(), H5P_DEFAULT));
  if (!d.ok()) fail(file + ": cannot open dataset " + p);
  return d;
}
}  // namespace

std::vector<std::string> H5Reader::groups(const std::string& group) const {
  return reading([&] { return list_children(fid_, path_, group, H5I_GROUP); });
}
std::vector<std::string> H5Reader::datasets(const std::string& group) const {
  return reading([&] { return list_children(fid_, path_, group, H5I_DATASET); });
}
std::vector<std::string> H5Reader::tables() const {
  return reading([&] {
    std::vector<std::string> out;
    find_tables(fid_, path_, "/", out);
    return out;
  });
}

std::int64_t H5Reader::rows(const std::string& dataset) const {
  return reading([&] {
    Dset d = open_dataset(fid_, path_, dataset);
    return static_cast<std::int64_t>(ds_info(d.get(), path_ + ":" + norm_path(dataset)).dims[0]);
  });
}
int H5Reader::width(const std::string& dataset) const {
  return reading([&] {
    Dset d = open_dataset(fid_, path_, dataset);
    return static_cast<int>(ds_info(d.get(), path_ + ":" + norm_path(dataset)).dims[1]);
  });
}
DType H5Reader::dtype(const std::string& dataset) const {
  return reading([&] {
    Dset d = open_dataset(fid_, path_, dataset);
    Type t(H5Dget_type(d.get()));
    DType out;
    if (!t.ok() || !to_dtype(t.get(), out))
      throw IoError(path_ + ":" + norm_path(dataset) + " has an unsupported element type");
    return out;
  });
}

template <class T>
Matrix<T> H5Reader::read_matrix(const std::string& dataset, bool require_1d) const {
  return reading([&] {
    const std::string where = path_ + ":" + norm_path(dataset);
    Dset d = open_dataset(fid_, path_, dataset);
    Type ft(H5Dget_type(d.get()));
    H5T_class_t cls = ft.ok() ? H5Tget_class(ft.get()) : H5T_NO_CLASS;
    if (cls != H5T_INTEGER && (std::is_integral_v<T> || cls != H5T_FLOAT))
      throw IoError(where + (std::is_integral_v<T> ? " is not an integer column"
                                                    : " is not a numeric column"));
    DsInfo info = ds_info(d.get(), where);
    if (require_1d && info.rank != 1)
      throw IoError(where + " is 2-D (" + std::to_string(info.dims[0]) + ", " +
                    std::to_string(info.dims[1]) + "); use the _2d reader");
    Matrix<T> m;
    m.rows = static_cast<std::int64_t>(info.dims[0]);
    m.width = static_cast<int>(info.dims[1]);
    m.data.resize(static_cast<size_t>(m.rows) * m.width);
    hid_t mt = std::is_integral_v<T> ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
    if (!m.data.empty() && H5Dread(d.get(), mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data.data()) < 0)
      fail("cannot read " + where);
    return m;
  });
}

std::vector<double> H5Reader::read_f64(const std::string& dataset) const {
  return read_matrix<double>(dataset, true).data;
}
std::vector<std::int64_t> H5Reader::read_i64(const std::string& dataset) const {
  return read_matrix<std::int64_t>(dataset, true).data;
}
Matrix<double> H5Reader::read_f64_2d(const std::string& dataset) const {
  return read_matrix<double>(dataset, false);
}
Matrix<std::int64_t> H5Reader::read_i64_2d(const std::string& dataset) const {
  return read_matrix<std::int64_t>(dataset, false);
}

namespace {
herr_t attr_name_cb(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> H5Reader::attr_names(const std::string& obj) const {
  return reading([&] {
    Obj o = open_object(fid_, path_, obj, false);
    std::vector<std::string> out;
    if (H5Aiterate2(o.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, attr_name_cb, &out) < 0)
      fail(path_ + ": cannot list attributes of " + norm_path(obj));
    return out;
  });
}
bool H5Reader::has_attr(const std::string& obj, const std::string& name) const {
  return reading([&] { return has_attr_impl(fid_, path_, obj, name); });
}
std::string H5Reader::get_attr_string(const std::string& obj, const std::string& name) const {
  return reading([&] { return get_attr_string_impl(fid_, path_, obj, name); });
}
std::int64_t H5Reader::get_attr_int(const std::string& obj, const std::string& name) const {
  return reading([&] { return get_attr_nums<std::int64_t>(fid_, path_, obj, name, true)[0]; });
}
double H5Reader::get_attr_double(const std::string& obj, const std::string& name) const {
  return reading([&] { return get_attr_nums<double>(fid_, path_, obj, name, true)[0]; });
}
std::vector<double> H5Reader::get_attr_doubles(const std::string& obj,
                                               const std::string& name) const {
  return reading([&] { return get_attr_nums<double>(fid_, path_, obj, name, false); });
}

}  // namespace huauv::io
