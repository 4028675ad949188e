// The keys in which two resolved configs (YAML dumps) differ, for refusals that must say which
// key differs and how (`train --resume`, `export-policy`).
#pragma once
#include <string>

namespace huauv {

// "agent.tau: 0.01 in THEIRS, 0.005 in OURS" for every differing key path (a key missing on one
// side reads "(none)"), "; "-separated, at most `max_keys` of them and then "and N more".
// Empty when the texts hold the same keys and values. Text that is not YAML compares whole.
std::string config_difference(const std::string& theirs, const std::string& ours, const std::string& theirs_name,
                              const std::string& ours_name, int max_keys = 3);

}  // namespace huauv
