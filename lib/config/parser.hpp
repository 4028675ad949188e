// Stage 2 of resolving a config: the composed YAML tree read into the typed structs by walking
// the schema's field lists, every key checked (type, range, names) and every unknown key
// refused with the nearest known one. Internal to lib/config.
#pragma once
#include <yaml-cpp/yaml.h>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "config/schema.hpp"

namespace huauv::config_detail {

// Where each key of the composed tree came from.
struct Origin {
  std::string chain;  // "a.yaml includes b.yaml", "--set agent.tau=abc", "default (scenario env1)"
  std::string file;   // the last link of the chain: the file or option that set the key
  YAML::Mark mark;    // of the key in that file (null for options and defaults)
  int seq = 0;        // layers applied later have larger numbers
  bool lines = true;  // false for options and defaults: no file positions to name
};
using Origins = std::map<std::string, Origin>;

// "file:line:col: key" for a message, from the key's origin (or `fallback` when it has none).
std::string locate(const Origins* o, const std::string& fallback, const std::string& key, const YAML::Mark& node_mark);

struct ParseContext {
  std::string source;              // the top-level file, for keys without an origin
  const Origins* origins = nullptr;
  bool legacy = false;             // a stored config of an older binary: accept its sentinels
};

// Reads fields from a YAML map, records which keys it consumed.
class Parser {
 public:
  Parser(YAML::Node node, std::string prefix, const ParseContext& ctx)
      : node_(std::move(node)), prefix_(std::move(prefix)), ctx_(ctx) {}

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& key, const std::string& msg) const;
  std::string full(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  // Returns the value node for key, or an invalid node if absent. Marks the key consumed.
  YAML::Node take(const std::string& key);
  double number(const YAML::Node& n, const std::string& key, const Range& r, const std::string& hint = "") const;
  static const char* kind(const YAML::Node& n);

  void operator()(const Key& key, double& x, const Range& r = any);
  // A key whose default depends on the method (agent.tau): left unset when absent. Older
  // binaries wrote -1 for "the method's default"; a stored config of theirs still reads.
  void operator()(const Key& key, std::optional<double>& x, const Range& r);
  void operator()(const Key& key, int& x, const Range& r = any);
  void operator()(const Key& key, std::uint64_t& x, const Range& = any);
  void operator()(const Key& key, bool& x, const Range& = any);
  void operator()(const Key& key, std::string& x);
  void operator()(const Key& key, std::vector<int>& x, const Range& r = any);
  // Named tests: a mapping of name -> {start, target}.
  void operator()(const Key& key, std::vector<ScenarioTest>& v);
  template <std::size_t N>
  void operator()(const Key& key, std::array<double, N>& x, const Range& r = any) {
    const YAML::Node n = take(key.name);
    if (!n) return;
    if (!n.IsSequence() || n.size() != N)
      fail(n.Mark(), full(key.name), "expected a list of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < N; ++i) x[i] = number(n[i], full(key.name) + "[" + std::to_string(i) + "]", r);
  }
  template <class E>
  void operator()(const Key& key, E& x, const EnumNames<E>& names) {
    const YAML::Node n = take(key.name);
    if (n) x = enum_value(n, full(key.name), names);
  }
  // A mode whose default depends on the method (agent.critic_loss); older binaries wrote `auto`.
  template <class E>
  void operator()(const Key& key, std::optional<E>& x, const EnumNames<E>& names) {
    const YAML::Node n = take(key.name);
    if (!n) return;
    if (ctx_.legacy && n.IsScalar() && n.Scalar() == "auto") return;
    x = enum_value(n, full(key.name), names, " (leave " + full(key.name) + " out for the method's default)");
  }
  // A nested struct.
  template <class S>
  void section(const Key& key, S& s) {
    const YAML::Node n = take(key.name);
    if (!n) return;
    if (!n.IsMap()) fail(n.Mark(), full(key.name), std::string("expected a mapping, got a ") + kind(n));
    Parser sub(n, full(key.name), ctx_);
    fields(sub, s);
    sub.check_unknown();
  }
  // A list of structs.
  template <class S>
  void list(const Key& key, std::vector<S>& v) {
    const YAML::Node n = take(key.name);
    if (!n) return;
    if (!n.IsSequence()) fail(n.Mark(), full(key.name), std::string("expected a list, got a ") + kind(n));
    v.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      S s{};
      const std::string at = full(key.name) + "[" + std::to_string(i) + "]";
      Parser sub(n[i], at, ctx_);
      if (!n[i].IsMap()) sub.fail(n[i].Mark(), at, "expected a mapping");
      fields(sub, s);
      sub.check_unknown();
      v.push_back(s);
    }
  }
  // A name that is no key but a likely mistake: refused with `why`.
  void refuse(const char* key, const char* why) {
    if (const YAML::Node n = take(key)) fail(n.Mark(), full(key), why);
  }
  // After visiting: every key of the map must have been consumed.
  void check_unknown() const;

 private:
  template <class E>
  E enum_value(const YAML::Node& n, const std::string& key, const EnumNames<E>& names, const std::string& hint = "") const {
    if (!n.IsScalar()) fail(n.Mark(), key, std::string("expected a string, got a ") + kind(n));
    std::string opts;
    for (const auto& [name, val] : names.names) {
      if (n.Scalar() == name) return val;
      opts += (opts.empty() ? "" : ", ") + std::string(name);
    }
    fail(n.Mark(), key, "must be one of " + opts + ", got '" + n.Scalar() + "'" + hint);
  }

  YAML::Node node_;
  std::string prefix_;
  const ParseContext& ctx_;
  std::vector<std::string> known_;
};

}  // namespace huauv::config_detail
