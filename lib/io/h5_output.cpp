// H5Output: create (.partial, renamed on commit) or append in place, tables, attributes,
// flush, snapshot, commit and abandon.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "io/atomic_file.hpp"
#include "io/h5_attributes.hpp"
#include "io/h5_file_state.hpp"

namespace fs = std::filesystem;

namespace huauv::io {

using namespace detail;

namespace {
Plist file_access_plist(FileState& f) {
  Plist fapl(guarded_fapl(&f.guard, &f.driver));
  // STRONG: H5Fclose really closes the file (needed before rename/unlink).
  if (!fapl.ok() || H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG) < 0)
    fail("cannot create file access property list");
  return fapl;
}

std::string dir_problem(const std::string& file) {
  fs::path dir = fs::path(file).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::exists(dir, ec)) return "directory " + dir.string() + " does not exist";
  if (!fs::is_directory(dir, ec)) return dir.string() + " is not a directory";
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    return "permission denied on directory " + dir.string() + " (" + std::strerror(errno) + ")";
  return "";
}
}  // namespace

void detail::FileState::close_discarding() noexcept {
  if (fid < 0) return;
  ErrGuard g;
  guard.discard = true;
  release_tables();
  H5Fclose(std::exchange(fid, -1));
  H5Eclear2(H5E_DEFAULT);
  release_guarded_driver(std::exchange(driver, -1));
}

void detail::FileState::close_file() {
  ErrGuard g;
  if (!broken && (H5Fflush(fid, H5F_SCOPE_LOCAL) < 0 || guard.error != 0)) {
    broken = true;
    const std::string d = h5_detail();
    close_discarding();
    if (guard.error != 0) throw IoError("cannot write " + path + ": " + std::strerror(guard.error));
    throw IoError("cannot flush " + path + (d.empty() ? "" : " (HDF5: " + d + ")"));
  }
  if (broken) {
    close_discarding();
    throw IoError("cannot close " + path + ": an earlier write failed");
  }
  release_tables();
  const herr_t rc = H5Fclose(std::exchange(fid, -1));
  const std::string d = rc < 0 ? h5_detail() : "";  // before the unregister call clears it
  release_guarded_driver(std::exchange(driver, -1));
  if (rc < 0) throw IoError("cannot close " + path + (d.empty() ? "" : " (HDF5: " + d + ")"));
  check_io();  // the last writes, made while closing
}

namespace {
// New objects of an open file in format 3's form (the chunk indexes of kObjectLowBound).
void use_object_format(hid_t fid, const std::string& path) {
  if (H5Fset_libver_bounds(fid, kObjectLowBound, H5F_LIBVER_V110) < 0)
    fail("cannot set the object format of " + path);
}
}  // namespace

H5Output H5Output::create(const std::string& final_path) {
  ErrGuard g;
  if (final_path.empty()) throw IoError("cannot create output: empty path");
  H5Output out;
  out.f_ = std::make_unique<detail::FileState>();
  auto& f = *out.f_;
  f.final_path = final_path;
  f.path = final_path + ".partial";
  f.create_mode = true;
  if (std::string p = dir_problem(f.path); !p.empty())
    throw IoError("cannot create " + f.path + ": " + p);
  std::error_code ec;
  if (fs::is_directory(final_path, ec))
    throw IoError("cannot create " + f.path + ": the final path " + final_path + " is a directory");
  Plist fcpl(H5Pcreate(H5P_FILE_CREATE));
  if (!fcpl.ok() || set_group_layout(fcpl.get()) < 0) fail("cannot create file creation property list");
  Plist fapl = file_access_plist(f);
  if (H5Pset_libver_bounds(fapl.get(), kFormatLowBound, H5F_LIBVER_V110) < 0)
    fail("cannot set the file format of " + f.path);
  f.fid = H5Fcreate(f.path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (f.fid < 0) {
    const std::string d = h5_detail();
    std::error_code ignore;
    fs::remove(f.path, ignore);  // HDF5 may have created it before failing
    throw IoError("cannot create " + f.path + (d.empty() ? "" : " (HDF5: " + d + ")"));
  }
  use_object_format(f.fid, f.path);
  out.set_attr_int("/", "complete", 0);
  out.set_attr_int("/", "io_format_version", kFormatVersion);
  f.h5flush();
  return out;
}

H5Output H5Output::open_append(const std::string& path) {
  ErrGuard g;
  H5Output out;
  out.f_ = std::make_unique<detail::FileState>();
  auto& f = *out.f_;
  f.final_path = f.path = path;
  f.create_mode = false;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("cannot open " + path + " for append: no such file");
  Plist fapl = file_access_plist(f);
  f.fid = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get());
  if (f.fid < 0) fail("cannot open " + path + " for append");
  // A file of format 2 or 3 gets its new objects as format 3 writes them (its existing columns
  // keep their chunk index); a format-1 file keeps its format.
  H5F_info2_t info;
  if (H5Fget_info2(f.fid, &info) < 0) fail("cannot read the superblock of " + path);
  if (info.super.version >= 2) use_object_format(f.fid, path);
  out.set_attr_int("/", "complete", 0);
  f.h5flush();
  return out;
}

