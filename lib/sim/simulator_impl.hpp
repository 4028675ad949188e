// The simulator's private state (Simulator::Impl) and helpers shared by its source files:
// simulator.cpp (build, reset, the step's stages), snapshot.cpp, range_scan.cpp.
#pragma once
#include <ode/ode.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "common/rng.hpp"
#include "sim/medium/medium_model.hpp"
#include "sim/simulator.hpp"

namespace huauv {

namespace sim_detail {
// ODE needs dInitODE2 once per process and per-thread data for every thread that calls it.
// The built library has no TLS ("OU") support, so the per-thread call is a cheap no-op, but it is
// made anyway (once per thread) so that a build with TLS also works.
void ensure_ode_thread();
}  // namespace sim_detail

struct Simulator::Impl {
  // A static obstacle: its ODE geom and world AABB (cached once; statics never move).
  struct Static {
    dGeomID geom = nullptr;
    double lo[3] = {0, 0, 0};
    double hi[3] = {0, 0, 0};
  };

  dWorldID world = nullptr;
  dSpaceID space = nullptr;  // holds the static geoms (destroyed with the space)
  dBodyID body = nullptr;
  dGeomID box = nullptr;     // vehicle collision box, attached to body, in no space
  dThreadingImplementationID threading = nullptr;
  std::vector<Static> statics;
  std::array<dGeomID, kMaxBeams> rays{};
  std::array<double, kMaxBeams> beam_cos{}, beam_sin{};
  int beams = 0;
  double bounding_radius = 0.0;  // of the vehicle box

  // Motors.
  double alpha_up = 0.0, alpha_down = 0.0;
  Vector4 omega = Vector4::Zero();
  std::array<Vector3, kNumRotors> rotor_pos{};
  std::array<double, kNumRotors> rotor_dir{};

  // Medium: the model's state, and the fluid each rotor sees this step (set by medium_stage).
  MediumState medium;
  std::array<Vector3, kNumRotors> rotor_fluid{};    // wind (air) or current (water), body axes
  std::array<double, kNumRotors> rotor_thrust_factor{};
  Vector6 hydro = Vector6::Zero();                  // body-axes medium wrench of this step

  // Disturbances and noise.
  Rng wind_rng, current_rng, sensor_rng;
  Eigen::Vector2d wind = Eigen::Vector2d::Zero();
  Vector3 current = Vector3::Zero();
  long wind_steps = 1, current_steps = 1;
  double wind_std0 = 0.0, current_std0 = 0.0;
  long step_count = 0;

  ~Impl() {
    for (dGeomID r : rays)
      if (r) dGeomDestroy(r);
    if (box) dGeomDestroy(box);
    if (space) dSpaceDestroy(space);  // cleanup mode on: destroys the static geoms
    if (world) {
      dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
      dWorldDestroy(world);  // destroys the body
    }
    if (threading) {
      dThreadingImplementationShutdownProcessing(threading);
      dThreadingFreeImplementation(threading);
    }
  }

  void add_static(dGeomID g) {
    Static s;
    s.geom = g;
    dReal aabb[6];
    dGeomGetAABB(g, aabb);
    constexpr double pad = 1e-9;
    for (int a = 0; a < 3; ++a) {
      s.lo[a] = aabb[2 * a] - pad;
      s.hi[a] = aabb[2 * a + 1] + pad;
    }
    statics.push_back(s);
  }

  // Segment [0, tmax] of o + t d against an AABB; returns entry parameter or +inf.
  static double slab_enter(const double o[3], const double d[3], const Static& s, double tmax) {
    double t0 = 0.0, t1 = tmax;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-300) {
        if (o[a] < s.lo[a] || o[a] > s.hi[a]) return std::numeric_limits<double>::infinity();
        continue;
      }
      const double inv = 1.0 / d[a];
      double ta = (s.lo[a] - o[a]) * inv, tb = (s.hi[a] - o[a]) * inv;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return std::numeric_limits<double>::infinity();
    }
    return t0;
  }

  // True when the vehicle box touches any static geom at the body's current pose.
  bool check_contact(const dReal* p) const {
    const double r2 = bounding_radius * bounding_radius;
    for (const Static& s : statics) {
      double d2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double e = std::max({s.lo[a] - p[a], 0.0, p[a] - s.hi[a]});
        d2 += e * e;
      }
      if (d2 > r2) continue;
      dContactGeom cg;
      if (dCollide(box, s.geom, 1, &cg, sizeof(dContactGeom)) > 0) return true;
    }
    return false;
  }

  void step_wind(const WindParams& w) {
    for (int a = 0; a < 2; ++a)
      wind[a] += w.theta * (w.mu - wind[a]) * w.period + w.sigma * wind_rng.normal();
  }

  void step_current(const CurrentParams& c) {
    for (int a = 0; a < 3; ++a)
      current[a] += c.theta * (c.velocity[a] - current[a]) * c.period + c.sigma * current_rng.normal();
  }
};

}  // namespace huauv
