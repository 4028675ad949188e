// `huauv report`, step 2: Table II over the replicates of each row, beside the paper's values
// (paper_table2.hpp), and every evaluation file on its own.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/stats.hpp"
#include "experiment/paper_table2.hpp"
#include "experiment/report.hpp"

namespace huauv {

namespace {

// Half-width of the 95 % confidence interval of a mean over k replicates (Student t).
double ci95(const std::vector<double>& v) {
  const std::size_t k = v.size();
  if (k < 2) return NAN;
  static const double t975[] = {0, 12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086};
  const double t = k - 1 <= 20 ? t975[k - 1] : 1.96;
  const double m = mean(v, NAN);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return t * std::sqrt(s / (k - 1)) / std::sqrt(static_cast<double>(k));
}

// One row of Table II: a single replicate's mean ± std over its trials, or over several
// training seeds the mean of the replicates ± the 95 % confidence interval of that mean.
struct RowSummary {
  int seeds = 0, trials = 0;
  double t_air = NAN, t_air_pm = NAN, t_under = NAN, t_under_pm = NAN;
  double success = NAN, success_pm = NAN;  // success_pm: NaN for a single seed
};

RowSummary aggregate(const std::vector<Replicate>& reps) {
  RowSummary s;
  s.seeds = static_cast<int>(reps.size());
  std::vector<double> ta, tu, su;
  for (const auto& r : reps) {
    ta.push_back(r.t_air_mean);
    tu.push_back(r.t_under_mean);
    su.push_back(r.success);
    s.trials += r.trials;
  }
  if (s.seeds == 1) {
    const auto& r = reps[0];
    s.t_air = r.t_air_mean;
    s.t_air_pm = r.t_air_sd;
    s.t_under = r.t_under_mean;
    s.t_under_pm = r.t_under_sd;
  } else {
    s.t_air = mean(ta, NAN);
    s.t_air_pm = ci95(ta);
    s.t_under = mean(tu, NAN);
    s.t_under_pm = ci95(tu);
    s.success_pm = ci95(su);
  }
  s.success = mean(su, NAN);  // a single seed's own value, exactly
  return s;
}

void write_header(std::ostringstream& md, const EvalFiles& e) {
  const auto& non_spec = e.non_spec;
  md << "# Table II reproduction\n\n";
  md << "Mean ± std over the trials of each evaluation (failed trials included), success in %. "
        "With several training seeds, each cell is the mean over seeds ± the 95 % confidence "
        "interval of that mean (Student t), and `seeds` gives their number. Paper values: docs/model.md §7.\n\n";
  if (!non_spec.empty()) {
    md << "**Not the docs/model.md §5 protocol:** " << non_spec.size()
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
}

}  // namespace

std::string fmt(const char* f, double a, double b) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

Table2Text format_table2(const EvalFiles& e) {
  std::ostringstream md, csv;
  write_header(md, e);
  md << "| env | test | t_air (s) | t_under (s) | success (%) | paper t_air | paper t_under | paper success | Δ success | seeds | trials |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "env,test,method,t_air_mean,t_air_std,t_under_mean,t_under_std,success_pct,success_ci95,seeds,trials,"
         "paper_t_air_mean,paper_t_air_std,paper_t_under_mean,paper_t_under_std,paper_success_pct,success_diff\n";
  for (const PaperRow& p : kPaperTable2) {
    auto it = e.rows.find({p.env, p.direction, p.method});
    const std::string test = std::string(p.direction) + "-" + p.method;
    std::string cell_air = "—", cell_under = "—", cell_success = "—", diff = "—", diff_csv;
    std::string csv_vals = ",,,,,,0,0";
    RowSummary s;
    if (it != e.rows.end()) {
      s = aggregate(it->second);
      cell_air = fmt("%.2f ± %.2f", s.t_air, s.t_air_pm);
      cell_under = fmt("%.2f ± %.2f", s.t_under, s.t_under_pm);
      std::string counts = ",";
      counts += std::to_string(s.seeds);
      counts += ",";
      counts += std::to_string(s.trials);
      if (s.seeds == 1) {
        cell_success = fmt("%.0f", s.success);
        csv_vals = fmt("%.4f,%.4f", s.t_air, s.t_air_pm) + "," + fmt("%.4f,%.4f", s.t_under, s.t_under_pm) + "," +
                   fmt("%.2f", s.success) + "," + counts;
      } else {
        cell_success = fmt("%.1f ± %.1f", s.success, s.success_pm);
        csv_vals = fmt("%.4f,%.4f", s.t_air, s.t_air_pm) + "," + fmt("%.4f,%.4f", s.t_under, s.t_under_pm) + "," +
                   fmt("%.2f,%.2f", s.success, s.success_pm) + counts;
      }
      diff = fmt("%+.0f", s.success - p.success);
      if (std::isfinite(s.success)) diff_csv = fmt("%.2f", s.success - p.success);
    }
    md << "| " << p.env << " | " << test << " | " << cell_air << " | " << cell_under << " | " << cell_success << " | "
       << fmt("%.2f ± %.2f", p.t_air, p.t_air_sd) << " | " << fmt("%.2f ± %.2f", p.t_under, p.t_under_sd) << " | "
       << fmt("%.0f", p.success) << " | " << diff << " | " << s.seeds << " | " << s.trials << " |\n";
    csv << p.env << "," << p.direction << "," << p.method << "," << csv_vals << "," << fmt("%.2f,%.2f", p.t_air, p.t_air_sd)
        << "," << fmt("%.2f,%.2f", p.t_under, p.t_under_sd) << "," << fmt("%.0f", p.success) << "," << diff_csv << "\n";
  }

  // Every evaluation file on its own (each training seed of a row, and the LEE rows).
  std::ostringstream per_md, per_csv;
  per_csv << "env,test,method,file,trials,t_air_mean,t_air_std,t_under_mean,t_under_std,success_pct,policy\n";
  for (const auto& [key, reps] : e.rows) {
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

  return {md.str(), csv.str(), per_csv.str()};
}

}  // namespace huauv