H5Output::H5Output(H5Output&& o) noexcept = default;
H5Output& H5Output::operator=(H5Output&& o) noexcept {
  if (this != &o) {
    abandon();
    f_ = std::move(o.f_);
  }
  return *this;
}
H5Output::~H5Output() { abandon(); }

bool H5Output::is_open() const { return f_ && f_->open(); }
const std::string& H5Output::path() const {
  static const std::string empty;
  return f_ ? f_->path : empty;
}
const std::string& H5Output::final_path() const {
  static const std::string empty;
  return f_ ? f_->final_path : empty;
}

Table& H5Output::table(const std::string& group_path, const std::vector<Column>& cols) {
  if (!f_) throw IoError("table(): output is not open");
  f_->check_usable("table()");
  std::string p = norm_path(group_path);
  if (p == "/") throw IoError(f_->path + ": a table cannot be the root group");
  auto it = f_->tables.find(p);
  if (it != f_->tables.end()) {
    const auto& have = it->second->cols_;
    bool same = have.size() == cols.size();
    for (size_t i = 0; same && i < cols.size(); ++i)
      same = have[i].name == cols[i].name && have[i].type == cols[i].type &&
             have[i].width == cols[i].width;
    if (!same) throw IoError("table " + f_->path + ":" + p + " already opened with other columns");
    return *it->second;
  }
  std::unique_ptr<Table> t(new Table(f_.get(), p, cols));
  bool created = false;
  f_->open_table(*t, &created);
  f_->check_io();
  return *f_->tables.emplace(p, std::move(t)).first->second;
}

bool H5Output::has_table(const std::string& group_path) const {
  if (!is_open()) return false;
  ErrGuard g;
  std::string p = norm_path(group_path);
  return f_->tables.count(p) > 0 || path_exists(f_->fid, p);
}

#define HUAUV_ATTR_PROLOGUE(op)                       \
  if (!f_) throw IoError(std::string(op) + ": output is not open"); \
  f_->check_usable(op);                               \
  ErrGuard g

void H5Output::set_attr(const std::string& obj, const std::string& name, const std::string& v) {
  HUAUV_ATTR_PROLOGUE("set_attr");
  Obj o = open_object(f_->fid, f_->path, obj, true);
  write_attr_string(o.get(), name, v, attr_where(f_->path, obj, name));
  f_->check_io();
}
void H5Output::set_attr(const std::string& obj, const std::string& name, const char* v) {
  set_attr(obj, name, std::string(v ? v : ""));
}
void H5Output::set_attr(const std::string& obj, const std::string& name, double v) {
  HUAUV_ATTR_PROLOGUE("set_attr");
  Obj o = open_object(f_->fid, f_->path, obj, true);
  write_attr_num(o.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, 1, true,
                 attr_where(f_->path, obj, name));
  f_->check_io();
}
void H5Output::set_attr(const std::string& obj, const std::string& name,
                        const std::vector<double>& v) {
  HUAUV_ATTR_PROLOGUE("set_attr");
  Obj o = open_object(f_->fid, f_->path, obj, true);
  write_attr_num(o.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size(), false,
                 attr_where(f_->path, obj, name));
  f_->check_io();
}
void H5Output::set_attr_int(const std::string& obj, const std::string& name, std::int64_t v) {
  HUAUV_ATTR_PROLOGUE("set_attr");
  Obj o = open_object(f_->fid, f_->path, obj, true);
  write_attr_num(o.get(), name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, 1, true,
                 attr_where(f_->path, obj, name));
  f_->check_io();
}
bool H5Output::has_attr(const std::string& obj, const std::string& name) const {
  HUAUV_ATTR_PROLOGUE("has_attr");
  return has_attr_impl(f_->fid, f_->path, obj, name);
}
std::string H5Output::get_attr_string(const std::string& obj, const std::string& name) const {
  HUAUV_ATTR_PROLOGUE("get_attr_string");
  return get_attr_string_impl(f_->fid, f_->path, obj, name);
}
std::int64_t H5Output::get_attr_int(const std::string& obj, const std::string& name) const {
  HUAUV_ATTR_PROLOGUE("get_attr_int");
  return get_attr_nums<std::int64_t>(f_->fid, f_->path, obj, name, true)[0];
}
double H5Output::get_attr_double(const std::string& obj, const std::string& name) const {
  HUAUV_ATTR_PROLOGUE("get_attr_double");
  return get_attr_nums<double>(f_->fid, f_->path, obj, name, true)[0];
}
std::vector<double> H5Output::get_attr_doubles(const std::string& obj,
                                               const std::string& name) const {
  HUAUV_ATTR_PROLOGUE("get_attr_doubles");
  return get_attr_nums<double>(f_->fid, f_->path, obj, name, false);
}
#undef HUAUV_ATTR_PROLOGUE

