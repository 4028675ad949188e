#include "experiment/version.hpp"

#include "git_commit.hpp"  // generated at build time (cmake/git_commit.cmake)

namespace huauv {
std::string git_commit() { return HUAUV_GIT_COMMIT; }
std::string version_string() { return std::string(HUAUV_VERSION) + " (commit " + HUAUV_GIT_COMMIT + ")"; }
}  // namespace huauv
