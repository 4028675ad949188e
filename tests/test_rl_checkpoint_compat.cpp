// Checkpoint format compatibility: tests/data/rl_checkpoint_v1_<method>.bin were written by the
// binary before save/load became one field list per agent (commit 2863446), with the trace of
// what that agent then did in .trace. Today's code must (1) write the same bytes for the same
// agent, and (2) load the old file into an agent that acts and learns bit-identically to the
// old one. Regenerate only for a deliberate format change (bump kAgentFrame.version):
//   HUAUV_WRITE_FIXTURES=1 build/tests/test_rl_checkpoint_compat
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "common/rng.hpp"
#include "rl/agent.hpp"
#include "common/serialize.hpp"

using namespace huauv;
using namespace huauv::rl;

namespace {

constexpr int kObs = 5, kAct = 2;

// Tiny networks and a ring that wraps, so the fixture is a few KB but holds every section.
AgentParams tiny() {
  AgentParams p;
  p.actor_hidden = {4};
  p.critic_hidden = {4};
  p.batch_size = 4;
  p.buffer_size = 16;
  p.warmup = 8;
  p.policy_delay = 2;
  p.grad_clip = 5.0;
  return p;
}

// Synthetic interaction (as tests/test_rl_checkpoint.cpp): every action, loss and alpha.
std::vector<double> drive(Agent& agent, Rng& env, int steps) {
  std::vector<double> trace;
  std::vector<float> s(kObs), a(kAct), s2(kObs);
  for (int t = 0; t < steps; ++t) {
    for (auto& x : s) x = static_cast<float>(env.uniform(-1, 1));
    for (auto& x : s2) x = static_cast<float>(env.uniform(-1, 1));
    agent.act(s.data(), a.data(), /*explore=*/true);
    trace.insert(trace.end(), a.begin(), a.end());
    agent.store(s.data(), a.data(), static_cast<float>(env.uniform(-1, 1)), s2.data(), env.uniform() < 0.1);
    const UpdateStats st = agent.update();
    trace.push_back(st.critic_loss);
    trace.push_back(st.actor_loss);
    trace.push_back(st.alpha);
    if (t % 10 == 9) agent.end_episode();
  }
  // Deterministic actions on fixed states.
  std::vector<float> obs(kObs);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < kObs; ++i) obs[i] = 0.3f * static_cast<float>(k - 1) + 0.1f * static_cast<float>(i);
    agent.act(obs.data(), a.data(), false);
    trace.insert(trace.end(), a.begin(), a.end());
  }
  return trace;
}

std::unique_ptr<Agent> fixture_agent(Method m) {
  auto a = make_agent(m, tiny(), kObs, kAct, 42);
  Rng env(7);
  drive(*a, env, 40);  // > capacity 16 and > warmup 8: wrapped ring, Adam moments, decayed noise
  return a;
}

std::vector<double> continuation(Agent& a) {
  Rng env(123);
  return drive(a, env, 20);
}

std::vector<std::uint8_t> blob_of(const Agent& a) {
  ByteWriter w;
  a.save(w);
  return w.take();
}

std::string path_of(Method m, const char* ext) {
  return std::string(HUAUV_SOURCE_DIR) + "/tests/data/rl_checkpoint_v1_" + method_name(m) + ext;
}

std::vector<std::uint8_t> read_bytes(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  EXPECT_TRUE(f) << "cannot open " << p;
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// The trace as C99 hex floats, one a line: exact, and readable in a diff.
std::string trace_text(const std::vector<double>& t) {
  std::string s;
  char buf[64];
  for (double v : t) {
    std::snprintf(buf, sizeof buf, "%a\n", v);
    s += buf;
  }
  return s;
}
std::vector<double> read_trace(const std::string& p) {
  std::ifstream f(p);
  EXPECT_TRUE(f) << "cannot open " << p;
  std::vector<double> t;
  std::string line;
  while (std::getline(f, line)) t.push_back(std::strtod(line.c_str(), nullptr));
  return t;
}

class CheckpointCompat : public ::testing::TestWithParam<Method> {};

TEST_P(CheckpointCompat, OldCheckpointLoadsAndActsBitIdentically) {
  const Method m = GetParam();
  if (std::getenv("HUAUV_WRITE_FIXTURES")) {
    auto a = fixture_agent(m);
    const auto blob = blob_of(*a);
    std::ofstream(path_of(m, ".bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(blob.data()), static_cast<std::streamsize>(blob.size()));
    std::ofstream(path_of(m, ".trace")) << trace_text(continuation(*a));
    GTEST_SKIP() << "wrote " << path_of(m, ".bin");
  }
  const auto old_blob = read_bytes(path_of(m, ".bin"));
  const auto old_trace = read_trace(path_of(m, ".trace"));
  ASSERT_GT(old_blob.size(), 1000u);
  ASSERT_EQ(old_trace.size(), 20u * (kAct + 3) + 3u * kAct);

  // The fixtures' numbers are the default build's (tests/CMakeLists.txt); other builds check the
  // format only: the old file loads and saves back to its bytes.
  constexpr bool kSameBits = HUAUV_REFERENCE_BUILD;
  // The same agent saved today: byte for byte the old file.
  auto a = fixture_agent(m);
  if (kSameBits) EXPECT_EQ(blob_of(*a), old_blob);

  // The old file loaded today (into an agent of another seed: all state from the file) saves
  // back to the same bytes and continues exactly as the old binary did.
  auto b = make_agent(m, tiny(), kObs, kAct, 999);
  ByteReader r(old_blob);
  b->load(r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(blob_of(*b), old_blob);
  if (kSameBits) EXPECT_EQ(continuation(*b), old_trace);
  else (void)continuation(*b);  // acts and learns on the loaded state (checked for bits in the default build)
}

INSTANTIATE_TEST_SUITE_P(Methods, CheckpointCompat, ::testing::Values(Method::ddpg, Method::sac, Method::td3),
                         [](const auto& info) { return std::string(method_name(info.param)); });

}  // namespace
