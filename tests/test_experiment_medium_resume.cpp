// Checkpoints written before the medium hook (no medium.waves in their config identity) still
// pass the resume config check, with medium.profile still the model key.
#include <gtest/gtest.h>

#include <string>

#include "config/config.hpp"
#include "experiment/train/train.hpp"

using namespace huauv;

TEST(MediumResume, IdentityWithoutWavesMatchesFlatSurfaceOnly) {
  for (const char* profile : {"as_published", "physical"}) {
    ExperimentConfig c = parse_config(std::string("scenario: env1\nmethod: ddpg\nmedium: {profile: ") + profile + "}\n", "t.yaml");
    ExperimentConfig c0 = c;
    c0.train.episodes = 0;
    c0.train.keep_checkpoints_every = 0;
    const std::string identity = dump_config(c0);
    // The identity an older binary wrote: the same, without the waves block.
    std::string older = identity;
    const auto at = older.find("  waves:\n");
    ASSERT_NE(at, std::string::npos) << identity;
    const auto end = older.find("\n", older.find("direction:", at));
    older.erase(at, end + 1 - at);
    ASSERT_EQ(older.find("waves"), std::string::npos);
    ASSERT_NE(older.find(std::string("  profile: ") + profile + "\n"), std::string::npos);
    EXPECT_TRUE(resume_config_matches(identity, c));
    EXPECT_TRUE(resume_config_matches(older, c)) << profile;
    ExperimentConfig wavy = c;
    wavy.medium.waves.amplitude = 0.1;
    EXPECT_FALSE(resume_config_matches(older, wavy));
    ExperimentConfig other = c;
    other.medium.profile = std::string(profile) == "physical" ? MediumProfile::as_published : MediumProfile::physical;
    EXPECT_FALSE(resume_config_matches(older, other));
  }
}
