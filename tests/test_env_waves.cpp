// t_air / t_under accounting under surface waves (docs/medium.md): the env counts a physics
// step as air or water by the local surface height, so a vehicle held at a fixed height sees the
// analytic share of the wave period above the surface.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "config/config.hpp"
#include "env/nav_env.hpp"

using namespace huauv;

namespace {

// Lee holds start = target at height z0 for `steps` env steps (0.2 s each); returns t_air share.
double air_share(double z0, const std::string& waves, double* t_total = nullptr) {
  const ExperimentConfig c = parse_config(
      "scenario: env1\nmethod: lee\nwind: {enabled: false}\nmedium: {profile: physical" + waves + "}\n", "t.yaml");
  NavEnv env(c);
  const Vector3 p(1.0, -1.0, z0);
  env.reset(p, 0.0, p, 1);
  for (int k = 0; k < 40; ++k) {  // 8 s = 4 wave periods of 2 s
    const StepResult r = env.step_lee_baseline();
    EXPECT_FALSE(r.collision);
    EXPECT_LT((env.vehicle().position - p).norm(), 0.05) << k;  // held within 5 cm
  }
  const double ta = env.episode().t_air, tu = env.episode().t_under;
  if (t_total) *t_total = ta + tu;
  return ta / (ta + tu);
}

}  // namespace

TEST(EnvWaves, AirTimeIsTheShareOfThePeriodAboveTheSurface) {
  // Flat tank: a vehicle at z = 0.15 is always in air.
  double total = 0.0;
  EXPECT_EQ(air_share(0.15, "", &total), 1.0);
  EXPECT_NEAR(total, 8.0, 1e-9);
  // Waves of A = 0.3 m, T = 2 s: in air while eta < 0.15, i.e. 1 - acos(0.5) / pi = 2/3 of the time.
  EXPECT_NEAR(air_share(0.15, ", waves: {amplitude: 0.3, period: 2.0, direction: 0.5}", &total), 2.0 / 3.0, 0.03);
  EXPECT_NEAR(total, 8.0, 1e-9);
}

TEST(EnvWaves, WavesKeysAreValidated) {
  for (const char* bad : {"{amplitude: -0.1}", "{period: 0}", "{period: .nan}", "{direction: 4.0}", "{height: 1}"}) {
    try {
      parse_config(std::string("scenario: env1\nmethod: lee\nmedium: {waves: ") + bad + "}\n", "w.yaml");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("w.yaml:3"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("medium.waves."), std::string::npos) << e.what();
    }
  }
  const ExperimentConfig c = parse_config("medium: {waves: {amplitude: 0.2, period: 3}}\n", "w.yaml");
  EXPECT_EQ(c.medium.waves.amplitude, 0.2);
  EXPECT_EQ(c.medium.waves.period, 3.0);
  EXPECT_EQ(c.medium.waves.direction, 0.0);
  // The dump round-trips the new keys.
  EXPECT_EQ(dump_config(parse_config(dump_config(c), "d.yaml")), dump_config(c));
}
