#pragma once
#include <string>
namespace huauv {
// "0.1.0 (commit abcdef123456)" — written into every output file for provenance.
std::string version_string();
std::string git_commit();
// This machine's name, "?" when it has none (run logs, locks, provenance).
std::string this_host();
}  // namespace huauv
