// Internal to lib/io: a file in HDF5's 1.0 format (huauv's format 1, before checksums) read
// whole in a child process first, so that a damaged one that HDF5 1.10 would crash or hang on is
// refused instead (h5_isolated_read.cpp).
#pragma once
#include <string>

namespace huauv::io::detail {

// Why `path` cannot be read ("HDF5 died reading it (signal 11)", "did not finish ..."), or ""
// where the child read it to the end, or where it is no format-1 file (checksums guard those).
std::string isolated_read_problem(const std::string& path);

}  // namespace huauv::io::detail
