// Checkpoints: save -> load into a fresh agent -> identical actions, and after identical further
// interaction (act, store, update, end_episode) bit-identical state. Bad blobs (truncated,
// random, corrupt, other shapes/methods) raise FormatError with a useful message and leave the
// agent untouched.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "common/rng.hpp"
#include "rl/agent.hpp"
#include "common/serialize.hpp"

using namespace huauv;
using namespace huauv::rl;

namespace {

constexpr int kObs = 5, kAct = 2;

AgentParams tiny() {
  AgentParams p;
  p.actor_hidden = {16, 16};
  p.critic_hidden = {16, 16};
  p.batch_size = 8;
  p.buffer_size = 64;  // small, so the ring wraps during the test
  p.warmup = 20;
  p.policy_delay = 2;
  p.grad_clip = 5.0;  // exercise the clipping path too
  return p;
}

// Drives an agent through `steps` environment steps with a synthetic environment drawn from
// `env` (identical env streams give identical inputs). Returns every action and update stat.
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
    trace.push_back(st.updated);
    if (t % 10 == 9) agent.end_episode();
  }
  return trace;
}

std::vector<std::uint8_t> blob_of(const Agent& a) {
  ByteWriter w;
  a.save(w);
  return w.take();
}

std::string load_error(Agent& agent, const std::uint8_t* p, std::size_t n) {
  ByteReader r(p, n);
  try {
    agent.load(r);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}
std::string load_error(Agent& agent, const std::vector<std::uint8_t>& b) { return load_error(agent, b.data(), b.size()); }

// agent.alpha_lr 0 is a fixed temperature: alpha stays exactly init_alpha through updates, while
// the automatic temperature moves it.
TEST(SacTemperature, ZeroAlphaLearningRateKeepsAlphaFixed) {
  AgentParams p = tiny();
  p.init_alpha = 0.05;
  for (const double lr : {0.0, 1e-2}) {
    p.alpha_lr = lr;
    auto sac = make_agent(Method::sac, p, kObs, kAct, 42);
    Rng env(7);
    drive(*sac, env, 150);
    if (lr == 0.0) EXPECT_EQ(sac->alpha(), std::exp(static_cast<double>(static_cast<float>(std::log(0.05)))));
    else EXPECT_GT(std::fabs(sac->alpha() - 0.05), 1e-3);
  }
}

class Checkpoint : public ::testing::TestWithParam<Method> {};

TEST_P(Checkpoint, ResumeIsBitExact) {
  const Method m = GetParam();
  auto original = make_agent(m, tiny(), kObs, kAct, 42);
  Rng env(7);
  drive(*original, env, 150);  // > capacity 64 and > warmup: ring wrapped, updates running
  const auto blob = blob_of(*original);

  auto resumed = make_agent(m, tiny(), kObs, kAct, 999);  // other seed: everything must come from the blob
  ByteReader r(blob);
  resumed->load(r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(resumed->buffer_size(), original->buffer_size());
  EXPECT_EQ(resumed->alpha(), original->alpha());
  EXPECT_EQ(blob_of(*resumed), blob);

  // Same deterministic action.
  std::vector<float> obs(kObs, 0.3f), a1(kAct), a2(kAct);
  original->act(obs.data(), a1.data(), false);
  resumed->act(obs.data(), a2.data(), false);
  EXPECT_EQ(a1, a2);

  // Continue both with identical inputs: identical actions (noise streams), stats, and state.
  Rng env1(123), env2(123);
  const auto t1 = drive(*original, env1, 60);
  const auto t2 = drive(*resumed, env2, 60);
  EXPECT_EQ(t1, t2);
  EXPECT_EQ(blob_of(*original), blob_of(*resumed));
}

TEST_P(Checkpoint, LoadIntoFreshAgentBeforeWarmup) {
  const Method m = GetParam();
  auto a = make_agent(m, tiny(), kObs, kAct, 1);
  Rng env(3);
  drive(*a, env, 5);  // buffer partly filled, no update yet
  const auto blob = blob_of(*a);
  auto b = make_agent(m, tiny(), kObs, kAct, 2);
  ByteReader r(blob);
  b->load(r);
  EXPECT_EQ(b->buffer_size(), 5u);
  Rng e1(4), e2(4);
  EXPECT_EQ(drive(*a, e1, 40), drive(*b, e2, 40));
}

TEST_P(Checkpoint, TruncatedBlobs) {
  const Method m = GetParam();
  auto a = make_agent(m, tiny(), kObs, kAct, 5);
  Rng env(6);
  drive(*a, env, 30);
  const auto blob = blob_of(*a);
  auto b = make_agent(m, tiny(), kObs, kAct, 8);
  const auto before = blob_of(*b);
  for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(8), std::size_t(15),
                        std::size_t(16), std::size_t(24), std::size_t(100), blob.size() / 2, blob.size() - 9,
                        blob.size() - 1}) {
    const std::string e = load_error(*b, blob.data(), n);
    EXPECT_NE(e.find("truncated"), std::string::npos) << n << " bytes: '" << e << "'";
  }
  EXPECT_EQ(blob_of(*b), before) << "a failed load modified the agent";
}

