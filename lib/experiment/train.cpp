#include "experiment/train.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/checkpoint.hpp"
#include "experiment/version.hpp"
#include "io/h5_output.hpp"
#include "rl/agent.hpp"

namespace huauv {

namespace fs = std::filesystem;
using io::Column;
using io::DType;

namespace {

constexpr std::uint64_t kEpisodeSeedStream = 7;

const std::vector<Column>& episode_columns() {
  static const std::vector<Column> cols = {
      {"episode", DType::i32, 1, "", "episode index (0-based)"},
      {"return", DType::f64, 1, "", "sum of rewards"},
      {"steps", DType::i32, 1, "", "env steps in the episode"},
      {"arrivals", DType::i32, 1, "", "targets reached"},
      {"collision", DType::i32, 1, "", "1 if the episode ended in a collision"},
      {"collision_cause", DType::i32, 1, "", "0 none, 1 range, 2 floor, 3 ceiling, 4 contact"},
      {"eval", DType::i32, 1, "", "1 for a deterministic evaluation episode (no noise, no updates, not stored)"},
      {"env_steps", DType::i64, 1, "", "cumulative training env steps"},
      {"updates", DType::i64, 1, "", "cumulative gradient updates"},
      {"wall_time", DType::f64, 1, "s", "cumulative wall-clock time (not reproducible)"},
      {"alpha", DType::f64, 1, "", "SAC temperature at episode end (0 for DDPG/TD3)"},
      {"mean_q", DType::f64, 1, "", "mean Q of the updates in this episode"},
      {"critic_loss", DType::f64, 1, "", "mean critic loss of the updates in this episode"},
      {"t_air", DType::f64, 1, "s", "simulated time with z > 0"},
      {"t_under", DType::f64, 1, "s", "simulated time with z <= 0"},
  };
  return cols;
}

const std::vector<Column>& step_columns() {
  static const std::vector<Column> cols = {
      {"episode", DType::i32, 1, "", "episode index"},
      {"step", DType::i32, 1, "", "env step within the episode (1-based)"},
      {"position", DType::f64, 3, "m", "body origin after the step"},
      {"action", DType::f32, 3, "", "action applied"},
      {"target", DType::f64, 3, "m", "current target"},
      {"reward", DType::f64, 1, "", "reward"},
  };
  return cols;
}

// Config identity for resume: everything except the run length must match the checkpoint.
std::string config_identity(const ExperimentConfig& cfg) {
  ExperimentConfig c = cfg;
  c.train.episodes = 0;
  c.train.keep_checkpoints_every = 0;  // output only
  // Labels and Lee-baseline keys that do not change a training: the scenario's test names
  // (start and target stay in), and lee.reference_speed, whose default changed from 0 to 0.25.
  c.scenario.tests.clear();
  c.scenario.test.clear();
  c.lee.reference_speed = 0.0;
  return dump_config(c);
}

}  // namespace

bool resume_config_matches(const std::string& stored, const ExperimentConfig& cfg) {
  const std::string current = config_identity(cfg);
  if (stored == current) return true;
  // Re-read the stored identity so that this binary's defaults fill the keys it lacks. It holds
  // train.episodes 0, below the config minimum, so it is read at 1 and compared at 0 again.
  std::string text = stored;
  const std::string zero = "\ntrain:\n  episodes: 0\n";
  const auto at = text.find(zero);
  if (at == std::string::npos) return false;
  text.replace(at, zero.size(), "\ntrain:\n  episodes: 1\n");
  try {
    return config_identity(parse_stored_config(text, "checkpoint config")) == current;
  } catch (const std::exception&) {
    return false;  // a key this binary does not know (a newer binary wrote it), or a bad value
  }
}

namespace {

void write_text_atomic(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
    f << text;
    if (!f) throw std::runtime_error("write failed: " + tmp.string());
  }
  fs::rename(tmp, p);
}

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

TrainResult run_training(const ExperimentConfig& cfg_in, const TrainOptions& opt, const std::atomic<bool>& stop,
                         const std::function<void(const TrainProgress&)>& progress) {
  if (cfg_in.method == Method::lee) throw std::invalid_argument("train: method lee has nothing to train; use `huauv eval`");
  ExperimentConfig cfg = cfg_in;
  cfg.train.episodes = opt.episodes;
  cfg.seed = opt.seed;
  const fs::path dir(opt.out_dir);
  const std::string ckpt_file = checkpoint_path(opt.out_dir);
  const fs::path h5_file = dir / "train.h5";
  const fs::path h5_snapshot = dir / "train.snapshot.h5";  // consistent copy at each checkpoint
  const std::string identity = config_identity(cfg);

  auto agent = rl::make_agent(cfg.method, cfg.agent, kObsDim, kActDim, Rng::derive(opt.seed, 1));
  TrainLoopState loop;
  std::optional<io::H5Output> file;

  if (opt.resume) {
    if (!fs::exists(ckpt_file))
      throw std::runtime_error("--resume: no checkpoint at " + ckpt_file + " (start without --resume)");
    const CheckpointHeader h = load_checkpoint(ckpt_file, *agent, loop);
    if (!resume_config_matches(h.config_identity, cfg))
      throw std::runtime_error("--resume: " + ckpt_file +
                               " was written with a different config or seed; refusing to mix runs "
                               "(only train.episodes / --episodes may change)");
    // A finished run with an intact log is left exactly as it is (files, and the record of
    // the binary that trained it), so rerunning a batch script is a no-op.
    if (loop.episode >= opt.episodes && finished_log_intact(h5_file, loop.episode)) {
      TrainResult done;
      done.episodes_done = loop.episode;
      done.checkpoint = ckpt_file;
      return done;
    }
    // A kill during a flush can damage train.h5; the snapshot taken with the checkpoint is
    // then the consistent copy to continue from.
    auto open_log = [&]() -> io::Table& {
      file.emplace(io::H5Output::open_append(h5_file.string()));
      return file->table("/episodes", episode_columns());
    };
    io::Table* ep_ptr = nullptr;
    try {
      if (!fs::exists(h5_file)) throw io::IoError(h5_file.string() + " is missing");
      ep_ptr = &open_log();
    } catch (const io::IoError& e) {
      if (!fs::exists(h5_snapshot)) throw std::runtime_error("--resume: " + std::string(e.what()) + " and no snapshot exists");
      file.reset();
      fs::copy_file(h5_snapshot, h5_file, fs::copy_options::overwrite_existing);
      ep_ptr = &open_log();
    }
    io::Table& ep = *ep_ptr;
    if (ep.rows() < loop.episode)
      throw std::runtime_error("--resume: " + h5_file.string() + " holds " + std::to_string(ep.rows()) +
                               " episodes but the checkpoint is at " + std::to_string(loop.episode));
    ep.truncate(loop.episode);
    if (cfg.train.log_steps) file->table("/steps", step_columns()).truncate(loop.step_rows);
  } else {
    if (fs::exists(ckpt_file))
      throw std::runtime_error(opt.out_dir + " already holds a training run (" + ckpt_file +
                               "); pass --resume to continue it or choose another --out");
    fs::create_directories(dir);
    file.emplace(io::H5Output::create(h5_file.string()));
    // create() writes a .partial; training logs live in place so that a resume can append.
    file->set_attr("/", "kind", "train");
    file->set_attr("/", "config", opt.config_yaml);
    file->set_attr("/", "seed", opt.seed);
    file->set_attr("/", "version", version_string());
    file->set_attr("/", "git_commit", git_commit());
    file->set_attr("/", "method", method_name(cfg.method));
    file->set_attr("/", "scenario", cfg.scenario.name);
    file->table("/episodes", episode_columns());
    if (cfg.train.log_steps) file->table("/steps", step_columns());
    file->commit(false);
    file.emplace(io::H5Output::open_append(h5_file.string()));
    file->table("/episodes", episode_columns());
  }
  // The resolved config with the binary that started the run; a resume adds a line naming its
  // own binary, so a run continued by a newer build says so.
  const fs::path cfg_copy = dir / "config.yaml";
  if (opt.resume && fs::exists(cfg_copy)) {
    std::ifstream in(cfg_copy, std::ios::binary);
    std::ostringstream old;
    old << in.rdbuf();
    write_text_atomic(cfg_copy, old.str() + "# resumed at episode " + std::to_string(loop.episode) + " by huauv " +
                                    version_string() + "\n");
  } else {
    write_text_atomic(cfg_copy, "# huauv " + version_string() + "\n" + opt.config_yaml);
  }
  file->set_attr("/", "episodes_requested", opt.episodes);
  io::Table& ep_table = file->table("/episodes", episode_columns());
  io::Table* step_table = cfg.train.log_steps ? &file->table("/steps", step_columns()) : nullptr;

  const int keep_every = cfg.train.keep_checkpoints_every;
  auto keep_due = [&]() { return keep_every > 0 && loop.episode % keep_every == 0; };
  // A kept copy is a byte copy of the checkpoint taken with its train.snapshot.h5.
  auto save = [&]() {
    file->set_attr("/", "episodes_completed", loop.episode);
    loop.step_rows = step_table ? step_table->rows() : 0;
    file->snapshot(h5_snapshot.string());  // flushes, then copies
    save_checkpoint(ckpt_file, identity, *agent, loop);
    if (keep_due()) {
      const fs::path kept = kept_checkpoint_path(opt.out_dir, loop.episode);
      fs::create_directories(kept.parent_path());
      const fs::path tmp = kept.string() + ".tmp";
      fs::copy_file(ckpt_file, tmp, fs::copy_options::overwrite_existing);
      fs::rename(tmp, kept);
    }
  };

  NavEnv env(cfg);
  std::deque<double> recent;
  const auto t0 = std::chrono::steady_clock::now();
  const double wall_before = loop.wall_time;
  const std::int64_t steps_before = loop.env_steps, updates_before = loop.updates;
  const int start_episode = loop.episode;
  TrainResult result;
  Observation obs;
  float action_f[kActDim];

  while (loop.episode < opt.episodes) {
    if (stop.load()) {
      result.interrupted = true;
      break;
    }
    const int e = loop.episode;
    const bool is_eval = cfg.train.eval_every > 0 && (e + 1) % cfg.train.eval_every == 0;
    env.reset_training(Rng::derive(opt.seed, kEpisodeSeedStream + static_cast<std::uint64_t>(e) * 16),
                       static_cast<std::uint64_t>(e));
    EpisodeRecord rec;
    rec.episode = e;
    rec.eval = is_eval;
    double q_sum = 0, loss_sum = 0;
    int n_upd = 0;
    while (true) {
      obs = env.observation();
      agent->act(obs.data(), action_f, !is_eval);
      const Eigen::Vector3d action(action_f[0], action_f[1], action_f[2]);
      const StepResult sr = env.step(action);
      rec.ret += sr.reward;
      rec.arrivals += sr.arrived;
      if (step_table) {
        step_table->put(0, e);
        step_table->put(1, env.episode().step);
        step_table->put(2, env.vehicle().position.data(), 3);
        step_table->put(3, action_f, 3);
        step_table->put(4, env.episode().target.data(), 3);
        step_table->put(5, sr.reward);
        step_table->end_row();
      }
      if (!is_eval) {
        rl::store_transition(*agent, cfg.agent.arrival_repeats, obs.data(), action_f, static_cast<float>(sr.reward),
                             env.observation().data(), sr.arrived, sr.collision);
        ++loop.env_steps;
        loop.update_credit += cfg.agent.updates_per_step;
        while (loop.update_credit >= 1.0) {
          loop.update_credit -= 1.0;
          const rl::UpdateStats u = agent->update();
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
    if (!is_eval) agent->end_episode();
    rec.steps = env.episode().step;
    rec.t_air = env.episode().t_air;
    rec.t_under = env.episode().t_under;
    rec.env_steps = loop.env_steps;
    rec.updates = loop.updates;
    rec.alpha = agent->alpha();
    rec.mean_q = n_upd ? q_sum / n_upd : 0.0;
    rec.critic_loss = n_upd ? loss_sum / n_upd : 0.0;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rec.wall_time = wall_before + elapsed;
    loop.wall_time = rec.wall_time;

    io::Table& t = ep_table;
    t.put(0, rec.episode);
    t.put(1, rec.ret);
    t.put(2, rec.steps);
    t.put(3, rec.arrivals);
    t.put(4, rec.collision);
    t.put(5, rec.cause);
    t.put(6, rec.eval);
    t.put(7, rec.env_steps);
    t.put(8, rec.updates);
    t.put(9, rec.wall_time);
    t.put(10, rec.alpha);
    t.put(11, rec.mean_q);
    t.put(12, rec.critic_loss);
    t.put(13, rec.t_air);
    t.put(14, rec.t_under);
    t.end_row();
    ++loop.episode;

    recent.push_back(rec.ret);
    if (recent.size() > 100) recent.pop_front();
    if (progress) {
      TrainProgress p;
      p.episode = loop.episode;
      p.episodes = opt.episodes;
      double s = 0;
      for (double r : recent) s += r;
      p.avg_return = s / recent.size();
      p.env_steps_per_s = elapsed > 0 ? (loop.env_steps - steps_before) / elapsed : 0;
      p.updates_per_s = elapsed > 0 ? (loop.updates - updates_before) / elapsed : 0;
      p.eta_s = elapsed / std::max(1, loop.episode - start_episode) * (opt.episodes - loop.episode);
      p.last = &rec;
      progress(p);
    }
    if (loop.episode < opt.episodes && (loop.episode % cfg.train.checkpoint_every == 0 || keep_due())) save();
  }
  save();
  file->commit(loop.episode >= opt.episodes);
  result.episodes_done = loop.episode;
  result.checkpoint = ckpt_file;
  return result;
}

}  // namespace huauv
