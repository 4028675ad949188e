// `huauv report`, step 3: the tables. The headline table of success over training seeds with
// our interval and the paper's value, the times, the verdicts, the probability of improvement
// and every seed of every row (Markdown); Table II (table2.csv, its first 17 columns as before);
// every eval file (table2_seeds.csv); every seed (table2_per_seed.csv, the input of
// scripts/publish/plot_seeds.py); every pair (table2_improvement.csv).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/stats.hpp"
#include "experiment/report/paper_table2.hpp"
#include "experiment/report/report.hpp"

namespace huauv {

namespace {

// Half-width of the 95 % confidence interval of a mean over k replicates (Student t): the
// success_ci95 column of table2.csv, kept for readers of that format.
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

// The first columns of a table2.csv line, as before the few-seed statistics: a single
// replicate's mean ± std over its trials, or over several seeds the mean of the replicates ±
// the Student-t half-width.
std::string legacy_csv_values(const std::vector<Replicate>& reps) {
  std::vector<double> ta, tu, su;
  int trials = 0;
  for (const auto& r : reps) {
    ta.push_back(r.t_air_mean);
    tu.push_back(r.t_under_mean);
    su.push_back(r.success);
    trials += r.trials;
  }
  const std::string counts = std::to_string(reps.size()) + "," + std::to_string(trials);
  if (reps.size() == 1) {
    const auto& r = reps[0];
    return fmt("%.4f,%.4f", r.t_air_mean, r.t_air_sd) + "," + fmt("%.4f,%.4f", r.t_under_mean, r.t_under_sd) + "," +
           fmt("%.2f", r.success) + ",," + counts;
  }
  return fmt("%.4f,%.4f", mean(ta, NAN), ci95(ta)) + "," + fmt("%.4f,%.4f", mean(tu, NAN), ci95(tu)) + "," +
         fmt("%.2f,%.2f", mean(su, NAN), ci95(su)) + "," + counts;
}

std::string num(double v, const char* f = "%.1f") { return std::isfinite(v) ? fmt(f, v) : ""; }
std::string interval(const stats::Interval& i, const char* f = "%.1f") {
  return "[" + fmt(f, i.lo) + ", " + fmt(f, i.hi) + "]";
}

std::string seed_values(const RowStats& r, const char* sep, bool with_seed) {
  std::string s;
  for (std::size_t i = 0; i < r.reps.size(); ++i) {
    if (i) s += sep;
    if (with_seed && !r.reps[i].seed.empty()) s += r.reps[i].seed + ": ";
    s += fmt("%.0f", r.reps[i].success);
  }
  return s;
}

// What the interval is, in a few words.
std::string interval_kind_text(const RowStats& r) {
  const std::size_t n = r.reps.size();
  if (r.interval_kind == "Wilson")
    return "Wilson interval of the one evaluation's " + std::to_string(r.reps[0].trials) + " trials" +
           (r.reps[0].seed.empty() ? "" : "; one training seed, so it holds none of the seed-to-seed spread");
  std::string s = "bootstrap interval of the " + r.interval_kind + " over " + std::to_string(n) + " seeds";
  switch (r.success.seed_count) {
    case stats::SeedCount::kTooFew: return s + ", too few for it to mean much";
    case stats::SeedCount::kFew: return s + ", few, so it covers less than its nominal 95 %";
    case stats::SeedCount::kEnough: break;
  }
  return s;
}

std::string headline_interval(const RowStats& r) {
  std::string flag = r.interval_kind;
  if (r.interval_kind == "Wilson" && !r.reps[0].seed.empty()) flag += ", one seed";
  if (r.interval_kind != "Wilson" && r.success.seed_count == stats::SeedCount::kTooFew) flag += ", too few seeds";
  if (r.success.seed_count == stats::SeedCount::kFew) flag += ", few seeds";
  return interval(r.interval) + " " + flag;
}

std::string row_name(const RowKey& k) { return "env " + k.env() + " " + k.direction + " " + k.label(); }

std::string time_cell(const stats::SeedSummary& s) {
  if (s.n == 0) return "—";
  std::string c = fmt("%.2f", s.mean);
  if (s.mean_ci) c += " " + interval(*s.mean_ci, "%.2f");
  return c;
}

std::string time_seeds(const RowStats& r, bool air) {
  std::string s;
  for (std::size_t i = 0; i < r.reps.size(); ++i) {
    const double v = air ? r.reps[i].t_air_mean : r.reps[i].t_under_mean;
    s += (i ? " / " : "") + (std::isfinite(v) ? fmt("%.2f", v) : std::string("—"));
  }
  return s;
}

void write_header(std::ostringstream& md, const EvalFiles& e) {
  const auto& non_spec = e.non_spec;
  md << "# Table II reproduction\n\n";
  md << "Each row is one (env, test, method) of the paper's Table II, or of a sweep's variant of it; its value "
        "is the success rate (%) of each training seed's agent over one evaluation (100 trials in Table II, seeds "
        "1000–1099, failed trials included). Our interval is the 95 % percentile bootstrap interval over seeds "
        "(50 000 resamples, resampling seed 0) of the interquartile mean (IQM) from 4 seeds up, and of the mean "
        "below 4 seeds, where it means little; for a single evaluation, the 95 % Wilson interval of its trials. "
        "Paper values: docs/model.md §7. Definitions and how to read the table: docs/statistics.md.\n\n";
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

std::string verdict(const RowStats& r, const Causes& causes) {
  const PaperRow& p = *r.paper;
  std::string s = "**" + row_name(r.key) + "**: the paper's " + fmt("%.0f", p.success) + " % lies ";
  if (*r.paper_inside) return s + "inside our interval " + interval(r.interval) + " (" + interval_kind_text(r) + ").";
  s += "**outside** our interval " + interval(r.interval) + " (" + interval_kind_text(r) + "; " + r.interval_kind + " " +
       fmt("%.1f", r.estimate) + " %).";
  if (r.reps.size() > 1 && r.paper_in_every_wilson)
    s += " It lies inside the 95 % Wilson interval of every seed's evaluation, so the gap is within the "
         "trial-to-trial noise of one evaluation.";
  const auto c = causes.find({r.key.env(), r.key.direction, r.key.label()});
  if (c != causes.end())
    s += " Measured cause: " + c->second;
  else if (!(r.reps.size() > 1 && r.paper_in_every_wilson))
    s += " Unexplained: no measured cause is recorded for this row.";
  return s;
}

}  // namespace

std::string fmt(const char* f, double a, double b) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

Table2Text format_table2(const EvalFiles& e, const ReportStats& st, const Causes& causes) {
  std::ostringstream md, csv;
  write_header(md, e);

  // --- headline: success
  md << "## Success over training seeds\n\n";
  md << "| env | test | method | seeds | success per seed (%) | mean | IQM | our 95 % interval | paper | paper inside |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RowStats& r : st.rows) {
    md << "| " << r.key.env() << " | " << r.key.direction << " | " << r.key.label() << " | " << r.reps.size() << " | "
       << seed_values(r, ", ", true) << " | " << fmt("%.1f", r.success.mean) << " | "
       << (r.success.iqm ? fmt("%.1f", *r.success.iqm) : "—") << " | " << headline_interval(r) << " | "
       << (r.paper ? fmt("%.0f", r.paper->success) : "—") << " | "
       << (r.paper_inside ? (*r.paper_inside ? "yes" : "**no**") : "—") << " |\n";
  }
  if (!st.paper_missing.empty()) {
    md << "\nTable II rows without an evaluation here:";
    for (std::size_t i = 0; i < st.paper_missing.size(); ++i)
      md << (i ? ", " : " ") << "env " << st.paper_missing[i]->env << " " << st.paper_missing[i]->direction << " "
         << st.paper_missing[i]->method;
    md << ".\n";
  }

