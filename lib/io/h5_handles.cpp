#include "io/h5_handles.hpp"

#include "io/h5_header_check.hpp"

#include <cstring>

// The sanitizers' settings in every sanitized binary that reads HDF5 (huauv, the tests, the
// fuzz harnesses); read at start-up, before ASAN_OPTIONS and LSAN_OPTIONS; unused otherwise. A
// failed malloc returns NULL, as it does without ASan: HDF5 allocates what a damaged size field
// says (8 TiB) and reports the failure; ASan's default aborts. HDF5 1.10 then loses the partly
// loaded object; huauv closes its handles by RAII and HDF5 frees at exit any left open, so a leak
// inside libhdf5 is libhdf5's (a damaged object header: 56 bytes, test_io_h5_format).
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5_serial.so\n"; }

namespace huauv::io {

const char* dtype_name(DType t) {
  switch (t) {
    case DType::f64: return "float64";
    case DType::f32: return "float32";
    case DType::i32: return "int32";
    case DType::i64: return "int64";
    case DType::u8: return "uint8";
  }
  return "?";
}

namespace detail {

namespace {
herr_t walk_cb(unsigned n, const H5E_error2_t* e, void* data) {
  auto* v = static_cast<std::vector<std::string>*>(data);
  if (e->desc && *e->desc) v->emplace_back(e->desc);
  return 0;
}
}  // namespace

std::string h5_detail() {
  std::vector<std::string> msgs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, walk_cb, &msgs);
  H5Eclear2(H5E_DEFAULT);
  std::string out;
  int used = 0;
  for (const auto& m : msgs) {
    if (used == 2) break;
    if (out.find(m) != std::string::npos) continue;
    if (!out.empty()) out += "; ";
    out += m;
    ++used;
  }
  return out;
}

[[noreturn]] void fail(const std::string& what) {
  std::string d = h5_detail();
  throw IoError(d.empty() ? what : what + " (HDF5: " + d + ")");
}

// ---- types ---------------------------------------------------------------------------------

hid_t file_type(DType t) {
  switch (t) {
    case DType::f64: return H5T_IEEE_F64LE;
    case DType::f32: return H5T_IEEE_F32LE;
    case DType::i32: return H5T_STD_I32LE;
    case DType::i64: return H5T_STD_I64LE;
    case DType::u8: return H5T_STD_U8LE;
  }
  throw IoError("bad dtype");
}
hid_t mem_type(DType t) {
  switch (t) {
    case DType::f64: return H5T_NATIVE_DOUBLE;
    case DType::f32: return H5T_NATIVE_FLOAT;
    case DType::i32: return H5T_NATIVE_INT32;
    case DType::i64: return H5T_NATIVE_INT64;
    case DType::u8: return H5T_NATIVE_UINT8;
  }
  throw IoError("bad dtype");
}
int elem_size(DType t) {
  switch (t) {
    case DType::f64: case DType::i64: return 8;
    case DType::f32: case DType::i32: return 4;
    case DType::u8: return 1;
  }
  return 0;
}

// Maps an HDF5 datatype onto DType, or returns false.
bool to_dtype(hid_t tid, DType& out) {
  H5T_class_t cls = H5Tget_class(tid);
  size_t sz = H5Tget_size(tid);
  if (cls == H5T_FLOAT) {
    if (sz == 8) { out = DType::f64; return true; }
    if (sz == 4) { out = DType::f32; return true; }
  } else if (cls == H5T_INTEGER) {
    bool sign = H5Tget_sign(tid) == H5T_SGN_2;
    if (sign && sz == 8) { out = DType::i64; return true; }
    if (sign && sz == 4) { out = DType::i32; return true; }
    if (!sign && sz == 1) { out = DType::u8; return true; }
  }
  return false;
}

Type fixed_utf8(size_t n) {
  Type t(H5Tcopy(H5T_C_S1));
  if (!t.ok() || H5Tset_size(t.get(), n) < 0 || H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0 ||
      H5Tset_strpad(t.get(), H5T_STR_NULLPAD) < 0)
    fail("cannot create string type");
  return t;
}


// ---- paths ---------------------------------------------------------------------------------

std::string norm_path(const std::string& p) {
  std::string out = "/";
  size_t i = 0;
  while (i < p.size()) {
    size_t j = p.find('/', i);
    if (j == std::string::npos) j = p.size();
    if (j > i) {
      std::string part = p.substr(i, j - i);
      if (part == "." || part == "..") throw IoError("invalid HDF5 path '" + p + "'");
      if (out.size() > 1) out += '/';
      out += part;
    }
    i = j + 1;
  }
  return out;
}

std::string join(const std::string& group, const std::string& name) {
  return group == "/" ? "/" + name : group + "/" + name;
}

namespace {
std::string file_name(hid_t id) {
  const ssize_t n = H5Fget_name(id, nullptr, 0);
  if (n <= 0) return "?";
  std::string s(static_cast<size_t>(n) + 1, '\0');
  H5Fget_name(id, s.data(), s.size());
  s.resize(static_cast<size_t>(n));
  return s;
}
}  // namespace

bool path_exists(hid_t fid, const std::string& p) {
  std::string path = norm_path(p);
  if (path == "/") return true;
  // A lookup reads the group's links: each group's header is checked before one looks in it.
  const std::string file = file_name(fid);
  if (!check_object_header(fid, "/", file, "/")) return false;
  size_t pos = 1;
  while (true) {
    size_t j = path.find('/', pos);
    std::string prefix = path.substr(0, j);
    htri_t e = H5Lexists(fid, prefix.c_str(), H5P_DEFAULT);
    if (e <= 0) return false;
    if (j == std::string::npos) break;
    if (!check_object_header(fid, prefix.c_str(), file, prefix)) return false;
    // intermediate component must be a group to descend
    Obj o(H5Oopen(fid, prefix.c_str(), H5P_DEFAULT));
    if (!o.ok() || H5Iget_type(o.get()) != H5I_GROUP) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    pos = j + 1;
  }
  return true;
}

namespace {
Plist group_create_plist() {
  Plist gcpl(H5Pcreate(H5P_GROUP_CREATE));
  if (!gcpl.ok() || set_group_layout(gcpl.get()) < 0) fail("cannot create group property list");
  return gcpl;
}
}  // namespace

herr_t set_group_layout(hid_t plist) {
  if (H5Pset_link_creation_order(plist, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0) return -1;
  // Links and attributes past 8 go to "dense" storage, a fractal heap whose blocks carry no
  // checksum: one damaged byte there made libhdf5 free a wild pointer while listing the group
  // (h5py, tests/h5_corruption_check.py). Kept in the object header, they are checksummed.
  if (H5Pset_link_phase_change(plist, kCompactMax, kCompactMax - 1) < 0) return -1;
  return H5Pset_attr_phase_change(plist, kCompactMax, kCompactMax - 1);
}

void create_groups(hid_t fid, const std::string& path, const std::string& file) {
  std::string p = norm_path(path);
  size_t pos = 1;
  while (pos <= p.size()) {
    size_t j = p.find('/', pos);
    std::string prefix = p.substr(0, j);
    htri_t e = H5Lexists(fid, prefix.c_str(), H5P_DEFAULT);
    if (e < 0) fail(file + ": cannot look up " + prefix);
    if (e == 0) {
      Plist gcpl = group_create_plist();
      Grp g(H5Gcreate2(fid, prefix.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
      if (!g.ok()) fail(file + ": cannot create group " + prefix);
    }
    if (j == std::string::npos) break;
    pos = j + 1;
  }
}

Obj open_object(hid_t fid, const std::string& file, const std::string& path, bool create) {
  std::string p = norm_path(path);
  if (!path_exists(fid, p)) {
    if (!create) throw IoError(file + ": no object " + p);
    create_groups(fid, p, file);
  }
  if (!check_object_header(fid, p.c_str(), file, p)) fail(file + ": cannot open " + p);
  Obj o(H5Oopen(fid, p.c_str(), H5P_DEFAULT));
  if (!o.ok()) fail(file + ": cannot open " + p);
  return o;
}

bool valid_name(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos &&
         n.find('\0') == std::string::npos;
}

struct ListCtx {
  std::vector<std::string> names;
  H5I_type_t want;
  const std::string* file;
  std::string group;
  std::string error;  // a corrupt header: thrown once the iteration has ended
};
herr_t list_cb(hid_t gid, const char* name, const H5L_info_t*, void* data) {
  auto* ctx = static_cast<ListCtx*>(data);
  bool loaded = false;
  try {
    loaded = check_object_header(gid, name, *ctx->file, join(ctx->group, name));
  } catch (const IoError& e) {
    ctx->error = e.what();
    return -1;
  }
  hid_t o = loaded ? H5Oopen(gid, name, H5P_DEFAULT) : -1;
  if (o < 0) {
    H5Eclear2(H5E_DEFAULT);
    return 0;  // dangling soft/external link: skip
  }
  if (H5Iget_type(o) == ctx->want) ctx->names.emplace_back(name);
  H5Oclose(o);
  return 0;
}

std::vector<std::string> list_children(hid_t fid, const std::string& file, const std::string& group,
                                       H5I_type_t want) {
  Obj g = open_object(fid, file, group, false);
  if (H5Iget_type(g.get()) != H5I_GROUP) throw IoError(file + ": " + norm_path(group) + " is not a group");
  H5_index_t idx = H5_INDEX_NAME;
  Plist gcpl(H5Gget_create_plist(g.get()));
  unsigned flags = 0;
  if (gcpl.ok() && H5Pget_link_creation_order(gcpl.get(), &flags) >= 0 &&
      (flags & H5P_CRT_ORDER_INDEXED))
    idx = H5_INDEX_CRT_ORDER;
  ListCtx ctx{{}, want, &file, norm_path(group), {}};
  if (H5Literate(g.get(), idx, H5_ITER_INC, nullptr, list_cb, &ctx) < 0) {
    if (!ctx.error.empty()) {
      H5Eclear2(H5E_DEFAULT);
      throw IoError(ctx.error);
    }
    fail(file + ": cannot list " + norm_path(group));
  }
  return ctx.names;
}

}  // namespace detail
}  // namespace huauv::io
