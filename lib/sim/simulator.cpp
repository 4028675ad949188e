// HUAUV simulator on ODE (docs/model.md §1-§3). See simulator.hpp for the interface.
//
// step() is a short sequence of named stages, in the spirit of MuJoCo's mj_step:
//   1. advance_disturbances: wind / current OU processes advance when a new `period` begins
//      (held in between);
//   2. read_body: the ODE body state in body axes;
//   3. medium_stage: the free surface, the fluid at each rotor (water or air, current or wind)
//      and the medium wrench of the medium model (lib/sim/medium/, docs/medium.md; UUV
//      Simulator "fossen" HMFossen + BuoyantObject by default);
//   4. rotor_stage: motor first-order lag (exact discretisation, RotorS FirstOrderFilter), then
//      thrust, yaw reaction, rotor drag and rolling moment (RotorS gazebo_motor_model), summed in
//      body axes about the CoM;
//   5. integrate: rotor + medium wrench applied, dWorldStep (deterministic direct solver; no
//      joints, so no contact response), speed guard;
//   6. detect_contacts: the vehicle box against the static geoms (dCollide after a cheap
//      bounding-sphere vs AABB pre-check);
//   7. refresh_state: state_ from the new body state.
#include "sim/simulator.hpp"

#include <ode/ode.h>
#include <ode/threading_impl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "common/rng.hpp"
#include "common/rng_streams.hpp"
#include "sim/simulator_impl.hpp"

