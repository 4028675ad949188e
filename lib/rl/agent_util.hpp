// Pieces shared by the DDPG, SAC and TD3 agents: parameter resolution, critic losses and the
// checkpoint envelope / shape checks.
#pragma once
#include <cmath>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/framing.hpp"
#include "common/rng.hpp"
#include "config/params.hpp"
#include "rl/adam.hpp"
#include "rl/mlp.hpp"
#include "rl/noise.hpp"
#include "rl/replay.hpp"
#include "common/serialize.hpp"
#include "rl/thread_pool.hpp"

namespace huauv::rl {

inline GemmPrecision gemm_precision(Precision p) { return p == Precision::bf16 ? GemmPrecision::bf16 : GemmPrecision::fp32; }
inline const char* precision_name(Precision p) { return p == Precision::bf16 ? "bf16" : "fp32"; }

// GEMM buffers in agent.precision (std::invalid_argument for bf16 where the CPU lacks it;
// make_agent refuses that case first, naming the key). The learners' every scratch is one.
inline std::unique_ptr<GemmScratch> make_scratch(Precision p) {
  auto s = std::make_unique<GemmScratch>();
  s->set_precision(gemm_precision(p));
  return s;
}

enum class LossKind { mse, huber };

// critic_loss left unset: default_critic_loss(m), Huber for DDPG (the authors' code), MSE for SAC and TD3.
LossKind resolve_critic_loss(const AgentParams& p, Method m);
// tau left unset: default_tau(m), DDPG 0.001 (Lillicrap 2015), SAC/TD3 0.01 (docs/model.md §6).
double resolve_tau(const AgentParams& p, Method m);
// Rejects params the agents cannot run with (std::invalid_argument).
void validate_params(const AgentParams& p, int obs_dim, int act_dim);

// Mean critic loss over n samples and its gradient dL/dq (already divided by n):
//  mse:   L = 1/n sum (q - y)^2                  (torch.nn.functional.mse_loss)
//  huber: L = 1/n sum h(q - y), h(d) = d^2/2 for |d| <= 1, |d| - 1/2 otherwise
//                                                 (smooth_l1_loss / huber_loss, delta = 1)
template <class T>
T critic_loss_grad(const T* q, const T* y, int n, LossKind kind, T* dq) {
  T loss = 0;
  const T inv_n = T(1) / static_cast<T>(n);
  for (int i = 0; i < n; ++i) {
    const T d = q[i] - y[i];
    if (kind == LossKind::mse) {
      loss += d * d;
      dq[i] = T(2) * d * inv_n;
    } else if (std::abs(d) <= T(1)) {
      loss += T(0.5) * d * d;
      dq[i] = d * inv_n;
    } else {
      loss += std::abs(d) - T(0.5);
      dq[i] = (d > T(0) ? T(1) : T(-1)) * inv_n;
    }
  }
  return loss * inv_n;
}

// f(0) and f(1), the twin critics' independent work (SAC, TD3): side by side on the thread pool
// of `s` (the actor's products) when it has one, else one after the other. Each critic's
// products then run on its own one-thread buffers, so it computes what it computes alone.
template <class F>
void run_twin(GemmScratch& s, F&& f) {
  if (s.threads() >= 2) {
    auto chunk = [&](int c, int) { f(c); };
    s.pool().run(2, chunk);
  } else {
    f(0);
    f(1);
  }
}

// Both critics' loss and gradients (SAC, TD3): each critic forward on its workspace's input,
// the loss against y, and backward with weight gradients; the two side by side (run_twin).
// Returns the summed loss, and in *mean_q (when given) the mean of Q_1.
template <class T>
T twin_critic_loss(GemmScratch& s, Mlp<T>& q1, MlpWorkspace<T>& w1, Mlp<T>& q2, MlpWorkspace<T>& w2, const T* y,
                   int n, LossKind kind, T* mean_q) {
  T l[2];
  run_twin(s, [&](int i) {
    Mlp<T>& q = i == 0 ? q1 : q2;
    MlpWorkspace<T>& ws = i == 0 ? w1 : w2;
    q.forward(ws, n);
    l[i] = critic_loss_grad(ws.output(), y, n, kind, ws.grad_output());
    q.backward(ws, n, /*param_grads=*/true);  // leaves the outputs in place
  });
  if (mean_q) {
    T m = 0;
    for (int j = 0; j < n; ++j) m += w1.output()[j];
    *mean_q = m / static_cast<T>(n);
  }
  return l[0] + l[1];
}

// std::invalid_argument unless the batch holds n transitions of these dims (update_on).
void check_batch(const ReplayBatch& b, int obs_dim, int act_dim, int n);

// Writes the critic input [s; a] (obs+act rows) for n columns.
template <class T, class S>
void write_state_action(T* dst, const S* s, int obs_dim, const S* a, int act_dim, int n) {
  const int rows = obs_dim + act_dim;
  for (int j = 0; j < n; ++j) {
    T* d = dst + static_cast<std::size_t>(j) * rows;
    for (int i = 0; i < obs_dim; ++i) d[i] = static_cast<T>(s[static_cast<std::size_t>(j) * obs_dim + i]);
    for (int i = 0; i < act_dim; ++i) d[obs_dim + i] = static_cast<T>(a[static_cast<std::size_t>(j) * act_dim + i]);
  }
}

// ---- checkpoints ------------------------------------------------------------------------
// The agent's state is a frame (common/framing.hpp) "HUAUVAGT", version 1, whose one head
// field is the method.
extern const FrameFormat kAgentFrame;
struct NetShape {
  std::string name;
  std::vector<int> sizes;  // {in, hidden..., out}
};
// Header: obs/act dims, every network's layer shapes, replay capacity.
void write_header(ByteWriter& w, int obs_dim, int act_dim, const std::vector<NetShape>& nets,
                  int buffer_capacity);
// Throws FormatError naming the first mismatch, e.g.
// "checkpoint actor layer 1 is 256x512 but config wants 512x512".
void check_header(ByteReader& r, int obs_dim, int act_dim, const std::vector<NetShape>& nets,
                  int buffer_capacity);

void write_rng(ByteWriter& w, const Rng& rng);
void read_rng(ByteReader& r, Rng& rng, const char* what);

template <class T>
void write_params(ByteWriter& w, const std::string& name, const Mlp<T>& net) {
  w.put_string(name);
  w.put_array(net.params(), net.num_params());
}
template <class T>
void read_params(ByteReader& r, const std::string& name, Mlp<T>& net) {
  r.expect_tag(name);
  r.get_array(net.params(), net.num_params(), (name + " parameters").c_str());
}

// ---- one field list for both directions --------------------------------------------------
// Each agent lists its checkpoint payload once, in order, as
//   template <class Self, class Ar> static void fields(Self& agent, Ar& ar);
// and runs it with a SaveArchive (Self const: writes each field) or a LoadArchive (reads and
// checks each field), so save and load cannot drift apart and a new field is one line.

class SaveArchive {
 public:
  explicit SaveArchive(ByteWriter& w) : w_(w) {}
  void header(int obs_dim, int act_dim, const std::vector<NetShape>& nets, int buffer_capacity) {
    write_header(w_, obs_dim, act_dim, nets, buffer_capacity);
  }
  template <class T>
  void net(const std::string& name, const Mlp<T>& n) { write_params(w_, name, n); }
  template <class T>
  void adam(const Adam<T>& opt, const char* /*name*/) { opt.save(w_); }
  void replay(const ReplayBuffer& b) { b.save(w_); }
  void noise(const ExplorationNoise& n) { n.save(w_); }
  void rng(const Rng& r, const char* /*what*/) { write_rng(w_, r); }
  template <class T>
  void value(const T& v, const char* /*what*/) { w_.put<T>(v); }
  // Count and elements; the count is fixed by the config (LoadArchive checks it).
  template <class T>
  void array(const std::vector<T>& v, const char* /*what*/) { w_.put_vector(v); }

