// The output directory of a training run (layout in train.hpp) and what is written to it: the
// episode log train.h5 with its snapshot, the config copy, and checkpoint.bin with its kept
// copies on the checkpoint cadence. run_training (train.cpp) owns the loop.
#pragma once
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "config/params.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/log_tables.hpp"
#include "experiment/train/train.hpp"
#include "io/h5_schema.hpp"

namespace huauv {

struct RunPaths {
  explicit RunPaths(const std::string& out_dir);
  std::string out_dir;
  std::filesystem::path dir, h5, snapshot, config_copy, lock;
  std::string checkpoint;
};

// One run, one writer: an exclusive flock(2) on DIR/.lock, held for the run's lifetime. The
// kernel drops it when the process ends however it ends (SIGKILL included), so a killed job
// leaves no lock behind, only its holder line, which the next holder overwrites. The file is
// never deleted: unlinking a lock file lets two processes lock two different inodes.
// Acquiring creates DIR; a busy DIR throws RunBusyError naming the holder, having written nothing.
class RunLock {
 public:
  explicit RunLock(const RunPaths& p);
  ~RunLock();  // empties the holder line, then closes (releasing the lock)
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

// The trainings running now beside the run directory `dir`: the other directories in its parent
// whose lock holder line names this host and a live process (a killed holder's line names a dead
// one; a finished holder empties it). It only reads, taking no lock, so that a sibling starting
// at the same moment is never refused. For compute.fill_cores.
int other_trainings(const std::filesystem::path& dir);

// Another process holds the run directory (exit 1 in the CLI: a runtime condition, not bad input).
struct RunBusyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// DIR/train.h5, open for appending for the whole run.
class TrainLog {
 public:
  // A new run: creates DIR and train.h5 (root attributes, empty tables), then reopens it.
  static TrainLog create(const RunPaths& p, const ExperimentConfig& cfg, const TrainOptions& opt);
  // A resumed run: reopens train.h5, or the snapshot taken with the checkpoint when train.h5 is
  // missing or damaged, and cuts it to the checkpoint's rows.
  static TrainLog reopen(const RunPaths& p, const ExperimentConfig& cfg, const TrainLoopState& loop);

  void append(const EpisodeRecord& r) { episodes_->append(r); }
  void append(const StepRow& r) { steps_->append(r); }
  bool logs_steps() const { return steps_.has_value(); }
  std::int64_t step_rows() const { return steps_ ? steps_->rows() : 0; }
  io::H5Output& file() { return *file_; }

 private:
  TrainLog(const RunPaths& p, const ExperimentConfig& cfg);
  std::optional<io::H5Output> file_;
  std::optional<io::TableOf<EpisodeRecord>> episodes_;
  std::optional<io::TableOf<StepRow>> steps_;
};

// DIR/config.yaml: the resolved config with the binary that started the run; a resume appends
// a line naming its own binary, so a run continued by a newer build says so.
void write_config_copy(const RunPaths& p, const TrainOptions& opt, int resumed_at_episode);

// checkpoint.bin every train.checkpoint_every episodes (with a snapshot of the log, so that the
// two always match), and a kept copy every train.keep_checkpoints_every episodes.
class CheckpointCadence {
 public:
  CheckpointCadence(const RunPaths& p, const TrainParams& train, std::string identity)
      : p_(p), train_(train), identity_(std::move(identity)) {}
  // After `episode` episodes of `episodes`: is a save due before the final one?
  bool due(int episode, int episodes) const {
    return episode < episodes && (episode % train_.checkpoint_every == 0 || keep_due(episode));
  }
  void save(TrainLog& log, const rl::Agent& agent, TrainLoopState& loop) const;

 private:
  bool keep_due(int episode) const {
    return train_.keep_checkpoints_every > 0 && episode % train_.keep_checkpoints_every == 0;
  }
  const RunPaths& p_;
  TrainParams train_;
  std::string identity_;
};

}  // namespace huauv
