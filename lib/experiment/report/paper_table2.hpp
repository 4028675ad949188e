// The paper's Table II (docs/model.md §7), as data: one row per (env, test direction, method), in the
// paper's row order. `huauv report` prints these beside the reproduction.
#pragma once

namespace huauv {

struct PaperRow {
  int env;
  const char* direction;  // "Air-Water" / "Water-Air"
  const char* method;     // "DDPG", "SAC", "LEE"
  double t_air, t_air_sd, t_under, t_under_sd, success;  // s, s, s, s, %
};

// clang-format off
inline constexpr PaperRow kPaperTable2[] = {
    // env  test         method   t_air  ±      t_under  ±      success
    {1,     "Air-Water", "DDPG",  15.29,  2.40, 33.05,   10.91,  96},
    {1,     "Air-Water", "SAC",   39.81, 23.16, 23.64,   19.63,  72},
    {1,     "Air-Water", "LEE",    3.73,  0.42, 39.21,    2.94, 100},
    {1,     "Water-Air", "DDPG",  18.78,  1.21,  6.10,    0.17,  97},
    {1,     "Water-Air", "SAC",   33.98, 26.15, 17.36,   12.87,  75},
    {1,     "Water-Air", "LEE",   25.50,  0.27,  2.65,    0.15, 100},
    {2,     "Air-Water", "DDPG",  20.06, 13.92, 59.83,   22.49,  54},
    {2,     "Air-Water", "SAC",   60.88, 30.25, 17.38,   16.10,  37},
    {2,     "Air-Water", "LEE",    6.77,  0.32,  0.90,    0.17,   0},
    {2,     "Water-Air", "DDPG",  53.56, 31.28,  5.98,    1.31,  57},
    {2,     "Water-Air", "SAC",   29.98, 14.48,  6.61,    0.82,  71},
    {2,     "Water-Air", "LEE",   10.89,  1.28,  3.64,    0.58,   0},
};
// clang-format on

}  // namespace huauv
