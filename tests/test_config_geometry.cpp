// The one pose check (config/geometry.hpp) on the real scenarios: the messages the config gives,
// riser z ranges, the collision range around walls and risers (distances computed by hand),
// and the strict boundary the tank sampler relies on.
#include <gtest/gtest.h>

#include <cmath>

#include "config/config.hpp"
#include "config/geometry.hpp"

using namespace huauv;

namespace {
std::string error_of(const std::string& yaml) {
  try {
    parse_config(yaml, "t.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(PoseCheck, InsideAndOutsideGiveTheConfigsMessages) {
  const Scenario s = scenario_env2();
  PoseCheck c = check_pose(s, {2, 2, 2});
  EXPECT_EQ(c.fault, PoseFault::inside_riser);
  EXPECT_EQ(c.riser, 0);
  EXPECT_EQ(c.text, "(2, 2, 2) is inside riser 0 at (2, 2), radius 0.6");
  EXPECT_EQ(error_of("scenario: {base: env2, start: [2, 2, 2]}\n"), "t.yaml:1:24: scenario.start: " + c.text);
  c = check_pose(s, {6, 0, 2});
  EXPECT_EQ(c.fault, PoseFault::outside_tank);
  EXPECT_EQ(c.text, "(6, 0, 2) is outside the tank (|x|, |y| < 4.9)");
  c = check_pose(s, {0, 0, -1.4});  // on the floor is outside: the interior is open
  EXPECT_EQ(c.fault, PoseFault::outside_height);
  EXPECT_EQ(c.text, "z = -1.4 is outside the tank (floor -1.4, ceiling 4.8)");
  EXPECT_EQ(check_pose(s, {0, 4.9, 1}).fault, PoseFault::outside_tank);
  EXPECT_FALSE(check_pose(s, {0, 0, 2.5}));
}

// (-2.5, 1.5) is sqrt(0.5) from riser 3's axis at (-2, 2): 0.107 m from its surface. A pose of
// the config (only inside a riser is refused there), but not a pose 0.6 m clear.
TEST(PoseCheck, CollisionRangeAroundRisersAndWalls) {
  const Scenario s = scenario_env2();
  const Vec3d p{-2.5, 1.5, 3.0};
  EXPECT_FALSE(check_pose(s, p));
  EXPECT_EQ(error_of("scenario: {base: env2, start: [-2.5, 1.5, 3.0]}\n"), "");
  PoseCheck c = check_pose(s, p, 0.6);
  EXPECT_EQ(c.fault, PoseFault::near_riser);
  EXPECT_EQ(c.riser, 3);
  EXPECT_DOUBLE_EQ(c.gap, std::sqrt(0.5) - 0.6);
  EXPECT_EQ(c.text, "(-2.5, 1.5, 3) is 0.107 m from the surface of riser 3 at (-2, 2), radius 0.6");
  EXPECT_FALSE(check_pose(s, p, 0.1));  // 0.107 m is clear of 0.1
  c = check_pose(s, {4.5, 0, 1}, 0.6);
  EXPECT_EQ(c.fault, PoseFault::near_wall);
  EXPECT_NEAR(c.gap, 0.4, 1e-12);
  EXPECT_EQ(c.text, "(4.5, 0, 1) is 0.4 m from the tank wall at x = 4.9");
  c = check_pose(s, {0, -4.6, 1}, 0.6);
  EXPECT_EQ(c.text, "(0, -4.6, 1) is 0.3 m from the tank wall at y = -4.9");
  EXPECT_FALSE(check_pose(s, {4.2, 0, 1}, 0.6));
}

// A riser is a cylinder over its z range: above a stub that ends at z = -0.5 is free space, for
// the config and for every clearance check; within the clearance of its top it is not.
TEST(PoseCheck, RisersSpanTheirZRangeOnly) {
  Scenario s = scenario_env1();
  s.risers = {Riser{1.0, 1.0, 0.6, -1.4, -0.5}};
  EXPECT_EQ(check_pose(s, {1, 1, -1}).fault, PoseFault::inside_riser);
  EXPECT_FALSE(check_pose(s, {1, 1, 2}));
  EXPECT_FALSE(check_pose(s, {1, 1, 2}, 0.85));
  const PoseCheck c = check_pose(s, {1, 1, 0.0}, 0.6);  // 0.5 m above the top
  EXPECT_EQ(c.fault, PoseFault::near_riser);
  EXPECT_DOUBLE_EQ(c.gap, 0.5);
  EXPECT_FALSE(check_pose(s, {1, 1, 0.2}, 0.6));  // 0.7 m above it
  EXPECT_EQ(error_of("scenario: {base: env1, risers: [{x: 0, y: 0, radius: 0.6, z_min: -1.4, z_max: -0.5}]}\n"), "");
}

// The tank sampler keeps the strict rule: exactly radius + clearance from the axis is clear.
TEST(PoseCheck, ClearOfRiserIsStrictAtTheBoundary) {
  const Riser r{0.0, 0.0, 0.5, -1.4, 5.4};
  EXPECT_TRUE(clear_of_riser(r, 0.75, 0.0, 1.0, 0.25));
  EXPECT_FALSE(clear_of_riser(r, std::nextafter(0.75, 0.0), 0.0, 1.0, 0.25));
  EXPECT_TRUE(clear_of_riser(r, 0.0, 0.0, 5.4 + 0.5, 0.25));  // above the top + clearance
  EXPECT_FALSE(clear_of_riser(r, 0.0, 0.0, 5.4 + 0.25, 0.25));
}
