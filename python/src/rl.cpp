// huauv._core.rl: one DDPG, SAC or TD3 learner of lib/rl with its weights as NumPy arrays and
// update_on() on a given batch and noise, for cross-checks against other implementations
// (docs/python.md, tests/python/test_torch_crosscheck.py).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "binding.hpp"
#include "rl/ddpg.hpp"
#include "rl/sac.hpp"
#include "rl/td3.hpp"

namespace huauv::py_binding {

namespace {

using rl::Mlp;
using Arr = py::array_t<float, py::array::c_style | py::array::forcecast>;

AgentParams params_from(const py::dict& d) {
  AgentParams p;
  for (const auto& [k, v] : d) {
    const auto key = py::cast<std::string>(k);
    if (key == "actor_hidden") p.actor_hidden = py::cast<std::vector<int>>(v);
    else if (key == "critic_hidden") p.critic_hidden = py::cast<std::vector<int>>(v);
    else if (key == "actor_lr") p.actor_lr = py::cast<double>(v);
    else if (key == "critic_lr") p.critic_lr = py::cast<double>(v);
    else if (key == "alpha_lr") p.alpha_lr = py::cast<double>(v);
    else if (key == "gamma") p.gamma = py::cast<double>(v);
    else if (key == "tau") p.tau = py::cast<double>(v);
    else if (key == "batch_size") p.batch_size = py::cast<int>(v);
    else if (key == "grad_clip") p.grad_clip = py::cast<double>(v);
    else if (key == "init_alpha") p.init_alpha = py::cast<double>(v);
    else if (key == "target_entropy") p.target_entropy = py::cast<double>(v);
    else if (key == "policy_delay") p.policy_delay = py::cast<int>(v);
    else if (key == "target_noise") p.target_noise = py::cast<double>(v);
    else if (key == "target_noise_clip") p.target_noise_clip = py::cast<double>(v);
    else if (key == "critic_loss") {
      const auto s = py::cast<std::string>(v);
      if (s == "mse") p.critic_loss = CriticLoss::mse;
      else if (s == "huber") p.critic_loss = CriticLoss::huber;
      else throw py::value_error("rl.Agent: critic_loss must be 'mse' or 'huber', not '" + s + "'");
    } else {
      throw py::value_error("rl.Agent: unknown parameter '" + key + "'");
    }
  }
  // update_on never looks at the replay buffer; keep it small.
  p.buffer_size = std::max(1, p.batch_size);
  return p;
}

// [W0 (out x in), b0, W1, b1, ...], W row-major as torch.nn.Linear.weight.
py::list get_net(const Mlp<float>& net) {
  py::list out;
  for (int l = 0; l < net.num_layers(); ++l) {
    Arr w({net.layer_out(l), net.layer_in(l)});
    Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        w.mutable_data(), net.layer_out(l), net.layer_in(l)) = net.weight(l);
    Arr b(net.layer_out(l));
    std::copy_n(net.bias(l).data(), net.layer_out(l), b.mutable_data());
    out.append(w);
    out.append(b);
  }
  return out;
}

void set_net(Mlp<float>& net, const std::string& name, const py::handle& arrays) {
  const auto list = py::cast<std::vector<py::object>>(arrays);
  if (static_cast<int>(list.size()) != 2 * net.num_layers())
    throw py::value_error("rl.Agent.set_weights: '" + name + "' needs " + std::to_string(2 * net.num_layers()) +
                          " arrays (W, b per layer), got " + std::to_string(list.size()));
  for (int l = 0; l < net.num_layers(); ++l) {
    const Arr w = Arr::ensure(list[2 * l]), b = Arr::ensure(list[2 * l + 1]);
    if (!w || w.ndim() != 2 || w.shape(0) != net.layer_out(l) || w.shape(1) != net.layer_in(l) || !b ||
        b.ndim() != 1 || b.shape(0) != net.layer_out(l))
      throw py::value_error("rl.Agent.set_weights: '" + name + "' layer " + std::to_string(l) + " needs W of shape (" +
                            std::to_string(net.layer_out(l)) + ", " + std::to_string(net.layer_in(l)) +
                            ") and b of shape (" + std::to_string(net.layer_out(l)) + ",)");
    net.weight(l) = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        w.data(), net.layer_out(l), net.layer_in(l));
    std::copy_n(b.data(), net.layer_out(l), net.bias(l).data());
  }
}

