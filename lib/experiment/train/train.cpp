#include "experiment/train/train.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>

#include "common/rng_streams.hpp"
#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/train/config_diff.hpp"
#include "experiment/train/her.hpp"
#include "experiment/train/train_run.hpp"
#include "io/h5_output.hpp"
#include "rl/agent.hpp"
#include "rl/gemm.hpp"

namespace huauv {

namespace fs = std::filesystem;

namespace {

// Keys a training does not depend on, so a resume may change them (or an older binary wrote them
// otherwise): its length and kept copies, the names of the test poses (start and target stay
// in), and lee.reference_speed, which only the Lee baseline flies (its default changed from 0 to
// 0.25). compute.* is never stored (kTagCompute).
constexpr unsigned kNotTheTraining = kTagResumable | kTagLabel | kTagLeeOnly;

// Config identity, stored in every checkpoint: the dump with those keys at zero.
std::string config_identity(const ExperimentConfig& cfg) { return dump_config(zero_tagged(cfg, kNotTheTraining)); }

// A stored identity read by this binary, whose defaults fill the keys an older one lacked; the
// keys it holds at zero (train.episodes 0 is below the config minimum) read as absent.
ExperimentConfig read_identity(const std::string& stored) {
  return parse_stored_config(stored, "checkpoint config", kNotTheTraining);
}

}  // namespace

bool resume_config_matches(const std::string& stored, const ExperimentConfig& cfg) {
  try {
    return config_differences(read_identity(stored), cfg, kNotTheTraining | kTagCompute).empty();
  } catch (const std::exception&) {
    return false;  // a key this binary does not know (a newer binary wrote it), or a bad value
  }
}

std::string resume_config_difference(const std::string& stored, const ExperimentConfig& cfg) {
  if (resume_config_matches(stored, cfg)) return "";
  // The stored identity as this binary writes it, so that both sides have the same form.
  std::string theirs = stored;
  try {
    theirs = config_identity(read_identity(stored));
  } catch (const std::exception&) {
  }
  const std::string d = config_difference(theirs, config_identity(cfg), "the checkpoint", "this run");
  return d.empty() ? "the stored config does not read back here" : d;
}

int trained_rng_streams(const std::string& stored) {
  try {
    return read_identity(stored).task.rng_streams;
  } catch (const std::exception&) {
    return 0;
  }
}

namespace {

// True when DIR/train.h5 opens and is marked complete with exactly `episodes` rows.
bool finished_log_intact(const fs::path& h5_file, int episodes) {
  try {
    const io::H5Reader f(h5_file.string());
    return f.get_attr_int("/", "complete") == 1 && f.rows("/episodes/episode") == episodes;
  } catch (const std::exception&) {
    return false;  // damaged or missing: the normal resume path repairs it from the snapshot
  }
}

}  // namespace

std::string checkpoint_path(const std::string& out_dir) { return (fs::path(out_dir) / "checkpoint.bin").string(); }
std::string kept_checkpoint_path(const std::string& out_dir, int episode) {
  char name[32];
  std::snprintf(name, sizeof name, "ep%05d.bin", episode);
  return (fs::path(out_dir) / "checkpoints" / name).string();
}

namespace {

// Moving average of the last 100 returns and throughput, for the progress callback.
class ProgressMeter {
 public:
  ProgressMeter(const TrainLoopState& loop, int episodes)
      : t0_(std::chrono::steady_clock::now()),
        wall_before_(loop.wall_time),
        steps_before_(loop.env_steps),
        updates_before_(loop.updates),
        start_episode_(loop.episode),
        episodes_(episodes) {}
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  double wall_time(double elapsed) const { return wall_before_ + elapsed; }
  TrainProgress update(const TrainLoopState& loop, const EpisodeRecord& rec, double elapsed) {
    recent_.push_back(rec.ret);
    if (recent_.size() > 100) recent_.pop_front();
    TrainProgress p;
    p.episode = loop.episode;
    p.episodes = episodes_;
    double s = 0;
    for (double r : recent_) s += r;
    p.avg_return = s / recent_.size();
    p.env_steps_per_s = elapsed > 0 ? (loop.env_steps - steps_before_) / elapsed : 0;
    p.updates_per_s = elapsed > 0 ? (loop.updates - updates_before_) / elapsed : 0;
    p.eta_s = elapsed / std::max(1, loop.episode - start_episode_) * (episodes_ - loop.episode);
    p.last = &rec;
    return p;
  }

