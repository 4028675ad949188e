// `huauv report [RUN_DIR] [--seeds-csv F ...] [--out DIR] [--causes F]`: Table II from the eval
// HDF5 files of a run directory and/or from published per-seed CSVs, with the few-seed
// statistics of docs/statistics.md, beside the paper's values (docs/model.md §7), plus a
// provenance block. Files: RUN_DIR/eval/*.h5 (any name; each file is one replicate of its
// (env, direction, method, variant) row), RUN_DIR/train/*/train.h5. Reading: report_read.cpp;
// statistics: report_stats.cpp; formatting: report_table.cpp; here the provenance and the files.
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/report/report.hpp"
#include "experiment/version.hpp"
#include "io/atomic_file.hpp"
#include "io/h5_output.hpp"

namespace huauv {

namespace fs = std::filesystem;

namespace {

std::string machine_description() {
  std::string model = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores, host " + this_host();
}

// Commits, machine, training lengths and wall times, the configs.
std::string provenance(const fs::path& dir, const EvalFiles& evals) {
  const auto& files = evals.files;
  const auto& configs = evals.configs;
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
        const TrainRunSummary t = read_train_summary(rd / "train.h5");
        prov << "| " << rd.filename().string() << " | " << t.method << " | " << t.scenario << " | " << t.episodes << " | "
             << t.env_steps << " | " << t.updates << " | " << fmt("%.0f", t.wall_time) << " | " << t.complete << " | "
             << t.git_commit << " |\n";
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
  return prov.str();
}

}  // namespace

int run_report_command(const std::string& run_dir, std::ostream& out) {
  ReportCommand cmd;
  cmd.run_dir = run_dir;
  return run_report_command(cmd, out);
}

int run_report_command(const ReportCommand& cmd, std::ostream& out) {
  if (cmd.run_dir.empty() && cmd.seeds_csv.empty()) throw UsageError("report: give RUN_DIR or --seeds-csv FILE");
  if (cmd.run_dir.empty() && cmd.out_dir.empty()) throw UsageError("report: --out DIR is needed with --seeds-csv and no RUN_DIR");
  const fs::path dir = cmd.out_dir.empty() ? fs::path(cmd.run_dir) : fs::path(cmd.out_dir);
  EvalFiles evals;
  if (!cmd.run_dir.empty()) {
    const fs::path eval_dir = fs::path(cmd.run_dir) / "eval";
    if (!fs::is_directory(eval_dir)) throw UsageError(cmd.run_dir + ": no eval/ directory with HDF5 files to report");
    evals = read_eval_files(eval_dir);
  }
  for (const auto& f : cmd.seeds_csv) {
    if (!fs::is_regular_file(f)) throw UsageError("--seeds-csv " + f + ": no such file");
    read_seeds_csv(f, evals);
  }
  if (!cmd.causes.empty() && !fs::is_regular_file(cmd.causes))
    throw UsageError("--causes " + cmd.causes + ": no such file");
  check_duplicate_seeds(evals);
  const Causes causes = cmd.causes.empty() ? Causes{} : read_causes_csv(cmd.causes);
  if (!fs::is_directory(dir)) throw UsageError("--out " + dir.string() + ": not a directory");

  const ReportStats st = compute_report_stats(evals);
  const Table2Text t = format_table2(evals, st, causes);
  const bool with_h5 = !evals.files.empty();
  const std::string prov = with_h5 ? provenance(fs::path(cmd.run_dir), evals) : "";
  std::string inputs;
  if (!evals.csv_files.empty()) {
    inputs = "## Inputs\n\nPer-seed CSVs (one line per evaluation file):";
    for (const auto& f : evals.csv_files) inputs += " `" + f + "`";
    inputs += ". Their evaluation files' commits, machine and configs are not in them: the report that read "
              "those files wrote them to the provenance.md beside its table2_seeds.csv.\n";
  }
  // Each file is replaced atomically: a failure (a full disk) leaves the earlier one intact.
  std::vector<std::pair<fs::path, std::string>> outputs = {
      {dir / "table2.md", t.md + (inputs.empty() ? "" : "\n" + inputs) + (prov.empty() ? "" : "\n" + prov)},
      {dir / "table2.csv", t.csv},
      {dir / "table2_per_seed.csv", t.per_seed_csv},
      {dir / "table2_improvement.csv", t.improvement_csv}};
  // The per-file table and the provenance come from eval files only, so a report of published
  // CSVs does not replace them (nor its own input).
  if (with_h5) {
    outputs.emplace_back(dir / "table2_seeds.csv", t.seeds_csv);
    outputs.emplace_back(dir / "provenance.md", prov);
  }
  for (const auto& [path, text] : outputs)
    for (const auto& in : cmd.seeds_csv) {
      std::error_code ec;
      if (fs::exists(path) && fs::equivalent(path, in, ec))
        throw UsageError("--seeds-csv " + in + ": is also an output of this report (" + path.string() + ")");
    }
  for (const auto& [path, text] : outputs) io::write_file_atomic(path.string(), text);
  out << t.md;
  out << "wrote";
  for (std::size_t i = 0; i < outputs.size(); ++i) out << (i ? ", " : " ") << outputs[i].first.string();
  out << "\n";
  return 0;
}

}  // namespace huauv
