#include <spdlog/spdlog.h>

#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/eval/eval_grid.hpp"

namespace huauv {

int run_grid_command(const ExperimentConfig& cfg, const EvalCommand& cmd, EvalOptions opt, const Policy& policy,
                     const std::atomic<bool>& stop, std::ostream& out) {
  GridSpec spec = parse_grid_spec(*cmd.grid);
  if (cmd.trials_given) spec.trials = cmd.trials;
  const Grid grid = make_grid(cfg, spec);
  out << "grid: " << grid.cells.size() << " cells (clearance " << grid.clearance << " m), " << grid.pairs.size()
      << " pairs, " << grid.trials << " trials each (seeds " << cmd.seed << ".." << cmd.seed + grid.trials - 1 << ")\n";
  if (grid.riser_sides_dropped)
    spdlog::warn("{} riser-side cells left out: they would lie within the clearance of a wall or another riser",
                 grid.riser_sides_dropped);
  create_output_parent(opt.out);
  const GridSummary s = run_grid(cfg, dump_config(cfg), grid, opt, policy, stop);
  out << s.lines();
  spdlog::info("wrote {}", opt.out);
  return s.interrupted ? 130 : 0;
}

}  // namespace huauv
