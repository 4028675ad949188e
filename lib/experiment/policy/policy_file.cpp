#include "experiment/policy/policy_file.hpp"

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "common/framing.hpp"
#include "env/nav_env.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/commands.hpp"
#include "experiment/train/train.hpp"
#include "experiment/version.hpp"
#include "io/atomic_file.hpp"

namespace huauv {

namespace fs = std::filesystem;

const FrameFormat kPolicyFrame{{'H', 'U', 'A', 'U', 'V', 'P', 'O', 'L'}, kPolicyFormat, "policy file", 0};

namespace {

// The observation and action NavEnv has (docs/model.md §3-§5, env/nav_env.cpp update_observation
// and the velocity-command bridge). Raw values, no normalisation. A file whose layout text
// differs was written for another interface and is refused.
constexpr const char* kObservationLayout =
    "range[0..19] m (beam order fov_min..fov_max, 0 past sensor.beams), prev_action[20..22], "
    "heading_error[23] rad, elevation[24] rad, distance[25] m";
// The paper's layout, followed by what task.observe_depth and task.observe_velocity append.
std::string observation_layout(const TaskParams& t) {
  std::string s = kObservationLayout;
  if (t.observe_depth) s += ", z[" + std::to_string(kObsDepth) + "] m";
  if (t.observe_velocity) {
    const int i = obs_velocity_index(t);
    s += ", velocity in the yaw frame (forward, left, up)[" + std::to_string(i) + ".." + std::to_string(i + 2) + "] m/s";
  }
  return s;
}
constexpr const char* kActionLayout =
    "[-1,1]^3: forward speed (a0+1)/2 task.v_max, vertical speed a1 task.vz_max, yaw change a2 task.yaw_max";
constexpr std::uint8_t kNormalisationNone = 0;

const char* head_name(Method m) { return m == Method::sac ? "tanh(mean): outputs [mean, log_std]" : "identity"; }

std::uint8_t activation_code(rl::Activation a) { return static_cast<std::uint8_t>(a); }
rl::Activation activation_from(std::uint8_t c, const std::string& path) {
  if (c > static_cast<std::uint8_t>(rl::Activation::tanh))
    throw FormatError(path + ": unknown activation code " + std::to_string(c));
  return static_cast<rl::Activation>(c);
}

std::string sizes_text(const std::vector<int>& s) {
  std::string t;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i) t += '-';
    t += std::to_string(s[i]);
  }
  return t;
}

Method method_from(const std::string& name, const std::string& path) {
  const std::optional<Method> m = method_from_name(name);
  if (!m || *m == Method::lee) throw FormatError(path + ": policy method '" + name + "' (expected ddpg, sac or td3)");
  return *m;
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FormatError(path + ": policy file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path + ": cannot open policy file");
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// RUN/checkpoint.bin or RUN/checkpoints/epNNNNN.bin: the part of the path that names the run.
std::string source_name(const std::string& checkpoint) {
  const fs::path p(checkpoint);
  const fs::path dir = p.parent_path();
  if (dir.filename() == "checkpoints") return (dir.parent_path().filename() / "checkpoints" / p.filename()).string();
  return (dir.filename() / p.filename()).string();
}

std::string default_config_path(const std::string& checkpoint) {
  const fs::path dir = fs::path(checkpoint).parent_path();
  if (dir.filename() == "checkpoints") return (dir.parent_path() / "config.yaml").string();
  return (dir / "config.yaml").string();
}

// The keys tagged kTagInterface (config.hpp) with their values, in schema order.
std::vector<KeyValue> interface_values(const ExperimentConfig& c) {
  std::vector<KeyValue> out;
  for (KeyValue& kv : key_values(c))
    if (kv.tags & kTagInterface) out.push_back(std::move(kv));
  return out;
}

}  // namespace

std::vector<std::uint8_t> policy_file_bytes(const PolicyFile& pf) {
  const rl::Mlp<float>& net = pf.policy.actor();
  ByteWriter p;
  const std::size_t begin = begin_frame(p, kPolicyFrame);
  p.put_string(method_name(pf.policy.method()));
  p.put_string(pf.config_yaml);
  p.put(pf.provenance.train_seed);
  p.put(static_cast<std::int32_t>(pf.provenance.episodes));
  p.put_string(pf.provenance.train_version);
  p.put_string(pf.provenance.export_version);
  p.put_string(pf.provenance.source);
  p.put(pf.provenance.alpha);
  p.put(static_cast<std::uint32_t>(pf.policy.obs_dim()));
  p.put(static_cast<std::uint32_t>(pf.policy.act_dim()));
  p.put_string(observation_layout(parse_stored_config(pf.config_yaml, "policy file's config").task));
  p.put(kNormalisationNone);
  p.put_string(kActionLayout);
  p.put_string(head_name(pf.policy.method()));
  std::vector<std::int32_t> sizes(net.sizes().begin(), net.sizes().end());
  p.put_vector(sizes);
  p.put(activation_code(net.activation(0)));
  p.put(activation_code(net.activation(net.num_layers() - 1)));
  p.put_array(net.params(), net.num_params());
  end_frame(p, begin);
  return p.take();
}

void save_policy_file(const std::string& path, const PolicyFile& pf) {
  const auto b = policy_file_bytes(pf);
  io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(b.data()), b.size()));
}

