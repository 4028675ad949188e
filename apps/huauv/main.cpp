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
#include <iostream>
#include <optional>
#include <sstream>

#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/version.hpp"
#include "rl/serialize.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInterrupted = 130;

std::optional<huauv::Vector3> parse_point(const std::string& s, const std::string& flag) {
  if (s.empty()) return std::nullopt;
  std::stringstream ss(s);
  std::string tok;
  std::vector<double> v;
  while (std::getline(ss, tok, ',')) {
    try {
      std::size_t pos = 0;
      v.push_back(std::stod(tok, &pos));
      if (pos != tok.size()) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw huauv::ConfigError(flag + ": expected X,Y,Z numbers, got '" + s + "'");
    }
  }
  if (v.size() != 3) throw huauv::ConfigError(flag + ": expected X,Y,Z, got '" + s + "'");
  return huauv::Vector3(v[0], v[1], v[2]);
}

// Loads CONFIG; the literals "default" (Lee baseline) and "quick" (small DDPG) are embedded.
huauv::LoadedConfig load(const std::string& path) {
  if (path == "default") return {huauv::parse_config(huauv::kDefaultConfigYaml, "<default>"), "<default>"};
  if (path == "quick") return {huauv::parse_config(huauv::kQuickConfigYaml, "<quick>"), "<quick>"};
  return {huauv::load_config(path), path};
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

  // --- eval
  auto* eval = app.add_subcommand("eval", "Run the Table II test protocol (N trials) and write an HDF5 file");
  std::string eval_config, eval_out, eval_start, eval_target, eval_ckpt;
  int eval_trials = -1;
  std::optional<std::uint64_t> eval_seed;
  bool eval_no_traj = false;
  eval->add_option("CONFIG", eval_config, "experiment YAML (or the embedded 'default' or 'quick')")->required();
  eval->add_option("--trials", eval_trials, "number of trials (default: eval.trials, 100)")->check(CLI::PositiveNumber);
  eval->add_option("--seed", eval_seed, "trial i uses seed S+i (default: config seed)");
  eval->add_option("--out", eval_out, "HDF5 output file (default: eval.h5)");
  eval->add_option("--start", eval_start, "override start X,Y,Z");
  eval->add_option("--target", eval_target, "override target X,Y,Z");
  eval->add_option("--checkpoint", eval_ckpt, "trained agent checkpoint (ddpg, sac, td3)");
  eval->add_flag("--no-trajectories", eval_no_traj, "skip per-step trajectories");

  // --- train
  auto* train = app.add_subcommand("train", "Train a DDPG, SAC or TD3 agent (SPEC §5 protocol)");
  std::string train_config, train_out = "run";
  int train_episodes = -1;
  std::optional<int> train_keep_every;
  std::optional<std::uint64_t> train_seed;
  bool train_resume = false;
  train->add_option("CONFIG", train_config, "experiment YAML (or the embedded 'default' or 'quick')")->required();
  train->add_option("--episodes", train_episodes, "episodes (default: train.episodes)")->check(CLI::PositiveNumber);
  train->add_option("--seed", train_seed, "seed (default: config seed)");
  train->add_option("--out", train_out, "output directory");
  train->add_flag("--resume", train_resume, "continue from the last checkpoint in --out");
  train->add_option("--keep-checkpoints-every", train_keep_every,
                    "also keep OUT/checkpoints/epNNNNN.bin every N episodes, 0 = none (default: "
                    "train.keep_checkpoints_every); an output option, so a resume may change it")
      ->check(CLI::NonNegativeNumber);

  // --- config show
  auto* config = app.add_subcommand("config", "Config utilities");
  config->require_subcommand(1);
  auto* show = config->add_subcommand("show", "Print the fully resolved config");
  std::string show_config;
  show->add_option("CONFIG", show_config, "experiment YAML (or the embedded 'default' or 'quick')")->required();

  // --- bench
  auto* bench = app.add_subcommand("bench", "Measure update, inference and env throughput");
  std::string bench_config = "default";
  bool bench_json = false;
  double bench_seconds = 1.0;
  bench->add_option("CONFIG", bench_config, "experiment YAML whose networks and batch are used");
  bench->add_flag("--json", bench_json, "print JSON");
  bench->add_option("--seconds", bench_seconds, "time per measurement")->check(CLI::PositiveNumber);

  // --- report
  auto* report = app.add_subcommand("report", "Write Table II (md, csv) and provenance from a run directory");
  std::string report_dir;
  report->add_option("RUN_DIR", report_dir, "directory with eval/*.h5 (and train/*/train.h5)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }

  try {
    if (*show) {
      auto c = load(show_config);
      std::cout << huauv::dump_config(c.cfg);
      return kExitOk;
    }
    if (*eval) {
      auto c = load(eval_config);
      huauv::EvalCommand cmd;
      cmd.trials = eval_trials > 0 ? eval_trials : c.cfg.eval.trials;
      cmd.seed = eval_seed.value_or(c.cfg.seed);
      cmd.out = eval_out.empty() ? "eval.h5" : eval_out;
      cmd.start = parse_point(eval_start, "--start");
      cmd.target = parse_point(eval_target, "--target");
      cmd.checkpoint = eval_ckpt;
      cmd.record_trajectories = !eval_no_traj;
      const int rc = huauv::run_eval_command(c, cmd, g_stop, std::cout);
      return rc == 0 ? kExitOk : (rc == 130 ? kExitInterrupted : rc);
    }
    if (*train) {
      auto c = load(train_config);
      huauv::TrainCommand cmd;
      if (train_keep_every) c.cfg.train.keep_checkpoints_every = *train_keep_every;
      cmd.episodes = train_episodes > 0 ? train_episodes : c.cfg.train.episodes;
      cmd.seed = train_seed.value_or(c.cfg.seed);
      cmd.out = train_out;
      cmd.resume = train_resume;
      const int rc = huauv::run_train_command(c, cmd, g_stop, std::cout);
      return rc;
    }
    if (*report) return huauv::run_report_command(report_dir, std::cout);
    if (*bench) {
      auto c = load(bench_config);
      return huauv::run_bench_command(c, bench_seconds, bench_json, std::cout);
    }
  } catch (const huauv::ConfigError& e) {
    std::cerr << "huauv: config error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const huauv::FormatError& e) {
    std::cerr << "huauv: bad checkpoint: " << e.what() << "\n";
    return kExitUsage;
  } catch (const huauv::UsageError& e) {
    std::cerr << "huauv: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "huauv: error: " << e.what() << "\n";
    return kExitRuntime;
  }
  return kExitOk;
}
