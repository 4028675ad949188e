// Internal to lib/io: bounds that HDF5 1.10 leaves unchecked in version-1 (unchecksummed) object
// headers, checked before an object is opened (h5_header_check.cpp).
#pragma once
#include <cstdint>
#include <string>

#include "io/h5_handles.hpp"

namespace huauv::io::detail {

// Why the object header at `header_addr` (an HDF5 address) of the open file `fd` holds a
// message that HDF5 would decode past its end, or "" where none does (or it is not version 1).
std::string header_overrun(int fd, std::uint64_t header_addr);

// Throws IoError naming `file` and `obj` where the header of `name` (relative to `loc`) has such
// a message. False, with HDF5's error stack set, where HDF5 cannot load the header: the caller
// refuses the object (or skips a dangling link) rather than asking HDF5 to load it again. A file
// open for writing is not checked (its headers may be in HDF5's cache only).
bool check_object_header(hid_t loc, const char* name, const std::string& file, const std::string& obj);

}  // namespace huauv::io::detail
