#include "experiment/train/config_diff.hpp"

#include <yaml-cpp/yaml.h>

#include <map>

namespace huauv {

namespace {

void flatten(const YAML::Node& n, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar(), out);
    return;
  }
  YAML::Emitter e;
  e << YAML::Flow << n;
  out[prefix] = e.c_str();
}

std::map<std::string, std::string> flat(const std::string& text) {
  std::map<std::string, std::string> out;
  try {
    flatten(YAML::Load(text), "", out);
  } catch (const YAML::Exception&) {
    out["(config)"] = text;
  }
  return out;
}

}  // namespace

std::string config_difference(const std::string& theirs, const std::string& ours, const std::string& theirs_name,
                              const std::string& ours_name, int max_keys) {
  const auto a = flat(theirs), b = flat(ours);
  std::map<std::string, std::pair<std::string, std::string>> diff;
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    const std::string w = it == b.end() ? "(none)" : it->second;
    if (w != v) diff[k] = {v, w};
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) diff[k] = {"(none)", v};
  std::string s;
  int n = 0;
  for (const auto& [k, v] : diff) {
    if (n == max_keys) {
      s += "; and " + std::to_string(diff.size() - n) + " more";
      break;
    }
    s += (n ? "; " : "") + k + ": " + v.first + " in " + theirs_name + ", " + v.second + " in " + ours_name;
    ++n;
  }
  return s;
}

}  // namespace huauv
