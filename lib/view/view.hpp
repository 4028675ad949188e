// `huauv view`: one self-contained HTML page that replays huauv's HDF5 files in 3-D
// (docs/viewer.md). The page's code is viewer/ (three.js), bundled at build time and compiled in
// (viewer_bundle.hpp); the flight data goes in as a JSON header with base64 little-endian columns.
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace huauv::view {

struct ViewCommand {
  std::vector<std::string> files;  // eval, grid or train files, any mix
  std::string out = "replay.html";
  // Trajectory rows embedded over all files, at most: beyond it every trial keeps every k-th
  // step and its last (the page says so). 100 trials x 500 steps is 50 100 rows.
  std::int64_t max_rows = 300000;
  // Fly the pairs of grid files again for the replay of their cells (grid_replay.hpp).
  bool replay_grids = true;
};

// What one file contributed, for the command's summary line and the tests.
struct FileSummary {
  std::string path, kind;
  std::int64_t trials = 0, rows = 0, rows_embedded = 0, stride = 1;
  bool trajectories = false;  // eval: the file's /trajectory; grid: its pairs flown again
  std::int64_t pairs = 0;      // grid
  double replay_seconds = 0;   // grid: the time its flights took
  std::string replay_why;      // grid: why its cells have no replay
};

struct PageData {
  std::string json;  // the <script id="huauv-data"> text
  std::vector<FileSummary> files;
};

// Reads and checks the files, and flies grid files' pairs again (cmd.replay_grids). A file that
// is no huauv file, is truncated or lacks a dataset the page needs throws UsageError naming the
// file and what is missing. A grid whose flights cannot be made or differ from its trials is no
// error: its page lists the trials, and `err` (if given) says why.
PageData read_page_data(const ViewCommand& cmd, std::ostream* err = nullptr);

// The whole page around `data_json`; throws std::runtime_error when this binary was built
// without the viewer bundle (no node/npm at build time).
std::string page_html(const std::string& data_json, const std::string& title);

// Reads, writes cmd.out atomically (nothing is written on bad input), prints one line a file
// and the page's size to `out`, progress and a grid without replay to `err`. Returns the exit
// code (0).
int run_view_command(const ViewCommand& cmd, std::ostream& out, std::ostream& err);

// RFC 4648 base64 (with padding).
std::string base64(const void* data, std::size_t n);

}  // namespace huauv::view
