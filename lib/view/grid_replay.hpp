// `huauv view` of a grid file: grid files keep no trajectories, so the view flies the grid's
// pairs again, from the file's own config and policy source, with run_eval (the code path of
// `huauv eval --grid`: one run_eval per pair, trial i with seed S + i), and embeds the flights
// as the replay of every cell (docs/viewer.md). The re-flown trials are checked against the
// file's /trials: a difference (another binary, a changed checkpoint) drops the replay.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/h5_output.hpp"

namespace huauv::view {

// Trajectory columns as the page embeds them (the /trajectory datasets of an eval file),
// widths 1, 3, 4, beams, 1, 1, 1, 3; reward and linear_velocity may be empty (older files).
struct TrajectoryColumns {
  std::vector<std::int64_t> trial, step;
  std::vector<double> time, position, orientation, ranges, medium, distance, reward, linear_velocity;
  int beams = 0;
  std::int64_t rows() const { return static_cast<std::int64_t>(trial.size()); }
};

struct GridReplay {
  bool ok = false;
  std::string why;            // why there is no replay (when !ok)
  TrajectoryColumns flights;  // `trial` is the row of the trial in /trials
  std::int64_t trials = 0;    // trials flown and found equal to the file's
  double seconds = 0;         // wall time of the flights
};

// Flies every trial of the grid file `r` (opened from `path`) again and compares its outcome,
// collision cause, steps, t_air, t_under and final distance with the file's /trials row. The
// policy source is the file's `checkpoint` attribute (a .policy or a checkpoint.bin, as given
// to `huauv eval`, tried as written and then beside the grid file), none for method lee.
// Never throws for a replay that cannot be made: it returns ok = false and the reason.
GridReplay replay_grid(const std::string& path, const io::H5Reader& r);

}  // namespace huauv::view
