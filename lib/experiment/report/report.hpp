// `huauv report` in four steps: read the replicates, from eval files or from published per-seed
// CSVs (report_read.cpp); the few-seed statistics of each row (report_stats.cpp, over
// lib/common/fewseed_stats, docs/statistics.md); format the tables (report_table.cpp); then add
// the provenance block and write the files (report.cpp). Internal to lib/experiment; the command
// is in commands.hpp.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/fewseed_stats.hpp"
#include "experiment/report/paper_table2.hpp"

namespace huauv {

// One evaluation: one replicate (training seed) of its row.
struct Replicate {
  std::string file;    // the eval file's name (the CSV's `file` column)
  std::string source;  // where it was read: the HDF5 path, or "CSV:line"
  std::string seed;    // training seed, empty when unknown (report_read.cpp says where it comes from)
  double t_air_mean = 0, t_air_sd = 0, t_under_mean = 0, t_under_sd = 0, success = 0;  // s, s, s, s, %
  int trials = 0, successes = 0;
  bool complete = true;
  std::string policy;  // the eval file's `policy` attribute (files older than it: deterministic)
  bool from_csv = false;
  // The seed, or the file name without extension where the training seed is unknown.
  std::string seed_label() const;
};

// A row: (scenario, test direction, method) and, when the files of one such triple differ in
// their configs, the variant: the differing keys, e.g. "critic_loss=mse" (empty for Table II).
struct RowKey {
  std::string scenario;   // "env1", "env2", or a scenario's name
  std::string direction;  // "Air-Water" / "Water-Air" (or the named test flown)
  std::string method;     // "DDPG", "SAC", "TD3", "LEE"
  std::string variant;
  auto operator<=>(const RowKey&) const = default;
  // "SAC" or "SAC critic_loss=mse": the `method` column of the CSVs.
  std::string label() const { return variant.empty() ? method : method + " " + variant; }
  // "1" for env1, "2" for env2, else the scenario name: the `env` column.
  std::string env() const;
};

struct EvalFiles {
  std::vector<std::string> files;      // every HDF5 eval file read, sorted
  std::vector<std::string> csv_files;  // every per-seed CSV read, in order
  std::map<RowKey, std::vector<Replicate>> rows;
  std::map<std::string, std::string> configs;                 // file name -> resolved config
  std::vector<std::pair<std::string, std::string>> non_spec;  // (file, policy) outside docs/model.md §5
};

// Reads EVAL_DIR/*.h5; files that are not huauv evals are skipped. Rows are split by variant.
EvalFiles read_eval_files(const std::filesystem::path& eval_dir);
// Adds the lines of a per-seed CSV (the columns of table2_seeds.csv) to `e`. Throws UsageError
// naming file, line and column on bad input.
void read_seeds_csv(const std::filesystem::path& csv, EvalFiles& e);
// Refuses (UsageError) a row with two replicates of one seed label, naming both sources.
void check_duplicate_seeds(const EvalFiles& e);

// The variant label of each config among configs of one (scenario, test, method): the keys in
// which they differ, ignoring the per-evaluation and per-replicate keys (the seed, the test
// pose, the trial count, the `compute` section, output-only options). Labels are
// "key=value ...", keys by their last component where that is unambiguous. Exposed for tests.
std::vector<std::string> variant_labels(const std::vector<std::string>& config_yamls);

// The provenance row of one training run: RUN_DIR/train/NAME/train.h5's attributes and the last
// of its per-episode counters. Throws where the file cannot be read (the report then prints the
// run as unreadable).
struct TrainRunSummary {
  std::string method, scenario, git_commit;
  std::size_t episodes = 0;
  long long env_steps = 0, updates = 0;
  double wall_time = 0;  // s
  long long complete = 0;
};
TrainRunSummary read_train_summary(const std::filesystem::path& train_h5);

// Measured causes for rows whose paper value lies outside our interval (--causes FILE):
// (env column, test, method label) -> Markdown text.
using Causes = std::map<std::tuple<std::string, std::string, std::string>, std::string>;
Causes read_causes_csv(const std::filesystem::path& csv);

// The statistics of one row (report_stats.cpp).
struct RowStats {
  RowKey key;
  const PaperRow* paper = nullptr;
  std::vector<Replicate> reps;  // ordered by seed (numbers numerically), the bootstrap's input order
  stats::SeedSummary success, t_air, t_under;
  std::vector<stats::Interval> wilson;  // per replicate, in %
  // The interval held against the paper: the IQM's bootstrap interval from 4 seeds up, the
  // mean's below, the Wilson interval of the one evaluation for a single seed.
  double estimate = 0;
  stats::Interval interval;
  std::string interval_kind;  // "IQM", "mean", "Wilson"
  std::optional<bool> paper_inside;
  bool paper_in_every_wilson = false;
};

struct Improvement {
  std::string scenario, direction, x, y;  // labels
  std::size_t nx = 0, ny = 0;
  double p = 0;
  stats::Interval ci;
};

struct ReportStats {
  std::vector<RowStats> rows;  // Table II's order first, then the other rows in key order
  std::vector<const PaperRow*> paper_missing;  // Table II rows without any replicate
  std::vector<Improvement> improvements;       // every pair of rows of one (scenario, test)
};

ReportStats compute_report_stats(const EvalFiles& e);

struct Table2Text {
  std::string md, csv, seeds_csv, per_seed_csv, improvement_csv;
};
// The headline table, the verdicts, the probability of improvement and each row's seeds
// (Markdown), Table II (CSV), every eval file (CSV), every seed (CSV for scripts/publish/plot_seeds.py)
// and every pair (CSV).
Table2Text format_table2(const EvalFiles& e, const ReportStats& s, const Causes& causes);

std::string fmt(const char* f, double a, double b = 0);
// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s);

}  // namespace huauv
