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

// Why the header of the object at `header_addr` states a first chunk larger than the file (HDF5
// allocates that much before it reads it), or "".
std::string header_size_problem(int fd, std::uint64_t header_addr);
// The same for the root group's header, which HDF5 loads when it opens the file: "" or why.
std::string root_header_problem(int fd);

// Throws IoError naming `file` and `obj` where the header of `name` (relative to `loc`) has such
// a message. False, with HDF5's error stack set, where HDF5 cannot load the header: the caller
// refuses the object (or skips a dangling link) rather than asking HDF5 to load it again. A file
// open for writing is not checked (its headers may be in HDF5's cache only).
bool check_object_header(hid_t loc, const char* name, const std::string& file, const std::string& obj);

}  // namespace huauv::io::detail
