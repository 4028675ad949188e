// Internal to lib/io: reading and writing HDF5 attributes (variable-length UTF-8 strings,
// float64 and int64 scalars, float64 vectors) on any object of an open file. Shared by
// H5Output, H5Reader and the table writer (each column's "unit" and "doc").
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/h5_handles.hpp"

namespace huauv::io::detail {

// "<file>: attribute '<name>' of <obj>", for messages.
std::string attr_where(const std::string& file, const std::string& obj, const std::string& name);

// Write, replacing an attribute of the same name.
void write_attr_string(hid_t oid, const std::string& name, const std::string& v, const std::string& where);
void write_attr_num(hid_t oid, const std::string& name, hid_t ftype, hid_t mtype, const void* v,
                    hsize_t n, bool scalar, const std::string& where);

bool has_attr_impl(hid_t fid, const std::string& file, const std::string& obj, const std::string& name);
std::string get_attr_string_impl(hid_t fid, const std::string& file, const std::string& obj,
                                 const std::string& name);
// T = std::int64_t or double; `scalar` requires exactly one element.
template <class T>
std::vector<T> get_attr_nums(hid_t fid, const std::string& file, const std::string& obj,
                             const std::string& name, bool scalar);

}  // namespace huauv::io::detail
