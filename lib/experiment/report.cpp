// `huauv report RUN_DIR`: Table II from the eval HDF5 files of a run directory, beside the
// paper's values (SPEC §7), plus a provenance block. Files: RUN_DIR/eval/*.h5 (any name; each
// file is one replicate of its (env, direction, method) row), RUN_DIR/train/*/train.h5.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/version.hpp"
#include "io/h5_output.hpp"

namespace huauv {

namespace fs = std::filesystem;

namespace {

struct PaperRow {
  int env;
  const char* direction;  // "Air-Water" / "Water-Air"
  const char* method;     // "DDPG", "SAC", "LEE"
  double t_air, t_air_sd, t_under, t_under_sd, success;
};
// SPEC §7 (the paper's Table II), in its row order.
const PaperRow kPaper[] = {
    {1, "Air-Water", "DDPG", 15.29, 2.40, 33.05, 10.91, 96}, {1, "Air-Water", "SAC", 39.81, 23.16, 23.64, 19.63, 72},
    {1, "Air-Water", "LEE", 3.73, 0.42, 39.21, 2.94, 100},   {1, "Water-Air", "DDPG", 18.78, 1.21, 6.10, 0.17, 97},
    {1, "Water-Air", "SAC", 33.98, 26.15, 17.36, 12.87, 75}, {1, "Water-Air", "LEE", 25.50, 0.27, 2.65, 0.15, 100},
    {2, "Air-Water", "DDPG", 20.06, 13.92, 59.83, 22.49, 54}, {2, "Air-Water", "SAC", 60.88, 30.25, 17.38, 16.10, 37},
    {2, "Air-Water", "LEE", 6.77, 0.32, 0.90, 0.17, 0},      {2, "Water-Air", "DDPG", 53.56, 31.28, 5.98, 1.31, 57},
    {2, "Water-Air", "SAC", 29.98, 14.48, 6.61, 0.82, 71},   {2, "Water-Air", "LEE", 10.89, 1.28, 3.64, 0.58, 0},
};

struct Replicate {
  std::string file;
  double t_air_mean, t_air_sd, t_under_mean, t_under_sd, success;
  int trials;
  bool complete;
  std::string policy;  // the eval file's `policy` attribute (files older than it: deterministic)
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / v.size();
}
double sd(const std::vector<double>& v) {  // population std over trials (the paper's "±")
  if (v.empty()) return NAN;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / v.size());
}
// Half-width of the 95 % confidence interval of a mean over k replicates (Student t).
double ci95(const std::vector<double>& v) {
  const std::size_t k = v.size();
  if (k < 2) return NAN;
  static const double t975[] = {0, 12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086};
  const double t = k - 1 <= 20 ? t975[k - 1] : 1.96;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return t * std::sqrt(s / (k - 1)) / std::sqrt(static_cast<double>(k));
}

std::string method_label(const std::string& m) {
  if (m == "ddpg") return "DDPG";
  if (m == "sac") return "SAC";
  if (m == "td3") return "TD3";
  return "LEE";
}

std::string fmt(const char* f, double a, double b = 0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

std::string machine_description() {
  std::string model = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return model + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores, host " + host;
}

}  // namespace

int run_report_command(const std::string& run_dir, std::ostream& out) {
  const fs::path dir(run_dir);
  const fs::path eval_dir = dir / "eval";
  if (!fs::is_directory(eval_dir)) throw UsageError(run_dir + ": no eval/ directory with HDF5 files to report");
  using Key = std::tuple<int, std::string, std::string>;  // env, direction, method label
  std::map<Key, std::vector<Replicate>> rows;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(eval_dir))
    if (e.path().extension() == ".h5") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::map<std::string, std::string> configs;  // file -> config
  std::vector<std::pair<std::string, std::string>> non_spec;  // (file, policy) outside SPEC §5
  for (const auto& f : files) {
    io::H5Reader r(f);
    if (!r.has_attr("/", "kind") || r.get_attr_string("/", "kind") != "eval") continue;
    const std::string scen = r.get_attr_string("/", "scenario");
    const int env = scen == "env2" ? 2 : (scen == "env1" ? 1 : 0);
    if (env == 0) continue;
    // The named test the file flew (eval files since the `test` attribute); older files: the
    // side of the surface the start is on.
    const std::string test = r.has_attr("/", "test") ? r.get_attr_string("/", "test") : "";
    const auto start = r.get_attr_doubles("/", "start");
    const std::string direction = test == "air_water"   ? "Air-Water"
                                  : test == "water_air" ? "Water-Air"
                                  : start.size() == 3 && start[2] > 0 ? "Air-Water" : "Water-Air";
    const std::string method = method_label(r.get_attr_string("/", "method"));
    Replicate rep;
    rep.file = fs::path(f).filename().string();
    const auto ta = r.read_f64("/eval/t_air"), tu = r.read_f64("/eval/t_under"), su = r.read_f64("/eval/success");
    rep.t_air_mean = mean(ta);
    rep.t_air_sd = sd(ta);
    rep.t_under_mean = mean(tu);
    rep.t_under_sd = sd(tu);
    rep.success = 100.0 * mean(su);
    rep.trials = static_cast<int>(su.size());
    rep.complete = r.get_attr_int("/", "complete") == 1;
    rep.policy = r.has_attr("/", "policy") ? r.get_attr_string("/", "policy") : method == "LEE" ? "lee" : "deterministic";
    if (rep.policy != "deterministic" && rep.policy != "lee") non_spec.emplace_back(rep.file, rep.policy);
    rows[{env, direction, method}].push_back(rep);
    configs[rep.file] = r.get_attr_string("/", "config");
  }
  if (rows.empty()) throw UsageError(eval_dir.string() + ": no huauv eval files found");