  // --- times
  md << "\n## Times\n\nEach seed's mean over its trials (failed trials included; seeds in the order above), "
        "the mean over seeds with its 95 % bootstrap interval, and the paper's mean ± std over trials. "
        "The paper's LEE times point to a slower vehicle (docs/findings.md, \"Lee baseline\"), so only "
        "success is held against the paper.\n\n";
  md << "| env | test | method | t_air per seed (s) | t_air mean | paper t_air | t_under per seed (s) | t_under mean | paper t_under |\n";
  md << "|---|---|---|---|---|---|---|---|---|\n";
  for (const RowStats& r : st.rows) {
    md << "| " << r.key.env() << " | " << r.key.direction << " | " << r.key.label() << " | " << time_seeds(r, true)
       << " | " << time_cell(r.t_air) << " | " << (r.paper ? fmt("%.2f ± %.2f", r.paper->t_air, r.paper->t_air_sd) : "—")
       << " | " << time_seeds(r, false) << " | " << time_cell(r.t_under) << " | "
       << (r.paper ? fmt("%.2f ± %.2f", r.paper->t_under, r.paper->t_under_sd) : "—") << " |\n";
  }

  // --- verdicts
  md << "\n## The paper's values against our intervals\n\n";
  int outside = 0;
  for (const RowStats& r : st.rows)
    if (r.paper) {
      md << "- " << verdict(r, causes) << "\n";
      outside += !*r.paper_inside;
    }
  md << "\n" << outside << " row(s) with the paper's value outside our interval.\n";

