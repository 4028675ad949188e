// Internal to lib/io: version-1 (unchecksummed) object headers, and the chunk sizes of every
// header, checked before HDF5 1.10 loads them (h5_header_check.cpp).
#pragma once
#include <cstdint>
#include <string>

#include "io/h5_handles.hpp"

namespace huauv::io::detail {

// Why the superblock, or the root group's header that HDF5 loads when it opens the file, is
// not one huauv reads (h5_header_check.cpp), or "".
std::string root_header_problem(int fd);

// Throws IoError naming `file` and `obj` where the header of `name` (relative to `loc`) is not
// one huauv reads. False, with HDF5's error stack set, where HDF5 cannot load the header: the
// caller refuses the object (or skips a dangling link) rather than asking HDF5 to load it again.
// A file open for writing is not checked (its headers may be in HDF5's cache only).
// The root's ("/") is walked once, by root_header_problem before the file opens.
bool check_object_header(hid_t loc, const char* name, const std::string& file, const std::string& obj);

}  // namespace huauv::io::detail
