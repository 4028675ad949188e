// A scenario's solid geometry as a pose meets it (docs/model.md §1): the one home of the checks
// that a point lies in the tank and clear of its walls and risers. The config's poses
// (validate_config), the fixed poses of `huauv eval --grid` and the tank sampler of
// task.start_sampling all ask here, so they agree on what a riser is (a cylinder over its z range).
#pragma once
#include <cmath>
#include <string>

#include "config/params.hpp"

namespace huauv {

// True when (x, y, z) keeps `clearance` from riser r: at least radius + clearance from its axis,
// or more than `clearance` beyond its z range.
inline bool clear_of_riser(const Riser& r, double x, double y, double z, double clearance) {
  return !(z >= r.z_min - clearance && z <= r.z_max + clearance && std::hypot(x - r.x, y - r.y) < r.radius + clearance);
}

enum class PoseFault { none, outside_tank, outside_height, inside_riser, near_wall, near_riser };

struct PoseCheck {
  PoseFault fault = PoseFault::none;
  int riser = -1;    // inside_riser, near_riser: the riser's index in scenario.risers
  double gap = 0.0;  // near_wall, near_riser: the horizontal distance from the surface, m
  std::string text;  // for a message: "(2, 2, 2) is inside riser 0 at (2, 2), radius 0.6"
  explicit operator bool() const { return fault != PoseFault::none; }
};

// The first fault of p as a pose of s: outside the tank interior (|x|, |y| < tank_half_width),
// not strictly between floor and ceiling, inside a riser (within its z range), or, for
// clearance > 0, nearer than `clearance` to a wall or (as clear_of_riser) a riser.
PoseCheck check_pose(const Scenario& s, const Vec3d& p, double clearance = 0.0);

}  // namespace huauv