  // --- probability of improvement
  if (!st.improvements.empty()) {
    md << "\n## Probability of improvement\n\n"
          "P(X > Y): the chance that a seed of X scores higher than a seed of Y on the same test, ties counted "
          "half (rliable's probability of improvement, the Mann–Whitney U over n m); its 95 % bootstrap "
          "interval resamples each method's seeds on their own.\n\n";
    md << "| env | test | X | Y | seeds X / Y | P(X > Y) | 95 % interval |\n|---|---|---|---|---|---|---|\n";
    for (const auto& im : st.improvements)
      md << "| " << RowKey{im.scenario, "", "", ""}.env() << " | " << im.direction << " | " << im.x << " | " << im.y
         << " | " << im.nx << " / " << im.ny << " | " << fmt("%.2f", im.p) << " | " << interval(im.ci, "%.2f") << " |\n";
  }

  // --- every seed
  md << "\n## Every seed of every row\n\nEach evaluation's success with the 95 % Wilson interval of its trials "
        "(trial-to-trial noise of one trained agent), and its mean ± std over trials.\n";
  for (const RowStats& r : st.rows) {
    md << "\n### " << row_name(r.key) << "\n\n";
    md << "| seed | file | trials | successes | success (%) | Wilson 95 % (%) | t_air (s) | t_under (s) | policy |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < r.reps.size(); ++i) {
      const Replicate& p = r.reps[i];
      md << "| " << (p.seed.empty() ? "—" : p.seed) << " | `" << p.file << "` | " << p.trials << " | " << p.successes
         << " | " << fmt("%.0f", p.success) << " | " << interval(r.wilson[i]) << " | "
         << (std::isfinite(p.t_air_mean) ? fmt("%.2f ± %.2f", p.t_air_mean, p.t_air_sd) : "—") << " | "
         << (std::isfinite(p.t_under_mean) ? fmt("%.2f ± %.2f", p.t_under_mean, p.t_under_sd) : "—") << " | "
         << (p.policy.empty() ? "—" : p.policy) << " |\n";
    }
    md << "\nMean " << fmt("%.1f", r.success.mean) << " %";
    if (r.success.mean_ci) md << ", bootstrap interval " << interval(*r.success.mean_ci);
    if (r.success.iqm) md << "; IQM " << fmt("%.1f", *r.success.iqm) << " %, bootstrap interval " << interval(*r.success.iqm_ci);
    md << ". " << r.success.note << ".\n";
  }

