// `huauv report`, step 1: the replicates, one per eval file or per line of a per-seed CSV, and
// the split of a (scenario, test, method) into variants by the keys their configs differ in.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "common/stats.hpp"
#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/report/report.hpp"
#include "io/h5_output.hpp"

namespace huauv {

namespace fs = std::filesystem;

std::string Replicate::seed_label() const { return seed.empty() ? fs::path(file).stem().string() : seed; }

std::string RowKey::env() const {
  if (scenario == "env1") return "1";
  if (scenario == "env2") return "2";
  return scenario;
}

namespace {

// --- variants -------------------------------------------------------------------------------

// Keys that differ between the replicates of one row without making another experiment (the
// key tags of config.hpp): the evaluation seed (the training seed is not in an eval file's
// config), the test pose, the trial count, the output-only keys and compute. Unlike a resume,
// a row tells apart train.episodes (a shorter training is another experiment) and the named
// tests scenario.tests (other tests under one scenario name are another scenario file).
bool per_replicate_key(const std::string& k) { return key_tags(k) & (kTagReplicate | kTagOutput | kTagCompute); }

// Keys the method never reads: the Lee baseline's reference trajectory (lee.reference_speed,
// whose default changed between binaries) is not flown by a DRL agent, whose velocity commands
// go through the Lee controller's gains, and the Lee baseline has no agent to train.
bool unused_by_method(const std::string& k, const std::string& method) {
  return key_tags(k) & (method == "lee" ? kTagLearnerOnly : kTagLeeOnly);
}

// A node as one line of YAML flow style, so that a list or a mapping is one comparable value.
std::string flow(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsNull()) return "null";
  std::string s;
  if (n.IsSequence()) {
    s = "[";
    for (std::size_t i = 0; i < n.size(); ++i) s += (i ? ", " : "") + flow(n[i]);
    return s + "]";
  }
  s = "{";
  bool first = true;
  for (const auto& kv : n) {
    s += (first ? "" : ", ") + kv.first.Scalar() + ": " + flow(kv.second);
    first = false;
  }
  return s + "}";
}

void flatten(const YAML::Node& n, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar(), out);
    return;
  }
  out[prefix] = flow(n);
}

// The config as this binary resolves it (every key, defaults filled in), so that files written
// by binaries that knew fewer keys compare equal where they ran the same; as stored if it does
// not parse here.
std::map<std::string, std::string> flat_config(const std::string& yaml) {
  std::string text = yaml;
  try {
    text = dump_config(parse_stored_config(yaml, "eval config"));
  } catch (const std::exception&) {
  }
  std::map<std::string, std::string> out;
  try {
    flatten(YAML::Load(text), "", out);
  } catch (const YAML::Exception&) {
    out["(config)"] = yaml;  // not YAML: the whole text is the value
  }
  return out;
}

// --- training seed --------------------------------------------------------------------------

// The `_s<N>` suffix of a name (an eval file's stem, a run directory), else "".
std::string name_seed(const std::string& name) {
  static const std::regex suffix(R"(_s(\d+)$)");
  std::smatch m;
  return std::regex_search(name, m, suffix) ? m[1].str() : std::string();
}

// An eval file's config holds the evaluation seed only. The training seed is, in order: the
// `_s<N>` suffix of the eval file name (the label scripts/reproduce_table2.sh and the workflow
// give), the `seed` attribute of the training run's train.h5 beside the checkpoint the file
// names, the `_s<N>` suffix of that run directory; else unknown.
std::string training_seed(const fs::path& eval_file, const std::string& checkpoint, const fs::path& run_dir) {
  if (std::string s = name_seed(eval_file.stem().string()); !s.empty()) return s;
  if (checkpoint.empty()) return "";
  const fs::path ck(checkpoint);
  // The run directory: the checkpoint's folder, or its parent for a kept checkpoint.
  std::vector<fs::path> dirs = {ck.parent_path(), ck.parent_path().parent_path()};
  if (!ck.parent_path().filename().empty()) dirs.push_back(run_dir / "train" / ck.parent_path().filename());
  for (const auto& d : dirs) {
    std::error_code ec;
    if (d.empty() || !fs::is_regular_file(d / "train.h5", ec)) continue;
    try {
      io::H5Reader r((d / "train.h5").string());
      if (r.has_attr("/", "seed")) return std::to_string(r.get_attr_int("/", "seed"));
    } catch (const std::exception&) {
    }
  }
  for (const auto& d : dirs)
    if (std::string s = name_seed(d.filename().string()); !s.empty()) return s;
  return "";
}

