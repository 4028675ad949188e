#include "experiment/version.hpp"

#include <unistd.h>

#include "git_commit.hpp"  // generated at build time (cmake/git_commit.cmake)

namespace huauv {
std::string git_commit() { return HUAUV_GIT_COMMIT; }
std::string version_string() { return std::string(HUAUV_VERSION) + " (commit " + HUAUV_GIT_COMMIT + ")"; }
std::string this_host() {
  char host[256] = {};
  return ::gethostname(host, sizeof host - 1) == 0 ? std::string(host) : std::string("?");
}
}  // namespace huauv
