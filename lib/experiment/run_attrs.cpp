#include "experiment/run_attrs.hpp"

#include "config/config.hpp"
#include "experiment/eval/eval.hpp"
#include "experiment/version.hpp"
#include "io/h5_output.hpp"

namespace huauv {

void write_run_attrs(io::H5Output& f, const std::string& kind, const std::string& config_yaml,
                     std::uint64_t seed, const ExperimentConfig& cfg) {
  f.set_attr("/", "kind", kind);
  f.set_attr("/", "config", config_yaml);
  f.set_attr("/", "seed", seed);
  f.set_attr("/", "version", version_string());
  f.set_attr("/", "git_commit", git_commit());
  f.set_attr("/", "method", method_name(cfg.method));
  f.set_attr("/", "scenario", cfg.scenario.name);
}

void write_policy_attrs(io::H5Output& f, const std::string& checkpoint, bool lee, PolicyKind kind) {
  f.set_attr("/", "checkpoint", checkpoint);
  f.set_attr("/", "policy", std::string(lee ? "lee" : policy_kind_name(kind)));
}

}  // namespace huauv
