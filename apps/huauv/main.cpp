// huauv: the command line. It parses arguments, loads the config, installs signal handlers and
// calls the library; everything else lives in lib/.
//
// Exit codes: 0 ok, 1 runtime failure, 2 usage or config error, 130 interrupted (partial
// results were written and are marked incomplete).
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/policy/policy_file.hpp"
#include "experiment/eval/select.hpp"
#include "experiment/version.hpp"
#include "common/serialize.hpp"
#include "io/h5_output.hpp"
#include "view/view.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInterrupted = 130;

// Every option that stands for a config key becomes an override of that key, so that its value
// is checked exactly as in a file (and --set of the same key in the same way).
struct Overrides {
  std::vector<huauv::ConfigOverride> list;
  void set_args(const std::vector<std::string>& args) {
    for (const auto& a : args) list.push_back(huauv::parse_set_option(a));
  }
  void option(const std::string& flag, const std::optional<std::string>& v, const std::string& key) {
    if (v) list.push_back({flag + " " + *v, key, *v});
  }
  // --start X,Y,Z as the YAML list [X,Y,Z].
  void point(const std::string& flag, const std::optional<std::string>& v, const std::string& key) {
    if (v) list.push_back({flag + " " + *v, key, "[" + *v + "]"});
  }
};

// Loads CONFIG with the overrides; the literals "default" (Lee baseline) and "quick" (small
// DDPG) are embedded.
huauv::LoadedConfig load(const std::string& path, const std::vector<huauv::ConfigOverride>& ov) {
  auto r = huauv::resolve_config(path, ov);
  const bool streams = huauv::key_given(r, "task.rng_streams");
  return {std::move(r.cfg), r.source, streams};
}

// HUAUV_DOCS_EPISODES=N (the docs test, tests/docs/run_docs.py; docs/usage.md): train at most N
// episodes, whatever the config or --episodes say, so that the documented trainings run in
// seconds. The cap is a train.episodes override like --episodes (the stored config says what
// ran), and a note on stderr says it was applied.
void docs_episodes(const std::string& config, Overrides& ov) {
  const char* env = std::getenv("HUAUV_DOCS_EPISODES");
  if (!env || !*env) return;
  const std::string v = env;
  if (v.find_first_not_of("0123456789") != std::string::npos || v.size() > 7 || std::stoi(v) < 1)
    throw huauv::UsageError("HUAUV_DOCS_EPISODES=" + v + ": expected a positive whole number of episodes");
  const int cap = std::stoi(v);
  const int asked = huauv::resolve_config(config, ov.list).cfg.train.episodes;
  if (asked <= cap) return;
  std::cerr << "huauv: HUAUV_DOCS_EPISODES=" << cap << ": training " << cap << " episodes instead of " << asked << "\n";
  ov.list.push_back({"HUAUV_DOCS_EPISODES=" + v, "train.episodes", v});
}

double parse_seconds(const std::string& s) {
  double x = 0;
  std::size_t pos = 0;
  try {
    x = std::stod(s, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == 0 || pos != s.size() || !std::isfinite(x) || !(x > 0) || x > 3600)
    throw huauv::UsageError("--seconds " + s + ": expected a number of seconds in (0, 3600]");
  return x;
}

}  // namespace

