#include "experiment/commands.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "config/config.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/train/continued_training.hpp"
#include "experiment/policy/policy_file.hpp"
#include "experiment/train/train.hpp"
#include "experiment/train/train_run.hpp"
#include "experiment/version.hpp"
#include "rl/agent.hpp"

namespace huauv {

namespace {

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = static_cast<long>(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

}  // namespace

void create_output_parent(const std::string& file) {
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir.string() + " for " + file + ": " + ec.message());
}

std::string unused_output_path(const std::string& name) {
  const std::filesystem::path p(name);
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) return name;
  const std::string stem = (p.parent_path() / p.stem()).string(), ext = p.extension().string();
  for (int i = 2;; ++i) {
    const std::string c = stem + "-" + std::to_string(i) + ext;
    if (!std::filesystem::exists(c, ec)) return c;
  }
}

EvalPolicy::EvalPolicy() = default;
EvalPolicy::~EvalPolicy() = default;

std::unique_ptr<EvalPolicy> make_eval_policy(const ExperimentConfig& cfg, const std::string& config_source,
                                             const std::string& checkpoint, const std::string& policy_file,
                                             std::uint64_t seed) {
  auto p = std::make_unique<EvalPolicy>();
  if (!policy_file.empty()) {
    if (!checkpoint.empty()) throw UsageError("--policy and --checkpoint: give one of them");
    p->shipped = std::make_shared<PolicyFile>(load_policy_file(policy_file));
    check_policy_config(*p->shipped, policy_file, cfg, config_source);
    p->policy = [s = p->shipped](const Observation& o) {
      float act[kActDim];
      s->policy.act(o.data(), act);
      return Eigen::Vector3d(act[0], act[1], act[2]);
    };
  } else if (cfg.method == Method::lee) {
    if (!checkpoint.empty()) throw UsageError("--checkpoint given but the config's method is lee (no network)");
  } else {
    if (checkpoint.empty())
      throw UsageError(std::string("method ") + method_name(cfg.method) +
                       " needs --checkpoint PATH (a checkpoint.bin written by `huauv train`)");
    p->agent = rl::make_agent(cfg.method, cfg.agent, obs_dim(cfg.task), kActDim, 0);
    p->trained_rng_streams = trained_rng_streams(load_agent_from_checkpoint(checkpoint, *p->agent).config_identity);
    p->agent->set_threads(cfg.compute.threads);
    p->policy = [a = p->agent.get(), explore = cfg.eval.explore](const Observation& o) {
      float act[kActDim];
      a->act(o.data(), act, explore);
      return Eigen::Vector3d(act[0], act[1], act[2]);
    };
  }
  EvalOptions& opt = p->opt;
  if (p->shipped) {
    opt.learner_state = [alpha = p->shipped->provenance.alpha] { return LearnerState{alpha, 0}; };
  } else if (p->agent && cfg.eval.continue_training) {
    p->continued = std::make_unique<ContinuedTrainingTest>(cfg, *p->agent, seed);
    p->continued->attach(opt);
    p->policy = p->continued->policy();
  } else if (p->agent) {
    opt.learner_state = [a = p->agent.get()] { return LearnerState{a->alpha(), 0}; };
    if (cfg.eval.explore) {
      opt.policy_kind = PolicyKind::explore;
      opt.begin_trial = [a = p->agent.get(), sigma = cfg.eval.noise_sigma](std::uint64_t s) { a->reset_exploration(s, sigma); };
    }
  }
  opt.checkpoint = p->shipped ? policy_file : checkpoint;
  return p;
}

