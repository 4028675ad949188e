#include "config/parser.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "config/text.hpp"

namespace huauv::config_detail {

namespace {
// "a.b[2].c" -> "a.b" ... : the key path of the nearest map entry, for Origin lookup.
const Origin* find_origin(const Origins& o, std::string key) {
  const auto br = key.find('[');
  if (br != std::string::npos) key.resize(br);
  while (!key.empty()) {
    const auto it = o.find(key);
    if (it != o.end()) return &it->second;
    const auto dot = key.rfind('.');
    if (dot == std::string::npos) break;
    key.resize(dot);
  }
  return nullptr;
}
}  // namespace

std::string locate(const Origins* o, const std::string& fallback, const std::string& key, const YAML::Mark& node_mark) {
  const Origin* org = o ? find_origin(*o, key) : nullptr;
  std::ostringstream s;
  if (!org) {
    s << fallback;
    if (node_mark.line >= 0) s << ":" << (node_mark.line + 1) << ":" << (node_mark.column + 1);
  } else {
    s << org->chain;
    const YAML::Mark& m = node_mark.line >= 0 ? node_mark : org->mark;
    if (org->lines && m.line >= 0) s << ":" << (m.line + 1) << ":" << (m.column + 1);
  }
  s << ": " << key;
  return s.str();
}

void Parser::fail(const YAML::Mark& m, const std::string& key, const std::string& msg) const {
  throw ConfigError(locate(ctx_.origins, ctx_.source, key, m) + ": " + msg);
}

YAML::Node Parser::take(const std::string& key) {
  known_.push_back(key);
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.Scalar() == key) return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

double Parser::number(const YAML::Node& n, const std::string& key, const Range& r, const std::string& hint) const {
  if (!n.IsScalar()) fail(n.Mark(), key, std::string("expected a number, got a ") + kind(n));
  double x;
  try {
    x = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n.Mark(), key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(x)) fail(n.Mark(), key, "must be finite, got '" + n.Scalar() + "'");
  if (!in_range(x, r)) fail(n.Mark(), key, "must be " + range_text(r) + ", got " + n.Scalar() + hint);
  return x;
}

const char* Parser::kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: return "list";
    case YAML::NodeType::Map: return "mapping";
    case YAML::NodeType::Null: return "null value";
    default: return "scalar";
  }
}

void Parser::operator()(const Key& key, double& x, const Range& r) {
  const YAML::Node n = take(key.name);
  if (n) x = number(n, full(key.name), r);
}

void Parser::operator()(const Key& key, std::optional<double>& x, const Range& r) {
  const YAML::Node n = take(key.name);
  if (!n) return;
  if (ctx_.legacy && n.IsScalar()) {
    try {
      if (n.as<double>() < 0) return;
    } catch (const YAML::Exception&) {
    }
  }
  x = number(n, full(key.name), r, " (leave " + full(key.name) + " out for the method's default)");
}

void Parser::operator()(const Key& key, int& x, const Range& r) {
  const YAML::Node n = take(key.name);
  if (!n) return;
  const double d = number(n, full(key.name), r);
  if (d != std::floor(d) || std::fabs(d) > 2e9) fail(n.Mark(), full(key.name), "expected an integer, got " + n.Scalar());
  x = static_cast<int>(d);
}

void Parser::operator()(const Key& key, std::uint64_t& x, const Range&) {
  const YAML::Node n = take(key.name);
  if (!n) return;
  if (!n.IsScalar()) fail(n.Mark(), full(key.name), std::string("expected an integer, got a ") + kind(n));
  try {
    const std::string s = n.Scalar();
    if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("");
    x = std::stoull(s);
  } catch (const std::exception&) {
    fail(n.Mark(), full(key.name), "expected a non-negative integer below 2^64, got '" + n.Scalar() + "'");
  }
}

void Parser::operator()(const Key& key, bool& x, const Range&) {
  const YAML::Node n = take(key.name);
  if (!n) return;
  try {
    if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
    x = n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(n.Mark(), full(key.name),
         "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : std::string(kind(n))) + "'");
  }
}

void Parser::operator()(const Key& key, std::string& x) {
  const YAML::Node n = take(key.name);
  if (!n) return;
  if (n.IsNull()) {
    x.clear();
    return;
  }
  if (!n.IsScalar()) fail(n.Mark(), full(key.name), std::string("expected a string, got a ") + kind(n));
  if (const std::string why = text_problem(n.Scalar()); !why.empty())
    fail(n.Mark(), full(key.name), "expected one line of printable UTF-8 text, got " + why);
  x = n.Scalar();
}

void Parser::operator()(const Key& key, std::vector<int>& x, const Range& r) {
  const YAML::Node n = take(key.name);
  if (!n) return;
  const std::string k = full(key.name);
  if (!n.IsSequence() || n.size() == 0) fail(n.Mark(), k, "expected a non-empty list of integers");
  x.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double d = number(n[i], k + "[" + std::to_string(i) + "]", r);
    if (d != std::floor(d)) fail(n[i].Mark(), k, "expected integers");
    x.push_back(static_cast<int>(d));
  }
}

void Parser::operator()(const Key& key, std::vector<ScenarioTest>& v) {
  const YAML::Node n = take(key.name);
  if (!n) return;
  if (!n.IsMap()) fail(n.Mark(), full(key.name), std::string("expected a mapping of test names, got a ") + kind(n));
  v.clear();
  for (auto it = n.begin(); it != n.end(); ++it) {
    ScenarioTest t;
    t.name = it->first.Scalar();
    if (const std::string why = text_problem(t.name); !why.empty())
      fail(it->first.Mark(), full(key.name), "a test name must be one line of printable UTF-8 text, got " + why);
    const std::string k = full(key.name) + "." + t.name;
    if (!it->second.IsMap()) fail(it->second.Mark(), k, "expected a mapping with start and target");
    Parser sub(it->second, k, ctx_);
    const YAML::Node s = sub.take("start"), g = sub.take("target");
    if (!s || !g) fail(it->first.Mark(), k, "needs both start and target");
    sub("start", t.start);
    sub("target", t.target);
    sub.check_unknown();
    v.push_back(t);
  }
}

void Parser::check_unknown() const {
  if (!node_) return;
  if (!node_.IsMap())
    fail(node_.Mark(), prefix_.empty() ? "(top level)" : prefix_, std::string("expected a mapping, got a ") + kind(node_));
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (std::find(known_.begin(), known_.end(), k) != known_.end()) continue;
    std::string best;
    std::size_t best_d = 3;
    for (const auto& c : known_) {
      const std::size_t d = edit_distance(k, c);
      if (d < best_d) best_d = d, best = c;
    }
    std::string msg = "unknown key";
    if (!best.empty()) msg += " (did you mean '" + best + "'?)";
    else {
      msg += "; known keys:";
      for (const auto& c : known_) msg += " " + c;
    }
    fail(it->first.Mark(), full(k), msg);
  }
}

}  // namespace huauv::config_detail