 private:
  ByteWriter& w_;
};

class LoadArchive {
 public:
  explicit LoadArchive(ByteReader& r) : r_(r) {}
  void header(int obs_dim, int act_dim, const std::vector<NetShape>& nets, int buffer_capacity) {
    check_header(r_, obs_dim, act_dim, nets, buffer_capacity);
  }
  template <class T>
  void net(const std::string& name, Mlp<T>& n) { read_params(r_, name, n); }
  template <class T>
  void adam(Adam<T>& opt, const char* name) { opt.load(r_, name); }
  void replay(ReplayBuffer& b) { b.load(r_); }
  void noise(ExplorationNoise& n) { n.load(r_); }
  void rng(Rng& r, const char* what) { read_rng(r_, r, what); }
  template <class T>
  void value(T& v, const char* what) { v = r_.get<T>(what); }
  template <class T>
  void array(std::vector<T>& v, const char* what) { r_.get_array(v.data(), v.size(), what); }

 private:
  ByteReader& r_;
};

// The envelope around fields(SaveArchive&).
template <class Fields>
void save_fields(ByteWriter& w, Method m, Fields&& fields) {
  const std::size_t begin = begin_frame(w, kAgentFrame, {static_cast<std::uint32_t>(m)});
  SaveArchive ar(w);
  fields(ar);
  end_frame(w, begin);
}
// The payload of the agent frame at r, which must hold a method-m agent.
ByteReader open_agent_frame(ByteReader& r, Method m);
// Opens the envelope, runs fields(LoadArchive&) and requires the payload to end there.
template <class Fields>
void load_fields(ByteReader& r, Method m, Fields&& fields) {
  ByteReader payload = open_agent_frame(r, m);
  LoadArchive ar(payload);
  fields(ar);
  if (!payload.at_end())
    throw FormatError("checkpoint has " + std::to_string(payload.remaining()) + " unexpected trailing payload bytes");
}

// `trained` as the agent type A (load_networks_from), or std::invalid_argument naming `method`.
template <class A, class Base>
const A& as_method(const Base& trained, const char* method) {
  const auto* t = dynamic_cast<const A*>(&trained);
  if (!t) throw std::invalid_argument(std::string("load_networks_from: the trained agent is not a ") + method + " agent");
  return *t;
}

// dst's parameters := src's (the networks' shapes must match: std::invalid_argument otherwise).
template <class T>
void copy_params(Mlp<T>& dst, const Mlp<T>& src, const char* name) {
  if (dst.sizes() != src.sizes())
    throw std::invalid_argument(std::string("load_networks_from: the ") + name + " networks differ in shape");
  std::copy(src.params(), src.params() + src.num_params(), dst.params());
}

}  // namespace huauv::rl
