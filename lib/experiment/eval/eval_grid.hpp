// Beyond Table II (docs/model.md §5.4): an agent or the Lee baseline flown over a grid of
// start/target pairs derived from the scenario geometry (docs/model.md §1), to show where it
// succeeds. Every pair is one run_eval (the Table II code path, trial i with seed S + i), so
// a pair with a Table II pose gives exactly that test's trials. One HDF5 file
// (docs/hdf5_schema.md, "huauv eval --grid"); user guide in docs/usage.md.
#pragma once
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "config/params.hpp"
#include "experiment/eval/eval.hpp"

namespace huauv {

enum class GridDirection : int { air_water = 0, water_air = 1 };
const char* grid_direction_name(GridDirection d);

// Which end of a pair moves over the grid. `water`: the water end, so both maps are over the
// same underwater cells (air -> water targets, water -> air starts, the air pose fixed).
// `target`: the targets, as the heading says (water -> air flies from the fixed water pose to
// air targets at the air pose's height).
enum class GridVary { water, target };

// The GRIDSPEC of `huauv eval --grid`; every key is optional.
struct GridSpec {
  double spacing = 1.0;              // lattice pitch in x and y, m, centred on the tank axis
  std::optional<double> clearance;   // from walls and riser surfaces; default collision_range + arrival_radius
  std::optional<Vec3d> air, water;   // fixed poses; default the scenario's named air/water test poses
  GridVary vary = GridVary::water;
  std::vector<GridDirection> directions = {GridDirection::air_water, GridDirection::water_air};
  bool riser_sides = true;           // 4 cells around every riser: near, far, left, right of the air pose
  int trials = 3;                    // per pair (trial i: seed S + i, as Table II)
};

// Reads a GRIDSPEC: empty = the defaults, text starting with '{' = an inline YAML mapping,
// anything else a YAML file. Throws ConfigError naming the file (or "--grid") and the key.
GridSpec parse_grid_spec(const std::string& spec);

enum class GridCellSource : int { lattice = 0, riser_side = 1, test = 2 };
enum class RiserSide : int { none = -1, near = 0, far = 1, left = 2, right = 3 };

// One x-y cell of the map: the varied end of a pair sits above or below it.
struct GridCell {
  double x = 0, y = 0;
  GridCellSource source = GridCellSource::lattice;
  int riser = -1;  // riser index for riser_side cells
  RiserSide side = RiserSide::none;
};

struct GridPair {
  int cell = 0;
  GridDirection direction = GridDirection::air_water;
  Vec3d start{}, target{};
  int test = -1;  // index in scenario.tests of the named test with exactly these poses, or -1
};

struct Grid {
  double spacing = 0, clearance = 0;
  Vec3d air{}, water{};
  GridVary vary = GridVary::water;
  int trials = 0;
  std::vector<GridCell> cells;
  std::vector<GridPair> pairs;  // direction by direction, cells in order
  int riser_sides_dropped = 0;  // riser-side cells that would break the clearance
};

// The grid of a config. Lattice and riser-side cells keep `clearance` from walls and riser
// surfaces; the named tests' cells are added as they are (the config validated them). Throws
// ConfigError naming the GRIDSPEC key for a pose that cannot be used.
Grid make_grid(const ExperimentConfig& cfg, const GridSpec& spec);

struct GridDirectionSummary {
  GridDirection direction = GridDirection::air_water;
  int pairs = 0;             // completed pairs
  int solved = 0;            // pairs whose every trial arrived
  int trials = 0, successes = 0;
  double solved_fraction() const { return pairs ? static_cast<double>(solved) / pairs : 0.0; }
  double success_fraction() const { return trials ? static_cast<double>(successes) / trials : 0.0; }
};

struct GridSummary {
  int pairs_requested = 0, pairs_completed = 0;
  bool interrupted = false;
  std::vector<GridDirectionSummary> directions;
  std::string lines() const;  // what `huauv eval --grid` prints, one line per direction
};

// Flies every pair of `grid` with run_eval (trials grid.trials, seeds opt.seed + i; opt's policy
// hooks as for `huauv eval`) and writes opt.out. `stop` is polled between trials: an
// interrupted grid keeps every completed trial and its file has complete = 0.
GridSummary run_grid(const ExperimentConfig& cfg, const std::string& config_yaml, const Grid& grid,
                     const EvalOptions& opt, const Policy& policy, const std::atomic<bool>& stop);

}  // namespace huauv