  // --- table2.csv: the columns before the few-seed statistics, then theirs.
  csv << "env,test,method,t_air_mean,t_air_std,t_under_mean,t_under_std,success_pct,success_ci95,seeds,trials,"
         "paper_t_air_mean,paper_t_air_std,paper_t_under_mean,paper_t_under_std,paper_success_pct,success_diff,"
         "variant,seed_values,success_mean,success_iqm,interval_kind,ci_lo,ci_hi,paper_inside,mean_ci_lo,mean_ci_hi,"
         "iqm_ci_lo,iqm_ci_hi,seed_count_note\n";
  auto paper_cols = [](const PaperRow* p) {
    if (!p) return std::string(",,,,");
    return fmt("%.2f,%.2f", p->t_air, p->t_air_sd) + "," + fmt("%.2f,%.2f", p->t_under, p->t_under_sd) + "," +
           fmt("%.0f", p->success);
  };
  auto csv_row = [&](const RowStats& r) {
    const auto& s = r.success;
    csv << r.key.env() << "," << csv_field(r.key.direction) << "," << csv_field(r.key.label()) << ","
        << legacy_csv_values(r.reps) << "," << paper_cols(r.paper) << ","
        << (r.paper ? fmt("%.2f", s.mean - r.paper->success) : "") << "," << csv_field(r.key.variant) << ","
        << seed_values(r, ";", false) << "," << fmt("%.4f", s.mean) << "," << (s.iqm ? fmt("%.4f", *s.iqm) : "") << ","
        << r.interval_kind << "," << fmt("%.4f,%.4f", r.interval.lo, r.interval.hi) << ","
        << (r.paper_inside ? (*r.paper_inside ? "1" : "0") : "") << ","
        << (s.mean_ci ? fmt("%.4f,%.4f", s.mean_ci->lo, s.mean_ci->hi) : ",") << ","
        << (s.iqm_ci ? fmt("%.4f,%.4f", s.iqm_ci->lo, s.iqm_ci->hi) : ",") << "," << csv_field(s.note) << "\n";
  };
  for (const PaperRow& p : kPaperTable2) {
    bool any = false;
    for (const RowStats& r : st.rows)
      if (r.paper == &p) {
        csv_row(r);
        any = true;
      }
    if (!any)
      csv << p.env << "," << p.direction << "," << p.method << ",,,,,,,0,0," << paper_cols(&p) << ",,,,,,,,,,,,,,\n";
  }
  for (const RowStats& r : st.rows)
    if (!r.paper) csv_row(r);

  // --- table2_seeds.csv: every eval file read here (not the lines of input CSVs).
  std::ostringstream seeds;
  seeds << "env,test,method,file,trials,t_air_mean,t_air_std,t_under_mean,t_under_std,success_pct,policy\n";
  for (const auto& [key, reps] : e.rows)
    for (const auto& r : reps)
      if (!r.from_csv)
        seeds << key.env() << "," << csv_field(key.direction) << "," << csv_field(key.label()) << "," << csv_field(r.file)
              << "," << r.trials << "," << fmt("%.4f,%.4f", r.t_air_mean, r.t_air_sd) << ","
              << fmt("%.4f,%.4f", r.t_under_mean, r.t_under_sd) << "," << fmt("%.2f", r.success) << "," << r.policy << "\n";

  // --- table2_per_seed.csv: scripts/publish/plot_seeds.py's columns first.
  std::ostringstream per;
  per << "row,method,seed,value,paper,ci_lo,ci_hi,estimate,interval_kind,env,test,variant,file,trials,successes,"
         "wilson_lo,wilson_hi,t_air_mean,t_under_mean\n";
  for (const RowStats& r : st.rows)
    for (std::size_t i = 0; i < r.reps.size(); ++i) {
      const Replicate& p = r.reps[i];
      per << csv_field("env " + r.key.env() + " " + r.key.direction) << "," << csv_field(r.key.label()) << ","
          << csv_field(p.seed_label()) << "," << fmt("%.2f", p.success) << ","
          << (r.paper ? fmt("%.0f", r.paper->success) : "") << "," << fmt("%.4f,%.4f", r.interval.lo, r.interval.hi) << ","
          << fmt("%.4f", r.estimate) << "," << r.interval_kind << "," << csv_field(r.key.env()) << ","
          << csv_field(r.key.direction) << "," << csv_field(r.key.variant) << "," << csv_field(p.file) << "," << p.trials
          << "," << p.successes << "," << fmt("%.4f,%.4f", r.wilson[i].lo, r.wilson[i].hi) << ","
          << num(p.t_air_mean, "%.4f") << "," << num(p.t_under_mean, "%.4f") << "\n";
    }

  // --- table2_improvement.csv
  std::ostringstream imp;
  imp << "env,test,method_x,method_y,seeds_x,seeds_y,p_improvement,ci_lo,ci_hi\n";
  for (const auto& im : st.improvements)
    imp << csv_field(RowKey{im.scenario, "", "", ""}.env()) << "," << csv_field(im.direction) << "," << csv_field(im.x)
        << "," << csv_field(im.y) << "," << im.nx << "," << im.ny << "," << fmt("%.6f", im.p) << ","
        << fmt("%.6f,%.6f", im.ci.lo, im.ci.hi) << "\n";

  return {md.str(), csv.str(), seeds.str(), per.str(), imp.str()};
}

}  // namespace huauv