PolicyFile load_policy_file(const std::string& path) { return load_policy_bytes(read_bytes(path), path); }

PolicyFile load_policy_bytes(const std::vector<std::uint8_t>& bytes, const std::string& path) {
  if (has_magic(bytes.data(), bytes.size(), kCheckpointFrame))
    throw FormatError(path + ": a huauv training checkpoint, not a policy file (use --checkpoint, or "
                             "`huauv export-policy` to make a policy file from it)");
  try {
    ByteReader file(bytes);
    ByteReader pr = read_frame(file, kPolicyFrame, FrameEnd::input).payload;
    const Method m = method_from(pr.get_string("method", 16), path);
    std::string config_yaml = pr.get_string("config", 1 << 24);
    PolicyProvenance prov;
    prov.train_seed = pr.get<std::uint64_t>("train_seed");
    prov.episodes = pr.get<std::int32_t>("episodes");
    prov.train_version = pr.get_string("train_version");
    prov.export_version = pr.get_string("export_version");
    prov.source = pr.get_string("source");
    prov.alpha = pr.get<double>("alpha");
    const auto file_obs_dim = pr.get<std::uint32_t>("obs_dim");
    const auto act_dim = pr.get<std::uint32_t>("act_dim");
    const std::string obs_layout = pr.get_string("observation layout");
    const auto norm = pr.get<std::uint8_t>("normalisation");
    const std::string act_layout = pr.get_string("action layout");
    const std::string head = pr.get_string("action head");
    // The embedded config must build exactly this network, on this observation.
    ExperimentConfig cfg;
    try {
      cfg = parse_stored_config(config_yaml, path + " (embedded config)");
    } catch (const ConfigError& e) {
      throw FormatError(std::string(e.what()));
    }
    const int want_obs = obs_dim(cfg.task);
    const std::string want_layout = observation_layout(cfg.task);
    if (static_cast<int>(file_obs_dim) != want_obs || act_dim != kActDim || obs_layout != want_layout ||
        act_layout != kActionLayout)
      throw FormatError(path + ": written for an observation of " + std::to_string(file_obs_dim) + " and an action of " +
                        std::to_string(act_dim) + " (" + obs_layout + "; " + act_layout + "); its config and this huauv have " +
                        std::to_string(want_obs) + " and " + std::to_string(kActDim) + " (" + want_layout + "; " +
                        kActionLayout + ")");
    if (norm != kNormalisationNone)
      throw FormatError(path + ": observation normalisation " + std::to_string(norm) + " (this huauv has none, 0)");
    if (head != head_name(m))
      throw FormatError(path + ": action head '" + head + "' for " + method_name(m) + " (expected '" +
                        head_name(m) + "')");
    const auto sizes32 = pr.get_vector<std::int32_t>("actor sizes", 64);
    const rl::Activation hidden = activation_from(pr.get<std::uint8_t>("hidden activation"), path);
    const rl::Activation output = activation_from(pr.get<std::uint8_t>("output activation"), path);
    const std::vector<int> sizes(sizes32.begin(), sizes32.end());

    if (cfg.method != m)
      throw FormatError(path + ": the network is a " + method_name(m) + " actor but the embedded config has method " +
                        method_name(cfg.method));
    const rl::ActorShape want = rl::actor_shape(m, cfg.agent, want_obs, kActDim);
    if (sizes != want.sizes || (sizes.size() > 2 && hidden != want.hidden) || output != want.output)
      throw FormatError(path + ": actor network " + sizes_text(sizes) + " does not have the shape " +
                        sizes_text(want.sizes) + " that the embedded config (agent.actor_hidden, observation " +
                        std::to_string(want_obs) + ", action " + std::to_string(kActDim) + ") builds");
    rl::Mlp<float> net(sizes, hidden, output);
    pr.get_array(net.params(), net.num_params(), "actor weights");
    if (!pr.at_end()) throw FormatError(path + ": trailing bytes after the actor weights");
    return PolicyFile{std::move(config_yaml), std::move(prov), rl::DeterministicPolicy(m, std::move(net), kActDim)};
  } catch (const FormatError& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw FormatError(path + ": " + what);
  }
}

