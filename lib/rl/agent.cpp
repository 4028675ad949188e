#include "rl/agent.hpp"

#include <stdexcept>
#include <string>

#include "config/config.hpp"
#include "rl/ddpg.hpp"
#include "rl/gemm.hpp"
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
  // No silent fallback: runs would differ by machine without saying so (rl/gemm.hpp).
  if (m != Method::lee && p.precision == Precision::bf16 && !gemm_bf16_available())
    throw ConfigError(std::string("agent.precision: bf16 needs a CPU with AVX512_BF16 (the avx512_bf16 flag of "
                                  "/proc/cpuinfo; AMD Zen 4 on, Intel Cooper Lake and Sapphire Rapids on)") +
                      (gemm_uses_avx512() ? "" : " and a binary built for AVX-512") +
                      "; this one has none. Use agent.precision: fp32 here (its results differ from bf16's)");
  switch (m) {
    case Method::ddpg: return std::make_unique<Ddpg>(p, obs_dim, act_dim, seed);
    case Method::sac: return std::make_unique<Sac>(p, obs_dim, act_dim, seed);
    case Method::td3: return std::make_unique<Td3>(p, obs_dim, act_dim, seed);
    case Method::lee: break;
  }
  throw std::invalid_argument(std::string("make_agent: method '") + method_name(m) + "' is not a learning agent");
}

}  // namespace huauv::rl
