#include "config/text.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace huauv::config_detail {

std::string fmt_num(double x) {
  char buf[64];
  if (std::isfinite(x) && x == std::trunc(x) && std::fabs(x) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::string shortest(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a float in YAML
  return s;
}

std::string range_text(const Range& r) {
  if (r.lo > -kInf && r.hi < kInf)
    return std::string(r.lo_open ? "in (" : "in [") + fmt_num(r.lo) + ", " + fmt_num(r.hi) +
           (r.hi_open ? ")" : "]");
  if (r.lo > -kInf) return std::string(r.lo_open ? "> " : ">= ") + fmt_num(r.lo);
  if (r.hi < kInf) return std::string(r.hi_open ? "< " : "<= ") + fmt_num(r.hi);
  return "finite";
}

std::string text_problem(const std::string& s) {
  char hex[16];
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const std::size_t n = b < 0x80 ? 1 : (b & 0xE0) == 0xC0 ? 2 : (b & 0xF0) == 0xE0 ? 3 : (b & 0xF8) == 0xF0 ? 4 : 0;
    std::uint32_t c = n == 1 ? b : n == 2 ? (b & 0x1F) : n == 3 ? (b & 0x0F) : (b & 0x07);
    bool ok = n > 0 && i + n <= s.size();
    for (std::size_t k = 1; ok && k < n; ++k) {
      const auto t = static_cast<unsigned char>(s[i + k]);
      ok = (t & 0xC0) == 0x80;
      c = (c << 6) | (t & 0x3F);
    }
    // Overlong forms, surrogates and code points past U+10FFFF are not UTF-8 either.
    static const std::uint32_t kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (!ok || c < kMin[n] || (c >= 0xD800 && c <= 0xDFFF) || c > 0x10FFFF) {
      std::snprintf(hex, sizeof hex, "0x%02X", b);
      return "not UTF-8 (byte " + std::string(hex) + " at " + std::to_string(i) + ")";
    }
    if (c < 0x20 || (c >= 0x7F && c <= 0x9F) || c == 0x2028 || c == 0x2029) {
      std::snprintf(hex, sizeof hex, "U+%04X", static_cast<unsigned>(c));
      return "a control character or line break (" + std::string(hex) + " at byte " + std::to_string(i) + ")";
    }
    i += n;
  }
  return "";
}

bool in_range(double x, const Range& r) {
  if (!std::isfinite(x)) return false;
  if (r.lo_open ? !(x > r.lo) : !(x >= r.lo)) return false;
  if (r.hi_open ? !(x < r.hi) : !(x <= r.hi)) return false;
  return true;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

namespace {
// An alias stands for its anchor's whole value, so a few lines of aliases of aliases can stand
// for billions of values, which every pass over the tree would walk (a fuzzer's find). A
// document may expand to this many nodes; a resolved config of configs/ has at most about 500.
constexpr std::size_t kMaxYamlNodes = 100000;
// An alias inside its own anchor (`x: &a [*a]`) nests without end, and the walks recurse: they
// ran out of stack before the node budget did (a fuzzer's find). configs/ nest 5 deep at most.
constexpr int kMaxYamlDepth = 100;

enum class Expansion { ok, too_many, too_deep };

// Whether n expands to at most `budget` nodes (which it uses up), kMaxYamlDepth deep.
Expansion expansion(const YAML::Node& n, std::size_t& budget, int depth) {
  if (depth > kMaxYamlDepth) return Expansion::too_deep;
  if (budget == 0) return Expansion::too_many;
  --budget;
  Expansion e = Expansion::ok;
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size() && e == Expansion::ok; ++i) e = expansion(n[i], budget, depth + 1);
  } else if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end() && e == Expansion::ok; ++it) {
      e = expansion(it->first, budget, depth + 1);
      if (e == Expansion::ok) e = expansion(it->second, budget, depth + 1);
    }
  }
  return e;
}

// YAML 1.2 requires the keys of a mapping to be unique; yaml-cpp keeps both entries and the
// merge would silently take the last, so a repeated key (a typo, mostly) is refused.
void refuse_duplicate_keys(const YAML::Node& n, const std::string& source, const std::string& prefix) {
  const auto place = [&](const YAML::Mark& m) {
    return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  };
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) refuse_duplicate_keys(n[i], source, prefix + "[" + std::to_string(i) + "]");
  } else if (n.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) continue;  // reported as a bad key where the key is read
      const std::string k = it->first.Scalar();
      const std::string path = prefix.empty() ? k : prefix + "." + k;
      const auto [first, fresh] = seen.emplace(k, it->first.Mark());
      if (!fresh)
        throw ConfigError(place(it->first.Mark()) + ": " + path + ": duplicate key, already given at " +
                          place(first->second) + " (YAML keys must be unique; remove one)");
      refuse_duplicate_keys(it->second, source, path);
    }
  }
}
}  // namespace

void refuse_huge_yaml(const YAML::Node& n, const std::string& source) {
  std::size_t budget = kMaxYamlNodes;
  const Expansion e = expansion(n, budget, 0);
  if (e == Expansion::too_many)
    throw ConfigError(source + ": the YAML expands to more than " + std::to_string(kMaxYamlNodes) +
                      " values (aliases that repeat aliases?)");
  if (e == Expansion::too_deep)
    throw ConfigError(source + ": the YAML nests more than " + std::to_string(kMaxYamlDepth) +
                      " levels deep (an alias inside its own anchor?)");
}

YAML::Node load_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream o;
    o << source << ":" << (e.mark.line + 1) << ":" << (e.mark.column + 1) << ": YAML syntax error: " << e.msg;
    throw ConfigError(o.str());
  }
  refuse_huge_yaml(root, source);
  refuse_duplicate_keys(root, source, "");
  return root;
}

std::string read_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError(path + ": " + what + " not found");
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a directory, expected a YAML " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool blank(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto p = line.find_first_not_of(" \t\r");
    if (p != std::string::npos && line[p] != '#') return false;
  }
  return true;
}

std::string leaf_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar().empty() ? "''" : n.Scalar();
  YAML::Node flow = YAML::Clone(n);
  flow.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter e;
  e << flow;
  return e.c_str();
}

}  // namespace huauv::config_detail