// --- CSV ------------------------------------------------------------------------------------

// One line of RFC 4180 CSV (quoted fields, doubled quotes inside; no line breaks in fields).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::pair<int, std::vector<std::string>>> lines;  // (line number, fields)
};

CsvTable read_csv(const fs::path& path, const std::vector<std::string>& required) {
  std::ifstream in(path);
  if (!in) throw UsageError(path.string() + ": cannot read");
  CsvTable t;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (line.empty() || line == "\r") continue;
    auto f = split_csv(line);
    if (t.header.empty()) {
      t.header = f;
      for (const auto& r : required)
        if (std::find(t.header.begin(), t.header.end(), r) == t.header.end())
          throw UsageError(path.string() + ": missing column '" + r + "'");
      continue;
    }
    if (f.size() != t.header.size())
      throw UsageError(path.string() + ":" + std::to_string(no) + ": " + std::to_string(f.size()) + " fields, the header has " +
                       std::to_string(t.header.size()));
    t.lines.emplace_back(no, std::move(f));
  }
  if (t.header.empty()) throw UsageError(path.string() + ": empty file");
  return t;
}

struct CsvLine {
  const fs::path& path;
  const CsvTable& t;
  int no;
  const std::vector<std::string>& f;
  bool has(const std::string& col) const { return std::find(t.header.begin(), t.header.end(), col) != t.header.end(); }
  const std::string& get(const std::string& col) const {
    return f[std::find(t.header.begin(), t.header.end(), col) - t.header.begin()];
  }
  std::string where(const std::string& col) const {
    return path.string() + ":" + std::to_string(no) + ": column '" + col + "'";
  }
  double number(const std::string& col) const {
    const std::string& s = get(col);
    double x = 0;
    std::size_t pos = 0;
    try {
      x = std::stod(s, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
    if (pos == 0 || pos != s.size() || !std::isfinite(x)) throw UsageError(where(col) + ": '" + s + "' is not a number");
    return x;
  }
};

}  // namespace

std::vector<std::string> variant_labels(const std::vector<std::string>& config_yamls) {
  std::vector<std::map<std::string, std::string>> flat;
  for (const auto& y : config_yamls) flat.push_back(flat_config(y));
  std::set<std::string> all;
  for (const auto& f : flat)
    for (const auto& kv : f) all.insert(kv.first);
  // One row's files share their method (it is part of the row key).
  const std::string method = !flat.empty() && flat[0].count("method") ? flat[0].at("method") : "";
  std::vector<std::string> differ;
  for (const auto& k : all) {
    if (per_replicate_key(k) || unused_by_method(k, method)) continue;
    std::set<std::string> values;
    for (const auto& f : flat) values.insert(f.count(k) ? f.at(k) : "(none)");
    if (values.size() > 1) differ.push_back(k);
  }
  // A key by its last component where no other differing key ends the same way.
  std::map<std::string, int> last_count;
  auto last = [](const std::string& k) { return k.substr(k.rfind('.') + 1); };
  for (const auto& k : differ) ++last_count[last(k)];
  std::vector<std::string> labels;
  for (const auto& f : flat) {
    std::string l;
    for (const auto& k : differ) {
      if (!l.empty()) l += " ";
      l += (last_count[last(k)] == 1 ? last(k) : k) + "=" + (f.count(k) ? f.at(k) : "(none)");
    }
    labels.push_back(l);
  }
  return labels;
}

TrainRunSummary read_train_summary(const fs::path& train_h5) {
  io::H5Reader r(train_h5.string());
  TrainRunSummary t;
  t.episodes = r.read_i64("/episodes/episode").size();
  const auto steps = r.read_i64("/episodes/env_steps");
  const auto upd = r.read_i64("/episodes/updates");
  const auto wall = r.read_f64("/episodes/wall_time");
  t.env_steps = steps.empty() ? 0 : steps.back();
  t.updates = upd.empty() ? 0 : upd.back();
  t.wall_time = wall.empty() ? 0.0 : wall.back();
  t.method = r.get_attr_string("/", "method");
  t.scenario = r.get_attr_string("/", "scenario");
  t.complete = r.get_attr_int("/", "complete");
  t.git_commit = r.get_attr_string("/", "git_commit");
  return t;
}

EvalFiles read_eval_files(const fs::path& eval_dir) {
  EvalFiles out;
  auto& files = out.files;
  for (const auto& e : fs::directory_iterator(eval_dir))
    if (e.path().extension() == ".h5") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  struct Pending {
    RowKey key;
    Replicate rep;
    std::string config;
  };
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<Pending>> groups;
  std::vector<std::string> evals;
  for (const auto& f : files) {
    io::H5Reader r(f);
    if (!r.has_attr("/", "kind") || r.get_attr_string("/", "kind") != "eval") continue;
    evals.push_back(f);
    const std::string scen = r.get_attr_string("/", "scenario");
    const auto start = r.get_attr_doubles("/", "start");
    // The named test the file flew (eval files since the `test` attribute); older files: the
    // side of the surface the start is on.
    const std::string test = r.has_attr("/", "test") ? r.get_attr_string("/", "test") : "";
    const std::string direction = test == "air_water"   ? "Air-Water"
                                  : test == "water_air" ? "Water-Air"
                                  : !test.empty()       ? test
                                  : start.size() == 3 && start[2] > 0 ? "Air-Water" : "Water-Air";
    // As the table labels it; a name that is no method is the baseline's.
    const std::string method = method_label(method_from_name(r.get_attr_string("/", "method")).value_or(Method::lee));
    Replicate rep;
    rep.file = fs::path(f).filename().string();
    rep.source = f;
    const auto ta = r.read_f64("/eval/t_air"), tu = r.read_f64("/eval/t_under"), su = r.read_f64("/eval/success");
    const MeanStd air = mean_std(ta, NAN), under = mean_std(tu, NAN);
    rep.t_air_mean = air.mean;
    rep.t_air_sd = air.std;
    rep.t_under_mean = under.mean;
    rep.t_under_sd = under.std;
    rep.success = 100.0 * mean(su, NAN);
    rep.trials = static_cast<int>(su.size());
    if (rep.trials == 0) throw UsageError(f + ": no completed trials to report");
    for (double s : su) rep.successes += s > 0.5;
    rep.complete = r.get_attr_int("/", "complete") == 1;
    rep.policy = r.has_attr("/", "policy") ? r.get_attr_string("/", "policy") : method == "LEE" ? "lee" : "deterministic";
    if (rep.policy != "deterministic" && rep.policy != "lee") out.non_spec.emplace_back(rep.file, rep.policy);
    const std::string ck = r.has_attr("/", "checkpoint") ? r.get_attr_string("/", "checkpoint") : "";
    rep.seed = training_seed(f, ck, eval_dir.parent_path());
    const std::string cfg = r.get_attr_string("/", "config");
    out.configs[rep.file] = cfg;
    groups[{scen, direction, method}].push_back({{scen, direction, method, ""}, rep, cfg});
  }
  out.files = evals;
  for (auto& [g, members] : groups) {
    std::vector<std::string> cfgs;
    for (const auto& p : members) cfgs.push_back(p.config);
    const std::vector<std::string> labels = variant_labels(cfgs);
    for (std::size_t i = 0; i < members.size(); ++i) {
      members[i].key.variant = labels[i];
      out.rows[members[i].key].push_back(members[i].rep);
    }
  }
  if (out.rows.empty()) throw UsageError(eval_dir.string() + ": no huauv eval files found");
  return out;
}

void read_seeds_csv(const fs::path& path, EvalFiles& e) {
  const CsvTable t = read_csv(path, {"env", "test", "method", "file", "trials", "success_pct"});
  if (t.lines.empty()) throw UsageError(path.string() + ": no data lines");
  e.csv_files.push_back(path.string());
  for (const auto& [no, f] : t.lines) {
    const CsvLine l{path, t, no, f};
    RowKey key;
    const std::string env = l.get("env");
    key.scenario = env == "1" ? "env1" : env == "2" ? "env2" : env;
    key.direction = l.get("test");
    // The method column carries the variant after the method: "SAC critic_loss=mse".
    const std::string label = l.get("method");
    const auto sp = label.find(' ');
    key.method = label.substr(0, sp);
    if (sp != std::string::npos) key.variant = label.substr(sp + 1);
    if (key.scenario.empty() || key.direction.empty() || key.method.empty())
      throw UsageError(path.string() + ":" + std::to_string(no) + ": empty env, test or method");
    Replicate rep;
    rep.file = l.get("file");
    rep.source = path.string() + ":" + std::to_string(no);
    rep.from_csv = true;
    const double trials = l.number("trials");
    if (trials < 1 || trials != std::floor(trials) || trials > 1e9)
      throw UsageError(l.where("trials") + ": '" + l.get("trials") + "' is not a positive whole number");
    rep.trials = static_cast<int>(trials);
    rep.success = l.number("success_pct");
    // The percentage is written with 2 decimals: it must be a whole number of trials.
    const double k = rep.success * rep.trials / 100.0;
    if (rep.success < 0 || rep.success > 100 || std::fabs(k - std::round(k)) > 0.005 * rep.trials / 100.0 + 1e-9)
      throw UsageError(l.where("success_pct") + ": " + l.get("success_pct") + " % is not a whole number of " +
                       l.get("trials") + " trials");
    rep.successes = static_cast<int>(std::lround(k));
    auto opt = [&](const char* col) { return l.has(col) && !l.get(col).empty() ? l.number(col) : NAN; };
    rep.t_air_mean = opt("t_air_mean");
    rep.t_air_sd = opt("t_air_std");
    rep.t_under_mean = opt("t_under_mean");
    rep.t_under_sd = opt("t_under_std");
    rep.policy = l.has("policy") ? l.get("policy") : "";
    if (!rep.policy.empty() && rep.policy != "deterministic" && rep.policy != "lee") e.non_spec.emplace_back(rep.file, rep.policy);
    // The training seed: a `seed` column if there is one, else the eval file name's `_s<N>`.
    rep.seed = l.has("seed") && !l.get("seed").empty() ? l.get("seed") : name_seed(fs::path(rep.file).stem().string());
    e.rows[key].push_back(rep);
  }
}

void check_duplicate_seeds(const EvalFiles& e) {
  for (const auto& [key, reps] : e.rows) {
    std::map<std::string, const Replicate*> seen;
    for (const auto& r : reps) {
      auto [it, fresh] = seen.emplace(r.seed_label(), &r);
      if (!fresh)
        throw UsageError("env " + key.env() + " " + key.direction + " " + key.label() + ", seed " + r.seed_label() +
                         ": given twice, by " + it->second->source + " (" + it->second->file + ") and by " + r.source +
                         " (" + r.file + ")");
    }
  }
}

Causes read_causes_csv(const fs::path& path) {
  const CsvTable t = read_csv(path, {"env", "test", "method", "cause"});
  Causes c;
  for (const auto& [no, f] : t.lines) {
    const CsvLine l{path, t, no, f};
    if (!c.emplace(std::make_tuple(l.get("env"), l.get("test"), l.get("method")), l.get("cause")).second)
      throw UsageError(path.string() + ":" + std::to_string(no) + ": a second cause for env " + l.get("env") + " " +
                       l.get("test") + " " + l.get("method"));
  }
  return c;
}

}  // namespace huauv
