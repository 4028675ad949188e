// `huauv report RUN_DIR` in three steps: read the eval files (report_read.cpp), aggregate and
// format Table II and the per-seed table (report_table.cpp), then add the provenance block and
// write the files (report.cpp). Internal to lib/experiment; the command is in commands.hpp.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace huauv {

// One evaluation file: one replicate (training seed) of its Table II row.
struct Replicate {
  std::string file;
  double t_air_mean, t_air_sd, t_under_mean, t_under_sd, success;
  int trials;
  bool complete;
  std::string policy;  // the eval file's `policy` attribute (files older than it: deterministic)
};

using RowKey = std::tuple<int, std::string, std::string>;  // env, direction, method label

struct EvalFiles {
  std::vector<std::string> files;  // every RUN_DIR/eval/*.h5, sorted
  std::map<RowKey, std::vector<Replicate>> rows;
  std::map<std::string, std::string> configs;                 // file name -> resolved config
  std::vector<std::pair<std::string, std::string>> non_spec;  // (file, policy) outside docs/model.md §5
};

// Reads RUN_DIR/eval/*.h5; files that are not huauv evals of env1/env2 are skipped.
EvalFiles read_eval_files(const std::filesystem::path& eval_dir);

struct Table2Text {
  std::string md, csv, seeds_csv;
};
// Table II beside the paper's values (Markdown and CSV) and every file on its own (CSV, and a
// Markdown section when a row has several seeds).
Table2Text format_table2(const EvalFiles& e);

std::string fmt(const char* f, double a, double b = 0);

}  // namespace huauv
