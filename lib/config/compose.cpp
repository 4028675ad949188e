#include "config/compose.hpp"

#include <algorithm>
#include <sstream>

#include "config/text.hpp"

namespace huauv {

namespace detail {
// configs/scenarios/env1.yaml and env2.yaml, compiled in (lib/config/builtin_scenarios.cpp.in).
extern const char* const kScenarioEnv1Yaml;
extern const char* const kScenarioEnv2Yaml;
}  // namespace detail

ConfigOverride parse_set_option(const std::string& arg) {
  const std::string option = "--set " + arg;
  const auto eq = arg.find('=');
  if (eq == std::string::npos)
    throw ConfigError(option + ": expected KEY.PATH=VALUE (for example --set agent.tau=0.005)");
  const std::string key = arg.substr(0, eq);
  std::stringstream ss(key);
  int parts = 0;
  for (std::string p; std::getline(ss, p, '.'); ++parts)
    if (p.empty() || p.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      throw ConfigError(option + ": '" + key + "' is not a key path (names of lowercase letters, digits and _, joined by '.')");
  if (parts == 0 || key.back() == '.')
    throw ConfigError(option + ": '" + key + "' is not a key path (names of lowercase letters, digits and _, joined by '.')");
  return ConfigOverride{option, key, arg.substr(eq + 1)};
}

namespace config_detail {

namespace {
// Old flat configs/ names -> their replacements (docs/configs.md), for the not-found message.
const std::pair<const char*, const char*> kMovedConfigs[] = {
    {"env1.yaml", "configs/scenarios/env1.yaml"},
    {"env2.yaml", "configs/scenarios/env2.yaml"},
    {"ddpg_small_env1.yaml", "configs/experiments/table2/ddpg_env1.yaml"},
    {"ddpg_small_env2.yaml", "configs/experiments/table2/ddpg_env2.yaml"},
    {"sac_r025_huber_env1.yaml", "configs/experiments/table2/sac_env1.yaml"},
    {"sac_r025_huber_env2.yaml", "configs/experiments/table2/sac_env2.yaml"},
    {"lee_env1_air_water.yaml", "configs/experiments/table2/lee_env1_air_water.yaml"},
    {"lee_env1_water_air.yaml", "configs/experiments/table2/lee_env1_water_air.yaml"},
    {"lee_env2_air_water.yaml", "configs/experiments/table2/lee_env2_air_water.yaml"},
    {"lee_env2_water_air.yaml", "configs/experiments/table2/lee_env2_water_air.yaml"},
    {"ddpg_code_env1.yaml", "configs/experiments/table2/code/ddpg_env1.yaml"},
    {"ddpg_code_env2.yaml", "configs/experiments/table2/code/ddpg_env2.yaml"},
    {"sac_code_env1.yaml", "configs/experiments/table2/code/sac_env1.yaml"},
    {"sac_code_env2.yaml", "configs/experiments/table2/code/sac_env2.yaml"},
    {"ddpg_env1.yaml", "configs/experiments/table2/paper/ddpg_env1.yaml"},
    {"ddpg_env2.yaml", "configs/experiments/table2/paper/ddpg_env2.yaml"},
    {"sac_env1.yaml", "configs/experiments/table2/paper/sac_env1.yaml"},
    {"sac_env2.yaml", "configs/experiments/table2/paper/sac_env2.yaml"},
    {"sac_r025_env1.yaml", "configs/experiments/ablations/sac_mse_env1.yaml"},
    {"sac_r025_env2.yaml", "configs/experiments/ablations/sac_mse_env2.yaml"},
    {"sac_r025_alpha005_env2.yaml", "configs/experiments/ablations/sac_mse_alpha005_env2.yaml"},
    {"sac_r025_sparse_env1.yaml", "configs/experiments/ablations/sac_mse_sparse_env1.yaml"},
    {"sac_r025_sparse_env2.yaml", "configs/experiments/ablations/sac_mse_sparse_env2.yaml"},
    {"ddpg_small_r025_env2.yaml", "configs/experiments/ablations/ddpg_r025_env2.yaml"},
    {"ddpg_small_sparse_env2.yaml", "configs/experiments/ablations/ddpg_sparse_env2.yaml"},
};

}  // namespace

std::string moved_hint(const std::filesystem::path& p) {
  if (p.parent_path().filename() != "configs") return "";
  const std::string name = p.filename().string();
  for (const auto& [old_name, now] : kMovedConfigs)
    if (name == old_name)
      return "; configs/ was reorganised by purpose: configs/" + name + " is now " + now + " (docs/configs.md)";
  return "; configs/ was reorganised into scenarios/, agents/ and experiments/ (docs/configs.md maps old paths to new)";
}

namespace {

std::string join_chain(const std::string& chain, const std::string& next) {
  return chain.empty() ? next : chain + " includes " + next;
}

std::string at(const Where& w, const YAML::Mark& m) {
  std::string s = w.chain;
  if (w.has_lines && m.line >= 0) s += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  return s;
}

bool has_map(const YAML::Node& n, const std::string& key) {
  const YAML::Node& c = n;
  return c[key] && c[key].IsMap();
}

void merge_map(Tree& t, YAML::Node dst, const YAML::Node& src, const std::string& prefix, const Where& w, int seq,
               bool skip_base);

}  // namespace

void erase_below(Origins& o, const std::string& path) {
  for (auto it = o.lower_bound(path); it != o.end() && it->first.compare(0, path.size(), path) == 0;) {
    const char next = it->first.size() > path.size() ? it->first[path.size()] : '\0';
    if (next == '\0' || next == '.') it = o.erase(it);
    else ++it;
  }
}

void expand_scenario(Tree& t, YAML::Node dst, const YAML::Node& ref, const Where& w, int depth) {
  if (!ref.IsScalar()) throw ConfigError(at(w, ref.Mark()) + ": scenario: expected env1, env2, a scenario file, or a mapping");
  if (depth > 8) throw ConfigError(at(w, ref.Mark()) + ": scenario: scenario files include each other too deeply");
  const std::string name = ref.Scalar();
  std::string text, label;
  std::filesystem::path dir = w.dir;
  const bool builtin = name == "env1" || name == "env2";
  if (builtin) {
    text = name == "env1" ? detail::kScenarioEnv1Yaml : detail::kScenarioEnv2Yaml;
    label = "configs/scenarios/" + name + ".yaml (built in)";
  } else {
    std::filesystem::path p(name);
    if (p.is_relative()) p = w.dir / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!std::filesystem::exists(p, ec))
      throw ConfigError(at(w, ref.Mark()) + ": scenario: '" + name +
                        "' is not env1, env2 or an existing scenario file (looked for " + p.string() + ")" + moved_hint(p));
    text = read_file(p.string(), "scenario file");
    label = p.string();
    dir = p.parent_path();
  }
  if (blank(text)) throw ConfigError(label + ": scenario file is empty");
  const YAML::Node root = load_yaml(text, label);
  const Where sw{join_chain(w.chain, label), label, dir, true};
  if (!root.IsMap()) throw ConfigError(at(sw, root.Mark()) + ": expected a mapping of scenario keys");
  if (root["base"]) expand_scenario(t, dst, root["base"], sw, depth + 1);
  merge_map(t, dst, root, "scenario", sw, ++t.seq, true);
  if (!root["name"]) {  // a scenario file is named after itself
    dst["name"] = std::filesystem::path(label).stem().string();
    t.origins["scenario.name"] = Origin{sw.chain, sw.file, YAML::Mark::null_mark(), t.seq};
  }
}

namespace {

// Merges src into dst: nested mappings key by key, any other value replaces. `scenario:` is
// special at the top level: a reference (a name, a file, or a mapping with `base:`) replaces
// the whole scenario, a mapping without `base:` changes the inherited one key by key.
void merge_map(Tree& t, YAML::Node dst, const YAML::Node& src, const std::string& prefix, const Where& w, int seq,
               bool skip_base) {
  for (auto it = src.begin(); it != src.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (skip_base && k == "base") continue;
    const YAML::Node v = it->second;  // a handle: `it->` yields a temporary
    const std::string path = prefix.empty() ? k : prefix + "." + k;
    const Origin org{w.chain, w.file, w.has_lines ? it->first.Mark() : YAML::Mark::null_mark(), seq, w.has_lines};
    if (path == "scenario" && (v.IsScalar() || (v.IsMap() && v["base"]))) {
      erase_below(t.origins, path);
      dst[k] = YAML::Node(YAML::NodeType::Map);
      t.origins[path] = org;
      expand_scenario(t, dst[k], v.IsScalar() ? v : v["base"], w, 0);
      if (v.IsMap()) merge_map(t, dst[k], v, path, w, ++t.seq, true);
      continue;
    }
    if (v.IsMap()) {
      if (!has_map(dst, k)) {
        erase_below(t.origins, path);
        dst[k] = YAML::Node(YAML::NodeType::Map);
      }
      t.origins[path] = org;
      merge_map(t, dst[k], v, path, w, seq, false);
    } else {
      erase_below(t.origins, path);
      dst[k] = v;
      t.origins[path] = org;
    }
  }
}

}  // namespace

void compose_text(Tree& t, const std::string& text, const Where& w, std::vector<std::filesystem::path>& stack) {
  if (blank(text))
    throw ConfigError(w.chain + ": config file is empty (the smallest config is `scenario: env1` and `method: lee`)");
  const YAML::Node root = load_yaml(text, w.file);
  if (!root.IsMap())
    throw ConfigError(w.chain + ":" + std::to_string(root.Mark().line + 1) + ": expected a mapping of keys at the top level");
  if (const YAML::Node b = root["base"]) {
    std::vector<YAML::Node> items;
    if (b.IsScalar()) items.push_back(b);
    else if (b.IsSequence()) for (const auto& x : b) items.push_back(x);
    else throw ConfigError(at(w, b.Mark()) + ": base: expected a file or a list of files");
    for (const YAML::Node& item : items) {
      if (!item.IsScalar()) throw ConfigError(at(w, item.Mark()) + ": base: expected a file name, got a list or mapping");
      std::filesystem::path p(item.Scalar());
      if (p.is_relative()) p = w.dir / p;
      p = p.lexically_normal();
      std::error_code ec;
      if (!std::filesystem::exists(p, ec) || std::filesystem::is_directory(p, ec))
        throw ConfigError(at(w, item.Mark()) + ": base: '" + item.Scalar() + "' not found (looked for " + p.string() + ")" +
                          moved_hint(p));
      const auto canon = std::filesystem::weakly_canonical(p, ec);
      if (std::find(stack.begin(), stack.end(), canon) != stack.end())
        throw ConfigError(at(w, item.Mark()) + ": base: cycle: " + p.string() + " is already being read (" +
                          join_chain(w.chain, p.string()) + ")");
      stack.push_back(canon);
      compose_text(t, read_file(p.string(), "config file"), Where{join_chain(w.chain, p.string()), p.string(), p.parent_path(), true},
                   stack);
      stack.pop_back();
    }
  }
  merge_map(t, t.root, root, "", w, ++t.seq, true);
}

Tree start_tree() {
  Tree t;
  t.root["scenario"] = YAML::Node(YAML::NodeType::Map);
  const Where w{"", "", ".", true};
  expand_scenario(t, t.root["scenario"], YAML::Node("env1"), w, 0);
  for (auto& [k, o] : t.origins) o.file += ", the default scenario", o.chain += ", the default scenario";
  return t;
}

void apply_override(Tree& t, const ConfigOverride& o) {
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(o.option + ": " + o.key + ": cannot read the value as YAML: " + e.msg);
  }
  refuse_huge_yaml(value, o.option);
  // KEY.PATH=VALUE as the nested mapping {KEY: {PATH: VALUE}}.
  std::vector<std::string> parts;
  std::stringstream ss(o.key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  YAML::Node nested = value;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node m(YAML::NodeType::Map);
    m[*it] = nested;
    nested = m;
  }
  merge_map(t, t.root, nested, "", Where{o.option, o.option, ".", false}, ++t.seq, false);
}

}  // namespace config_detail
}  // namespace huauv
