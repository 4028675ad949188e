// The range scan (docs/model.md §3): lidar in air, sonar in water, closest hit per beam.
#include <ode/ode.h>

#include <algorithm>
#include <limits>

#include "sim/simulator_impl.hpp"

namespace huauv {

using sim_detail::ensure_ode_thread;

double RangeScan::min() const {
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) m = std::min(m, range[i]);
  return m;
}

RangeScan Simulator::range_scan() {
  ensure_ode_thread();
  Impl& I = *impl_;
  RangeScan scan;
  scan.count = I.beams;
  const dReal* p = dBodyGetPosition(I.body);
  const dReal* qd = dBodyGetQuaternion(I.body);
  const Matrix3 R = Quaternion(qd[0], qd[1], qd[2], qd[3]).toRotationMatrix();
  const Vector3 o = Vector3(p[0], p[1], p[2]) + sensor_.mount_height * R.col(2);
  // Per-medium sensor model, chosen by the mount point's height above the local surface (lidar
  // in air, sonar in water).
  const bool water = o.z() <= medium_model_->surface_height(o.x(), o.y(), state_.time);
  const double range_max = water ? sensor_.range_max_water : sensor_.range_max;
  const double noise = water ? sensor_.noise_std_water : sensor_.noise_std_air;
  const double oa[3] = {o.x(), o.y(), o.z()};
  const int ns = static_cast<int>(I.statics.size());
  constexpr int kMaxStatics = 64;
  constexpr int kMaxRayContacts = 4;

  for (int i = 0; i < I.beams; ++i) {
    const Vector3 d = I.beam_cos[i] * R.col(0) + I.beam_sin[i] * R.col(1);
    const double da[3] = {d.x(), d.y(), d.z()};
    // Broad phase: segment vs cached AABBs, sorted by entry distance.
    int order[kMaxStatics];
    double enter[kMaxStatics];
    int n = 0;
    for (int s = 0; s < ns && n < kMaxStatics; ++s) {
      const double t = Impl::slab_enter(oa, da, I.statics[s], range_max);
      if (t == std::numeric_limits<double>::infinity()) continue;
      int j = n++;
      while (j > 0 && enter[j - 1] > t) {
        enter[j] = enter[j - 1];
        order[j] = order[j - 1];
        --j;
      }
      enter[j] = t;
      order[j] = s;
    }
    double best = std::numeric_limits<double>::infinity();
    if (n > 0) {
      dGeomID ray = I.rays[i];
      dGeomRaySetLength(ray, range_max);
      dGeomRaySet(ray, oa[0], oa[1], oa[2], da[0], da[1], da[2]);
      for (int j = 0; j < n && enter[j] <= best; ++j) {
        dContactGeom cg[kMaxRayContacts];
        const int nc = dCollide(ray, I.statics[order[j]].geom, kMaxRayContacts, cg, sizeof(dContactGeom));
        for (int c = 0; c < nc; ++c) best = std::min(best, static_cast<double>(cg[c].depth));
      }
    }
    double r;
    if (!(best <= range_max)) {
      r = sensor_.no_return;
    } else {
      r = best;
      if (noise > 0.0) r = std::min(range_max, r + noise * I.sensor_rng.normal());
      if (r < sensor_.range_min) r = 0.0;
    }
    scan.range[i] = r;
  }
  return scan;
}

}  // namespace huauv
