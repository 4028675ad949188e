// Training checkpoints: N episodes + stop + resume for N more must equal 2N straight, bit for bit
// (weights, optimisers, replay, noise, RNGs and the HDF5 episode table, wall_time aside).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "train_test_util.hpp"
#include "config/config.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/train/train.hpp"
#include "io/h5_output.hpp"
#include "rl/agent.hpp"

namespace fs = std::filesystem;
using namespace huauv;
using huauv::test::agent_bytes;
using huauv::test::expect_same_episodes;
using huauv::test::train_opts;

namespace {
// Tiny networks and short episodes: the test exercises the bookkeeping, not the learning.
std::string yaml(const std::string& method) {
  return "scenario: env1\nmethod: " + method +
         "\n"
         "agent: {actor_hidden: [16, 16], critic_hidden: [16, 16], batch_size: 16, buffer_size: 500, warmup: 32}\n"
         "task: {max_steps: 25, train_arrival_radius: 0.5, progress_reward: 10.0}\n"
         "train: {eval_every: 3, checkpoint_every: 2}\n";
}
fs::path dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("huauv_resume_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}
}  // namespace

class Resume : public ::testing::TestWithParam<std::string> {};

TEST_P(Resume, StopAndResumeEqualsStraightRun) {
  const ExperimentConfig c = parse_config(yaml(GetParam()), "t.yaml");
  const fs::path straight = dir(GetParam() + "_straight"), split = dir(GetParam() + "_split");
  std::atomic<bool> no_stop{false};
  const TrainResult r = run_training(c, train_opts(c, straight, 8, false), no_stop);
  EXPECT_EQ(r.episodes_done, 8);
  EXPECT_FALSE(r.interrupted);

  // Same run, stopped (as SIGINT would) after episode 3, then resumed up to 8.
  std::atomic<bool> stop{false};
  const TrainResult r1 = run_training(c, train_opts(c, split, 8, false), stop, [&](const TrainProgress& p) {
    if (p.episode == 3) stop = true;
  });
  EXPECT_TRUE(r1.interrupted);
  EXPECT_EQ(r1.episodes_done, 3);
  {
    io::H5Reader f((split / "train.h5").string());
    EXPECT_EQ(f.rows("/episodes/return"), 3);
    EXPECT_EQ(f.get_attr_int("/", "complete"), 0);
  }
  EXPECT_THROW(run_training(c, train_opts(c, split, 8, false), no_stop), std::runtime_error);  // refuses to overwrite
  const TrainResult r2 = run_training(c, train_opts(c, split, 8, true), no_stop);
  EXPECT_EQ(r2.episodes_done, 8);
  EXPECT_EQ(agent_bytes(c, straight), agent_bytes(c, split));
  expect_same_episodes(straight, split);
  io::H5Reader f((split / "train.h5").string());
  EXPECT_EQ(f.get_attr_int("/", "complete"), 1);
  // Updates happened (the buffer passed warm-up), so the comparison covers optimiser state.
  EXPECT_GT(f.read_i64("/episodes/updates").back(), 50);
}

TEST_P(Resume, CrashAfterACheckpointIsRepairedByResume) {
  const ExperimentConfig c = parse_config(yaml(GetParam()), "t.yaml");
  const fs::path straight = dir(GetParam() + "_s2"), crashed = dir(GetParam() + "_crash");
  std::atomic<bool> no_stop{false};
  run_training(c, train_opts(c, straight, 7, false), no_stop);
  // Run to the end, but keep the checkpoint written at episode 4: the state a kill -9 during
  // episode 5 or 6 would leave (train.h5 then holds rows past the checkpoint).
  const fs::path saved = crashed.string() + "_ckpt4.bin";
  fs::create_directories(saved.parent_path());
  run_training(c, train_opts(c, crashed, 7, false), no_stop, [&](const TrainProgress& p) {
    if (p.episode == 5) fs::copy_file(checkpoint_path(crashed.string()), saved, fs::copy_options::overwrite_existing);
  });
  fs::copy_file(saved, checkpoint_path(crashed.string()), fs::copy_options::overwrite_existing);
  run_training(c, train_opts(c, crashed, 7, true), no_stop);
  EXPECT_EQ(agent_bytes(c, straight), agent_bytes(c, crashed));
  expect_same_episodes(straight, crashed);
}

INSTANTIATE_TEST_SUITE_P(Methods, Resume, ::testing::Values("ddpg", "sac", "td3"));

TEST(ResumeErrors, ConfigChangeMissingAndCorruptCheckpoints) {
  const ExperimentConfig c = parse_config(yaml("ddpg"), "t.yaml");
  const fs::path out = dir("errors");
  std::atomic<bool> no_stop{false};
  // Resume with nothing there.
  try {
    run_training(c, train_opts(c, out, 2, true), no_stop);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no checkpoint"), std::string::npos) << e.what();
  }
  run_training(c, train_opts(c, out, 2, false), no_stop);
  // A different config (here the learning rate) must not be mixed into the run.
  ExperimentConfig other = c;
  other.agent.actor_lr = 5e-4;
  try {
    run_training(other, train_opts(other, out, 4, true), no_stop);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("different config"), std::string::npos) << e.what();
  }
  // Wrong network shape for evaluation: a clear FormatError.
  ExperimentConfig wide = c;
  wide.agent.actor_hidden = {32, 16};
  auto a = rl::make_agent(wide.method, wide.agent, 26, 3, 0);
  try {
    load_agent_from_checkpoint(checkpoint_path(out.string()), *a);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint"), std::string::npos) << e.what();
  }
  // Truncated and bit-flipped files.
  const std::string ck = checkpoint_path(out.string());
  const auto size = fs::file_size(ck);
  const std::string trunc = (out / "trunc.bin").string(), flip = (out / "flip.bin").string();
  fs::copy_file(ck, trunc);
  fs::resize_file(trunc, size / 2);
  fs::copy_file(ck, flip);
  {
    std::fstream f(flip, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 3));
    char ch;
    f.read(&ch, 1);
    f.seekp(static_cast<std::streamoff>(size / 3));
    ch ^= 0x10;
    f.write(&ch, 1);
  }
  auto b = rl::make_agent(c.method, c.agent, 26, 3, 0);
  EXPECT_THROW(load_agent_from_checkpoint(trunc, *b), FormatError);
  try {
    load_agent_from_checkpoint(flip, *b);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_agent_from_checkpoint((out / "none.bin").string(), *b), std::runtime_error);
}

