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

namespace huauv {

namespace {

// RNG stream ids for Rng::derive(seed, stream).
constexpr std::uint64_t kStreamWind = 101;
constexpr std::uint64_t kStreamCurrent = 102;
constexpr std::uint64_t kStreamSensor = 103;

// Divergence guards (see the constructor); no valid episode comes near them.
constexpr double kMaxAngularSpeed = 1000.0;  // rad/s
constexpr double kMaxLinearSpeed = 1000.0;   // m/s

std::once_flag g_ode_once;

// ODE needs dInitODE2 once per process and per-thread data for every thread that calls it.
// The built library has no TLS ("OU") support, so the per-thread call is a cheap no-op, but it is
// made anyway (once per thread) so that a build with TLS also works.
void ensure_ode_thread() {
  std::call_once(g_ode_once, [] { dInitODE2(0); });
  thread_local bool ready = false;
  if (!ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    ready = true;
  }
}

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

double VehicleState::yaw() const {
  const Quaternion& q = orientation;
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

double RangeScan::min() const {
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) m = std::min(m, range[i]);
  return m;
}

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

  I.wind_rng.reseed(Rng::derive(seed, kStreamWind));
  I.current_rng.reseed(Rng::derive(seed, kStreamCurrent));
  I.sensor_rng.reseed(Rng::derive(seed, kStreamSensor));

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