int run_eval_command(const LoadedConfig& c, const EvalCommand& cmd, const std::atomic<bool>& stop, std::ostream& out) {
  // The config is resolved and validated, start and target included (LoadedConfig); the trial
  // seed is recorded as the config's seed.
  ExperimentConfig cfg = c.cfg;
  cfg.seed = cmd.seed;

  const std::unique_ptr<EvalPolicy> ep = make_eval_policy(cfg, c.source, cmd.checkpoint, cmd.policy, cmd.seed);
  // The eval file names the streams that trained the policy, not the default's (no eval reads them).
  if (!c.rng_streams_given && ep->trained_rng_streams) cfg.task.rng_streams = ep->trained_rng_streams;
  const Policy& policy = ep->policy;
  EvalOptions opt = ep->opt;
  const auto& continued = ep->continued;
  if (cmd.grid) {
    if (continued)
      throw UsageError("--grid with eval.continue_training: the agent would learn from pair to pair, so each pair's "
                       "result would depend on the grid's order; evaluate a fixed policy");
    opt.seed = cmd.seed;
    opt.out = cmd.out;
    return run_grid_command(cfg, cmd, opt, policy, stop, out);
  }
  opt.trials = cmd.trials;
  opt.seed = cmd.seed;
  opt.out = cmd.out;
  opt.record_trajectories = cmd.record_trajectories;
  create_output_parent(cmd.out);
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t steps = 0;
  const EvalSummary s =
      run_eval(cfg, dump_config(cfg), opt, policy, stop, [&](int, const TrialResult& r) { steps += r.steps; });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << s.line() << "\n";
  if (continued)
    spdlog::info("continued training: {} transitions stored, {} updates", continued->stored(), continued->updates());
  spdlog::info("{} trials, {} env steps in {:.2f} s ({:.0f} env steps/s); wrote {}", s.trials, steps, wall,
               wall > 0 ? steps / wall : 0.0, cmd.out);
  return s.interrupted ? 130 : 0;
}

int run_train_command(const LoadedConfig& c, const TrainCommand& cmd, const std::atomic<bool>& stop, std::ostream& out) {
  if (c.cfg.method == Method::lee)
    throw UsageError("method lee has nothing to train; set method: ddpg, sac or td3 (or run `huauv eval`)");
  TrainOptions opt;
  opt.episodes = cmd.episodes;
  opt.seed = cmd.seed;
  opt.out_dir = cmd.out;
  opt.resume = cmd.resume;
  opt.rng_streams_given = c.rng_streams_given;
  ExperimentConfig resolved = c.cfg;
  resolved.train.episodes = cmd.episodes;
  resolved.seed = cmd.seed;
  opt.config_yaml = dump_config(resolved);

  const bool tty = isatty(fileno(stdout));
  auto last_log = std::chrono::steady_clock::now() - std::chrono::hours(1);
  auto progress = [&](const TrainProgress& p) {
    if (tty) {
      const int width = 30;
      const int filled = p.episodes ? width * p.episode / p.episodes : width;
      std::string bar(filled, '#');
      bar.resize(width, '.');
      std::fprintf(stdout, "\r[%s] %d/%d  avg return %.1f  %.0f steps/s  %.0f upd/s  ETA %s   ", bar.c_str(), p.episode,
                   p.episodes, p.avg_return, p.env_steps_per_s, p.updates_per_s, hms(p.eta_s).c_str());
      std::fflush(stdout);
    } else {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_log > std::chrono::seconds(10) || p.episode == p.episodes) {
        last_log = now;
        spdlog::info("episode {}/{}  avg return {:.1f}  {:.0f} env steps/s  {:.0f} updates/s  ETA {}", p.episode,
                     p.episodes, p.avg_return, p.env_steps_per_s, p.updates_per_s, hms(p.eta_s));
      }
    }
  };
  // compute.fill_cores: the cores the other trainings beside this one leave free, looked at every
  // 5 s (at an episode's end).
  const ComputeParams compute = c.cfg.compute;
  auto last_look = std::chrono::steady_clock::now() - std::chrono::hours(1);
  int fill_threads = compute.threads;
  if (compute.fill_cores > 0)
    opt.threads_now = [&] {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_look < std::chrono::seconds(5)) return fill_threads;
      last_look = now;
      const int others = other_trainings(opt.out_dir);
      const int n = std::max(compute.threads, compute.fill_cores / (1 + others));
      if (n != fill_threads)
        spdlog::info("threads {} -> {}: {} other training{} beside this one, --fill-cores {}", fill_threads, n, others,
                     others == 1 ? "" : "s", compute.fill_cores);
      return fill_threads = n;
    };
  const TrainResult r = run_training(c.cfg, opt, stop, progress);
  if (tty) std::fprintf(stdout, "\n");
  out << (r.interrupted ? "interrupted" : "finished") << " at episode " << r.episodes_done << "/" << cmd.episodes
      << "; checkpoint " << r.checkpoint << (r.interrupted ? " (continue with --resume)" : "") << "\n";
  return r.interrupted ? 130 : 0;
}

}  // namespace huauv