// A checkpoint written before a config key existed (its identity lacks the line) resumes when
// the key is at its default, and only then.
TEST(ResumeErrors, IdentityFromAnOlderBinaryMatchesWhenNewKeysAreDefault) {
  ExperimentConfig c = parse_config(yaml("sac"), "t.yaml");
  c.seed = 17;
  ExperimentConfig c0 = c;
  c0.train.episodes = 0;
  const std::string identity = dump_config(c0);
  auto without = [](std::string s, const std::string& line) {
    const auto at = s.find(line);
    EXPECT_NE(at, std::string::npos) << line;
    return at == std::string::npos ? s : s.erase(at, line.size());
  };
  const std::string older = without(without(identity, "  teleport_on_arrival: false\n"), "  action_latency: 0.0\n");
  EXPECT_TRUE(resume_config_matches(identity, c));
  EXPECT_TRUE(resume_config_matches(older, c));
  ExperimentConfig longer = c;
  longer.train.episodes = 999;  // the run length may change
  EXPECT_TRUE(resume_config_matches(older, longer));
  ExperimentConfig teleported = c;
  teleported.task.teleport_on_arrival = true;
  EXPECT_FALSE(resume_config_matches(older, teleported));
  // lee.reference_speed is read by the Lee baseline only, and its default moved from 0 to 0.25:
  // it is no part of a training's identity.
  ExperimentConfig moved = c;
  moved.lee.reference_speed = 0.5;
  EXPECT_TRUE(resume_config_matches(older, moved));
  ExperimentConfig lagged = c;
  lagged.task.action_latency = 0.1;
  EXPECT_FALSE(resume_config_matches(older, lagged));
  ExperimentConfig reseeded = c;
  reseeded.seed = 18;
  EXPECT_FALSE(resume_config_matches(older, reseeded));
  // A key this binary does not know (written by a newer one) never matches.
  std::string newer = identity;
  newer.insert(newer.find("  action_latency"), "  future_option: 1.0\n");
  EXPECT_FALSE(resume_config_matches(newer, c));
  EXPECT_FALSE(resume_config_matches("not: [a config", c));
}

// The resume check compares the resolved configs key by key, not the text: an identity whose
// YAML has another layout (flow style, another indent) is the same training. The check once
// patched the literal "\ntrain:\n  episodes: 0\n" and refused such a text.
TEST(ResumeErrors, IdentityIsComparedKeyByKeyNotAsText) {
  ExperimentConfig c = parse_config(yaml("td3"), "t.yaml");
  c.seed = 17;
  ExperimentConfig c0 = c;
  c0.train.episodes = 0;
  const YAML::Node tree = YAML::Load(dump_config(c0));
  YAML::Node one_line = YAML::Clone(tree);
  one_line.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter flow;
  flow << one_line;
  YAML::Emitter block;
  block.SetIndent(4);
  block << tree;
  for (const std::string& text : {std::string(flow.c_str()), std::string(block.c_str())}) {
    ASSERT_EQ(text.find("\ntrain:\n  episodes: 0\n"), std::string::npos) << text;
    EXPECT_TRUE(resume_config_matches(text, c)) << text;
    EXPECT_EQ(resume_config_difference(text, c), "");
    ExperimentConfig reseeded = c;
    reseeded.seed = 18;
    EXPECT_FALSE(resume_config_matches(text, reseeded));
    EXPECT_EQ(resume_config_difference(text, reseeded), "seed: 17 in the checkpoint, 18 in this run");
    ExperimentConfig longer = c;
    longer.train.episodes = 999;
    longer.train.keep_checkpoints_every = 5;
    longer.compute.threads = 2;
    EXPECT_TRUE(resume_config_matches(text, longer));
    ExperimentConfig logged = c;  // /steps covers every episode or none
    logged.train.log_steps = true;
    EXPECT_FALSE(resume_config_matches(text, logged));
  }
}

TEST(ResumeErrors, DamagedLogFallsBackToTheCheckpointSnapshot) {
  const ExperimentConfig c = parse_config(yaml("ddpg"), "t.yaml");
  const fs::path straight = dir("snap_straight"), damaged = dir("snap_damaged");
  std::atomic<bool> no_stop{false}, stop{false};
  run_training(c, train_opts(c, straight, 5, false), no_stop);
  run_training(c, train_opts(c, damaged, 5, false), stop, [&](const TrainProgress& p) {
    if (p.episode == 2) stop = true;
  });
  // Overwrite train.h5 with garbage, as a kill in the middle of a flush could leave it.
  { std::ofstream(damaged / "train.h5", std::ios::trunc) << "not an HDF5 file"; }
  run_training(c, train_opts(c, damaged, 5, true), no_stop);
  expect_same_episodes(straight, damaged);
  EXPECT_EQ(agent_bytes(c, straight), agent_bytes(c, damaged));
}
