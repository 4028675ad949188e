#include "io/h5_attributes.hpp"

#include <algorithm>
#include <cstring>

namespace huauv::io::detail {

std::string attr_where(const std::string& file, const std::string& obj, const std::string& name) {
  return file + ": attribute '" + name + "' of " + norm_path(obj);
}

namespace {

Attr replace_attr(hid_t oid, const std::string& name, hid_t type, hid_t space,
                  const std::string& where) {
  htri_t e = H5Aexists(oid, name.c_str());
  if (e < 0) fail("cannot look up " + where);
  if (e > 0 && H5Adelete(oid, name.c_str()) < 0) fail("cannot replace " + where);
  Attr a(H5Acreate2(oid, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!a.ok()) fail("cannot create " + where);
  return a;
}

Attr open_attr(hid_t fid, const std::string& file, const std::string& obj, const std::string& name) {
  Obj o = open_object(fid, file, obj, false);
  std::string where = attr_where(file, obj, name);
  htri_t e = H5Aexists(o.get(), name.c_str());
  if (e < 0) fail("cannot look up " + where);
  if (e == 0) throw IoError(where + " does not exist");
  Attr a(H5Aopen(o.get(), name.c_str(), H5P_DEFAULT));
  if (!a.ok()) fail("cannot open " + where);
  return a;
}

hssize_t attr_points(hid_t aid, const std::string& where) {
  Space s(H5Aget_space(aid));
  hssize_t n = s.ok() ? H5Sget_simple_extent_npoints(s.get()) : -1;
  if (n < 0) fail("cannot read dataspace of " + where);
  return n;
}

}  // namespace

void write_attr_string(hid_t oid, const std::string& name, const std::string& v,
                       const std::string& where) {
  // HDF5 has no zero-length type: "" is one NUL, which readers strip.
  Type t = fixed_utf8(std::max<size_t>(v.size(), 1));
  Space s(H5Screate(H5S_SCALAR));
  Attr a = replace_attr(oid, name, t.get(), s.get(), where);
  std::string buf = v;
  buf.resize(std::max<size_t>(v.size(), 1), '\0');
  if (H5Awrite(a.get(), t.get(), buf.data()) < 0) fail("cannot write " + where);
}

void write_attr_num(hid_t oid, const std::string& name, hid_t ftype, hid_t mtype, const void* v,
                    hsize_t n, bool scalar, const std::string& where) {
  Space s(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr));
  if (!s.ok()) fail("cannot create dataspace for " + where);
  Attr a = replace_attr(oid, name, ftype, s.get(), where);
  if (n > 0 && H5Awrite(a.get(), mtype, v) < 0) fail("cannot write " + where);
}

bool has_attr_impl(hid_t fid, const std::string& file, const std::string& obj,
                   const std::string& name) {
  if (!path_exists(fid, obj)) return false;
  Obj o = open_object(fid, file, obj, false);
  htri_t e = H5Aexists(o.get(), name.c_str());
  if (e < 0) fail("cannot look up " + attr_where(file, obj, name));
  return e > 0;
}

std::string get_attr_string_impl(hid_t fid, const std::string& file, const std::string& obj,
                                 const std::string& name) {
  std::string where = attr_where(file, obj, name);
  Attr a = open_attr(fid, file, obj, name);
  Type ft(H5Aget_type(a.get()));
  if (!ft.ok()) fail("cannot read type of " + where);
  if (H5Tget_class(ft.get()) != H5T_STRING) throw IoError(where + " is not a string");
  if (attr_points(a.get(), where) != 1) throw IoError(where + " is not a single string");
  htri_t var = H5Tis_variable_str(ft.get());
  if (var < 0) fail("cannot read type of " + where);
  if (var > 0) {
    Type mt(H5Tcopy(H5T_C_S1));
    H5Tset_size(mt.get(), H5T_VARIABLE);
    H5Tset_cset(mt.get(), H5Tget_cset(ft.get()));
    char* p = nullptr;
    if (H5Aread(a.get(), mt.get(), &p) < 0) fail("cannot read " + where);
    std::string out = p ? p : "";
    if (p) H5free_memory(p);
    return out;
  }
  size_t n = H5Tget_size(ft.get());
  std::string buf(n, '\0');
  Type mt(H5Tcopy(ft.get()));
  if (n > 0 && H5Aread(a.get(), mt.get(), buf.data()) < 0) fail("cannot read " + where);
  H5T_str_t pad = H5Tget_strpad(ft.get());
  if (pad == H5T_STR_SPACEPAD) {
    while (!buf.empty() && buf.back() == ' ') buf.pop_back();
  } else {
    buf.resize(std::strlen(buf.c_str()));
  }
  return buf;
}

template <class T>
std::vector<T> get_attr_nums(hid_t fid, const std::string& file, const std::string& obj,
                             const std::string& name, bool scalar) {
  std::string where = attr_where(file, obj, name);
  Attr a = open_attr(fid, file, obj, name);
  Type ft(H5Aget_type(a.get()));
  if (!ft.ok()) fail("cannot read type of " + where);
  H5T_class_t cls = H5Tget_class(ft.get());
  bool is_int = std::is_integral_v<T>;
  if (!(cls == H5T_INTEGER || (!is_int && cls == H5T_FLOAT)))
    throw IoError(where + (is_int ? " is not an integer" : " is not a number"));
  hssize_t n = attr_points(a.get(), where);
  if (scalar && n != 1)
    throw IoError(where + " has " + std::to_string(n) + " elements, expected one");
  std::vector<T> out(static_cast<size_t>(n));
  hid_t mt = is_int ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
  if (n > 0 && H5Aread(a.get(), mt, out.data()) < 0) fail("cannot read " + where);
  return out;
}

template std::vector<std::int64_t> get_attr_nums<std::int64_t>(hid_t, const std::string&, const std::string&,
                                                               const std::string&, bool);
template std::vector<double> get_attr_nums<double>(hid_t, const std::string&, const std::string&,
                                                   const std::string&, bool);

}  // namespace huauv::io::detail
