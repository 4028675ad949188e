// Internal to lib/io (not installed, not for callers): HDF5 error capture, RAII handles, the
// DType <-> HDF5 type mapping and object-path helpers shared by the table writer, the repair
// check, H5Output and H5Reader.
#pragma once
#include <hdf5.h>

#include <string>
#include <utility>
#include <vector>

#include "io/h5_output.hpp"

namespace huauv::io::detail {

static_assert(std::is_same_v<hid_t, std::int64_t>, "hid_t stored as std::int64_t in the header");

// ---- errors --------------------------------------------------------------------------------

// Silences HDF5's automatic error printing for the scope, restoring the previous handler
// (no process-wide change for other HDF5 users).
class ErrGuard {
 public:
  ErrGuard() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~ErrGuard() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  ErrGuard(const ErrGuard&) = delete;
  ErrGuard& operator=(const ErrGuard&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The innermost (most specific) HDF5 error descriptions of the current stack, or "".
std::string h5_detail();
// Throws IoError(what + the HDF5 detail), clearing the HDF5 error stack.
[[noreturn]] void fail(const std::string& what);

// Runs a read of H5Reader with HDF5's printing silenced; every IoError it throws (a failed
// HDF5 call, a missing object, a wrong type) becomes a BadFileError with the same message.
template <class F>
auto reading(F&& f) -> decltype(f()) {
  ErrGuard g;
  try {
    return f();
  } catch (const BadFileError&) {
    throw;
  } catch (const IoError& e) {
    H5Eclear2(H5E_DEFAULT);
    throw BadFileError(e.what());
  }
}

// ---- file format ---------------------------------------------------------------------------

// Format 3 (new files): superblock and object headers of the HDF5 1.8 format, which carry
// checksums; the chunk indexes of the 1.10 format (extensible and fixed arrays, checksummed);
// Fletcher32 on every chunk; fixed-length string attributes, so no global heap (whose damage
// crashes HDF5 1.10). Format 2 had the 1.8 format's chunk index, a v1 B-tree without checksums:
// one damaged byte of a chunk's coordinates there read the column as zeros. Format 1 (older
// binaries): the 1.0 format without checksums, variable-length strings. All are read.
constexpr std::int64_t kFormatVersion = 3;
// The superblock: not 1.10's, which marks a file open for writing, so that a killed writer's file
// no longer opens (HDF5: "file is already open for write"), neither to inspect nor to resume.
constexpr H5F_libver_t kFormatLowBound = H5F_LIBVER_V18;
// The objects, once the file exists: 1.10's, for the chunk indexes (the superblock stays 1.8's).
constexpr H5F_libver_t kObjectLowBound = H5F_LIBVER_V110;

// ---- handles -------------------------------------------------------------------------------

template <herr_t (*Close)(hid_t)>
class Hid {
 public:
  Hid() = default;
  explicit Hid(hid_t id) : id_(id) {}
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, -1)) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
    }
    return *this;
  }
  ~Hid() { reset(); }
  void reset() noexcept {
    if (id_ >= 0) Close(id_);
    id_ = -1;
  }
  hid_t get() const { return id_; }
  hid_t release() { return std::exchange(id_, -1); }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
};
using Obj = Hid<H5Oclose>;
using Grp = Hid<H5Gclose>;
using Dset = Hid<H5Dclose>;
using Space = Hid<H5Sclose>;
using Type = Hid<H5Tclose>;
using Plist = Hid<H5Pclose>;
using Attr = Hid<H5Aclose>;

// ---- types ---------------------------------------------------------------------------------

hid_t file_type(DType t);
hid_t mem_type(DType t);
int elem_size(DType t);
// Maps an HDF5 datatype onto DType, or returns false.
bool to_dtype(hid_t tid, DType& out);
// A fixed-length UTF-8 string type of n bytes (n >= 1), padded with NULs.
Type fixed_utf8(size_t n);

// ---- paths ---------------------------------------------------------------------------------

std::string norm_path(const std::string& p);  // "/a/b"; IoError for "." or ".." parts
std::string join(const std::string& group, const std::string& name);
bool path_exists(hid_t fid, const std::string& p);
// Creates the group and missing parents (all with link creation order tracked, so h5py lists
// columns and tables in the order they were defined).
void create_groups(hid_t fid, const std::string& path, const std::string& file);
// Every group's layout, the root's included (a group or file creation plist): links in creation
// order, and links and attributes (up to kCompactMax each) in the object header, which is
// checksummed, instead of an unchecksummed fractal heap.
constexpr unsigned kCompactMax = 1024;
herr_t set_group_layout(hid_t plist);
Obj open_object(hid_t fid, const std::string& file, const std::string& path, bool create);
bool valid_name(const std::string& n);  // a dataset name: no '/', not "." or ".."
// Names of the child objects of `group` of type `want`, in creation order where tracked.
std::vector<std::string> list_children(hid_t fid, const std::string& file, const std::string& group,
                                       H5I_type_t want);

}  // namespace huauv::io::detail