 private:
  std::chrono::steady_clock::time_point t0_;
  double wall_before_;
  std::int64_t steps_before_, updates_before_;
  int start_episode_, episodes_;
  std::deque<double> recent_;
};

}  // namespace

double lr_schedule_scale(double decay_to, int episode, int episodes) {
  return 1.0 - (1.0 - decay_to) * static_cast<double>(episode) / static_cast<double>(episodes);
}

namespace {

// One episode of the docs/model.md §5 protocol: act, step, log the step, store the transition and
// update (training episodes only). Returns the episode's record without the wall time.
EpisodeRecord run_episode(const ExperimentConfig& cfg, std::uint64_t seed, NavEnv& env, rl::Agent& agent,
                          const std::optional<YMirror>& mirror, HindsightRelabeller* her, TrainLoopState& loop,
                          TrainLog& log) {
  const int e = loop.episode;
  const bool is_eval = cfg.train.eval_every > 0 && (e + 1) % cfg.train.eval_every == 0;
  const std::uint64_t episode_seed = Rng::derive(seed, rng_stream::episode(static_cast<std::uint64_t>(e)));
  env.reset_training(episode_seed, static_cast<std::uint64_t>(e));
  if (her) her->begin_episode();
  // Set at every training episode (not saved): a resumed run continues the same schedule.
  if (!is_eval && cfg.agent.lr_decay_to != 1.0)
    agent.set_lr_scale(lr_schedule_scale(cfg.agent.lr_decay_to, e, cfg.train.episodes));
  EpisodeRecord rec;
  rec.episode = e;
  rec.eval = is_eval;
  double q_sum = 0, loss_sum = 0;
  int n_upd = 0;
  Observation obs;
  float action_f[kActDim];
  while (true) {
    obs = env.observation();
    agent.act(obs.data(), action_f, !is_eval);
    const Eigen::Vector3d action(action_f[0], action_f[1], action_f[2]);
    if (her && !is_eval) her->record(obs, action_f, env.vehicle().position, env.vehicle().yaw());
    const StepResult sr = env.step(action);
    if (her && !is_eval)
      her->record_outcome(env.observation(), env.vehicle().position, env.vehicle().yaw(), sr.collision, sr.arrived);
    rec.ret += sr.reward;
    rec.arrivals += sr.arrived;
    if (log.logs_steps()) {
      StepRow row;
      row.episode = e;
      row.step = env.episode().step;
      std::copy_n(env.vehicle().position.data(), 3, row.position.begin());
      std::copy_n(action_f, 3, row.action.begin());
      std::copy_n(env.episode().target.data(), 3, row.target.begin());
      row.reward = sr.reward;
      log.append(row);
    }
    if (!is_eval) {
      rl::store_transition(agent, cfg.agent.arrival_repeats, obs.data(), action_f, static_cast<float>(sr.reward),
                           env.observation().data(), sr.arrived, sr.collision);
      if (mirror) {  // and its mirror image in y (agent.mirror_augmentation)
        const Observation ms = mirror->observation(obs), ms2 = mirror->observation(env.observation());
        rl::store_transition(agent, cfg.agent.arrival_repeats, ms.data(), mirror->action(action_f).data(),
                             static_cast<float>(sr.reward), ms2.data(), sr.arrived, sr.collision);
      }
      ++loop.env_steps;
      loop.update_credit += cfg.agent.updates_per_step;
      while (loop.update_credit >= 1.0) {
        loop.update_credit -= 1.0;
        const rl::UpdateStats u = agent.update();
        if (u.updated) {
          ++loop.updates;
          ++n_upd;
          q_sum += u.mean_q;
          loss_sum += u.critic_loss;
        }
      }
    }
    if (sr.done()) {
      rec.collision = sr.collision;
      rec.cause = static_cast<int>(sr.cause);
      break;
    }
  }
  if (her && !is_eval) {  // goal relabelling at episode end (experiment/train/her.hpp)
    Rng her_rng(Rng::derive(episode_seed, rng_stream::kHer));
    for (const HerTransition& t : her->relabel(her_rng)) store_relabelled(agent, cfg.agent.arrival_repeats, mirror, t);
  }
  if (!is_eval) agent.end_episode();
  rec.steps = env.episode().step;
  rec.t_air = env.episode().t_air;
  rec.t_under = env.episode().t_under;
  rec.env_steps = loop.env_steps;
  rec.updates = loop.updates;
  rec.alpha = agent.alpha();
  rec.mean_q = n_upd ? q_sum / n_upd : 0.0;
  rec.critic_loss = n_upd ? loss_sum / n_upd : 0.0;
  return rec;
}

}  // namespace

TrainResult run_training(const ExperimentConfig& cfg_in, const TrainOptions& opt, const std::atomic<bool>& stop,
                         const std::function<void(const TrainProgress&)>& progress) {
  if (cfg_in.method == Method::lee) throw std::invalid_argument("train: method lee has nothing to train; use `huauv eval`");
  ExperimentConfig cfg = cfg_in;
  cfg.train.episodes = opt.episodes;
  cfg.seed = opt.seed;
  const RunPaths paths(opt.out_dir);
  TrainOptions run_opt = opt;  // its config_yaml follows the checkpoint's streams on a resume

  auto agent = rl::make_agent(cfg.method, cfg.agent, obs_dim(cfg.task), kActDim, Rng::derive(opt.seed, rng_stream::kAgent));
  agent->set_threads(cfg.compute.threads);  // not in config_identity: results are the same
  const std::optional<YMirror> mirror = cfg.agent.mirror_augmentation ? std::optional<YMirror>(cfg) : std::nullopt;
  std::optional<HindsightRelabeller> her;
  if (cfg.agent.her.strategy != HerStrategy::none) her.emplace(cfg);
  TrainLoopState loop;
  // Before anything in DIR is read or written, and released after train.h5 is closed (declared
  // first, destroyed last). --resume into a missing DIR creates nothing: it fails just below.
  std::optional<RunLock> lock;
  if (!opt.resume || fs::is_directory(paths.dir)) lock.emplace(paths);
  std::optional<TrainLog> log;
  if (opt.resume) {
    if (!fs::exists(paths.checkpoint))
      throw std::runtime_error("--resume: no checkpoint at " + paths.checkpoint + " (start without --resume)");
    const CheckpointHeader h = load_checkpoint(paths.checkpoint, *agent, loop);
    if (const int streams = trained_rng_streams(h.config_identity);
        !opt.rng_streams_given && streams && streams != cfg.task.rng_streams) {
      cfg.task.rng_streams = streams;
      run_opt.config_yaml = dump_config(cfg);
    }
    if (const std::string d = resume_config_difference(h.config_identity, cfg); !d.empty())
      throw std::runtime_error("--resume: " + paths.checkpoint + " was written with a different config or seed (" + d +
                               "); refusing to mix runs (only train.episodes, train.keep_checkpoints_every and "
                               "compute.threads may change)");
    // A finished run with an intact log is left exactly as it is (files, and the record of
    // the binary that trained it), so rerunning a batch script is a no-op.
    if (loop.episode >= opt.episodes && finished_log_intact(paths.h5, loop.episode)) {
      TrainResult done;
      done.episodes_done = loop.episode;
      done.checkpoint = paths.checkpoint;
      return done;
    }
    log.emplace(TrainLog::reopen(paths, cfg, loop));
  } else {
    if (fs::exists(paths.checkpoint))
      throw std::runtime_error(opt.out_dir + " already holds a training run (" + paths.checkpoint +
                               "); pass --resume to continue it or choose another --out");
    log.emplace(TrainLog::create(paths, cfg, opt));
  }
  const CheckpointCadence cadence(paths, cfg.train, config_identity(cfg));
  write_config_copy(paths, run_opt, loop.episode);
  log->file().set_attr("/", "episodes_requested", opt.episodes);
  // The kernel of the updates' products (agent.precision is in the config attribute).
  log->file().set_attr("/", "gemm_kernel", std::string(rl::gemm_kernel_name(
                                               cfg.agent.precision == Precision::bf16 ? rl::GemmPrecision::bf16
                                                                                     : rl::GemmPrecision::fp32)));

  NavEnv env(cfg);
  ProgressMeter meter(loop, opt.episodes);
  TrainResult result;
  int threads = cfg.compute.threads;
  while (loop.episode < opt.episodes) {
    if (stop.load()) {
      result.interrupted = true;
      break;
    }
    if (opt.threads_now)
      if (const int n = opt.threads_now(); n >= 1 && n != threads) agent->set_threads(threads = n);
    EpisodeRecord rec = run_episode(cfg, opt.seed, env, *agent, mirror, her ? &*her : nullptr, loop, *log);
    const double elapsed = meter.elapsed();
    rec.wall_time = meter.wall_time(elapsed);
    loop.wall_time = rec.wall_time;
    log->append(rec);
    ++loop.episode;
    if (progress) progress(meter.update(loop, rec, elapsed));
    if (cadence.due(loop.episode, opt.episodes)) cadence.save(*log, *agent, loop);
  }
  cadence.save(*log, *agent, loop);
  log->file().commit(loop.episode >= opt.episodes);
  result.episodes_done = loop.episode;
  result.checkpoint = paths.checkpoint;
  return result;
}

}  // namespace huauv
