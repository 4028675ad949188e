// The stream ids of common/rng_streams.hpp, grouped by the seed they are derived from: within a
// group no two purposes may share an id, or they draw the same numbers (issue 31, section 4: the
// fixed-start goal sampler and the wind, both 101 from the episode seed, before task.rng_streams 2).
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/rng.hpp"
#include "common/rng_streams.hpp"

using namespace huauv;
namespace rs = huauv::rng_stream;

namespace {

using Group = std::vector<std::pair<std::string, std::uint64_t>>;

// The streams of each parent seed, as the callers derive them (grep Rng::derive lib).
Group run_seed(int episodes) {
  Group g{{"agent", rs::kAgent}};
  for (int e = 0; e < episodes; ++e) g.emplace_back("episode " + std::to_string(e), rs::episode(e));
  return g;
}
const Group kAgentSeed{{"init", rs::kAgentInit}, {"replay", rs::kAgentReplay}, {"noise", rs::kAgentNoise},
                       {"update", rs::kAgentUpdate}};
const Group kEpisodeSeed{{"wind", rs::kWind},   {"current", rs::kCurrent}, {"sensor", rs::kSensor},
                         {"goals", rs::kGoals}, {"tank", rs::kTank},       {"her", rs::kHer}};
const Group kEvalSeed{{"wind", rs::kWind},           {"current", rs::kCurrent},          {"sensor", rs::kSensor},
                      {"validation", rs::kValidation}, {"policy noise", rs::kPolicyNoise}, {"restart", rs::kRestart}};

void expect_distinct(const Group& g, const char* parent) {
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j)
      EXPECT_NE(g[i].second, g[j].second) << parent << ": " << g[i].first << " and " << g[j].first << " share an id";
  // derive() is a bijection of the id for a fixed seed, so the streams differ too; checked on a
  // few seeds, the first numbers of every stream pairwise different.
  for (const std::uint64_t seed : {0ull, 1ull, 17ull, 777ull, 0x8000000000000005ull}) {
    std::set<std::uint64_t> first;
    for (const auto& [name, id] : g) first.insert(Rng(Rng::derive(seed, id)).next_u64());
    EXPECT_EQ(first.size(), g.size()) << parent << ", seed " << seed;
  }
}

}  // namespace

TEST(RngStreams, DistinctWithinEachParentSeed) {
  expect_distinct(run_seed(2000), "run seed");
  expect_distinct(kAgentSeed, "agent seed");
  expect_distinct(kEpisodeSeed, "episode seed");
  expect_distinct(kEvalSeed, "evaluation seed");
}

// Every episode index of a training (train.episodes goes to 1e8) misses the agent's id: episode
// ids are 7 mod 16, the agent's is 1.
TEST(RngStreams, NoEpisodeOfARunTakesTheAgentsStream) {
  EXPECT_NE(rs::kEpisodeBase % rs::kEpisodeStride, rs::kAgent % rs::kEpisodeStride);
  EXPECT_GT(rs::kEpisodeBase, rs::kAgent);
  EXPECT_EQ(rs::episode(0), 7u);
  EXPECT_EQ(rs::episode(6), 103u);  // the values huauv train has always used
}

// task.rng_streams 1 keeps the old goal stream, which is the wind's: the one collision, kept on
// purpose for runs made before 2, and absent from 2's set above.
TEST(RngStreams, VersionOneGoalStreamIsTheWinds) {
  EXPECT_EQ(rs::kGoalsV1, rs::kWind);
  Group v1 = kEpisodeSeed;
  for (auto& [name, id] : v1)
    if (name == "goals") id = rs::kGoalsV1;
  std::set<std::uint64_t> ids;
  for (const auto& [name, id] : v1) ids.insert(id);
  EXPECT_EQ(ids.size(), v1.size() - 1);
}