TEST_P(Checkpoint, RandomAndCorruptBytes) {
  const Method m = GetParam();
  auto a = make_agent(m, tiny(), kObs, kAct, 5);
  Rng env(6);
  drive(*a, env, 30);
  const auto blob = blob_of(*a);
  auto b = make_agent(m, tiny(), kObs, kAct, 8);
  const auto before = blob_of(*b);
  Rng rng(99);
  // Random bytes.
  std::vector<std::uint8_t> junk(5000);
  for (auto& x : junk) x = static_cast<std::uint8_t>(rng.below(256));
  EXPECT_NE(load_error(*b, junk).find("bad magic"), std::string::npos);
  // Valid magic, then random bytes.
  std::memcpy(junk.data(), blob.data(), 8);
  EXPECT_FALSE(load_error(*b, junk).empty());
  // One flipped byte anywhere in the payload: checksum mismatch.
  for (int trial = 0; trial < 20; ++trial) {
    auto bad = blob;
    bad[24 + rng.below(bad.size() - 32)] ^= static_cast<std::uint8_t>(1 + rng.below(255));
    EXPECT_NE(load_error(*b, bad).find("checksum"), std::string::npos);
  }
  EXPECT_EQ(blob_of(*b), before);
}

// Payload mutations with a *recomputed* checksum (a crafted blob): parsing must still either
// succeed or throw FormatError, never crash or throw anything else.
TEST_P(Checkpoint, CraftedPayloadsNeverCrash) {
  const Method m = GetParam();
  auto a = make_agent(m, tiny(), kObs, kAct, 5);
  Rng env(6);
  drive(*a, env, 30);
  const auto blob = blob_of(*a);
  const std::size_t head = 24;  // magic 8 + version 4 + method 4 + length 8
  std::uint64_t len;
  std::memcpy(&len, blob.data() + 16, 8);
  ASSERT_EQ(head + len + 8, blob.size());
  auto rebuild = [&](std::vector<std::uint8_t> payload) {
    ByteWriter w;  // (vector::insert here trips a GCC 12 -Warray-bounds false positive)
    w.put_bytes(blob.data(), head);
    w.patch<std::uint64_t>(16, payload.size());
    w.put_bytes(payload.data(), payload.size());
    w.put<std::uint64_t>(fnv1a64(payload.data(), payload.size()));
    return w.take();
  };
  const std::vector<std::uint8_t> payload(blob.begin() + head, blob.begin() + head + len);
  auto b = make_agent(m, tiny(), kObs, kAct, 8);
  Rng rng(17);
  int failures = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto p = payload;
    if (trial % 3 == 0) {
      p.resize(rng.below(p.size()));  // cut short
    } else {
      // Overwrite 1..4 bytes among the first 600 (header, tags, counts, sizes).
      const int k = 1 + static_cast<int>(rng.below(4));
      for (int i = 0; i < k; ++i) p[rng.below(std::min<std::size_t>(600, p.size()))] = static_cast<std::uint8_t>(rng.below(256));
    }
    const auto bad = rebuild(p);
    ByteReader r(bad);
    try {
      b->load(r);
    } catch (const FormatError&) {
      ++failures;
    }
  }
  EXPECT_GT(failures, 150);
  // The intact payload rebuilt the same way loads.
  const auto good = rebuild(payload);
  EXPECT_TRUE(load_error(*b, good).empty());
}

