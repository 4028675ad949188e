// Stage 1 of resolving a config: the file, its `base:` files (depth first, in order) and the
// command-line overrides merged into one YAML tree; every key remembers the file (or option)
// that set it last (Origin), for messages and `config show --sources`. Internal to lib/config.
#pragma once
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "config/parser.hpp"

namespace huauv::config_detail {

struct Tree {
  YAML::Node root{YAML::NodeType::Map};
  Origins origins;
  int seq = 0;
};

// A file (or option) being merged: its chain for messages and its directory for relative paths.
struct Where {
  std::string chain, file;
  std::filesystem::path dir;
  bool has_lines = true;
};

// For a config path that is not found: where configs/ moved it (docs/configs.md), or "".
std::string moved_hint(const std::filesystem::path& p);
// Drops the origins of `path` and of every key below it (a replaced value).
void erase_below(Origins& o, const std::string& path);
// Expands a scenario reference (env1, env2 or a scenario file, itself possibly with a `base:`)
// into dst, a fresh mapping at "scenario".
void expand_scenario(Tree& t, YAML::Node dst, const YAML::Node& ref, const Where& w, int depth);
// Reads a file's `base:` files (depth first, in order), then the file's own keys over them.
// `stack` holds the files being read, to refuse a cycle.
void compose_text(Tree& t, const std::string& text, const Where& w, std::vector<std::filesystem::path>& stack);
// Every tree starts with the default scenario, env 1, which a config replaces or changes.
Tree start_tree();
void apply_override(Tree& t, const ConfigOverride& o);

}  // namespace huauv::config_detail
