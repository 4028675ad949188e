// The resolved config as YAML (`config show`, the stored config of every output, a checkpoint's
// identity) and as "key: value  # who set it" lines (`config show --sources`).
#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "config/resolve.hpp"
#include "config/text.hpp"

namespace huauv {

namespace config_detail {

namespace {

// Writes every key but the compute ones (no part of what a config computes).
class Dumper {
 public:
  explicit Dumper(YAML::Emitter& e) : e_(e) {}
  void operator()(const Key& key, double& x, const Range& = any) {
    if (!skip(key)) e_ << YAML::Key << key.name << YAML::Value << shortest(x);
  }
  void operator()(const Key& key, int& x, const Range& = any) {
    if (!skip(key)) e_ << YAML::Key << key.name << YAML::Value << x;
  }
  void operator()(const Key& key, std::uint64_t& x, const Range& = any) {
    if (!skip(key)) e_ << YAML::Key << key.name << YAML::Value << x;
  }
  void operator()(const Key& key, bool& x, const Range& = any) {
    if (!skip(key)) e_ << YAML::Key << key.name << YAML::Value << x;
  }
  void operator()(const Key& key, std::string& x) {
    if (skip(key)) return;
    e_ << YAML::Key << key.name << YAML::Value;
    if (x.empty()) e_ << YAML::SingleQuoted << "";
    else e_ << x;
  }
  // Optional keys are resolved before dumping (dump_config); an unset one is left out.
  void operator()(const Key& key, std::optional<double>& x, const Range& = any) {
    if (x) (*this)(key, *x);
  }
  template <class E>
  void operator()(const Key& key, E& x, const EnumNames<E>& names) {
    if (skip(key)) return;
    for (const auto& [name, val] : names.names)
      if (val == x) e_ << YAML::Key << key.name << YAML::Value << name;
  }
  template <class E>
  void operator()(const Key& key, std::optional<E>& x, const EnumNames<E>& names) {
    if (x) (*this)(key, *x, names);
  }
  void operator()(const Key& key, std::vector<ScenarioTest>& v) {
    if (skip(key)) return;
    e_ << YAML::Key << key.name << YAML::Value << YAML::BeginMap;
    for (auto& t : v) {
      e_ << YAML::Key << t.name << YAML::Value << YAML::Flow << YAML::BeginMap;
      (*this)("start", t.start);
      (*this)("target", t.target);
      e_ << YAML::EndMap;
    }
    e_ << YAML::EndMap;
  }
  template <std::size_t N>
  void operator()(const Key& key, std::array<double, N>& x, const Range& = any) {
    if (skip(key)) return;
    e_ << YAML::Key << key.name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double v : x) e_ << shortest(v);
    e_ << YAML::EndSeq;
  }
  void operator()(const Key& key, std::vector<int>& x, const Range& = any) {
    if (skip(key)) return;
    e_ << YAML::Key << key.name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int v : x) e_ << v;
    e_ << YAML::EndSeq;
  }
  template <class S>
  void section(const Key& key, S& s) {
    if (skip(key)) return;
    e_ << YAML::Key << key.name << YAML::Value << YAML::BeginMap;
    fields(*this, s);
    e_ << YAML::EndMap;
  }
  template <class S>
  void list(const Key& key, std::vector<S>& v) {
    if (skip(key)) return;
    e_ << YAML::Key << key.name << YAML::Value << YAML::BeginSeq;
    for (auto& s : v) {
      e_ << YAML::Flow << YAML::BeginMap;
      fields(*this, s);
      e_ << YAML::EndMap;
    }
    e_ << YAML::EndSeq;
  }
  void refuse(const char*, const char*) {}

 private:
  static bool skip(const Key& key) { return key.tags & kTagCompute; }
  YAML::Emitter& e_;
};

void collect(const YAML::Node& n, const std::string& prefix, const ExperimentConfig& c, const Origins& o,
             std::vector<std::pair<std::string, std::string>>& out) {
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string path = prefix.empty() ? it->first.Scalar() : prefix + "." + it->first.Scalar();
    if (it->second.IsMap()) {
      collect(it->second, path, c, o, out);
      continue;
    }
    std::string who;
    const auto f = o.find(path);
    const auto test = o.find("scenario.test");
    if (f != o.end()) who = f->second.file;
    else if (path == "agent.tau" || path == "agent.critic_loss") who = std::string("default for method ") + method_name(c.method);
    else if ((path == "scenario.start" || path == "scenario.target") && test != o.end())
      who = "scenario.test (" + test->second.file + ")";
    else if (path == "scenario.test" && !c.scenario.test.empty()) who = "the test whose start and target these are";
    else who = "default";
    out.emplace_back(path + ": " + leaf_text(it->second), who);
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> collect_sources(const ExperimentConfig& c, const Origins& o) {
  std::vector<std::pair<std::string, std::string>> out;
  collect(YAML::Load(dump_config(c)), "", c, o, out);
  return out;
}

}  // namespace config_detail

std::string dump_config(const ExperimentConfig& cfg_in) {
  ExperimentConfig c = cfg_in;
  config_detail::resolve_agent(c);  // a config built in code may leave the method's defaults unset
  YAML::Emitter e;
  e << YAML::BeginMap;
  config_detail::Dumper d(e);
  config_detail::fields(d, c);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

bool key_given(const ResolvedConfig& r, const std::string& key) {
  for (const auto& [kv, who] : r.sources)
    if (kv.rfind(key + ": ", 0) == 0) return who != "default";  // collect()'s word for a plain default
  return false;
}

std::string dump_sources(const ResolvedConfig& r) {
  std::size_t w = 0;
  for (const auto& [kv, who] : r.sources) w = std::max(w, kv.size());
  w = std::min<std::size_t>(w, 60);
  std::string out;
  for (const auto& [kv, who] : r.sources) {
    out += kv;
    out += std::string(kv.size() < w ? w - kv.size() : 0, ' ') + "  # " + who + "\n";
  }
  return out;
}

}  // namespace huauv
