#include "fuzz/harness.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "common/framing.hpp"
#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/commands.hpp"
#include "experiment/policy/policy_file.hpp"
#include "experiment/report/report.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/train/train.hpp"
#include "io/h5_output.hpp"
#include "rl/agent_util.hpp"

// The sanitizers' settings for HDF5's damaged-size mallocs and leaks: lib/io/h5_handles.cpp.

namespace huauv::fuzz {

namespace fs = std::filesystem;

namespace {

// One scratch folder per process, emptied of the previous input's files before each input; in
// memory where there is /dev/shm, so that the report's fsyncs cost nothing.
const fs::path& scratch() {
  static const fs::path dir = [] {
    std::error_code ec;
    const fs::path base = fs::is_directory("/dev/shm", ec) && access("/dev/shm", W_OK) == 0 ? fs::path("/dev/shm")
                                                                                            : fs::temp_directory_path();
    const fs::path d = base / ("huauv-fuzz-" + std::to_string(getpid()));
    fs::create_directories(d);
    std::atexit([] { std::error_code ec; fs::remove_all(scratch(), ec); });
    return d;
  }();
  return dir;
}

void write_bytes(const fs::path& p, const std::uint8_t* data, std::size_t size) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error("fuzz harness: cannot write " + p.string());
}

const std::vector<std::string> kConfigFiles = {"c0.yaml", "c1.yaml", "c2.yaml", "c3.yaml", "c4.yaml", "c5.yaml"};

void fail(const std::string& what) { throw HarnessFailure(what); }

// Runs f; a refusal huauv exits 2 (or, for IoError, 1) with becomes its message.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const FormatError& e) {
    return e.what();
  } catch (const UsageError& e) {
    return e.what();
  } catch (const io::IoError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> split_nul(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> parts(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) parts.emplace_back();
    else parts.back() += static_cast<char>(data[i]);
  }
  return parts;
}

}  // namespace

const std::vector<std::string>& tiny_overrides() {
  static const std::vector<std::string> v = {"agent.actor_hidden=[4]", "agent.critic_hidden=[4]", "agent.buffer_size=32",
                                             "agent.batch_size=4", "agent.warmup=8"};
  return v;
}

void fix_checksums(std::vector<std::uint8_t>& b) {
  auto fix_at = [&](std::size_t at, const FrameFormat& f) {
    const std::size_t head = 8 + 4 + 4 * f.head_fields + 8;
    if (at + head > b.size()) return;
    std::uint64_t len;
    std::memcpy(&len, b.data() + at + head - 8, 8);
    if (len > b.size() - at - head || b.size() - at - head - len < 8) return;
    const std::uint64_t sum = fnv1a64(b.data() + at + head, static_cast<std::size_t>(len));
    std::memcpy(b.data() + at + head + len, &sum, 8);
  };
  std::vector<std::size_t> inner;
  for (std::size_t i = 1; i + 8 <= b.size(); ++i)
    if (b[i] == 'H' && has_magic(b.data() + i, b.size() - i, rl::kAgentFrame)) inner.push_back(i);
  for (auto it = inner.rbegin(); it != inner.rend(); ++it) fix_at(*it, rl::kAgentFrame);
  for (const FrameFormat* f : {&kCheckpointFrame, &kPolicyFrame, &rl::kAgentFrame})
    if (has_magic(b.data(), b.size(), *f)) fix_at(0, *f);
}

std::string run_config(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> files, sets;
  for (std::string& p : split_nul(data, size)) {
    if (p.rfind("--set ", 0) == 0) sets.emplace_back(p.begin() + 6, p.end());
    else files.push_back(std::move(p));
  }
  const fs::path dir = scratch() / "config";
  fs::create_directories(dir);
  for (std::size_t i = 0; i < kConfigFiles.size(); ++i) {
    const fs::path p = dir / kConfigFiles[i];
    if (i < files.size()) write_bytes(p, reinterpret_cast<const std::uint8_t*>(files[i].data()), files[i].size());
    else fs::remove(p);
  }
  return refusal([&] {
    std::vector<ConfigOverride> ov;
    for (const std::string& a : sets) ov.push_back(parse_set_option(a));
    const ResolvedConfig r = resolve_config((dir / "c0.yaml").string(), ov);
    dump_sources(r);
    // What huauv stores of an accepted config (a run's config.yaml, a file's `config`
    // attribute) must read back to the same config.
    const std::string dump = dump_config(r.cfg);
    ExperimentConfig back;
    try {
      back = parse_stored_config(dump, "dump");
    } catch (const ConfigError& e) {
      fail(std::string("the dump of an accepted config does not read back: ") + e.what() + "\n" + dump);
    }
    if (dump_config(back) != dump) fail("the dump of an accepted config reads back to another config:\n" + dump);
  });
}

namespace {

// The method of the agent frame in a checkpoint's bytes (that of the config a user resuming it
// gives), DDPG where the bytes do not say one.
Method method_of(const std::vector<std::uint8_t>& b) {
  std::size_t at = 20;  // after the frame's head: the identity and version strings
  for (int i = 0; i < 2; ++i) {
    std::uint64_t n;
    if (at + 8 > b.size()) return Method::ddpg;
    std::memcpy(&n, b.data() + at, 8);
    if (n > b.size() - at - 8) return Method::ddpg;
    at += 8 + static_cast<std::size_t>(n);
  }
  at += 4 + 5 * 8 + 12;  // the loop counters, then the agent frame's magic and version
  std::uint32_t m;
  if (at + 4 > b.size()) return Method::ddpg;
  std::memcpy(&m, b.data() + at, 4);
  return m == 2 ? Method::sac : m == 3 ? Method::td3 : Method::ddpg;
}

}  // namespace