PolicyFile policy_from_checkpoint(const std::string& checkpoint, const std::string& config_path_in) {
  const std::string config_path = config_path_in.empty() ? default_config_path(checkpoint) : config_path_in;
  std::error_code ec;
  if (!fs::exists(config_path, ec))
    throw ConfigError(config_path + ": the run's config.yaml not found (give it with --config)");
  std::ifstream in(config_path);
  std::stringstream text;
  text << in.rdbuf();
  ExperimentConfig cfg = parse_stored_config(text.str(), config_path);
  if (cfg.method == Method::lee) throw ConfigError(config_path + ": method lee has no policy network");
  auto agent = rl::make_agent(cfg.method, cfg.agent, obs_dim(cfg.task), kActDim, 0);
  TrainLoopState loop;
  const CheckpointHeader h = load_checkpoint(checkpoint, *agent, loop);
  if (const std::string d = resume_config_difference(h.config_identity, cfg); !d.empty())
    throw ConfigError(config_path + ": not the config " + checkpoint + " was trained with (" + d + ")");
  PolicyProvenance prov;
  prov.train_seed = cfg.seed;
  prov.episodes = loop.episode;
  prov.train_version = h.version;
  prov.export_version = version_string();
  prov.source = source_name(checkpoint);
  prov.alpha = agent->alpha();
  return PolicyFile{dump_config(cfg), std::move(prov), rl::deterministic_policy(*agent)};
}

const std::vector<std::string>& policy_interface_keys() {
  static const std::vector<std::string> names = keys_tagged(kTagInterface);
  return names;
}

void check_policy_config(const PolicyFile& p, const std::string& policy_path, const ExperimentConfig& cfg,
                         const std::string& source) {
  if (cfg.eval.explore || cfg.eval.continue_training)
    throw UsageError(std::string(cfg.eval.explore ? "eval.explore" : "eval.continue_training") +
                     " needs the training checkpoint (--checkpoint): a policy file " + policy_path +
                     " holds the deterministic policy only");
  const ExperimentConfig trained = parse_stored_config(p.config_yaml, policy_path + " (embedded config)");
  const std::vector<KeyValue> want = interface_values(trained), got = interface_values(cfg);
  for (std::size_t i = 0; i < want.size(); ++i)
    if (want[i].value != got[i].value)
      throw ConfigError(source + ": " + want[i].key + " is " + got[i].value + " but policy " + policy_path +
                        " was trained with " + want[i].value +
                        "; the key changes the policy's inputs or outputs (docs/policy_format.md)");
}

ResolvedConfig resolve_policy_config(const std::string& policy_path, const std::vector<ConfigOverride>& overrides) {
  const PolicyFile p = load_policy_file(policy_path);
  std::vector<ConfigOverride> ov{{"(policy file: trial seed 0 unless --seed)", "seed", "0"}};
  ov.insert(ov.end(), overrides.begin(), overrides.end());
  return resolve_stored_config(p.config_yaml, policy_path + " (embedded config)", ov);
}

int run_export_policy_command(const std::string& checkpoint, const std::string& config_path, const std::string& out,
                              std::ostream& os) {
  const PolicyFile p = policy_from_checkpoint(checkpoint, config_path);
  save_policy_file(out, p);
  // Read it back, so that a file this binary could not load is never left as a success.
  const PolicyFile back = load_policy_file(out);
  std::error_code ec;
  const auto bytes = fs::file_size(out, ec);
  os << "wrote " << out << " (" << bytes << " bytes): " << method_name(back.policy.method()) << " actor "
     << sizes_text(back.policy.actor().sizes()) << ", " << back.policy.actor().num_params() << " weights; trained "
     << back.provenance.episodes << " episodes, seed " << back.provenance.train_seed << ", huauv "
     << back.provenance.train_version << "; from " << back.provenance.source << "\n";
  return 0;
}

}  // namespace huauv