  std::ostringstream md, csv;
  md << "# Table II reproduction\n\n";
  md << "Mean ± std over the trials of each evaluation (failed trials included), success in %. "
        "With several training seeds, each cell is the mean over seeds ± the 95 % confidence "
        "interval of that mean (Student t), and `seeds` gives their number. Paper values: SPEC §7.\n\n";
  if (!non_spec.empty()) {
    md << "**Not the SPEC §5 protocol:** " << non_spec.size()
       << " evaluation file(s) did not act deterministically with the trained networks:";
    if (non_spec.size() <= 4) {
      for (std::size_t i = 0; i < non_spec.size(); ++i)
        md << (i ? ", `" : " `") << non_spec[i].first << "` (" << non_spec[i].second << ")";
    } else {  // a whole run directory: counts, and the per-file policy is in table2_seeds.csv
      std::map<std::string, int> counts;
      for (const auto& f : non_spec) ++counts[f.second];
      const char* sep = " ";
      for (const auto& [kind, n] : counts) {
        md << sep << n << " " << kind;
        sep = ", ";
      }
      md << " (the `policy` column of `table2_seeds.csv` names each file's)";
    }
    md << ". `explore` sampled the policy or added action noise (`eval.explore: true`); "
          "`continued_training` is the authors' test, which keeps training during it "
          "(`eval.continue_training: true`).\n\n";
  }
  md << "| env | test | t_air (s) | t_under (s) | success (%) | paper t_air | paper t_under | paper success | Δ success | seeds | trials |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "env,test,method,t_air_mean,t_air_std,t_under_mean,t_under_std,success_pct,success_ci95,seeds,trials,"
         "paper_t_air_mean,paper_t_air_std,paper_t_under_mean,paper_t_under_std,paper_success_pct,success_diff\n";
  for (const PaperRow& p : kPaper) {
    auto it = rows.find({p.env, p.direction, p.method});
    const std::string test = std::string(p.direction) + "-" + p.method;
    std::string cell_air = "—", cell_under = "—", cell_success = "—", diff = "—";
    std::string csv_vals = ",,,,,,0,0";
    int seeds = 0, trials = 0;
    if (it != rows.end()) {
      const auto& reps = it->second;
      seeds = static_cast<int>(reps.size());
      std::vector<double> ta, tu, su;
      for (const auto& r : reps) {
        ta.push_back(r.t_air_mean);
        tu.push_back(r.t_under_mean);
        su.push_back(r.success);
        trials += r.trials;
      }
      if (seeds == 1) {
        const auto& r = reps[0];
        cell_air = fmt("%.2f ± %.2f", r.t_air_mean, r.t_air_sd);
        cell_under = fmt("%.2f ± %.2f", r.t_under_mean, r.t_under_sd);
        cell_success = fmt("%.0f", r.success);
        csv_vals = fmt("%.4f,%.4f", r.t_air_mean, r.t_air_sd) + "," + fmt("%.4f,%.4f", r.t_under_mean, r.t_under_sd) + "," +
                   fmt("%.2f", r.success) + ",," + std::to_string(seeds) + "," + std::to_string(trials);
      } else {
        cell_air = fmt("%.2f ± %.2f", mean(ta), ci95(ta));
        cell_under = fmt("%.2f ± %.2f", mean(tu), ci95(tu));
        cell_success = fmt("%.1f ± %.1f", mean(su), ci95(su));
        csv_vals = fmt("%.4f,%.4f", mean(ta), ci95(ta)) + "," + fmt("%.4f,%.4f", mean(tu), ci95(tu)) + "," +
                   fmt("%.2f,%.2f", mean(su), ci95(su)) + "," + std::to_string(seeds) + "," + std::to_string(trials);
      }
      diff = fmt("%+.0f", mean(su) - p.success);
    }
    md << "| " << p.env << " | " << test << " | " << cell_air << " | " << cell_under << " | " << cell_success << " | "
       << fmt("%.2f ± %.2f", p.t_air, p.t_air_sd) << " | " << fmt("%.2f ± %.2f", p.t_under, p.t_under_sd) << " | "
       << fmt("%.0f", p.success) << " | " << diff << " | " << seeds << " | " << trials << " |\n";
    const double ours_success = it != rows.end() ? [&] {
      std::vector<double> su;
      for (const auto& r : it->second) su.push_back(r.success);
      return mean(su);
    }() : NAN;
    csv << p.env << "," << p.direction << "," << p.method << "," << csv_vals << "," << fmt("%.2f,%.2f", p.t_air, p.t_air_sd)
        << "," << fmt("%.2f,%.2f", p.t_under, p.t_under_sd) << "," << fmt("%.0f", p.success) << ","
        << (std::isfinite(ours_success) ? fmt("%.2f", ours_success - p.success) : "") << "\n";
  }

