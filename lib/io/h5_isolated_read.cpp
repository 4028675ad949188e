// Internal to lib/io: a format-1 file (HDF5's 1.0 format, no checksums) read whole in a child
// process before this process reads it (h5_isolated_read.hpp).
//
// HDF5 1.10 trusts the sizes and addresses in such a file's metadata: fuzzing found a damaged
// format-1 file that made it copy from past a header (checked since: h5_header_check.cpp), one
// that made it walk a global heap for good (the guarded driver), and ones whose global heap
// reads or string conversions fault (tests/data/fuzz/h5/). Rather than follow each, the child
// opens the file as H5Reader does (the guarded driver) and reads every attribute and dataset;
// where it dies or does not finish, the file is refused without this process touching it.
#include "io/h5_isolated_read.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <functional>
#include <thread>
#include <vector>

#include "io/h5_guarded_driver.hpp"
#include "io/h5_handles.hpp"
#include "io/h5_header_check.hpp"

// Defined where a sanitizer runs (its death callback is libFuzzer's crash report); null otherwise.
extern "C" void __sanitizer_set_death_callback(void (*)(void)) __attribute__((weak));

namespace huauv::io::detail {

namespace {

constexpr int kReadSeconds = 60;  // a whole format-1 file of huauv's reads in well under a second

bool superblock_version_below_2(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // the open that follows says why
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  bool old = false;
  const off_t size = ::lseek(fd, 0, SEEK_END);
  for (off_t at = 0; at + 9 <= size; at = at ? 2 * at : 512) {
    unsigned char b[9];
    if (::pread(fd, b, sizeof b, at) != static_cast<ssize_t>(sizeof b)) break;
    if (std::memcmp(b, sig, sizeof sig) != 0) continue;
    old = b[8] < 2;
    break;
  }
  ::close(fd);
  return old;
}

// The values of one attribute or dataset, converted as HDF5 converts them for a reader
// (variable-length strings through the global heap). Never freed: the child exits.
void read_all(hid_t type, hid_t space, const std::function<herr_t(hid_t, void*)>& read) {
  Type mem(H5Tget_native_type(type, H5T_DIR_ASCEND));
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (!mem.ok() || n < 0) return;
  const size_t size = H5Tget_size(mem.get());
  if (size == 0 || static_cast<std::uint64_t>(n) > (std::uint64_t{1} << 31) / size) return;
  std::vector<unsigned char> buf(static_cast<size_t>(n) * size + 1);
  read(mem.get(), buf.data());
}

herr_t read_attr(hid_t obj, const char* name, const H5A_info_t*, void*) {
  Attr a(H5Aopen(obj, name, H5P_DEFAULT));
  if (!a.ok()) return 0;
  Type t(H5Aget_type(a.get()));
  Space s(H5Aget_space(a.get()));
  if (t.ok() && s.ok()) read_all(t.get(), s.get(), [&](hid_t mem, void* buf) { return H5Aread(a.get(), mem, buf); });
  return 0;
}

herr_t read_object(hid_t root, const char* name, const H5O_info_t* info, void* path) {
  // A header the reader's own check refuses (h5_header_check.hpp) ends the walk: the reader
  // refuses it by its name.
  try {
    if (!check_object_header(root, name, *static_cast<const std::string*>(path), name)) return 0;
  } catch (const IoError&) {
    return 1;
  }
  Obj o(H5Oopen(root, name, H5P_DEFAULT));
  if (!o.ok()) return 0;
  H5Aiterate2(o.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, read_attr, nullptr);
  if (info->type == H5O_TYPE_DATASET) {
    Type t(H5Dget_type(o.get()));
    Space s(H5Dget_space(o.get()));
    if (t.ok() && s.ok())
      read_all(t.get(), s.get(), [&](hid_t mem, void* buf) { return H5Dread(o.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
  }
  return 0;
}

[[noreturn]] void child(const std::string& path) {
  // A fault ends the child, and only the child: no sanitizer or fuzzer handler of the parent's
  // (which would report it as the parent's, or write a fuzzer's crash file) runs here.
  for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) ::signal(sig, SIG_DFL);
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDERR_FILENO);  // HDF5's (and a sanitizer's) reports stay here
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t driver = -1;
  Plist fapl(guarded_fapl(nullptr, &driver));
  const hid_t f = fapl.ok() ? H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()) : -1;
  if (f >= 0) H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, read_object, const_cast<std::string*>(&path), H5O_INFO_BASIC);
  ::_exit(0);  // whatever HDF5 refused, it refuses in the reader too, with its reason
}

}  // namespace

std::string isolated_read_problem(const std::string& path) {
  if (!superblock_version_below_2(path)) return "";
  const pid_t pid = ::fork();
  if (pid < 0) return "";  // no process to spare: read it here, as before this check
  if (pid == 0) child(path);
  int status = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(kReadSeconds);
  while (true) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) return "";
    if (std::chrono::steady_clock::now() > until) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return "HDF5 did not finish reading it in " + std::to_string(kReadSeconds) + " s";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (WIFSIGNALED(status)) return "HDF5 died reading it (signal " + std::to_string(WTERMSIG(status)) + ")";
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    return "HDF5 failed reading it (exit " + std::to_string(WEXITSTATUS(status)) + ")";
  return "";
}

}  // namespace huauv::io::detail
