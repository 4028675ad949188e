// Internal to lib/io: an HDF5 file driver that does what the default POSIX driver (sec2) does,
// byte for byte, except that a failed write (ENOSPC, EIO) is recorded instead of reported.
//
// Why: with HDF5 1.10, once a flush has failed the file can never be closed ("slist already
// enabled?"), and the library then crashes at exit closing it. Here HDF5 never sees a failed
// write: the first failure's errno goes to IoGuard::error, every later write is dropped, and
// the caller checks IoGuard::error after each operation and throws IoError. The file closes
// cleanly; on disk it keeps whatever its writes up to the failure left (like a kill during a
// write, docs/hdf5_schema.md), and a .partial is deleted.
//
// Readers use it too (no guard): a read of a global heap collection that HDF5 1.10 would walk
// forever, or past its end, fails instead (heap_walk_ends in the .cpp).
#pragma once
#include <hdf5.h>

namespace huauv::io::detail {

struct IoGuard {
  int error = 0;         // errno of the first failed write or truncate, 0 if none
  bool discard = false;  // drop all writes from now on (a .partial about to be deleted)
};

// A file access property list using the guarded driver, reporting to `guard` (which must
// outlive the file; nullptr for a file opened read-only). `driver` receives the registration, to pass to release_guarded_driver()
// once the file is closed. Returns a negative id on failure.
hid_t guarded_fapl(IoGuard* guard, hid_t* driver);
void release_guarded_driver(hid_t driver) noexcept;

}  // namespace huauv::io::detail