std::string run_checkpoint(const std::uint8_t* data, std::size_t size) {
  // One config and agent per method, made once: a load replaces the whole agent or, refused,
  // leaves it as it was (rl/agent.hpp).
  struct Tiny {
    ExperimentConfig cfg;
    std::unique_ptr<rl::Agent> agent;
  };
  static std::map<Method, Tiny> tiny = [] {
    std::map<Method, Tiny> t;
    for (const char* m : {"ddpg", "sac", "td3"}) {
      std::vector<ConfigOverride> ov{parse_set_option(std::string("method=") + m)};
      for (const auto& s : tiny_overrides()) ov.push_back(parse_set_option(s));
      ExperimentConfig cfg = resolve_config("quick", ov).cfg;
      auto agent = rl::make_agent(cfg.method, cfg.agent, kObsDim, kActDim, 1);
      t.emplace(cfg.method, Tiny{std::move(cfg), std::move(agent)});
    }
    return t;
  }();
  std::vector<std::uint8_t> bytes(data, data + size);
  fix_checksums(bytes);
  const Tiny& t = tiny.at(method_of(bytes));
  rl::Agent& agent = *t.agent;
  TrainLoopState loop;
  CheckpointHeader h;
  const std::string msg = refusal([&] { h = load_checkpoint_bytes(bytes, "fuzz.ckpt", agent, loop); });
  if (!msg.empty()) return msg;
  // The agent's frame is the payload's tail: it saves back to the same bytes.
  const std::size_t agent_at = 20 + 8 + h.config_identity.size() + 8 + h.version.size() + 4 + 5 * 8;
  ByteWriter w;
  agent.save(w);
  if (agent_at + w.size() + 8 != bytes.size() || !std::equal(w.bytes().begin(), w.bytes().end(), bytes.begin() + agent_at))
    fail("a loaded checkpoint's agent does not save back to its bytes");
  // The resume check parses the identity, which mutations of the agent's bytes leave as it
  // was: each identity is checked once (the config harness fuzzes the parser).
  static std::map<std::string, std::string> checked;
  if (checked.size() > 256) checked.clear();
  const auto [it, fresh] = checked.try_emplace(h.config_identity + '\0' + method_name(t.cfg.method));
  if (fresh) it->second = refusal([&] { resume_config_difference(h.config_identity, t.cfg); });
  // What resumed training does with it: act, store, learn, end the episode.
  float obs[kObsDim], next[kObsDim], a[kActDim];
  for (int i = 0; i < kObsDim; ++i) obs[i] = next[i] = 0.1f * static_cast<float>(i % 7);
  for (int step = 0; step < 3; ++step) {
    agent.act(obs, a, /*explore=*/true);
    agent.act(obs, a, /*explore=*/false);
    agent.store(obs, a, 1.0f, next, step == 2);
    agent.update();
  }
  agent.end_episode();
  return it->second;
}

std::string run_policy(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  fix_checksums(bytes);
  std::optional<PolicyFile> p;
  std::string msg = refusal([&] { p.emplace(load_policy_bytes(bytes, "fuzz.policy")); });
  if (!msg.empty()) return msg;
  if (policy_file_bytes(*p) != bytes) fail("a loaded policy file does not save back to its bytes");
  float obs[kObsDim] = {}, a[kActDim];
  p->policy.act(obs, a);
  for (int i = 0; i < kObsDim; ++i) obs[i] = static_cast<float>(i) - 3.0f;
  p->policy.act(obs, a);
  // `eval --policy` resolves the embedded config and checks it against the policy: once per
  // config text, which mutations of the weights leave as it was.
  static std::map<std::string, std::string> checked;
  if (checked.size() > 256) checked.clear();
  const auto [it, fresh] = checked.try_emplace(p->config_yaml);
  if (fresh)
    it->second = refusal([&] {
      const ResolvedConfig r = resolve_stored_config(p->config_yaml, "fuzz.policy (embedded config)",
                                                     {{"(policy file)", "seed", "0"}});
      check_policy_config(*p, "fuzz.policy", r.cfg, "fuzz.policy (embedded config)");
    });
  return it->second;
}

std::string run_h5(const std::uint8_t* data, std::size_t size) {
  // The input alone in the run's eval/: a real eval file beside it made the report parse that
  // file's stored config three times per execution, 60 % of the CPU. Its training file is then
  // read twice: as the report reads it when the input is a readable eval, and directly.
  static const fs::path run = [] {
    const fs::path r = scratch() / "run";
    fs::create_directories(r / "eval");
    return r;
  }();
  write_bytes(run / "eval" / "e.h5", data, size);
  const fs::path train = run / "train" / "r" / "train.h5";
  write_bytes(train, data, size);
  // The report prints a training file it cannot read as unreadable, whatever the exception.
  bool train_read = true;
  try {
    read_train_summary(train);
  } catch (const std::exception&) {
    train_read = false;
  }
  std::ostringstream out;
  const std::string report = refusal([&] {
    ReportCommand cmd;
    cmd.run_dir = run.string();
    run_report_command(cmd, out);
  });
  // Accepted where one of the two reads it: a training file is no eval file.
  return train_read ? "" : report;
}

}  // namespace huauv::fuzz
