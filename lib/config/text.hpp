// Text helpers of lib/config: numbers as messages and dumps print them, ranges, and YAML and
// file reading with messages that name the file. Internal to lib/config.
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

#include "config/schema.hpp"

namespace huauv::config_detail {

// For messages: whole numbers as integers (1e8 as 100000000), others as the shortest text that
// reads back to x (4.9, not 4.9000000000000004).
std::string fmt_num(double x);
// Shortest text that reads back to the same double, kept a float in YAML ("1.0"), so that
// dumps round-trip bit-exactly.
std::string shortest(double x);

std::string range_text(const Range& r);  // "in [0, 1]", "> 0", "finite"
// Why `s` cannot be a name in a config (one line of printable UTF-8, as a dump writes and reads
// it back), or "" where it can: invalid UTF-8, a control character (C0, DEL, C1) or one of
// YAML 1.1's line breaks (U+2028, U+2029).
std::string text_problem(const std::string& s);
bool in_range(double x, const Range& r);
std::size_t edit_distance(const std::string& a, const std::string& b);

// A document that expands (aliases included) to over 10^5 values, or nests over 100 levels
// deep, is a ConfigError naming source.
void refuse_huge_yaml(const YAML::Node& n, const std::string& source);
// YAML text -> tree; a syntax error, a repeated key or an expansion refuse_huge_yaml refuses is
// a ConfigError naming source (and line:col where there is one).
YAML::Node load_yaml(const std::string& text, const std::string& source);
// A config or scenario file's bytes (`what` names it in messages).
std::string read_file(const std::string& path, const std::string& what);
// True when the text holds nothing but blank lines and comments.
bool blank(const std::string& text);
// A node as one line ("''" for an empty string, flow style for lists and mappings).
std::string leaf_text(const YAML::Node& n);

}  // namespace huauv::config_detail
