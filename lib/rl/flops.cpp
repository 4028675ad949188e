#include "rl/flops.hpp"

#include <vector>

namespace huauv::rl {

namespace {
std::vector<double> sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<double> s{static_cast<double>(in)};
  for (int h : hidden) s.push_back(h);
  s.push_back(out);
  return s;
}
// One pass of all layers' products on a batch of n: sum_l 2 s_l s_{l+1} n.
double layers(const std::vector<double>& s, double n, std::size_t from = 0) {
  double f = 0;
  for (std::size_t l = from; l + 1 < s.size(); ++l) f += 2.0 * s[l] * s[l + 1] * n;
  return f;
}
double forward(const std::vector<double>& s, double n) { return layers(s, n); }
// Backward with weight gradients and no input gradient (dW for every layer, dX above layer 0).
double backward_params(const std::vector<double>& s, double n) { return layers(s, n) + layers(s, n, 1); }
// Backward for the input-gradient rows `rows` only (no weight gradients).
double backward_input(const std::vector<double>& s, double n, double rows) {
  return layers(s, n, 1) + 2.0 * rows * s[1] * n;
}
}  // namespace

UpdateFlops update_stage_flops(Method m, const AgentParams& p, int obs_dim, int act_dim) {
  const double n = p.batch_size, A = act_dim;
  const auto critic = sizes(obs_dim + act_dim, p.critic_hidden, 1);
  switch (m) {
    case Method::ddpg: {
      const auto actor = sizes(obs_dim, p.actor_hidden, act_dim);
      return {forward(actor, n) + forward(critic, n), forward(critic, n) + backward_params(critic, n),
              forward(actor, n) + forward(critic, n) + backward_input(critic, n, A) + backward_params(actor, n)};
    }
    case Method::sac: {
      const auto actor = sizes(obs_dim, p.actor_hidden, 2 * act_dim);
      // each sample is backpropagated through the one critic its min picked
      return {forward(actor, n) + 2 * forward(critic, n), 2 * (forward(critic, n) + backward_params(critic, n)),
              forward(actor, n) + 2 * forward(critic, n) + backward_input(critic, n, A) + backward_params(actor, n)};
    }
    case Method::td3: {
      const auto actor = sizes(obs_dim, p.actor_hidden, act_dim);
      const double act = forward(actor, n) + forward(critic, n) + backward_input(critic, n, A) + backward_params(actor, n);
      return {forward(actor, n) + 2 * forward(critic, n), 2 * (forward(critic, n) + backward_params(critic, n)),
              act / p.policy_delay};
    }
    case Method::lee: break;
  }
  return {};
}

double update_flops(Method m, const AgentParams& p, int obs_dim, int act_dim) {
  return update_stage_flops(m, p, obs_dim, act_dim).total();
}

double actor_inference_flops(Method m, const AgentParams& p, int obs_dim, int act_dim) {
  if (m == Method::lee) return 0.0;
  return forward(sizes(obs_dim, p.actor_hidden, m == Method::sac ? 2 * act_dim : act_dim), 1.0);
}

}  // namespace huauv::rl
