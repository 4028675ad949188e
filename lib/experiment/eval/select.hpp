// Choosing a training's checkpoint on validation pairs (docs/navigator.md): every kept
// checkpoint (RUN/checkpoints/epNNNNN.bin) and the final one are flown, deterministically, over
// a fixed set of start/target pairs drawn over the tank's free space, air -> water and
// water -> air, and the one that solves most is copied to RUN/selected.bin. The pairs are not
// the success map's (whose air end is the scenario's air pose) nor Table II's: a pair whose end
// lies within `exclusion` of a named test's pose is drawn again. Ties go to the later checkpoint.
#pragma once
#include <atomic>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "config/params.hpp"
#include "env/nav_env.hpp"

namespace huauv {

struct ValidationPair {
  Vector3 start = Vector3::Zero(), target = Vector3::Zero();
  bool air_water = true;  // the direction: start in air, target under water
};

struct ValidationSpec {
  int pairs_per_direction = 50;
  std::uint64_t seed = 777;  // draws the pairs (its own stream) and the trial seeds seed + i
  double exclusion = 0.5;    // m from every named test's start and target
  // Of each pair's ends, this fraction drawn in the 1 m band along the walls' clearance limit
  // (task.tank_edge_fraction's rule, its default band), where uniform pairs saturate.
  double edge_fraction = 0.0;
};

// The validation pairs of a config (scenario, tank_clearance, goal heights), the same for every
// run of that scenario and spec: air -> water pairs first, then water -> air.
std::vector<ValidationPair> validation_pairs(const ExperimentConfig& cfg, const ValidationSpec& spec);

struct SelectionRow {
  int episode = 0;
  std::string checkpoint;  // relative to the run directory
  int solved_air_water = 0, solved_water_air = 0, pairs = 0;
  double score() const { return pairs ? static_cast<double>(solved_air_water + solved_water_air) / pairs : 0.0; }
};

struct SelectionResult {
  std::vector<SelectionRow> rows;  // in episode order
  int best = -1;                   // index in rows
};

// `huauv select RUN_DIR`: scores every checkpoint, writes RUN/selection.csv (one row a
// checkpoint) and RUN/selection.yaml (the pick, its score and the spec), and copies the pick to
// RUN/selected.bin, each atomically. Throws UsageError naming the run for a directory without
// checkpoints; `stop` (SIGINT) leaves every earlier output as it was.
// One trial at a time: a checkpoint takes seconds.
SelectionResult run_selection(const std::string& run_dir, const ValidationSpec& spec,
                              const std::atomic<bool>& stop, std::ostream& out);

}  // namespace huauv
