// Config resolution, the public entry points (config.hpp). A config is resolved in three stages:
//   1. compose (compose.cpp): the file, its `base:` files and the command-line overrides merged
//      into one YAML tree, every key remembering who set it;
//   2. parse (parser.cpp): the schema's field lists (schema.hpp) drive the parser, the dumper
//      (dump.cpp) and the key tags (keys.cpp), so a key exists in exactly one place;
//   3. resolve (resolve.cpp): the method's defaults and the scenario's named test filled in,
//      and the cross-field rules checked.
#include "config/config.hpp"

#include <filesystem>
#include <optional>
#include <set>

#include "config/resolve.hpp"
#include "config/text.hpp"

namespace huauv {

const char* const kDefaultConfigYaml =
    "# huauv embedded default: Lee baseline, env 1, air -> water (docs/model.md §5 Table II), on the default\n"
    "# 0.25 m/s trajectory reference (lee.reference_speed 0, the docs/model.md §4 step, overshoots the floor)\n"
    "scenario: env1\n"
    "method: lee\n";

const char* const kQuickConfigYaml =
    "# huauv embedded quick experiment: a small DDPG agent on env 1 (minutes on a laptop)\n"
    "scenario: env1\n"
    "method: ddpg\n"
    "agent: {actor_hidden: [64, 64], critic_hidden: [64, 64], actor_lr: 1.0e-3, critic_lr: 1.0e-3, tau: 0.005,\n"
    "        batch_size: 64, buffer_size: 20000, warmup: 256}\n"
    "task: {train_arrival_radius: 0.5, progress_reward: 10.0}\n"
    "train: {episodes: 30, checkpoint_every: 10}\n"
    "eval: {trials: 20}\n";

using namespace config_detail;

namespace {

struct KeyNames : NullVisitor {
  std::set<std::string> keys;
  template <class T, class... A>
  void operator()(const Key& k, T&, A&&...) { keys.insert(k.name); }
  template <class S>
  void list(const Key& k, std::vector<S>&) { keys.insert(k.name); }
};

// True when a file's top level holds scenario keys only (configs/scenarios/*.yaml: name, tests,
// risers, ...; `base:` then names a scenario). No experiment key is a scenario key, so such a
// file would otherwise fail on its first key.
bool scenario_document(const std::string& text, const std::string& source) {
  if (blank(text)) return false;
  const YAML::Node root = load_yaml(text, source);
  if (!root.IsMap() || root.size() == 0) return false;
  KeyNames names;
  Scenario s;
  fields(names, s);
  bool any = false;
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!it->first.IsScalar()) return false;
    const std::string k = it->first.Scalar();
    if (k == "base") continue;
    if (!names.keys.count(k)) return false;
    any = true;
  }
  return any;
}

// A config stored before scenarios had named tests has no scenario.tests, and the tree would keep
// the default scenario's (env 1's) whatever the stored scenario: `--test` on an old env-2 run
// would fly env 1's pairs. Such a scenario gets the tests of the built-in scenario of its name
// (same riser count), or none.
void restore_stored_tests(Tree& t, const std::string& text, const std::string& source) {
  const YAML::Node stored = load_yaml(text, source);
  if (!stored.IsMap() || !stored["scenario"] || !stored["scenario"].IsMap() || stored["scenario"]["tests"]) return;
  YAML::Node scen = t.root["scenario"];
  scen.remove("tests");
  erase_below(t.origins, "scenario.tests");
  const YAML::Node name = stored["scenario"]["name"];
  const std::string n = name && name.IsScalar() ? name.Scalar() : "";
  if (n != "env1" && n != "env2") return;
  const Scenario builtin = builtin_scenario(n);
  const YAML::Node risers = scen["risers"];
  if ((risers && risers.IsSequence() ? risers.size() : 0) != builtin.risers.size()) return;
  const auto point = [](const Vec3d& p) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (double x : p) seq.push_back(shortest(x));
    return seq;
  };
  YAML::Node tests(YAML::NodeType::Map);
  for (const ScenarioTest& st : builtin.tests) {
    tests[st.name]["start"] = point(st.start);
    tests[st.name]["target"] = point(st.target);
  }
  scen["tests"] = tests;
  t.origins["scenario.tests"] =
      Origin{source + ", named tests of the built-in " + n, source, YAML::Mark::null_mark(), 0, false};
}

// The mapping that holds a dotted path's last key: none where a mapping on the way is absent
// (with `create`, an absent one is made empty) or is not a mapping.
std::optional<YAML::Node> parent_map(const YAML::Node& root, const std::string& path, bool create) {
  YAML::Node n = root;
  std::string::size_type from = 0, dot;
  while ((dot = path.find('.', from)) != std::string::npos) {
    const std::string k = path.substr(from, dot - from);
    const YAML::Node& parent = n;  // a const lookup adds no key
    if (create && !parent[k]) n[k] = YAML::Node(YAML::NodeType::Map);
    const YAML::Node child = parent[k];
    if (!child || !child.IsMap()) return std::nullopt;
    n.reset(child);  // reset, not =: assignment would write into the tree
    from = dot + 1;
  }
  return n;
}

std::string leaf_key(const std::string& path) { return path.substr(path.rfind('.') + 1); }