int main(int argc, char** argv) {
  // glibc trims and re-maps large blocks on every free; the MLP workspaces make that 3x slower.
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  CLI::App app{"huauv: deep-RL mapless navigation of a hybrid aerial-underwater vehicle (Grando et al., ICRA 2021).\n"
               "Exit codes: 0 ok, 1 runtime failure, 2 usage/config error, 130 interrupted."};
  app.set_version_flag("--version", "huauv " + huauv::version_string());
  app.require_subcommand(1);

  std::vector<std::string> sets;
  const std::string set_help = "override a config key, e.g. --set agent.tau=0.005 (repeatable; VALUE is YAML)";

  // --- eval
  auto* eval = app.add_subcommand("eval", "Run the Table II test protocol (N trials) and write an HDF5 file");
  std::string eval_config, eval_out, eval_ckpt, eval_policy;
  std::optional<std::string> eval_trials, eval_seed, eval_start, eval_target, eval_test;
  bool eval_no_traj = false;
  eval->add_option("CONFIG", eval_config,
                   "experiment YAML (or the embedded 'default' or 'quick'); with --policy, default the policy's own");
  eval->add_option("--trials", eval_trials, "number of trials (eval.trials, default 100)");
  eval->add_option("--seed", eval_seed, "trial i uses seed S+i (seed, default 0)");
  eval->add_option("--out", eval_out,
                   "HDF5 output file, its folders created; overwritten if it exists (default: eval.h5, or grid.h5 "
                   "with --grid; a default never overwrites: if the file exists, eval-2.h5, eval-3.h5, ...)");
  eval->add_option("--test", eval_test, "fly the scenario's named test (scenario.test), e.g. air_water or water_air");
  eval->add_option("--start", eval_start, "start X,Y,Z (scenario.start)");
  eval->add_option("--target", eval_target, "target X,Y,Z (scenario.target)");
  eval->add_option("--checkpoint", eval_ckpt, "trained agent checkpoint (ddpg, sac, td3)");
  eval->add_option("--policy", eval_policy, "policy file (docs/policy_format.md, e.g. models/*.policy), deterministic");
  eval->add_flag("--no-trajectories", eval_no_traj, "skip per-step trajectories");
  std::optional<std::string> eval_grid;
  eval->add_option("--grid", eval_grid,
                   "fly a grid of start/target pairs over the tank (docs/usage.md); GRIDSPEC, optional: a YAML "
                   "file or '{spacing: 2, trials: 3}'; writes grid.h5 unless --out")
      ->expected(0, 1);
  eval->add_option("--set", sets, set_help)->allow_extra_args(false);
  std::optional<std::string> eval_threads;
  eval->add_option("--threads", eval_threads, "threads of the update arithmetic (compute.threads, default 1)");

  // --- train
  auto* train = app.add_subcommand("train", "Train a DDPG, SAC or TD3 agent (docs/model.md §5 protocol)");
  std::string train_config, train_out = "run";
  std::optional<std::string> train_episodes, train_keep_every, train_seed;
  bool train_resume = false;
  train->add_option("CONFIG", train_config, "experiment YAML (or the embedded 'default' or 'quick')")->required();
  train->add_option("--episodes", train_episodes, "episodes (train.episodes)");
  train->add_option("--seed", train_seed, "seed (seed, default 0)");
  train->add_option("--out", train_out, "output directory, created if missing (default: run)");
  train->add_flag("--resume", train_resume, "continue from the last checkpoint in --out");
  train->add_option("--keep-checkpoints-every", train_keep_every,
                    "also keep OUT/checkpoints/epNNNNN.bin every N episodes, 0 = none "
                    "(train.keep_checkpoints_every); an output option, so a resume may change it");
  train->add_option("--set", sets, set_help)->allow_extra_args(false);
  std::optional<std::string> train_threads;
  train->add_option("--threads", train_threads,
                    "threads of the update arithmetic (compute.threads, default 1); results are "
                    "the same for every count, so a resume may change it");
  std::optional<std::string> train_fill;
  train->add_option("--fill-cores", train_fill,
                    "share N cores evenly with the other trainings running beside this one in the "
                    "parent directory of --out: N / (1 + others) threads, never fewer than --threads "
                    "(compute.fill_cores, default 0: off); looked at every 5 s");

  // --- export-policy
  auto* export_policy =
      app.add_subcommand("export-policy", "Write a checkpoint's deterministic policy as a policy file (docs/policy_format.md)");
  std::string export_ckpt, export_out, export_config;
  export_policy->add_option("CHECKPOINT", export_ckpt, "checkpoint.bin or checkpoints/epNNNNN.bin of a run")->required();
  export_policy->add_option("--out", export_out, "policy file to write")->required();
  export_policy->add_option("--config", export_config, "the run's config.yaml (default: the one of the checkpoint's run)");

  // --- select
  auto* select = app.add_subcommand(
      "select", "Choose a training's checkpoint on validation pairs: RUN_DIR/selected.bin (docs/navigator.md)");
  std::string select_run;
  huauv::ValidationSpec select_spec;
  select->add_option("RUN_DIR", select_run, "a training's run directory (checkpoints/epNNNNN.bin and checkpoint.bin)")
      ->required()
      ->check(CLI::ExistingDirectory);
  select->add_option("--pairs", select_spec.pairs_per_direction, "validation pairs per direction (default: 50)")
      ->check(CLI::Range(1, 100000));
  select->add_option("--seed", select_spec.seed, "draws the validation pairs, and trial i's seed is SEED + i (default: 777)");
  select
      ->add_option("--edge-fraction", select_spec.edge_fraction,
                   "fraction of the pairs' ends drawn in the 1 m band along the walls (task.tank_edge_fraction's "
                   "rule; default: 0, uniform)")
      ->check(CLI::Range(0.0, 1.0));

  // --- config show
  auto* config = app.add_subcommand("config", "Config utilities");
  config->require_subcommand(1);
  auto* show = config->add_subcommand("show", "Print the fully resolved config");
  std::string show_config;
  bool show_sources = false;
  show->add_option("CONFIG", show_config, "experiment YAML (or the embedded 'default' or 'quick')")->required();
  show->add_flag("--sources", show_sources, "name the file, option or default that set each key");
  bool show_stored = false;
  show->add_flag("--stored", show_stored,
                 "CONFIG is a config huauv stored (a run's config.yaml), maybe by an older binary: read its "
                 "sentinels and missing named tests as that binary meant them");
  show->add_option("--set", sets, set_help)->allow_extra_args(false);

  // --- bench
  auto* bench = app.add_subcommand("bench", "Measure update, inference and env throughput");
  std::string bench_config = "default";
  bool bench_json = false;
  std::string bench_seconds = "1";
  bench->add_option("CONFIG", bench_config, "experiment YAML whose networks and batch are used (default: default)");
  bench->add_flag("--json", bench_json, "print JSON");
  bench->add_option("--seconds", bench_seconds, "time per measurement, in (0, 3600] (default: 1)");
  bench->add_option("--set", sets, set_help)->allow_extra_args(false);
  std::optional<std::string> bench_threads;
  bench->add_option("--threads", bench_threads, "threads of the updates and the GEMM (compute.threads, default 1)");
  std::optional<std::string> bench_precision;
  bench->add_option("--precision", bench_precision,
                    "fp32 or bf16 (agent.precision); bf16 also times fp32 in the same rounds");

  // --- report
  auto* report = app.add_subcommand("report", "Write Table II (md, csv) with few-seed statistics, and provenance, "
                                               "from a run directory or published per-seed CSVs");
  huauv::ReportCommand report_cmd;
  report->add_option("RUN_DIR", report_cmd.run_dir, "directory with eval/*.h5 (and train/*/train.h5)");
  report->add_option("--seeds-csv", report_cmd.seeds_csv,
                     "also read the evaluations listed in a per-seed CSV (table2_seeds.csv columns; repeatable)")
      ->allow_extra_args(false);
  report->add_option("--out", report_cmd.out_dir, "write the tables here (default: RUN_DIR)");
  report->add_option("--causes", report_cmd.causes,
                     "CSV env,test,method,cause: measured causes of rows whose paper value lies outside our interval");

  // --- view
  auto* view = app.add_subcommand("view", "Write one self-contained HTML page that replays eval, grid and training "
                                           "files in 3-D (docs/viewer.md)");
  huauv::view::ViewCommand view_cmd;
  view->add_option("FILE", view_cmd.files, "eval, grid or train .h5 files")->required();
  view->add_option("--out", view_cmd.out, "HTML file to write, its folders created (default: replay.html)");
  view->add_option("--max-rows", view_cmd.max_rows,
                   "trajectory rows embedded at most, over all files; beyond it every trial keeps every k-th "
                   "step (default: 300000)");
  bool view_no_replay = false;
  view->add_flag("--no-replay", view_no_replay,
                 "do not fly grid files' pairs again for the replay of their cells (docs/viewer.md)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }

  try {
    Overrides ov;
    ov.set_args(sets);
    if (*show) {
      const auto r = show_stored ? huauv::resolve_stored_file(show_config, ov.list) : huauv::resolve_config(show_config, ov.list);
      std::cout << (show_sources ? huauv::dump_sources(r) : huauv::dump_config(r.cfg));
      return kExitOk;
    }
    if (*eval) {
      if (eval_test && (eval_start || eval_target))
        throw huauv::UsageError("--test " + *eval_test + ": cannot be combined with --start or --target (the test sets both)");
      const bool grid = eval->count("--grid") > 0;
      if (grid && (eval_test || eval_start || eval_target))
        throw huauv::UsageError("--grid: cannot be combined with --test, --start or --target (the grid sets the "
                                "poses; its keys air and water set the fixed ones)");
      ov.option("--trials", eval_trials, "eval.trials");
      ov.option("--seed", eval_seed, "seed");
      ov.option("--test", eval_test, "scenario.test");
      ov.point("--start", eval_start, "scenario.start");
      ov.point("--target", eval_target, "scenario.target");
      ov.option("--threads", eval_threads, "compute.threads");
      if (eval_config.empty() && eval_policy.empty())
        throw huauv::UsageError("eval: CONFIG is required (or --policy FILE, which embeds its config)");
      const auto c = eval_config.empty() ? [&] {
        auto r = huauv::resolve_policy_config(eval_policy, ov.list);
        return huauv::LoadedConfig{std::move(r.cfg), r.source, true};
      }() : load(eval_config, ov.list);
      huauv::EvalCommand cmd;
      cmd.trials = c.cfg.eval.trials;
      cmd.seed = c.cfg.seed;
      cmd.out = eval_out.empty() ? huauv::unused_output_path(grid ? "grid.h5" : "eval.h5") : eval_out;
      if (grid) cmd.grid = eval_grid.value_or("");
      cmd.trials_given = eval_trials.has_value();
      cmd.checkpoint = eval_ckpt;
      cmd.policy = eval_policy;
      cmd.record_trajectories = !eval_no_traj;
      const int rc = huauv::run_eval_command(c, cmd, g_stop, std::cout);
      return rc == 0 ? kExitOk : (rc == 130 ? kExitInterrupted : rc);
    }
    if (*train) {
      ov.option("--episodes", train_episodes, "train.episodes");
      ov.option("--seed", train_seed, "seed");
      ov.option("--keep-checkpoints-every", train_keep_every, "train.keep_checkpoints_every");
      ov.option("--threads", train_threads, "compute.threads");
      ov.option("--fill-cores", train_fill, "compute.fill_cores");
      docs_episodes(train_config, ov);
      const auto c = load(train_config, ov.list);
      huauv::TrainCommand cmd;
      cmd.episodes = c.cfg.train.episodes;
      cmd.seed = c.cfg.seed;
      cmd.out = train_out;
      cmd.resume = train_resume;
      const int rc = huauv::run_train_command(c, cmd, g_stop, std::cout);
      return rc;
    }
    if (*select) {
      huauv::run_selection(select_run, select_spec, g_stop, std::cout);
      return kExitOk;
    }
    if (*export_policy) return huauv::run_export_policy_command(export_ckpt, export_config, export_out, std::cout);
    if (*report) return huauv::run_report_command(report_cmd, std::cout);
    if (*view) {
      view_cmd.replay_grids = !view_no_replay;
      return huauv::view::run_view_command(view_cmd, std::cout, std::cerr);
    }
    if (*bench) {
      const double seconds = parse_seconds(bench_seconds);
      ov.option("--threads", bench_threads, "compute.threads");
      ov.option("--precision", bench_precision, "agent.precision");
      const auto c = load(bench_config, ov.list);
      return huauv::run_bench_command(c, seconds, bench_json, std::cout);
    }
  } catch (const huauv::ConfigError& e) {
    std::cerr << "huauv: config error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const huauv::FormatError& e) {
    std::cerr << "huauv: bad checkpoint or policy file: " << e.what() << "\n";
    return kExitUsage;
  } catch (const huauv::UsageError& e) {
    std::cerr << "huauv: " << e.what() << "\n";
    return kExitUsage;
  } catch (const huauv::io::BadFileError& e) {
    std::cerr << "huauv: bad HDF5 file: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "huauv: error: " << e.what() << "\n";
    return kExitRuntime;
  }
  return kExitOk;
}
