// Shared by the training tests (test_train_resume, test_experiment_diskfull, ...): train options
// for a run directory, a checkpoint's agent as bytes, the check that two runs logged the same
// episodes, and the check that a stopped run resumes into the straight one.
#pragma once
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/train/train.hpp"
#include "io/h5_output.hpp"
#include "rl/agent.hpp"
#include "common/serialize.hpp"

namespace huauv::test {

inline TrainOptions train_opts(const ExperimentConfig& c, const std::filesystem::path& out, int episodes, bool resume) {
  TrainOptions o;
  o.episodes = episodes;
  o.seed = 17;
  o.out_dir = out.string();
  o.resume = resume;
  o.config_yaml = dump_config(c);
  return o;
}

// The agent of OUT's checkpoint, saved again: equal bytes mean equal networks, optimisers, buffer, RNGs.
inline std::vector<std::uint8_t> agent_bytes(const ExperimentConfig& c, const std::filesystem::path& out) {
  auto a = rl::make_agent(c.method, c.agent, kObsDim, kActDim, 0);
  load_agent_from_checkpoint(checkpoint_path(out.string()), *a);
  ByteWriter w;
  a->save(w);
  return w.take();
}

inline void expect_same_episodes(const std::filesystem::path& a, const std::filesystem::path& b) {
  io::H5Reader fa((a / "train.h5").string()), fb((b / "train.h5").string());
  for (const auto& name : fa.datasets("/episodes")) {
    if (name == "wall_time") continue;  // the only non-reproducible column
    EXPECT_EQ(fa.read_f64("/episodes/" + name), fb.read_f64("/episodes/" + name)) << name;
  }
  EXPECT_EQ(fa.rows("/episodes/return"), fb.rows("/episodes/return"));
}

// `first` trained for `episodes` in `straight`; in `split`, the same run stopped (as SIGINT
// would) after episode `stop_after` and resumed with `resumed` (`first` up to what a resume may
// change). Both log the same episodes and end with the same agent.
inline void expect_stopped_run_resumes_into_straight(const ExperimentConfig& first, const ExperimentConfig& resumed,
                                                     const std::filesystem::path& straight,
                                                     const std::filesystem::path& split, int episodes, int stop_after) {
  std::atomic<bool> no_stop{false}, stop{false};
  run_training(first, train_opts(first, straight, episodes, false), no_stop);
  const TrainResult r1 = run_training(first, train_opts(first, split, episodes, false), stop, [&](const TrainProgress& p) {
    if (p.episode == stop_after) stop = true;
  });
  ASSERT_TRUE(r1.interrupted);
  const TrainResult r2 = run_training(resumed, train_opts(resumed, split, episodes, true), no_stop);
  EXPECT_EQ(r2.episodes_done, episodes);
  expect_same_episodes(straight, split);
  EXPECT_EQ(agent_bytes(first, straight), agent_bytes(first, split));
}

}  // namespace huauv::test
