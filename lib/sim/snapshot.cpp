// Simulator::snapshot / restore: the complete mutable state, for checkpoints and replays.
#include <ode/ode.h>

#include <algorithm>
#include <limits>

#include "sim/simulator_impl.hpp"

namespace huauv {

using sim_detail::ensure_ode_thread;

SimSnapshot Simulator::snapshot() const {
  const Impl& I = *impl_;
  SimSnapshot s;
  const dReal* p = dBodyGetPosition(I.body);
  const dReal* q = dBodyGetQuaternion(I.body);
  const dReal* R = dBodyGetRotation(I.body);
  const dReal* v = dBodyGetLinearVel(I.body);
  const dReal* w = dBodyGetAngularVel(I.body);
  std::copy(p, p + 3, s.body_position.begin());
  std::copy(q, q + 4, s.body_quaternion.begin());
  std::copy(R, R + 12, s.body_rotation.begin());
  std::copy(v, v + 3, s.body_linear_velocity.begin());
  std::copy(w, w + 3, s.body_angular_velocity.begin());
  s.rotor_speed = I.omega;
  s.medium = I.medium;
  s.wind = I.wind;
  s.current = I.current;
  s.wind_rng = I.wind_rng.state();
  s.current_rng = I.current_rng.state();
  s.sensor_rng = I.sensor_rng.state();
  s.step_count = I.step_count;
  s.contact = contact_;
  s.state = state_;
  s.wrench = wrench_;
  return s;
}

void Simulator::restore(const SimSnapshot& s) {
  ensure_ode_thread();
  Impl& I = *impl_;
  const auto& p = s.body_position;
  dBodySetPosition(I.body, p[0], p[1], p[2]);
  const dQuaternion q = {s.body_quaternion[0], s.body_quaternion[1], s.body_quaternion[2], s.body_quaternion[3]};
  dBodySetQuaternion(I.body, q);  // also tells the collision box that the body moved
  // dBodySetQuaternion re-normalises, which can change the last bit; put the stored values back
  // into the body (ODE's getters return pointers to its storage).
  std::copy(s.body_quaternion.begin(), s.body_quaternion.end(), const_cast<dReal*>(dBodyGetQuaternion(I.body)));
  std::copy(s.body_rotation.begin(), s.body_rotation.end(), const_cast<dReal*>(dBodyGetRotation(I.body)));
  const auto& v = s.body_linear_velocity;
  const auto& w = s.body_angular_velocity;
  dBodySetLinearVel(I.body, v[0], v[1], v[2]);
  dBodySetAngularVel(I.body, w[0], w[1], w[2]);
  dBodySetForce(I.body, 0.0, 0.0, 0.0);
  dBodySetTorque(I.body, 0.0, 0.0, 0.0);
  dBodyEnable(I.body);
  I.omega = s.rotor_speed;
  I.medium = s.medium;
  I.wind = s.wind;
  I.current = s.current;
  I.wind_rng.set_state(s.wind_rng);
  I.current_rng.set_state(s.current_rng);
  I.sensor_rng.set_state(s.sensor_rng);
  I.step_count = s.step_count;
  contact_ = s.contact;
  state_ = s.state;
  wrench_ = s.wrench;
}

}  // namespace huauv
