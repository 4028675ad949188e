#include "config/geometry.hpp"

#include <algorithm>
#include <cstdio>

#include "config/text.hpp"

namespace huauv {

namespace {
using config_detail::fmt_num;

std::string point(const Vec3d& p) {
  std::string s = "(";  // appended, not "(" + ...: GCC 12 warns falsely (-Wrestrict) on that form
  s += fmt_num(p[0]) + ", " + fmt_num(p[1]) + ", " + fmt_num(p[2]) + ")";
  return s;
}

std::string metres(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

PoseCheck fault(PoseFault f, std::string text, int riser = -1, double gap = 0.0) {
  PoseCheck c;
  c.fault = f;
  c.riser = riser;
  c.gap = gap;
  c.text = std::move(text);
  return c;
}
}  // namespace

PoseCheck check_pose(const Scenario& s, const Vec3d& p, double clearance) {
  const double w = s.tank_half_width;
  if (std::fabs(p[0]) >= w || std::fabs(p[1]) >= w)
    return fault(PoseFault::outside_tank, point(p) + " is outside the tank (|x|, |y| < " + fmt_num(w) + ")");
  if (p[2] <= s.floor_z || p[2] >= s.ceiling_z)
    return fault(PoseFault::outside_height, "z = " + fmt_num(p[2]) + " is outside the tank (floor " + fmt_num(s.floor_z) +
                                                ", ceiling " + fmt_num(s.ceiling_z) + ")");
  for (std::size_t i = 0; i < s.risers.size(); ++i) {
    const Riser& r = s.risers[i];
    const double d = std::hypot(p[0] - r.x, p[1] - r.y);
    if (d <= r.radius && p[2] >= r.z_min && p[2] <= r.z_max)
      return fault(PoseFault::inside_riser,
                   point(p) + " is inside riser " + std::to_string(i) + " at (" + fmt_num(r.x) + ", " + fmt_num(r.y) +
                       "), radius " + fmt_num(r.radius),
                   static_cast<int>(i));
  }
  if (clearance <= 0.0) return {};
  // Compared as the tank sampler draws, inside [-(w - clearance), w - clearance].
  for (int axis = 0; axis < 2; ++axis)
    if (std::fabs(p[axis]) > w - clearance) {
      const double gap = w - std::fabs(p[axis]);
      return fault(PoseFault::near_wall,
                   point(p) + " is " + metres(gap) + " m from the tank wall at " + (axis ? "y = " : "x = ") +
                       fmt_num(p[axis] < 0 ? -w : w),
                   -1, gap);
    }
  for (std::size_t i = 0; i < s.risers.size(); ++i) {
    const Riser& r = s.risers[i];
    if (clear_of_riser(r, p[0], p[1], p[2], clearance)) continue;
    // Beside the riser, or above or below its ends.
    const double d = std::hypot(p[0] - r.x, p[1] - r.y);
    const double gap = d > r.radius ? d - r.radius : std::max(r.z_min - p[2], p[2] - r.z_max);
    return fault(PoseFault::near_riser,
                 point(p) + " is " + metres(gap) + " m from the surface of riser " + std::to_string(i) + " at (" +
                     fmt_num(r.x) + ", " + fmt_num(r.y) + "), radius " + fmt_num(r.radius),
                 static_cast<int>(i), gap);
  }
  return {};
}

}  // namespace huauv
