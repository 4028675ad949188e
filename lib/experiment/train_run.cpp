#include "experiment/train_run.hpp"

#include <fstream>
#include <sstream>

#include "config/config.hpp"
#include "experiment/version.hpp"
#include "io/atomic_file.hpp"

namespace huauv {

namespace fs = std::filesystem;

RunPaths::RunPaths(const std::string& out)
    : out_dir(out),
      dir(out),
      h5(dir / "train.h5"),
      snapshot(dir / "train.snapshot.h5"),  // consistent copy at each checkpoint
      config_copy(dir / "config.yaml"),
      checkpoint(checkpoint_path(out)) {}

TrainLog::TrainLog(const RunPaths& p, const ExperimentConfig& cfg) {
  file_.emplace(io::H5Output::open_append(p.h5.string()));
  episodes_.emplace(*file_, "/episodes");
  if (cfg.train.log_steps) steps_.emplace(*file_, "/steps");
}

TrainLog TrainLog::create(const RunPaths& p, const ExperimentConfig& cfg, const TrainOptions& opt) {
  fs::create_directories(p.dir);
  {
    // create() writes a .partial; training logs live in place so that a resume can append.
    io::H5Output f = io::H5Output::create(p.h5.string());
    f.set_attr("/", "kind", "train");
    f.set_attr("/", "config", opt.config_yaml);
    f.set_attr("/", "seed", opt.seed);
    f.set_attr("/", "version", version_string());
    f.set_attr("/", "git_commit", git_commit());
    f.set_attr("/", "method", method_name(cfg.method));
    f.set_attr("/", "scenario", cfg.scenario.name);
    io::TableOf<EpisodeRecord>(f, "/episodes");
    if (cfg.train.log_steps) io::TableOf<StepRow>(f, "/steps");
    f.commit(false);
  }
  return TrainLog(p, cfg);
}

TrainLog TrainLog::reopen(const RunPaths& p, const ExperimentConfig& cfg, const TrainLoopState& loop) {
  // A kill during a flush can damage train.h5; the snapshot taken with the checkpoint is then
  // the consistent copy to continue from.
  std::optional<TrainLog> log;
  try {
    if (!fs::exists(p.h5)) throw io::IoError(p.h5.string() + " is missing");
    log.emplace(TrainLog(p, cfg));
  } catch (const io::IoError& e) {
    if (!fs::exists(p.snapshot))
      throw std::runtime_error("--resume: " + std::string(e.what()) + " and no snapshot exists");
    log.reset();
    io::copy_file_atomic(p.snapshot.string(), p.h5.string());
    log.emplace(TrainLog(p, cfg));
  }
  if (log->episodes_->rows() < loop.episode)
    throw std::runtime_error("--resume: " + p.h5.string() + " holds " + std::to_string(log->episodes_->rows()) +
                             " episodes but the checkpoint is at " + std::to_string(loop.episode));
  log->episodes_->truncate(loop.episode);
  if (log->steps_) log->steps_->truncate(loop.step_rows);
  return std::move(*log);
}

void write_config_copy(const RunPaths& p, const TrainOptions& opt, int resumed_at_episode) {
  if (opt.resume && fs::exists(p.config_copy)) {
    std::ifstream in(p.config_copy, std::ios::binary);
    std::ostringstream old;
    old << in.rdbuf();
    io::write_file_atomic(p.config_copy.string(), old.str() + "# resumed at episode " +
                                                      std::to_string(resumed_at_episode) + " by huauv " +
                                                      version_string() + "\n");
  } else {
    io::write_file_atomic(p.config_copy.string(), "# huauv " + version_string() + "\n" + opt.config_yaml);
  }
}

void CheckpointCadence::save(TrainLog& log, const rl::Agent& agent, TrainLoopState& loop) const {
  log.file().set_attr("/", "episodes_completed", loop.episode);
  loop.step_rows = log.step_rows();
  log.file().snapshot(p_.snapshot.string());  // flushes, then copies
  save_checkpoint(p_.checkpoint, identity_, agent, loop);
  // A kept copy is a byte copy of the checkpoint taken with its train.snapshot.h5.
  if (keep_due(loop.episode)) {
    const fs::path kept = kept_checkpoint_path(p_.out_dir, loop.episode);
    fs::create_directories(kept.parent_path());
    io::copy_file_atomic(p_.checkpoint, kept.string());
  }
}

}  // namespace huauv