void H5Output::flush() {
  if (!f_) throw IoError("flush(): output is not open");
  f_->check_usable("flush()");
  for (auto& [k, t] : f_->tables) t->write_buffered();
  f_->h5flush();
}

void H5Output::snapshot(const std::string& dest_path) {
  flush();
  const std::string tmp = dest_path + ".partial";
  if (std::string p = dir_problem(tmp); !p.empty())
    throw IoError("cannot snapshot " + f_->path + " to " + dest_path + ": " + p);
  std::error_code ec;
  if (fs::equivalent(f_->path, dest_path, ec))
    throw IoError("cannot snapshot " + f_->path + " onto itself");
  try {
    copy_file_atomic(f_->path, dest_path, ".partial");
  } catch (const IoError& e) {
    throw IoError("cannot snapshot " + f_->path + " to " + dest_path + ": " + e.what());
  }
}

void H5Output::commit(bool complete) {
  if (!f_) throw IoError("commit(): output is not open");
  f_->check_usable("commit()");
  ErrGuard g;
  try {
    for (auto& [k, t] : f_->tables) t->write_buffered();
    set_attr_int("/", "complete", complete ? 1 : 0);
    f_->close_file();
  } catch (...) {
    // Nothing reaches the final path: a .partial is deleted, an appended file keeps its last
    // completed write.
    abandon();
    throw;
  }
  if (!f_->create_mode) return;
  f_->committed = true;
  if (!fsync_path(f_->path, false)) {
    const std::string e = std::strerror(errno);
    std::error_code ignore;
    fs::remove(f_->path, ignore);
    throw IoError("cannot fsync " + f_->path + ": " + e + " (removed; " + f_->final_path + " is unchanged)");
  }
  std::error_code ec;
  fs::rename(f_->path, f_->final_path, ec);
  if (ec)
    throw IoError("cannot rename " + f_->path + " to " + f_->final_path + ": " + ec.message() +
                  " (the data is in " + f_->path + ")");
  fsync_parent_dir(f_->final_path);
}

void H5Output::close() {
  if (!f_) throw IoError("close(): output is not open");
  if (f_->create_mode)
    throw IoError("close(): " + f_->path + " was made by create(); use commit() or abandon()");
  f_->check_usable("close()");
  ErrGuard g;
  try {
    for (auto& [k, t] : f_->tables) t->write_buffered();
    f_->close_file();
  } catch (...) {
    abandon();
    throw;
  }
}

void H5Output::abandon() noexcept {
  if (!f_) return;
  ErrGuard g;
  if (f_->open()) {
    // A .partial is deleted anyway, and a failed file cannot take more writes: close either
    // without writing. An intact appended file is flushed (its rows stay) and closed.
    if (f_->create_mode || f_->broken || H5Fflush(f_->fid, H5F_SCOPE_LOCAL) < 0 || f_->guard.error != 0) {
      f_->close_discarding();
    } else {
      f_->release_tables();
      if (H5Fclose(std::exchange(f_->fid, -1)) < 0) H5Eclear2(H5E_DEFAULT);
      release_guarded_driver(std::exchange(f_->driver, -1));
    }
  }
  if (f_->create_mode && !f_->committed) {
    std::error_code ec;
    fs::remove(f_->path, ec);
  }
  f_->committed = true;  // once: a later file at the same path is not ours
}

}  // namespace huauv::io
