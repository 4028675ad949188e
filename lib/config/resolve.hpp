// Stage 3 of resolving a config: the composed tree parsed (parser.hpp), the keys a config
// leaves to the method (agent.tau, agent.critic_loss) and the scenario's named test filled in,
// and the cross-field rules checked. Internal to lib/config.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "config/compose.hpp"

namespace huauv::config_detail {

// The typed config of a composed tree; `legacy` reads an older binary's stored sentinels.
ExperimentConfig resolve_tree(const Tree& t, const std::string& source, bool legacy);
// agent.tau and agent.critic_loss, where unset, to the method's defaults.
void resolve_agent(ExperimentConfig& c);
// A built-in scenario (env1, env2) as a config that names it gets it.
Scenario builtin_scenario(const std::string& name);
// Who set each key of the resolved config (`config show --sources`): a file, an option, or the default.
std::vector<std::pair<std::string, std::string>> collect_sources(const ExperimentConfig& c, const Origins& o);

}  // namespace huauv::config_detail
