#include "rl/agent_util.hpp"

#include <stdexcept>

#include "config/names.hpp"

namespace huauv::rl {

const FrameFormat kAgentFrame{{'H', 'U', 'A', 'U', 'V', 'A', 'G', 'T'}, 1, "agent checkpoint", 1};

namespace {
std::string shape_str(int out, int in) { return std::to_string(out) + "x" + std::to_string(in); }
}  // namespace

LossKind resolve_critic_loss(const AgentParams& p, Method m) {
  return p.critic_loss.value_or(default_critic_loss(m)) == CriticLoss::huber ? LossKind::huber : LossKind::mse;
}

double resolve_tau(const AgentParams& p, Method m) { return p.tau.value_or(default_tau(m)); }

void validate_params(const AgentParams& p, int obs_dim, int act_dim) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("agent: " + what); };
  if (obs_dim <= 0 || act_dim <= 0) bad("obs and act dims must be positive");
  for (int h : p.actor_hidden)
    if (h <= 0) bad("actor_hidden widths must be positive");
  for (int h : p.critic_hidden)
    if (h <= 0) bad("critic_hidden widths must be positive");
  if (p.batch_size <= 0) bad("batch_size must be positive");
  if (p.buffer_size <= 0) bad("buffer_size must be positive");
  if (p.warmup < 0) bad("warmup must be >= 0");
  if (!(p.actor_lr > 0) || !(p.critic_lr > 0)) bad("learning rates must be positive");
  if (!(p.alpha_lr >= 0)) bad("alpha_lr must be >= 0 (0: fixed temperature)");
  if (!(p.gamma >= 0 && p.gamma <= 1)) bad("gamma must be in [0, 1]");
  if (p.tau && !(*p.tau >= 0.0 && *p.tau <= 1.0)) bad("tau must be in [0, 1]");
  if (p.grad_clip < 0) bad("grad_clip must be >= 0");
  if (p.noise_sigma < 0 || p.noise_sigma_min < 0) bad("noise sigmas must be >= 0");
  if (!(p.init_alpha > 0)) bad("init_alpha must be positive");
  if (p.policy_delay <= 0) bad("policy_delay must be positive");
  if (p.target_noise < 0 || p.target_noise_clip < 0) bad("target noise and clip must be >= 0");
}

void check_batch(const ReplayBatch& b, int obs_dim, int act_dim, int n) {
  if (b.size() != n || b.done.size() != n || b.s.rows() != obs_dim || b.s.cols() != n || b.a.rows() != act_dim ||
      b.a.cols() != n || b.s2.rows() != obs_dim || b.s2.cols() != n)
    throw std::invalid_argument("update_on: the batch must hold batch_size = " + std::to_string(n) +
                                " transitions of obs dim " + std::to_string(obs_dim) + " and act dim " +
                                std::to_string(act_dim));
}

ByteReader open_agent_frame(ByteReader& r, Method m) {
  const Frame f = read_frame(r, kAgentFrame, FrameEnd::any);
  const std::uint32_t method = f.head[0];
  if (method != static_cast<std::uint32_t>(m)) {
    const char* got = method <= static_cast<std::uint32_t>(Method::td3) ? method_name(static_cast<Method>(method)) : "unknown";
    throw FormatError(std::string("checkpoint holds a ") + got + " agent but config wants " + method_name(m));
  }
  return f.payload;
}

void write_header(ByteWriter& w, int obs_dim, int act_dim, const std::vector<NetShape>& nets,
                  int buffer_capacity) {
  w.put<std::int32_t>(obs_dim);
  w.put<std::int32_t>(act_dim);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(nets.size()));
  for (const auto& n : nets) {
    w.put_string(n.name);
    w.put<std::uint32_t>(static_cast<std::uint32_t>(n.sizes.size() - 1));
    for (std::size_t l = 0; l + 1 < n.sizes.size(); ++l) {
      w.put<std::int32_t>(n.sizes[l + 1]);  // out
      w.put<std::int32_t>(n.sizes[l]);      // in
    }
  }
  w.put<std::int32_t>(buffer_capacity);
}

void check_header(ByteReader& r, int obs_dim, int act_dim, const std::vector<NetShape>& nets,
                  int buffer_capacity) {
  const auto od = r.get<std::int32_t>("obs dim");
  const auto ad = r.get<std::int32_t>("act dim");
  if (od != obs_dim || ad != act_dim)
    throw FormatError("checkpoint has obs/act dims " + std::to_string(od) + "/" + std::to_string(ad) +
                      " but config wants " + std::to_string(obs_dim) + "/" + std::to_string(act_dim));
  const auto count = r.get<std::uint32_t>("network count");
  if (count != nets.size())
    throw FormatError("checkpoint holds " + std::to_string(count) + " networks but config wants " +
                      std::to_string(nets.size()));
  for (const auto& n : nets) {
    const std::string name = r.get_string("network name", 64);
    if (name != n.name)
      throw FormatError("checkpoint network '" + name + "' found where '" + n.name + "' was expected");
    const auto layers = r.get<std::uint32_t>("layer count");
    const auto want = static_cast<std::uint32_t>(n.sizes.size() - 1);
    if (layers != want)
      throw FormatError("checkpoint " + n.name + " has " + std::to_string(layers) + " layers but config wants " +
                        std::to_string(want));
    for (std::uint32_t l = 0; l < layers; ++l) {
      const auto out = r.get<std::int32_t>("layer rows");
      const auto in = r.get<std::int32_t>("layer cols");
      if (out != n.sizes[l + 1] || in != n.sizes[l])
        throw FormatError("checkpoint " + n.name + " layer " + std::to_string(l) + " is " + shape_str(out, in) +
                          " but config wants " + shape_str(n.sizes[l + 1], n.sizes[l]));
    }
  }
  const auto cap = r.get<std::int32_t>("buffer capacity");
  if (cap != buffer_capacity)
    throw FormatError("checkpoint replay buffer capacity is " + std::to_string(cap) + " but config wants " +
                      std::to_string(buffer_capacity));
}

void write_rng(ByteWriter& w, const Rng& rng) {
  const auto& s = rng.state();
  for (auto v : s.s) w.put<std::uint64_t>(v);
  w.put<double>(s.cached_normal);
  w.put<std::uint64_t>(s.has_cached);
}

void read_rng(ByteReader& r, Rng& rng, const char* what) {
  Rng::State s;
  for (auto& v : s.s) v = r.get<std::uint64_t>(what);
  s.cached_normal = r.get<double>(what);
  s.has_cached = r.get<std::uint64_t>(what);
  if (s.has_cached > 1) throw FormatError(std::string("checkpoint ") + what + " state is invalid");
  if ((s.s[0] | s.s[1] | s.s[2] | s.s[3]) == 0)
    throw FormatError(std::string("checkpoint ") + what + " state is all zero (invalid for xoshiro)");
  rng.set_state(s);
}

}  // namespace huauv::rl