// The keys of kStoredDefaults that the stored config lacks, set to the value the binaries before
// the key ran with (a missing section is created).
void restore_stored_defaults(Tree& t, const std::string& source) {
  for (const StoredDefault& d : kStoredDefaults) {
    const std::string path = d.path;
    std::optional<YAML::Node> n = parent_map(t.root, path, true);  // none: the parser names the bad section
    if (!n) continue;
    const YAML::Node& parent = *n;  // a const lookup adds no key
    if (parent[leaf_key(path)]) continue;
    (*n)[leaf_key(path)] = YAML::Load(d.value);
    const std::string who = source + " (" + d.why + ")";
    t.origins[path] = Origin{who, who, YAML::Mark::null_mark(), 0, false};
  }
}

// A stored scenario is complete: its named tests replace the default scenario's instead of
// merging over them, or env 1's tests would come back into a scenario stored without them (a
// fuzzer's find: `eval --policy --test water_air` flew env 1's poses in a one-test tank).
void drop_inherited_tests(Tree& t, const std::string& text, const std::string& source) {
  const YAML::Node stored = load_yaml(text, source);
  if (!stored.IsMap() || !stored["scenario"] || !stored["scenario"].IsMap() || stored["scenario"]["base"]) return;
  const YAML::Node tests = stored["scenario"]["tests"];
  if (!tests || !tests.IsMap()) return;
  t.root["scenario"]["tests"] = YAML::Node(YAML::NodeType::Map);
  erase_below(t.origins, "scenario.tests");
}

// Removes the keys tagged any of `tags` from the tree, so that they read as absent.
void drop_tagged(Tree& t, unsigned tags) {
  if (!tags) return;
  for (const std::string& path : keys_tagged(tags)) {
    if (std::optional<YAML::Node> n = parent_map(t.root, path, false)) n->remove(leaf_key(path));
    erase_below(t.origins, path);
  }
}

// A stored config composed as huauv wrote it, with its older forms repaired.
Tree stored_tree(const std::string& text, const std::string& source) {
  Tree t = start_tree();
  drop_inherited_tests(t, text, source);
  std::vector<std::filesystem::path> stack;
  compose_text(t, text, Where{source, source, ".", true}, stack);
  restore_stored_tests(t, text, source);
  restore_stored_defaults(t, source);
  return t;
}

}  // namespace

ResolvedConfig resolve_config(const std::string& config, const std::vector<ConfigOverride>& overrides) {
  Tree t = start_tree();
  ResolvedConfig r;
  if (config == "default" || config == "quick") {
    r.source = "<" + config + ">";
    std::vector<std::filesystem::path> stack;
    compose_text(t, config == "default" ? kDefaultConfigYaml : kQuickConfigYaml, Where{r.source, r.source, ".", true}, stack);
  } else {
    const std::filesystem::path p(config);
    std::error_code ec;
    if (!std::filesystem::exists(p, ec)) throw ConfigError(config + ": config file not found" + moved_hint(p));
    r.source = config;
    const std::string text = read_file(config, "config file");
    const std::string dir = p.parent_path().string();
    if (scenario_document(text, config)) {
      // A scenario file given as the config: the experiment `scenario: FILE`, all else default.
      const Where w{"", "", ".", true};
      erase_below(t.origins, "scenario");
      t.origins["scenario"] = Origin{config, config, YAML::Mark::null_mark(), ++t.seq};
      t.root["scenario"] = YAML::Node(YAML::NodeType::Map);
      expand_scenario(t, t.root["scenario"], YAML::Node(config), w, 0);
    } else {
      std::vector<std::filesystem::path> stack{std::filesystem::weakly_canonical(p, ec)};
      compose_text(t, text, Where{config, config, dir.empty() ? "." : dir, true}, stack);
    }
  }
  for (const ConfigOverride& o : overrides) apply_override(t, o);
  r.cfg = resolve_tree(t, r.source, false);
  r.sources = collect_sources(r.cfg, t.origins);
  return r;
}

ExperimentConfig parse_config(const std::string& text, const std::string& source, const std::string& base_dir) {
  return parse_config(text, source, base_dir, {});
}

ExperimentConfig parse_config(const std::string& text, const std::string& source, const std::string& base_dir,
                              const std::vector<ConfigOverride>& overrides) {
  Tree t = start_tree();
  std::vector<std::filesystem::path> stack;
  compose_text(t, text, Where{source, source, base_dir, true}, stack);
  for (const ConfigOverride& o : overrides) apply_override(t, o);
  return resolve_tree(t, source, false);
}

ExperimentConfig parse_stored_config(const std::string& text, const std::string& source, unsigned drop) {
  Tree t = stored_tree(text, source);
  drop_tagged(t, drop);
  return resolve_tree(t, source, true);
}

ResolvedConfig resolve_stored_config(const std::string& text, const std::string& source,
                                     const std::vector<ConfigOverride>& overrides) {
  Tree t = stored_tree(text, source);
  for (const ConfigOverride& o : overrides) apply_override(t, o);
  ResolvedConfig r;
  r.source = source;
  r.cfg = resolve_tree(t, source, true);
  r.sources = collect_sources(r.cfg, t.origins);
  return r;
}

ResolvedConfig resolve_stored_file(const std::string& path, const std::vector<ConfigOverride>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError(path + ": config file not found");
  return resolve_stored_config(read_file(path, "config file"), path, overrides);
}

ExperimentConfig load_config(const std::string& path) { return resolve_config(path).cfg; }

}  // namespace huauv
