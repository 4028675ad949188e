// `huauv report RUN_DIR`: Table II from the eval HDF5 files of a run directory, beside the
// paper's values (docs/model.md §7), plus a provenance block. Files: RUN_DIR/eval/*.h5 (any name; each
// file is one replicate of its (env, direction, method) row), RUN_DIR/train/*/train.h5.
// Reading: report_read.cpp; aggregating and formatting: report_table.cpp; here the provenance
// and the files.
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/report.hpp"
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
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return model + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores, host " + host;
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
  return prov.str();
}

}  // namespace

int run_report_command(const std::string& run_dir, std::ostream& out) {
  const fs::path dir(run_dir);
  const fs::path eval_dir = dir / "eval";
  if (!fs::is_directory(eval_dir)) throw UsageError(run_dir + ": no eval/ directory with HDF5 files to report");
  const EvalFiles evals = read_eval_files(eval_dir);
  const Table2Text t = format_table2(evals);
  const std::string prov = provenance(dir, evals);
  // Each file is replaced atomically: a failure (a full disk) leaves the earlier one intact.
  const std::pair<fs::path, std::string> outputs[] = {{dir / "table2.md", t.md + "\n" + prov},
                                                      {dir / "table2.csv", t.csv},
                                                      {dir / "table2_seeds.csv", t.seeds_csv},
                                                      {dir / "provenance.md", prov}};
  for (const auto& [path, text] : outputs) io::write_file_atomic(path.string(), text);
  out << t.md;
  out << "wrote " << (dir / "table2.md").string() << ", " << (dir / "table2.csv").string() << ", "
      << (dir / "table2_seeds.csv").string() << ", " << (dir / "provenance.md").string() << "\n";
  return 0;
}

}  // namespace huauv