class PyAgent {
 public:
  PyAgent(const std::string& method, int obs_dim, int act_dim, const py::dict& params, std::uint64_t seed)
      : p_(params_from(params)), obs_dim_(obs_dim), act_dim_(act_dim) {
    try {
      const std::optional<Method> m = method_from_name(method);
      if (m == Method::ddpg) ddpg_ = std::make_unique<rl::Ddpg>(p_, obs_dim, act_dim, seed);
      else if (m == Method::sac) sac_ = std::make_unique<rl::Sac>(p_, obs_dim, act_dim, seed);
      else if (m == Method::td3) td3_ = std::make_unique<rl::Td3>(p_, obs_dim, act_dim, seed);
      else throw py::value_error("rl.Agent: method must be 'ddpg', 'sac' or 'td3', not '" + method + "'");
      m_ = *m;
    } catch (const std::invalid_argument& e) {
      throw py::value_error(std::string("rl.Agent: ") + e.what());
    }
    batch_.resize(obs_dim, act_dim, p_.batch_size);
  }

  std::map<std::string, Mlp<float>*> nets() {
    if (ddpg_) {
      auto& n = ddpg_->learner();
      return {{"actor", &n.actor}, {"critic", &n.critic}, {"actor_target", &n.actor_target},
              {"critic_target", &n.critic_target}};
    }
    if (td3_) {
      auto& n = td3_->learner();
      return {{"actor", &n.actor}, {"q1", &n.q1}, {"q2", &n.q2}, {"actor_target", &n.actor_target},
              {"q1_target", &n.q1_target}, {"q2_target", &n.q2_target}};
    }
    auto& n = sac_->learner();
    return {{"actor", &n.actor}, {"q1", &n.q1}, {"q2", &n.q2}, {"q1_target", &n.q1_target},
            {"q2_target", &n.q2_target}};
  }

  py::dict get_weights() {
    py::dict d;
    for (auto& [name, net] : nets()) d[py::str(name)] = get_net(*net);
    if (sac_) {
      Arr la(1);
      la.mutable_data()[0] = sac_->log_alpha();
      d["log_alpha"] = la;
    }
    return d;
  }

  void set_weights(const py::dict& d) {
    auto ns = nets();
    for (const auto& [k, v] : d) {
      const auto key = py::cast<std::string>(k);
      if (sac_ && key == "log_alpha") {
        const Arr a = Arr::ensure(v);
        if (!a || a.size() != 1) throw py::value_error("rl.Agent.set_weights: 'log_alpha' must hold one number");
        sac_->set_log_alpha(a.data()[0]);
        continue;
      }
      auto it = ns.find(key);
      if (it == ns.end()) throw py::value_error("rl.Agent.set_weights: this agent has no network '" + key + "'");
      set_net(*it->second, key, v);
    }
  }

