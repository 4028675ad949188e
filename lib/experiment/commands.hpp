// The subcommands of `huauv`, as library calls with plain options. They print to `out` and
// return the process exit code; apps/huauv only parses arguments and calls them.
#pragma once
#include <atomic>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/params.hpp"
#include "experiment/eval/eval.hpp"

namespace huauv {

namespace rl {
class Agent;
}
struct PolicyFile;
class ContinuedTrainingTest;

// A bad command line that the argument parser cannot see (e.g. --checkpoint for method lee).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LoadedConfig {
  ExperimentConfig cfg;
  std::string source;  // file path or "<default>"
  // task.rng_streams set by the config or an option (key_given): a resume, or an eval of a
  // checkpoint, then keeps it; otherwise they take the checkpoint's (run_training).
  bool rng_streams_given = false;
};

// The start and target are the config's (scenario.start, scenario.target): the command line
// sets them as config keys, so that they are checked as in a file.
struct EvalCommand {
  int trials = 100;
  std::uint64_t seed = 0;
  std::string out = "eval.h5";
  std::string checkpoint;
  std::string policy;  // a policy file (docs/policy_format.md), instead of checkpoint
  bool record_trajectories = true;
  // --grid [GRIDSPEC] (experiment/eval/eval_grid.hpp): fly a grid of start/target pairs instead of
  // one; `trials` then sets the trials per pair only if trials_given (else the GRIDSPEC's).
  std::optional<std::string> grid;
  bool trials_given = false;
};

struct TrainCommand {
  int episodes = 1000;
  std::uint64_t seed = 0;
  std::string out = "run";
  bool resume = false;
};

// Creates the missing folders above an output file (`eval --out runs/eval/x.h5`), as train does
// for its --out; throws std::runtime_error naming the folder when it cannot.
void create_output_parent(const std::string& file);
// `name` if no file of that name exists, else the first free NAME-2.EXT, NAME-3.EXT, ...: the
// default output of `eval` (eval.h5, grid.h5), so that a default never overwrites a result.
std::string unused_output_path(const std::string& name);

// The policy that `huauv eval` flies and the EvalOptions hooks it needs (policy_kind,
// learner_state, begin_trial, the continued-training hooks; `checkpoint` for provenance): from
// `policy_file` (a .policy, checked against cfg, named `config_source` in messages), from
// `checkpoint` (methods ddpg, sac, td3) or, for method lee, none (an empty Policy). Throws
// UsageError for a missing or contradictory source, FormatError for a bad file. `huauv view`
// builds a grid file's policy with it too, to fly the grid's pairs again (docs/viewer.md).
struct EvalPolicy {
  Policy policy;
  EvalOptions opt;  // the hooks above only; trials, seed, out and poses are the caller's
  std::unique_ptr<rl::Agent> agent;
  std::shared_ptr<PolicyFile> shipped;
  std::unique_ptr<ContinuedTrainingTest> continued;  // eval.continue_training
  int trained_rng_streams = 0;  // the checkpoint's task.rng_streams (0: no checkpoint, or unread)
  EvalPolicy();
  ~EvalPolicy();
};
std::unique_ptr<EvalPolicy> make_eval_policy(const ExperimentConfig& cfg, const std::string& config_source,
                                             const std::string& checkpoint, const std::string& policy_file,
                                             std::uint64_t seed);

int run_eval_command(const LoadedConfig& c, const EvalCommand& cmd, const std::atomic<bool>& stop, std::ostream& out);
// The --grid part of run_eval_command, with the policy and its hooks built (commands_grid.cpp).
int run_grid_command(const ExperimentConfig& cfg, const EvalCommand& cmd, EvalOptions opt, const Policy& policy,
                     const std::atomic<bool>& stop, std::ostream& out);
int run_train_command(const LoadedConfig& c, const TrainCommand& cmd, const std::atomic<bool>& stop, std::ostream& out);
int run_bench_command(const LoadedConfig& c, double seconds, bool json, std::ostream& out);
// Table II (table2.md, table2.csv) and provenance.md from RUN_DIR/eval/*.h5 and RUN_DIR/train/*.
int run_report_command(const std::string& run_dir, std::ostream& out);
// The same from eval files and/or published per-seed CSVs (`--seeds-csv`, the columns of
// table2_seeds.csv), into `out_dir` (default RUN_DIR); `causes`: measured causes of the rows
// whose paper value lies outside our interval (env,test,method,cause).
struct ReportCommand {
  std::string run_dir;  // may be empty when seeds_csv is not
  std::vector<std::string> seeds_csv;
  std::string out_dir;
  std::string causes;
};
int run_report_command(const ReportCommand& cmd, std::ostream& out);

}  // namespace huauv