TEST_P(Checkpoint, MismatchesAreExplained) {
  const Method m = GetParam();
  auto a = make_agent(m, tiny(), kObs, kAct, 5);
  const auto blob = blob_of(*a);

  AgentParams wide = tiny();
  wide.actor_hidden = {16, 32};
  auto b = make_agent(m, wide, kObs, kAct, 5);
  const auto before = blob_of(*b);
  EXPECT_EQ(load_error(*b, blob), "checkpoint actor layer 1 is 16x16 but config wants 32x16");
  EXPECT_EQ(blob_of(*b), before);

  AgentParams deep = tiny();
  deep.critic_hidden = {16, 16, 16};
  auto c = make_agent(m, deep, kObs, kAct, 5);
  EXPECT_EQ(load_error(*c, blob), "checkpoint critic has 3 layers but config wants 4");

  auto d = make_agent(m, tiny(), kObs + 1, kAct, 5);
  EXPECT_EQ(load_error(*d, blob), "checkpoint has obs/act dims 5/2 but config wants 6/2");

  AgentParams big = tiny();
  big.buffer_size = 128;
  auto e = make_agent(m, big, kObs, kAct, 5);
  EXPECT_EQ(load_error(*e, blob), "checkpoint replay buffer capacity is 64 but config wants 128");

  const Method other = m == Method::sac ? Method::ddpg : Method::sac;
  auto f = make_agent(other, tiny(), kObs, kAct, 5);
  EXPECT_EQ(load_error(*f, blob), std::string("checkpoint holds a ") + method_name(m) + " agent but config wants " +
                                      method_name(other));
}

INSTANTIATE_TEST_SUITE_P(AllMethods, Checkpoint, ::testing::Values(Method::ddpg, Method::sac, Method::td3),
                         [](const auto& info) { return std::string(method_name(info.param)); });

TEST(MakeAgent, RejectsLeeAndBadParams) {
  EXPECT_THROW(make_agent(Method::lee, AgentParams{}, 26, 3, 0), std::invalid_argument);
  AgentParams p = tiny();
  p.tau = 1.5;
  EXPECT_THROW(make_agent(Method::ddpg, p, 26, 3, 0), std::invalid_argument);
  p = tiny();
  p.batch_size = 0;
  EXPECT_THROW(make_agent(Method::td3, p, 26, 3, 0), std::invalid_argument);
}

TEST(ByteReader, BoundsChecked) {
  ByteWriter w;
  w.put<std::int32_t>(7);
  w.put_string("abc");
  w.put_vector(std::vector<float>{1, 2, 3});
  ByteReader r(w.bytes());
  EXPECT_EQ(r.get<std::int32_t>("x"), 7);
  EXPECT_EQ(r.get_string("s"), "abc");
  EXPECT_EQ(r.get_vector<float>("v", 10), (std::vector<float>{1, 2, 3}));
  EXPECT_TRUE(r.at_end());
  EXPECT_THROW(r.get<std::uint8_t>("past end"), FormatError);
  // A count claiming more elements than bytes left is rejected before allocating.
  ByteWriter w2;
  w2.put<std::uint64_t>(1ull << 60);
  ByteReader r2(w2.bytes());
  EXPECT_THROW(r2.get_vector<double>("huge", ~std::size_t(0)), FormatError);
}

}  // namespace
