#include "rl/agent.hpp"

#include <stdexcept>
#include <string>

#include "rl/ddpg.hpp"
#include "rl/sac.hpp"
#include "rl/td3.hpp"

namespace huauv::rl {

int store_transition(Agent& agent, int arrival_repeats, const float* s, const float* a, float r, const float* s2,
                     bool arrived, bool terminal) {
  const int pushes = arrived ? arrival_repeats : 1;
  for (int k = 0; k < pushes; ++k) agent.store(s, a, r, s2, terminal);
  return pushes;
}

std::unique_ptr<Agent> make_agent(Method m, const AgentParams& p, int obs_dim, int act_dim,
                                  std::uint64_t seed) {
  switch (m) {
    case Method::ddpg: return std::make_unique<Ddpg>(p, obs_dim, act_dim, seed);
    case Method::sac: return std::make_unique<Sac>(p, obs_dim, act_dim, seed);
    case Method::td3: return std::make_unique<Td3>(p, obs_dim, act_dim, seed);
    case Method::lee: break;
  }
  throw std::invalid_argument(std::string("make_agent: method '") + method_name(m) + "' is not a learning agent");
}

}  // namespace huauv::rl