namespace huauv {

using sim_detail::ensure_ode_thread;

namespace {

// Divergence guards (see the constructor); no valid episode comes near them.
constexpr double kMaxAngularSpeed = 1000.0;  // rad/s
constexpr double kMaxLinearSpeed = 1000.0;   // m/s

std::once_flag g_ode_once;

// Stationary std of the discrete OU  x <- x + theta (mu - x) period + sigma N(0,1).
double ou_stationary_std(double theta, double sigma, double period) {
  const double phi = 1.0 - theta * period;
  if (std::abs(phi) < 1.0) return sigma / std::sqrt(1.0 - phi * phi);
  return sigma;  // non-stationary parameters: start with one innovation's spread
}

long steps_per_period(double period, double dt) {
  if (!(period > 0.0)) return 1;
  return std::max<long>(1, std::lround(period / dt));
}

}  // namespace

void sim_detail::ensure_ode_thread() {
  std::call_once(g_ode_once, [] { dInitODE2(0); });
  thread_local bool ready = false;
  if (!ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    ready = true;
  }
}

double VehicleState::yaw() const {
  const Quaternion& q = orientation;
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

Simulator::Simulator(const Scenario& scenario, const SimParams& sim, const VehicleParams& vehicle,
                     const MediumParams& medium, const WindParams& wind,
                     const CurrentParams& current, const SensorParams& sensor)
    : impl_(std::make_unique<Impl>()),
      scenario_(scenario),
      sim_(sim),
      vehicle_(vehicle),
      medium_(medium),
      wind_(wind),
      current_(current),
      sensor_(sensor) {
  if (!(sim_.physics_dt > 0.0) || sim_.physics_dt > 0.01 + 1e-12)
    throw std::invalid_argument("Simulator: physics_dt must be in (0, 0.01]");
  if (vehicle_.rotors.size() != static_cast<std::size_t>(kNumRotors))
    throw std::invalid_argument("Simulator: exactly 4 rotors are supported");
  if (sensor_.beams < 1 || sensor_.beams > kMaxBeams)
    throw std::invalid_argument("Simulator: sensor.beams must be in [1, 64]");
  if (!(vehicle_.mass > 0.0)) throw std::invalid_argument("Simulator: mass must be > 0");

  ensure_ode_thread();
  Impl& I = *impl_;
  const double dt = sim_.physics_dt;

  // World: own self-threaded implementation so that separate Simulators can be stepped on
  // separate threads; deterministic dWorldStep on one thread.
  I.world = dWorldCreate();
  dWorldSetGravity(I.world, 0.0, 0.0, -sim_.gravity);
  I.threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(I.world, dThreadingImplementationGetFunctions(I.threading),
                                       I.threading);
  dWorldSetStepIslandsProcessingMaxThreadCount(I.world, 1);
  dWorldSetAutoDisableFlag(I.world, 0);

  // Static geometry (docs/model.md §1).
  I.space = dSimpleSpaceCreate(nullptr);
  dSpaceSetCleanup(I.space, 1);
  const double hw = scenario_.tank_half_width, th = scenario_.wall_thickness;
  const double wall_c = hw + 0.5 * th, wall_len = 2.0 * (hw + th);
  const double wz0 = scenario_.wall_z_min, wz1 = scenario_.wall_z_max;
  const double wall_h = wz1 - wz0, wall_zc = 0.5 * (wz0 + wz1);
  for (int sgn : {+1, -1}) {
    dGeomID gx = dCreateBox(I.space, th, wall_len, wall_h);
    dGeomSetPosition(gx, sgn * wall_c, 0.0, wall_zc);
    I.add_static(gx);
    dGeomID gy = dCreateBox(I.space, wall_len, th, wall_h);
    dGeomSetPosition(gy, 0.0, sgn * wall_c, wall_zc);
    I.add_static(gy);
  }
  {
    // Floor: solid slab from the bottom of the walls up to its top face at floor_z.
    double floor_th = scenario_.floor_z - wz0;
    if (!(floor_th > 0.0)) floor_th = th;
    dGeomID gf = dCreateBox(I.space, wall_len, wall_len, floor_th);
    dGeomSetPosition(gf, 0.0, 0.0, scenario_.floor_z - 0.5 * floor_th);
    I.add_static(gf);
  }
  for (const Riser& r : scenario_.risers) {
    const double len = r.z_max - r.z_min;
    if (!(len > 0.0) || !(r.radius > 0.0)) throw std::invalid_argument("Simulator: bad riser");
    dGeomID gc = dCreateCylinder(I.space, r.radius, len);  // axis along z
    dGeomSetPosition(gc, r.x, r.y, 0.5 * (r.z_min + r.z_max));
    I.add_static(gc);
  }

  // Vehicle body and collision box.
  I.body = dBodyCreate(I.world);
  dMass m;
  dMassSetParameters(&m, vehicle_.mass, 0.0, 0.0, 0.0, vehicle_.inertia[0], vehicle_.inertia[1],
                     vehicle_.inertia[2], 0.0, 0.0, 0.0);
  dBodySetMass(I.body, &m);
  dBodySetAutoDisableFlag(I.body, 0);
  // Safety guard only: the as_published damping grows quadratically and *adds* energy, so an
  // absurd input (e.g. a tumbling body at > 30 rad/s) can diverge in finite time, which would
  // make ODE abort on a non-finite quaternion. These limits are far outside any flight.
  dBodySetMaxAngularSpeed(I.body, kMaxAngularSpeed);
  const auto& cb = vehicle_.collision_box;
  I.box = dCreateBox(nullptr, cb[0], cb[1], cb[2]);
  dGeomSetBody(I.box, I.body);
  I.bounding_radius = 0.5 * std::sqrt(cb[0] * cb[0] + cb[1] * cb[1] + cb[2] * cb[2]);

  // Range beams (docs/model.md §3): cached ray geoms in no space, tested against the statics only.
  I.beams = sensor_.beams;
  for (int i = 0; i < I.beams; ++i) {
    const double deg = I.beams == 1 ? sensor_.fov_min_deg
                                    : sensor_.fov_min_deg + i * (sensor_.fov_max_deg - sensor_.fov_min_deg) /
                                                               (I.beams - 1);
    const double a = deg * (M_PI / 180.0);
    I.beam_cos[i] = std::cos(a);
    I.beam_sin[i] = std::sin(a);
    I.rays[i] = dCreateRay(nullptr, sensor_.range_max);
    dGeomRaySetClosestHit(I.rays[i], 1);
    dGeomRaySetFirstContact(I.rays[i], 0);
    dGeomRaySetBackfaceCull(I.rays[i], 0);
  }

  // Motors (RotorS first-order filter, exact discretisation).
  I.alpha_up = std::exp(-dt / vehicle_.motor_time_constant_up);
  I.alpha_down = std::exp(-dt / vehicle_.motor_time_constant_down);
  for (int i = 0; i < kNumRotors; ++i) {
    const auto& r = vehicle_.rotors[i];
    I.rotor_pos[i] = Vector3(r.position[0], r.position[1], r.position[2]);
    I.rotor_dir[i] = static_cast<double>(r.direction);
  }

  medium_model_ = make_medium_model(medium_, sim_);

  I.wind_steps = steps_per_period(wind_.period, dt);
  I.current_steps = steps_per_period(current_.period, dt);
  I.wind_std0 = ou_stationary_std(wind_.theta, wind_.sigma, wind_.period);
  I.current_std0 = ou_stationary_std(current_.theta, current_.sigma, current_.period);

  reset(Vector3(scenario_.start[0], scenario_.start[1], scenario_.start[2]), scenario_.start_yaw, 0);
}

Simulator::~Simulator() = default;

double Simulator::submerged_volume(double z, const MediumParams& medium) {
  return medium.volume * submerged_fraction_ramp(z, medium.box_height);
}

double Simulator::hover_rotor_speed() const {
  return std::sqrt(vehicle_.mass * sim_.gravity /
                   (static_cast<double>(kNumRotors) * vehicle_.force_constant));
}

void Simulator::reset(const Vector3& position, double yaw, std::uint64_t seed) {
  ensure_ode_thread();
  Impl& I = *impl_;
  dBodySetPosition(I.body, position.x(), position.y(), position.z());
  const dQuaternion q = {std::cos(0.5 * yaw), 0.0, 0.0, std::sin(0.5 * yaw)};
  dBodySetQuaternion(I.body, q);
  dBodySetLinearVel(I.body, 0.0, 0.0, 0.0);
  dBodySetAngularVel(I.body, 0.0, 0.0, 0.0);
  dBodySetForce(I.body, 0.0, 0.0, 0.0);
  dBodySetTorque(I.body, 0.0, 0.0, 0.0);
  dBodyEnable(I.body);

  I.omega.setConstant(hover_rotor_speed());
  I.step_count = 0;

  I.wind_rng.reseed(Rng::derive(seed, rng_stream::kWind));
  I.current_rng.reseed(Rng::derive(seed, rng_stream::kCurrent));
  I.sensor_rng.reseed(Rng::derive(seed, rng_stream::kSensor));

  // Wind starts from a draw of its stationary distribution, so the process is stationary from
  // t = 0 (no zero-wind transient at the start of each episode).
  I.wind.setZero();
  if (wind_.enabled)
    for (int a = 0; a < 2; ++a) I.wind[a] = wind_.mu + I.wind_std0 * I.wind_rng.normal();

  I.current.setZero();
  if (current_.model == CurrentModel::constant || current_.model == CurrentModel::ou)
    I.current = Vector3(current_.velocity[0], current_.velocity[1], current_.velocity[2]);
  if (current_.model == CurrentModel::ou && current_.sigma > 0.0)
    for (int a = 0; a < 3; ++a) I.current[a] += I.current_std0 * I.current_rng.normal();

  // The medium model's state for the body at rest at the reset pose.
  BodyState at_rest;
  at_rest.dt = sim_.physics_dt;
  at_rest.position = position;
  at_rest.rotation = Quaternion(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  at_rest.current_world = I.current;
  at_rest.current = at_rest.rotation.transpose() * I.current;
  at_rest.surface = medium_model_->surface_height(position.x(), position.y(), 0.0);
  medium_model_->reset(at_rest, I.medium);

  contact_ = false;
  wrench_ = MediumWrench{};

  state_ = VehicleState{};
  state_.time = 0.0;
  const dReal* pb = dBodyGetPosition(I.body);
  const dReal* qb = dBodyGetQuaternion(I.body);  // as ODE stored it (normalised)
  state_.position = Vector3(pb[0], pb[1], pb[2]);
  state_.orientation = Quaternion(qb[0], qb[1], qb[2], qb[3]);
  state_.rotor_speed = I.omega;
  state_.surface = at_rest.surface;
  state_.submerged_fraction = medium_model_->submerged_fraction(position.z() - at_rest.surface);
  state_.wind = I.wind;
  state_.current = I.current;
}

// The body state at the start of a step, in the axes the stages use.
struct Simulator::Frame {
  const dReal* p;  // world position (ODE storage)
  Matrix3 R;       // body -> world
  Vector3 v_b, w_b, wind_b, current_b;
};

void Simulator::step(const Vector4& rotor_speed_command) {
  ensure_ode_thread();
  advance_disturbances();
  const Frame f = read_body();
  medium_stage(f);
  Vector3 force_b, torque_b;
  rotor_stage(rotor_speed_command, f, force_b, torque_b);
  integrate(force_b, torque_b);
  detect_contacts();
  refresh_state();
}

// A new OU sample at the start of every period, held in between.
void Simulator::advance_disturbances() {
  Impl& I = *impl_;
  if (I.step_count > 0) {
    if (wind_.enabled && I.step_count % I.wind_steps == 0) I.step_wind(wind_);
    if (current_.model == CurrentModel::ou && I.step_count % I.current_steps == 0)
      I.step_current(current_);
  }
}

Simulator::Frame Simulator::read_body() const {
  const Impl& I = *impl_;
  const dReal* qd = dBodyGetQuaternion(I.body);
  const dReal* vw = dBodyGetLinearVel(I.body);
  const dReal* ww = dBodyGetAngularVel(I.body);
  const Quaternion q(qd[0], qd[1], qd[2], qd[3]);
  Frame f;
  f.p = dBodyGetPosition(I.body);
  f.R = q.toRotationMatrix();
  const Vector3 v_world(vw[0], vw[1], vw[2]);
  f.v_b = f.R.transpose() * v_world;
  f.w_b = f.R.transpose() * Vector3(ww[0], ww[1], ww[2]);
  f.wind_b = f.R.transpose() * Vector3(I.wind.x(), I.wind.y(), 0.0);
  f.current_b = f.R.transpose() * I.current;
  return f;
}

// Everything the medium does this step (docs/model.md §2): which fluid each rotor turns in, and the
// medium model's wrench on the body.
void Simulator::medium_stage(const Frame& f) {
  Impl& I = *impl_;
  const double t = static_cast<double>(I.step_count) * sim_.physics_dt;
  const MediumModel& model = *medium_model_;
  // A rotor at or below the local surface turns in water: thrust factor, drag against the current.
  for (int i = 0; i < kNumRotors; ++i) {
    const Vector3& r = I.rotor_pos[i];
    const double rotor_z = f.p[2] + f.R.row(2).dot(r);
    const double surface = model.surface_height(f.p[0] + f.R.row(0).dot(r), f.p[1] + f.R.row(1).dot(r), t);
    const bool under = rotor_z <= surface;
    I.rotor_thrust_factor[i] = under ? medium_.water_thrust_factor : 1.0;
    I.rotor_fluid[i] = under ? f.current_b : f.wind_b;
  }
  BodyState b;
  b.time = t;
  b.dt = sim_.physics_dt;
  b.position = Vector3(f.p[0], f.p[1], f.p[2]);
  b.rotation = f.R;
  b.velocity = f.v_b;
  b.angular_velocity = f.w_b;
  b.current_world = I.current;
  b.current = f.current_b;
  b.surface = model.surface_height(f.p[0], f.p[1], t);
  wrench_ = model.wrench(b, I.medium);
  I.hydro = wrench_.body();
}

// Motors and the rotor wrench in body axes about the CoM (RotorS gazebo_motor_model).
void Simulator::rotor_stage(const Vector4& rotor_speed_command, const Frame& f, Vector3& force_b,
                            Vector3& torque_b) {
  Impl& I = *impl_;
  // Exact discretisation of the first-order lag (RotorS FirstOrderFilter).
  const double w_max = vehicle_.max_rotor_speed;
  for (int i = 0; i < kNumRotors; ++i) {
    double c = rotor_speed_command[i];
    if (!(c > 0.0)) c = 0.0;  // also maps NaN to 0
    if (c > w_max) c = w_max;
    const double a = c > I.omega[i] ? I.alpha_up : I.alpha_down;
    I.omega[i] = a * I.omega[i] + (1.0 - a) * c;
  }

  force_b = Vector3::Zero();
  torque_b = Vector3::Zero();
  const double kf = vehicle_.force_constant, km = vehicle_.moment_constant;
  const double cd = vehicle_.rotor_drag_coefficient, cr = vehicle_.rolling_moment_coefficient;
  for (int i = 0; i < kNumRotors; ++i) {
    const Vector3& r = I.rotor_pos[i];
    const double w = I.omega[i];
    const double thrust = kf * w * w * I.rotor_thrust_factor[i];
    // Thrust along body +z at the rotor: force (0,0,T), torque r x (0,0,T).
    force_b.z() += thrust;
    torque_b.x() += r.y() * thrust;
    torque_b.y() -= r.x() * thrust;
    torque_b.z() -= I.rotor_dir[i] * km * thrust;  // yaw reaction
    // Rotor drag: rotor velocity relative to the fluid it turns in, with the component along
    // the rotor axis (body z) removed.
    const Vector3 rel = f.v_b + f.w_b.cross(r) - I.rotor_fluid[i];
    const Vector3 v_perp(rel.x(), rel.y(), 0.0);
    const double aw = std::abs(w);
    const Vector3 drag = -aw * cd * v_perp;
    force_b += drag;
    torque_b += r.cross(drag);
    torque_b += -aw * cr * v_perp;  // rolling moment, applied as a pure torque
  }
}

// Rotor and medium wrench applied, one dWorldStep, and the speed guard.
void Simulator::integrate(const Vector3& rotor_force_b, const Vector3& rotor_torque_b) {
  Impl& I = *impl_;
  Vector3 force_b = rotor_force_b, torque_b = rotor_torque_b;
  force_b += I.hydro.head<3>();
  torque_b += I.hydro.tail<3>();
  dBodyAddRelForce(I.body, force_b.x(), force_b.y(), force_b.z());
  dBodyAddRelTorque(I.body, torque_b.x(), torque_b.y(), torque_b.z());
  if (wrench_.buoyancy_world.z() != 0.0) dBodyAddForce(I.body, 0.0, 0.0, wrench_.buoyancy_world.z());
  dWorldStep(I.world, sim_.physics_dt);
  ++I.step_count;
  const dReal* v = dBodyGetLinearVel(I.body);
  const double v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (v2 > kMaxLinearSpeed * kMaxLinearSpeed) {
    const double f = kMaxLinearSpeed / std::sqrt(v2);
    dBodySetLinearVel(I.body, v[0] * f, v[1] * f, v[2] * f);
  }
}

// No response: contact ends the episode.
void Simulator::detect_contacts() {
  const dReal* pn = dBodyGetPosition(impl_->body);
  if (!contact_ && impl_->check_contact(pn)) contact_ = true;
}

void Simulator::refresh_state() {
  const Impl& I = *impl_;
  const dReal* pn = dBodyGetPosition(I.body);
  const dReal* qn = dBodyGetQuaternion(I.body);
  const dReal* vn = dBodyGetLinearVel(I.body);
  const dReal* wn = dBodyGetAngularVel(I.body);
  state_.time = static_cast<double>(I.step_count) * sim_.physics_dt;
  state_.position = Vector3(pn[0], pn[1], pn[2]);
  state_.orientation = Quaternion(qn[0], qn[1], qn[2], qn[3]);
  state_.linear_velocity = Vector3(vn[0], vn[1], vn[2]);
  state_.angular_velocity = state_.orientation.toRotationMatrix().transpose() * Vector3(wn[0], wn[1], wn[2]);
  state_.rotor_speed = I.omega;
  state_.surface = medium_model_->surface_height(pn[0], pn[1], state_.time);
  state_.submerged_fraction = medium_model_->submerged_fraction(pn[2] - state_.surface);
  state_.wind = I.wind;
  state_.current = I.current;
}

}  // namespace huauv
