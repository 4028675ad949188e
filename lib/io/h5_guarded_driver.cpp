#include "io/h5_guarded_driver.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <new>
#include <vector>

#include "io/h5_superblock.hpp"

namespace huauv::io::detail {

namespace {

constexpr haddr_t kMaxAddr = (static_cast<haddr_t>(1) << (8 * sizeof(off_t) - 1)) - 1;

struct FaplInfo {
  IoGuard* guard;
};

struct GuardedFile {
  H5FD_t pub;  // first member: HDF5 sees this part
  int fd = -1;
  haddr_t eoa = 0, eof = 0;
  dev_t device = 0;
  ino_t inode = 0;
  IoGuard* guard = nullptr;
  unsigned length_size = 0;  // the superblock's "size of lengths", 0 where it has none readable
};

GuardedFile* self(H5FD_t* f) { return reinterpret_cast<GuardedFile*>(f); }
const GuardedFile* self(const H5FD_t* f) { return reinterpret_cast<const GuardedFile*>(f); }

void record(GuardedFile* f, int err) {
  if (f->guard && f->guard->error == 0) f->guard->error = err ? err : EIO;
}
bool dropping(const GuardedFile* f) { return f->guard && (f->guard->error != 0 || f->guard->discard); }

// HDF5 1.10 walks the objects of a global heap collection (H5HG__cache_heap_deserialize)
// trusting their sizes: an object of size 0 never moves the walk on, and the reading process
// hangs for good, SIGTERM or not (a fuzzer's find: a damaged format-1 eval file held `huauv
// report`); an object past the collection's end lets H5HG_read copy from beyond it. So the
// read of a collection (its first bytes "GCOL", version 1) walks it first, as HDF5 will, and
// fails where that walk would not end exactly at the collection's end.
bool heap_walk_ends(const GuardedFile* f, haddr_t addr, const unsigned char* head) {
  const unsigned len = f->length_size;
  if (len == 0) return true;  // no superblock HDF5 could read either
  const std::uint64_t size = decode_le(head + 8, len);
  if (addr > f->eoa || size > f->eoa - addr) return true;  // HDF5's read of it fails
  const std::uint64_t hdr = 8 + len, obj_hdr = 8 + len;
  std::vector<unsigned char> chunk;
  try {
    chunk.resize(static_cast<size_t>(std::min<std::uint64_t>(size, f->eof > addr ? f->eof - addr : 0)));
  } catch (const std::bad_alloc&) {
    return false;
  }
  if (!read_zero_filled(f->fd, f->eof, addr, chunk.data(), chunk.size())) return false;
  unsigned char h[40];
  for (std::uint64_t p = hdr; p < size;) {
    if (p + obj_hdr > size) return true;  // the free space at the end, too small for a header
    std::memset(h, 0, sizeof h);
    if (p < chunk.size()) std::memcpy(h, chunk.data() + p, static_cast<size_t>(std::min<std::uint64_t>(obj_hdr, chunk.size() - p)));
    const unsigned idx = h[0] | (h[1] << 8);
    const std::uint64_t obj = decode_le(h + 8, len);
    const std::uint64_t need = idx > 0 ? obj_hdr + 8 * ((obj + 7) / 8) : obj;  // HDF5's arithmetic, wrap included
    if (need == 0 || need > size - p) return false;
    p += need;
  }
  return true;
}

H5FD_t* g_open(const char* name, unsigned flags, hid_t fapl, haddr_t maxaddr) {
  if (!name || !*name || maxaddr == 0 || maxaddr > kMaxAddr) return nullptr;
  int o = (flags & H5F_ACC_RDWR) ? O_RDWR : O_RDONLY;
  if (flags & H5F_ACC_TRUNC) o |= O_TRUNC;
  if (flags & H5F_ACC_CREAT) o |= O_CREAT;
  if (flags & H5F_ACC_EXCL) o |= O_EXCL;
  const int fd = ::open(name, o | O_CLOEXEC, 0666);
  if (fd < 0) return nullptr;
  struct stat st;
  if (::fstat(fd, &st) < 0) {
    ::close(fd);
    return nullptr;
  }
  auto* f = new (std::nothrow) GuardedFile();
  if (!f) {
    ::close(fd);
    return nullptr;
  }
  std::memset(&f->pub, 0, sizeof f->pub);
  f->fd = fd;
  f->eof = static_cast<haddr_t>(st.st_size);
  f->device = st.st_dev;
  f->inode = st.st_ino;
  const auto* info = static_cast<const FaplInfo*>(H5Pget_driver_info(fapl));
  f->guard = info ? info->guard : nullptr;
  const Superblock sb = find_superblock(fd, f->eof);
  f->length_size = valid_size(sb.length_size) ? sb.length_size : 0;
  return &f->pub;
}

herr_t g_close(H5FD_t* file) {
  GuardedFile* f = self(file);
  const int rc = ::close(f->fd);
  // close() can be the first to report a failed write (NFS); HDF5 is told nothing either way.
  if (rc < 0 && !dropping(f)) record(f, errno);
  delete f;
  return 0;
}

int g_cmp(const H5FD_t* a, const H5FD_t* b) {
  const GuardedFile *x = self(a), *y = self(b);
  if (x->device != y->device) return x->device < y->device ? -1 : 1;
  if (x->inode != y->inode) return x->inode < y->inode ? -1 : 1;
  return 0;
}

// The feature set of sec2, so that files are laid out exactly as with the default driver.
herr_t g_query(const H5FD_t*, unsigned long* flags) {
  if (flags)
    *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
             H5FD_FEAT_AGGREGATE_SMALLDATA | H5FD_FEAT_POSIX_COMPAT_HANDLE | H5FD_FEAT_SUPPORTS_SWMR_IO |
             H5FD_FEAT_DEFAULT_VFD_COMPATIBLE;
  return 0;
}

haddr_t g_get_eoa(const H5FD_t* f, H5FD_mem_t) { return self(f)->eoa; }
herr_t g_set_eoa(H5FD_t* f, H5FD_mem_t, haddr_t addr) {
  self(f)->eoa = addr;
  return 0;
}
haddr_t g_get_eof(const H5FD_t* f, H5FD_mem_t) { return self(f)->eof; }
herr_t g_get_handle(H5FD_t* f, hid_t, void** handle) {
  if (!handle) return -1;
  *handle = &self(f)->fd;
  return 0;
}

herr_t g_read(H5FD_t* file, H5FD_mem_t, hid_t, haddr_t addr, size_t size, void* buf) {
  GuardedFile* f = self(file);
  if (addr == HADDR_UNDEF || addr + size > f->eoa) return -1;
  const haddr_t at = addr;
  const size_t asked = size;
  auto* p = static_cast<unsigned char*>(buf);
  while (size > 0) {
    const ssize_t n = ::pread(f->fd, p, size, static_cast<off_t>(addr));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return -1;
    if (n == 0) {  // past the end of the file but not of the address space: zeros, as sec2
      std::memset(p, 0, size);
      break;
    }
    size -= static_cast<size_t>(n);
    addr += static_cast<haddr_t>(n);
    p += n;
  }
  // HDF5 reads global heaps as raw data, so any read may be one: those that start as one are walked.
  const auto* b = static_cast<const unsigned char*>(buf);
  if (f->length_size > 0 && asked >= 8 + f->length_size && std::memcmp(b, "GCOL", 4) == 0 && b[4] == 1 && !heap_walk_ends(f, at, b))
    return -1;
  return 0;
}

herr_t g_write(H5FD_t* file, H5FD_mem_t, hid_t, haddr_t addr, size_t size, const void* buf) {
  GuardedFile* f = self(file);
  if (addr == HADDR_UNDEF || addr + size > f->eoa) return -1;
  const haddr_t end = addr + size;
  if (!dropping(f)) {
    const auto* p = static_cast<const unsigned char*>(buf);
    while (size > 0) {
      const ssize_t n = ::pwrite(f->fd, p, size, static_cast<off_t>(addr));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        record(f, n < 0 ? errno : EIO);
        break;
      }
      size -= static_cast<size_t>(n);
      addr += static_cast<haddr_t>(n);
      p += n;
    }
  }
  // HDF5 goes on as if the write had happened (see the header).
  if (end > f->eof) f->eof = end;
  return 0;
}

herr_t g_truncate(H5FD_t* file, hid_t, hbool_t) {
  GuardedFile* f = self(file);
  if (f->eoa == f->eof) return 0;
  if (!dropping(f) && ::ftruncate(f->fd, static_cast<off_t>(f->eoa)) < 0) record(f, errno);
  f->eof = f->eoa;
  return 0;
}

herr_t g_lock(H5FD_t* file, hbool_t rw) {
  if (::flock(self(file)->fd, (rw ? LOCK_EX : LOCK_SH) | LOCK_NB) < 0) return errno == ENOSYS ? 0 : -1;
  return 0;
}
herr_t g_unlock(H5FD_t* file) {
  if (::flock(self(file)->fd, LOCK_UN) < 0) return errno == ENOSYS ? 0 : -1;
  return 0;
}

H5FD_class_t make_class() {
  H5FD_class_t c;
  std::memset(&c, 0, sizeof c);
  c.name = "huauv_guarded_sec2";
  c.maxaddr = kMaxAddr;
  c.fc_degree = H5F_CLOSE_WEAK;
  c.fapl_size = sizeof(FaplInfo);
  c.open = g_open;
  c.close = g_close;
  c.cmp = g_cmp;
  c.query = g_query;
  c.get_eoa = g_get_eoa;
  c.set_eoa = g_set_eoa;
  c.get_eof = g_get_eof;
  c.get_handle = g_get_handle;
  c.read = g_read;
  c.write = g_write;
  c.truncate = g_truncate;
  c.lock = g_lock;
  c.unlock = g_unlock;
  const H5FD_mem_t map[H5FD_MEM_NTYPES] = H5FD_FLMAP_DICHOTOMY;
  std::memcpy(c.fl_map, map, sizeof map);
  return c;
}

const H5FD_class_t kClass = make_class();  // constant; HDF5 copies it on registration

}  // namespace

hid_t guarded_fapl(IoGuard* guard, hid_t* driver) {
  *driver = H5FDregister(&kClass);
  if (*driver < 0) return -1;
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  const FaplInfo info{guard};
  if (fapl < 0 || H5Pset_driver(fapl, *driver, &info) < 0) {
    if (fapl >= 0) H5Pclose(fapl);
    release_guarded_driver(*driver);
    *driver = -1;
    return -1;
  }
  return fapl;
}

void release_guarded_driver(hid_t driver) noexcept {
  if (driver >= 0) H5FDunregister(driver);
}

}  // namespace huauv::io::detail
