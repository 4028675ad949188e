// The root attributes that say what made a result file, one writer for eval, grid and train
// files (docs/hdf5_schema.md, "Files written by huauv"), so that they cannot drift apart.
#pragma once
#include <cstdint>
#include <string>

namespace huauv {
struct ExperimentConfig;
enum class PolicyKind;
namespace io {
class H5Output;
}

// kind, config (the resolved YAML), seed, version, git_commit, method, scenario.
void write_run_attrs(io::H5Output& f, const std::string& kind, const std::string& config_yaml,
                     std::uint64_t seed, const ExperimentConfig& cfg);
// The policy flown by an eval or grid file: checkpoint ("" for none) and policy ("lee" for the
// Lee baseline, else the policy kind).
void write_policy_attrs(io::H5Output& f, const std::string& checkpoint, bool lee, PolicyKind kind);

}  // namespace huauv