  // Every evaluation file on its own (each training seed of a row, and the LEE rows).
  std::ostringstream per_md, per_csv;
  per_csv << "env,test,method,file,trials,t_air_mean,t_air_std,t_under_mean,t_under_std,success_pct,policy\n";
  for (const auto& [key, reps] : rows) {
    const auto& [env, direction, method] = key;
    for (const auto& r : reps) {
      per_csv << env << "," << direction << "," << method << "," << r.file << "," << r.trials << ","
              << fmt("%.4f,%.4f", r.t_air_mean, r.t_air_sd) << "," << fmt("%.4f,%.4f", r.t_under_mean, r.t_under_sd)
              << "," << fmt("%.2f", r.success) << "," << r.policy << "\n";
      if (reps.size() > 1)
        per_md << "| " << env << " | " << direction << "-" << method << " | `" << r.file << "` | "
               << fmt("%.2f ± %.2f", r.t_air_mean, r.t_air_sd) << " | " << fmt("%.2f ± %.2f", r.t_under_mean, r.t_under_sd)
               << " | " << fmt("%.0f", r.success) << " | " << r.trials << " |\n";
    }
  }
  if (!per_md.str().empty())
    md << "\n## Per training seed\n\nMean ± std over the trials of each evaluation file (also in "
          "`table2_seeds.csv`).\n\n| env | test | file | t_air (s) | t_under (s) | success (%) | trials |\n"
          "|---|---|---|---|---|---|---|\n"
       << per_md.str();

