// `huauv report`, step 1: the eval files of a run directory, one Replicate per file.
#include <algorithm>
#include <cmath>

#include "common/stats.hpp"
#include "experiment/commands.hpp"
#include "experiment/report.hpp"
#include "io/h5_output.hpp"

namespace huauv {

namespace fs = std::filesystem;

namespace {

std::string method_label(const std::string& m) {
  if (m == "ddpg") return "DDPG";
  if (m == "sac") return "SAC";
  if (m == "td3") return "TD3";
  return "LEE";
}

}  // namespace

EvalFiles read_eval_files(const fs::path& eval_dir) {
  EvalFiles out;
  auto& files = out.files;
  auto& rows = out.rows;
  auto& configs = out.configs;
  auto& non_spec = out.non_spec;
  for (const auto& e : fs::directory_iterator(eval_dir))
    if (e.path().extension() == ".h5") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    io::H5Reader r(f);
    if (!r.has_attr("/", "kind") || r.get_attr_string("/", "kind") != "eval") continue;
    const std::string scen = r.get_attr_string("/", "scenario");
    const int env = scen == "env2" ? 2 : (scen == "env1" ? 1 : 0);
    if (env == 0) continue;
    const auto start = r.get_attr_doubles("/", "start");
    // The named test the file flew (eval files since the `test` attribute); older files: the
    // side of the surface the start is on.
    const std::string test = r.has_attr("/", "test") ? r.get_attr_string("/", "test") : "";
    const std::string direction = test == "air_water"   ? "Air-Water"
                                  : test == "water_air" ? "Water-Air"
                                  : start.size() == 3 && start[2] > 0 ? "Air-Water" : "Water-Air";
    const std::string method = method_label(r.get_attr_string("/", "method"));
    Replicate rep;
    rep.file = fs::path(f).filename().string();
    const auto ta = r.read_f64("/eval/t_air"), tu = r.read_f64("/eval/t_under"), su = r.read_f64("/eval/success");
    const MeanStd air = mean_std(ta, NAN), under = mean_std(tu, NAN);
    rep.t_air_mean = air.mean;
    rep.t_air_sd = air.std;
    rep.t_under_mean = under.mean;
    rep.t_under_sd = under.std;
    rep.success = 100.0 * mean(su, NAN);
    rep.trials = static_cast<int>(su.size());
    rep.complete = r.get_attr_int("/", "complete") == 1;
    rep.policy = r.has_attr("/", "policy") ? r.get_attr_string("/", "policy") : method == "LEE" ? "lee" : "deterministic";
    if (rep.policy != "deterministic" && rep.policy != "lee") non_spec.emplace_back(rep.file, rep.policy);
    rows[{env, direction, method}].push_back(rep);
    configs[rep.file] = r.get_attr_string("/", "config");
  }
  if (rows.empty()) throw UsageError(eval_dir.string() + ": no huauv eval files found");
  return out;
}

}  // namespace huauv
