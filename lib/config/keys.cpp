// The key tags of config.hpp, read from the schema: which keys a command may ignore, a config
// with some keys zeroed (a checkpoint's identity), and key-by-key values and differences.
#include <string>
#include <vector>

#include "config/resolve.hpp"
#include "config/text.hpp"

namespace huauv {

namespace config_detail {
namespace {

std::string join_path(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

struct TaggedPath {
  std::string path;
  unsigned own = 0, all = 0;  // the key's own tags; with those of its sections
};

// Every key, section and list of the schema with its tags.
struct TagWalk : NullVisitor {
  std::string prefix;
  unsigned inherited = 0;
  std::vector<TaggedPath>* out = nullptr;
  void add(const Key& k) { out->push_back({join_path(prefix, k.name), k.tags, inherited | k.tags}); }
  template <class T, class... A>
  void operator()(const Key& k, T&, A&&...) { add(k); }
  template <class S>
  void section(const Key& k, S& s) {
    add(k);
    TagWalk sub;
    sub.prefix = join_path(prefix, k.name);
    sub.inherited = inherited | k.tags;
    sub.out = out;
    fields(sub, s);
  }
  template <class S>
  void list(const Key& k, std::vector<S>&) { add(k); }
};

const std::vector<TaggedPath>& tagged_paths() {
  static const std::vector<TaggedPath> paths = [] {
    std::vector<TaggedPath> out;
    ExperimentConfig c;
    TagWalk w;
    w.out = &out;
    fields(w, c);
    return out;
  }();
  return paths;
}

// Sets every key tagged any of `tags` to zero.
struct Zero {
  unsigned tags = 0, inherited = 0;
  bool hit(const Key& k) const { return ((inherited | k.tags) & tags) != 0; }
  template <class T, class... A>
  void operator()(const Key& k, T& x, A&&...) {
    if (hit(k)) x = T{};
  }
  template <class S>
  void section(const Key& k, S& s) {
    Zero sub{tags, inherited | k.tags};
    fields(sub, s);
  }
  template <class S>
  void list(const Key& k, std::vector<S>& v) {
    if (hit(k)) v.clear();
  }
  void refuse(const char*, const char*) {}
};

template <class It, class F>
std::string joined(It begin, It end, const char* open, const char* close, F&& text) {
  std::string s = open;
  for (It it = begin; it != end; ++it) s += (it == begin ? "" : ", ") + text(*it);
  return s + close;
}

// Every key with its value as messages write it.
struct Values {
  std::string prefix;
  unsigned inherited = 0;
  std::vector<KeyValue>* out = nullptr;

  void put(const Key& k, std::string v) { out->push_back({join_path(prefix, k.name), inherited | k.tags, std::move(v)}); }
  void operator()(const Key& k, double& x, const Range& = any) { put(k, fmt_num(x)); }
  void operator()(const Key& k, std::optional<double>& x, const Range& = any) { put(k, x ? fmt_num(*x) : "(unset)"); }
  void operator()(const Key& k, int& x, const Range& = any) { put(k, std::to_string(x)); }
  void operator()(const Key& k, std::uint64_t& x, const Range& = any) { put(k, std::to_string(x)); }
  void operator()(const Key& k, bool& x, const Range& = any) { put(k, x ? "true" : "false"); }
  void operator()(const Key& k, std::string& x) { put(k, x.empty() ? "''" : x); }
  void operator()(const Key& k, std::vector<int>& x, const Range& = any) {
    put(k, joined(x.begin(), x.end(), "[", "]", [](int i) { return std::to_string(i); }));
  }
  template <std::size_t N>
  void operator()(const Key& k, std::array<double, N>& x, const Range& = any) {
    put(k, joined(x.begin(), x.end(), "[", "]", [](double d) { return fmt_num(d); }));
  }
  template <class E>
  void operator()(const Key& k, E& x, const EnumNames<E>& names) {
    std::string v = "?";
    for (const auto& [name, val] : names.names)
      if (val == x) v = name;
    put(k, v);
  }
  template <class E>
  void operator()(const Key& k, std::optional<E>& x, const EnumNames<E>& names) {
    if (x) (*this)(k, *x, names);
    else put(k, "(unset)");
  }
  void operator()(const Key& k, std::vector<ScenarioTest>& v) {
    put(k, joined(v.begin(), v.end(), "{", "}", [](ScenarioTest& t) {
          const auto point = [](const Vec3d& p) { return joined(p.begin(), p.end(), "[", "]", fmt_num); };
          return t.name + ": {start: " + point(t.start) + ", target: " + point(t.target) + "}";
        }));
  }
  template <class S>
  void section(const Key& k, S& s) {
    Values sub{join_path(prefix, k.name), inherited | k.tags, out};
    fields(sub, s);
  }
  template <class S>
  void list(const Key& k, std::vector<S>& v) {
    put(k, joined(v.begin(), v.end(), "[", "]", [](S& item) {
          std::vector<KeyValue> kv;
          Values sub{"", 0, &kv};
          fields(sub, item);
          return joined(kv.begin(), kv.end(), "{", "}", [](const KeyValue& e) { return e.key + ": " + e.value; });
        }));
  }
  void refuse(const char*, const char*) {}
};

}  // namespace
}  // namespace config_detail

unsigned key_tags(const std::string& path) {
  std::string p = path.substr(0, path.find('['));
  while (!p.empty()) {
    for (const auto& t : config_detail::tagged_paths())
      if (t.path == p) return t.all;
    const auto dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p.resize(dot);
  }
  return 0;
}

std::vector<std::string> keys_tagged(unsigned tags) {
  std::vector<std::string> out;
  for (const auto& t : config_detail::tagged_paths())
    if (t.own & tags) out.push_back(t.path);
  return out;
}

ExperimentConfig zero_tagged(const ExperimentConfig& cfg, unsigned tags) {
  ExperimentConfig c = cfg;
  config_detail::Zero z{tags, 0};
  config_detail::fields(z, c);
  return c;
}

std::vector<KeyValue> key_values(const ExperimentConfig& cfg) {
  ExperimentConfig c = cfg;
  config_detail::resolve_agent(c);
  std::vector<KeyValue> out;
  config_detail::Values v{"", 0, &out};
  config_detail::fields(v, c);
  return out;
}

std::vector<KeyDifference> config_differences(const ExperimentConfig& a, const ExperimentConfig& b, unsigned ignore) {
  const std::vector<KeyValue> va = key_values(a), vb = key_values(b);  // the same keys, in the same order
  std::vector<KeyDifference> out;
  for (std::size_t i = 0; i < va.size() && i < vb.size(); ++i)
    if (!(va[i].tags & ignore) && va[i].value != vb[i].value) out.push_back({va[i].key, va[i].value, vb[i].value});
  return out;
}

}  // namespace huauv