  // Provenance: commits, machine, training lengths and wall times, the configs.
  std::ostringstream prov;
  prov << "## Provenance\n\n";
  prov << "- report written by huauv " << version_string() << "\n";
  prov << "- machine: " << machine_description() << "\n";
  std::map<std::string, int> commits;
  for (const auto& f : files) {
    io::H5Reader r(f);
    if (r.has_attr("/", "git_commit")) commits[r.get_attr_string("/", "git_commit")]++;
  }
  prov << "- eval files: " << files.size() << "; binary commits:";
  for (const auto& [c, n] : commits) prov << " " << c << " (" << n << ")";
  prov << "\n";
  const fs::path train_dir = dir / "train";
  if (fs::is_directory(train_dir)) {
    prov << "\n| training run | method | scenario | episodes | env steps | updates | wall time (s) | complete | commit |\n";
    prov << "|---|---|---|---|---|---|---|---|---|\n";
    std::vector<fs::path> runs;
    for (const auto& e : fs::directory_iterator(train_dir))
      if (fs::exists(e.path() / "train.h5")) runs.push_back(e.path());
    std::sort(runs.begin(), runs.end());
    for (const auto& rd : runs) {
      try {
        io::H5Reader r((rd / "train.h5").string());
        const auto ep = r.read_i64("/episodes/episode");
        const auto steps = r.read_i64("/episodes/env_steps");
        const auto upd = r.read_i64("/episodes/updates");
        const auto wall = r.read_f64("/episodes/wall_time");
        prov << "| " << rd.filename().string() << " | " << r.get_attr_string("/", "method") << " | "
             << r.get_attr_string("/", "scenario") << " | " << ep.size() << " | " << (steps.empty() ? 0 : steps.back())
             << " | " << (upd.empty() ? 0 : upd.back()) << " | " << fmt("%.0f", wall.empty() ? 0.0 : wall.back()) << " | "
             << r.get_attr_int("/", "complete") << " | " << r.get_attr_string("/", "git_commit") << " |\n";
      } catch (const std::exception& e) {
        prov << "| " << rd.filename().string() << " | unreadable: " << e.what() << " |||||||| \n";
      }
    }
  }
  prov << "\nEvaluation configs (resolved YAML is stored in each file's `config` attribute):\n\n";
  for (const auto& [file, cfg] : configs) {
    std::string method = "?", scenario = "?";
    try {
      const ExperimentConfig c = parse_stored_config(cfg, file);
      method = method_name(c.method);
      scenario = c.scenario.name;
      prov << "- `" << file << "`: method " << method << ", scenario " << scenario << ", start ["
           << c.scenario.start[0] << ", " << c.scenario.start[1] << ", " << c.scenario.start[2] << "], target ["
           << c.scenario.target[0] << ", " << c.scenario.target[1] << ", " << c.scenario.target[2] << "]\n";
    } catch (const std::exception& e) {
      prov << "- `" << file << "`: config does not parse with this binary (" << e.what() << ")\n";
    }
  }

  auto write = [&](const fs::path& p, const std::string& text) {
    std::ofstream f(p.string() + ".tmp");
    f << text;
    f.close();
    fs::rename(p.string() + ".tmp", p);
  };
  write(dir / "table2.md", md.str() + "\n" + prov.str());
  write(dir / "table2.csv", csv.str());
  write(dir / "table2_seeds.csv", per_csv.str());
  write(dir / "provenance.md", prov.str());
  out << md.str();
  out << "wrote " << (dir / "table2.md").string() << ", " << (dir / "table2.csv").string() << ", "
      << (dir / "table2_seeds.csv").string() << ", " << (dir / "provenance.md").string() << "\n";
  return 0;
}

}  // namespace huauv
