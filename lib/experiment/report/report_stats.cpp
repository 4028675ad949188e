// `huauv report`, step 2: the few-seed statistics of each row and of each pair of methods on a
// row (lib/common/fewseed_stats, docs/statistics.md "How huauv report uses them").
#include <algorithm>
#include <cmath>
#include <set>

#include "experiment/report/report.hpp"

namespace huauv {

namespace {

const PaperRow* paper_row(const RowKey& k) {
  for (const PaperRow& p : kPaperTable2)
    if (k.env() == std::to_string(p.env) && k.direction == p.direction && k.method == p.method) return &p;
  return nullptr;
}

// Seeds in a fixed order, whatever order the files or CSV lines came in, so that the bootstrap
// (whose draws index into the values) gives the same interval: numbers numerically, then text.
bool seed_order(const Replicate& a, const Replicate& b) {
  const std::string sa = a.seed_label(), sb = b.seed_label();
  auto number = [](const std::string& s) { return !s.empty() && s.size() < 19 && std::all_of(s.begin(), s.end(), ::isdigit); };
  const bool na = number(sa), nb = number(sb);
  if (na != nb) return na;
  if (na) return std::stoll(sa) < std::stoll(sb);
  return sa < sb;
}

// Summary over the finite values only (a time is NaN when a CSV has no time columns).
stats::SeedSummary summary_of(const std::vector<double>& v) {
  std::vector<double> x;
  for (double a : v)
    if (std::isfinite(a)) x.push_back(a);
  if (x.empty()) return {};
  return stats::summarize_seeds(x);
}

RowStats row_stats(const RowKey& key, const std::vector<Replicate>& in) {
  RowStats r;
  r.key = key;
  r.paper = paper_row(key);
  r.reps = in;
  std::stable_sort(r.reps.begin(), r.reps.end(), seed_order);
  std::vector<double> su, ta, tu;
  for (const auto& rep : r.reps) {
    su.push_back(rep.success);
    ta.push_back(rep.t_air_mean);
    tu.push_back(rep.t_under_mean);
    const stats::Interval w = stats::wilson_interval(rep.successes, rep.trials);
    r.wilson.push_back({100.0 * w.lo, 100.0 * w.hi});
  }
  r.success = stats::summarize_seeds(su);
  r.t_air = summary_of(ta);
  r.t_under = summary_of(tu);
  if (r.success.iqm_ci) {
    r.estimate = *r.success.iqm;
    r.interval = *r.success.iqm_ci;
    r.interval_kind = "IQM";
  } else if (r.success.mean_ci) {
    r.estimate = r.success.mean;
    r.interval = *r.success.mean_ci;
    r.interval_kind = "mean";
  } else {
    r.estimate = r.success.mean;
    r.interval = r.wilson[0];
    r.interval_kind = "Wilson";
  }
  if (r.paper) {
    r.paper_inside = r.interval.contains(r.paper->success);
    r.paper_in_every_wilson =
        std::all_of(r.wilson.begin(), r.wilson.end(), [&](const stats::Interval& w) { return w.contains(r.paper->success); });
  }
  return r;
}

}  // namespace

ReportStats compute_report_stats(const EvalFiles& e) {
  ReportStats s;
  std::set<RowKey> done;
  // Table II's order, each paper row followed by its variants; then every other row.
  for (const PaperRow& p : kPaperTable2) {
    bool any = false;
    for (const auto& [key, reps] : e.rows)
      if (paper_row(key) == &p) {
        s.rows.push_back(row_stats(key, reps));
        done.insert(key);
        any = true;
      }
    if (!any) s.paper_missing.push_back(&p);
  }
  for (const auto& [key, reps] : e.rows)
    if (!done.count(key)) s.rows.push_back(row_stats(key, reps));
  // Every pair of rows on one (scenario, test), in the order above.
  for (std::size_t i = 0; i < s.rows.size(); ++i)
    for (std::size_t j = i + 1; j < s.rows.size(); ++j) {
      const RowStats &a = s.rows[i], &b = s.rows[j];
      if (a.key.scenario != b.key.scenario || a.key.direction != b.key.direction) continue;
      std::vector<double> x, y;
      for (const auto& r : a.reps) x.push_back(r.success);
      for (const auto& r : b.reps) y.push_back(r.success);
      Improvement im;
      im.scenario = a.key.scenario;
      im.direction = a.key.direction;
      im.x = a.key.label();
      im.y = b.key.label();
      im.nx = x.size();
      im.ny = y.size();
      im.p = stats::probability_of_improvement(x, y);
      im.ci = stats::bootstrap_improvement_interval(x, y);
      s.improvements.push_back(im);
    }
  // The pairs grouped by (scenario, test) in the rows' order.
  std::vector<std::pair<std::string, std::string>> order;
  for (const auto& r : s.rows)
    if (std::find(order.begin(), order.end(), std::make_pair(r.key.scenario, r.key.direction)) == order.end())
      order.emplace_back(r.key.scenario, r.key.direction);
  std::stable_sort(s.improvements.begin(), s.improvements.end(), [&](const Improvement& a, const Improvement& b) {
    return std::find(order.begin(), order.end(), std::make_pair(a.scenario, a.direction)) <
           std::find(order.begin(), order.end(), std::make_pair(b.scenario, b.direction));
  });
  return s;
}

}  // namespace huauv