  // One update on a given batch (rows = transitions) and the noise the agent would draw.
  py::dict update(const py::handle& obs, const py::handle& act, const py::handle& rew, const py::handle& next_obs,
                  const py::handle& done, const py::object& eps, const py::object& eps_next,
                  const py::object& target_noise) {
    const int n = p_.batch_size;
    fill(obs, "obs", {n, obs_dim_}, batch_.s.data());
    fill(act, "act", {n, act_dim_}, batch_.a.data());
    fill(rew, "rew", {n}, batch_.r.data());
    fill(next_obs, "next_obs", {n, obs_dim_}, batch_.s2.data());
    fill(done, "done", {n}, batch_.done.data());
    auto need = [&](const py::object& x, const char* name, const char* who) {
      if (x.is_none()) throw py::value_error(std::string("rl.Agent.update: ") + who + " needs " + name);
      std::vector<float> v(static_cast<std::size_t>(n) * act_dim_);
      fill(x, name, {n, act_dim_}, v.data());
      return v;
    };
    auto refuse = [](const py::object& x, const char* name, const char* who) {
      if (!x.is_none()) throw py::value_error(std::string("rl.Agent.update: ") + who + " takes no " + name);
    };
    rl::UpdateStats st;
    if (ddpg_) {
      refuse(eps, "eps", "DDPG"), refuse(eps_next, "eps_next", "DDPG"), refuse(target_noise, "target_noise", "DDPG");
      st = ddpg_->update_on(batch_);
    } else if (td3_) {
      refuse(eps, "eps", "TD3"), refuse(eps_next, "eps_next", "TD3");
      const auto noise = need(target_noise, "target_noise", "TD3");
      st = td3_->update_on(batch_, noise.data());
    } else {
      refuse(target_noise, "target_noise", "SAC");
      const auto e = need(eps, "eps", "SAC"), e2 = need(eps_next, "eps_next", "SAC");
      st = sac_->update_on(batch_, e.data(), e2.data());
    }
    py::dict d;
    d["critic_loss"] = st.critic_loss;
    d["actor_loss"] = st.actor_loss;
    d["alpha"] = st.alpha;
    d["mean_q"] = st.mean_q;
    d["mean_log_prob"] = st.mean_log_prob;
    return d;
  }

  const AgentParams& params() const { return p_; }
  double tau() const { return rl::resolve_tau(p_, m_); }
  std::string critic_loss() const { return rl::resolve_critic_loss(p_, m_) == rl::LossKind::huber ? "huber" : "mse"; }

 private:
  static void fill(const py::handle& x, const char* name, const std::vector<py::ssize_t>& shape, float* dst) {
    const Arr a = Arr::ensure(x);
    bool ok = a && a.ndim() == static_cast<py::ssize_t>(shape.size());
    for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = a.shape(i) == shape[i];
    if (!ok) {
      std::string s = "(";
      for (auto v : shape) s += std::to_string(v) + ",";
      throw py::value_error(std::string("rl.Agent.update: ") + name + " must be a float array of shape " + s + ")");
    }
    std::copy_n(a.data(), a.size(), dst);
  }

  AgentParams p_;
  Method m_ = Method::ddpg;
  int obs_dim_, act_dim_;
  std::unique_ptr<rl::Ddpg> ddpg_;
  std::unique_ptr<rl::Sac> sac_;
  std::unique_ptr<rl::Td3> td3_;
  rl::ReplayBatch batch_;
};

}  // namespace

void bind_rl(py::module_& m) {
  auto r = m.def_submodule("rl", "lib/rl learners with NumPy weights and update on a given batch (docs/python.md)");
  py::class_<PyAgent>(r, "Agent")
      .def(py::init<const std::string&, int, int, const py::dict&, std::uint64_t>(), py::arg("method"),
           py::arg("obs_dim"), py::arg("act_dim"), py::kw_only(), py::arg("params") = py::dict(), py::arg("seed") = 0)
      .def("get_weights", &PyAgent::get_weights)
      .def("set_weights", &PyAgent::set_weights, py::arg("weights"))
      .def("update", &PyAgent::update, py::arg("obs"), py::arg("act"), py::arg("rew"), py::arg("next_obs"),
           py::arg("done"), py::kw_only(), py::arg("eps") = py::none(), py::arg("eps_next") = py::none(),
           py::arg("target_noise") = py::none())
      .def_property_readonly("batch_size", [](const PyAgent& a) { return a.params().batch_size; })
      .def_property_readonly("tau", &PyAgent::tau)
      .def_property_readonly("critic_loss", &PyAgent::critic_loss);
}

}  // namespace huauv::py_binding
