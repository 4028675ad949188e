// Typed experiment parameters. Every default is the docs/model.md default (section cited per block),
// so an empty section is a complete, faithful experiment. These are immutable *model* data;
// mutable state lives in the sim/env/rl classes (MuJoCo model/data split).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace huauv {

using Vec2d = std::array<double, 2>;
using Vec3d = std::array<double, 3>;
using Vec4d = std::array<double, 4>;
using Vec6d = std::array<double, 6>;
using Mat3d = std::array<double, 9>;  // row-major

// docs/model.md §1: a static vertical cylinder ("drilling riser").
struct Riser {
  double x = 0.0, y = 0.0;
  double radius = 0.6;
  double z_min = -1.4;  // floor top
  double z_max = 5.4;
};

// A named test of a scenario (docs/model.md §5): fly from start to target, e.g. Table II's
// air_water and water_air.
struct ScenarioTest {
  std::string name;
  Vec3d start = {0.0, 0.0, 0.0};
  Vec3d target = {0.0, 0.0, 0.0};
};

// docs/model.md §1: tank, floor, ceiling, obstacles, and the start/target pair. The built-in scenarios
// are configs/scenarios/env1.yaml and env2.yaml, compiled in (scenario_env1(), scenario_env2()).
struct Scenario {
  std::string name = "env1";
  double tank_half_width = 4.9;      // interior x, y in [-4.9, 4.9]
  double wall_thickness = 0.2;       // walls centred at +-(half_width + thickness/2)
  double wall_z_min = -4.6;
  double wall_z_max = 5.4;
  double floor_z = -1.4;             // top face of the floor
  double ceiling_z = 4.8;            // leaving z > ceiling ends the episode (no geometry)
  std::vector<Riser> risers;         // env 2: four, see configs/scenarios/env2.yaml
  // The experiment's start pose (training episodes start here) and test target. A config sets
  // them directly or through `test`, which copies the poses of one of `tests`.
  Vec3d start = {0.0, 0.0, 0.0};
  double start_yaw = 0.0;
  Vec3d target = {0.0, 0.0, 0.0};
  std::vector<ScenarioTest> tests;   // in file order
  // The test whose poses start and target are, or empty when they are no named test's.
  std::string test;
};

struct Rotor {
  Vec3d position;  // body axes (FLU), m
  int direction;   // +1 ccw, -1 cw
};

// docs/model.md §2: rigid body, rotors, motors.
struct VehicleParams {
  double mass = 2.079;
  Vec3d inertia = {0.0347563, 0.0458929, 0.0977};
  Vec3d collision_box = {0.47, 0.47, 0.09};
  std::vector<Rotor> rotors = {
      {{+0.19725, -0.19725, 0.035}, +1},
      {{-0.19725, +0.19725, 0.035}, +1},
      {{+0.19725, +0.19725, 0.035}, -1},
      {{-0.19725, -0.19725, 0.035}, -1},
  };
  double force_constant = 8.54858e-6;      // k_f, N/(rad/s)^2
  double moment_constant = 0.016;          // k_m, m
  double motor_time_constant_up = 0.0125;  // s
  double motor_time_constant_down = 0.025; // s
  double max_rotor_speed = 1838.0;         // rad/s
  double rotor_drag_coefficient = 8.06428e-5;
  double rolling_moment_coefficient = 1e-6;
};

// The medium models of lib/sim/medium/ (docs/medium.md); `medium.profile` names one. This list is
// the registry: adding a model means one file in lib/sim/medium/ that defines
// make_medium_<name>(), and its name here (the enum, the config names and the simulator's
// factory table are all generated from it).
#define HUAUV_MEDIUM_MODELS(X) \
  X(as_published)              \
  X(physical)

enum class MediumProfile {
#define HUAUV_MEDIUM_ENUM(name) name,
  HUAUV_MEDIUM_MODELS(HUAUV_MEDIUM_ENUM)
#undef HUAUV_MEDIUM_ENUM
};

// Linear (Airy) surface waves on the free surface (docs/medium.md; not in the paper):
// eta(x, y, t) = A cos(k (x cos d + y sin d) - w t), w = 2 pi / T, deep water w^2 = g k.
// Amplitude 0 is the paper's flat surface z = 0.
struct WavesParams {
  double amplitude = 0.0;  // A, m
  double period = 2.0;     // T, s
  double direction = 0.0;  // d, rad: the waves travel towards (cos d, sin d)
};

// docs/model.md §2: medium model (UUV Simulator "fossen" as the original vehicle used it).
struct MediumParams {
  MediumProfile profile = MediumProfile::as_published;  // the medium model
  double fluid_density = 1028.0;
  double volume = 1e-4;                 // displaced volume V, m^3
  double box_height = 0.1;              // h of the submerged-volume ramp
  Vec3d added_mass_linear = {1.93, 1.93, 1.93};
  Mat3d added_mass_rotational = {0.0156, 0.0014, 0.0004,  //
                                 0.0014, 0.03, 0.0011,    //
                                 0.0004, 0.0011, 0.0166}; // FRD body axes
  Vec6d linear_damping = {0.0125, 0.0125, 0.0499, 0.0125, 0.0125, 0.0499};
  Vec6d quadratic_damping = {0.0125, 0.0125, 0.0499, 0.0125, 0.0125, 0.0499};
  double accel_filter = 0.7;            // a_f <- k a_f + (1-k) dnu/dt
  double water_thrust_factor = 1.0;     // rotor thrust multiplier under water (option)
  bool added_mass = true;               // switches to isolate terms (diagnostics)
  bool coriolis = true;
  bool damping = true;
  bool buoyancy = true;
  WavesParams waves{};
};

// docs/model.md §2: OU wind, air only, stepped and held once per `period` s.
struct WindParams {
  bool enabled = true;
  double theta = 0.15;
  double mu = 0.0;
  double sigma = 0.075;
  double period = 1.0;
};

enum class CurrentModel { none, constant, ou };

// docs/model.md §2: water current (zero by default).
struct CurrentParams {
  CurrentModel model = CurrentModel::none;
  Vec3d velocity = {0.0, 0.0, 0.0};  // constant current, or OU mean
  double theta = 0.15;
  double sigma = 0.0;
  double period = 1.0;
};

// docs/model.md §3: 20 body-fixed beams.
struct SensorParams {
  int beams = 20;
  double fov_min_deg = -135.0;
  double fov_max_deg = 135.0;
  double mount_height = 0.05;
  double range_min = 0.5;
  double range_max = 10.0;
  double no_return = 20.0;
  double noise_std_air = 0.0;    // per-medium sensor model (option)
  double noise_std_water = 0.0;
  double range_max_water = 10.0;
};

// docs/model.md §1, §3, §4: integration and control rates.
struct SimParams {
  double physics_dt = 0.01;   // <= 0.01, divides control_dt
  double control_dt = 0.01;   // Lee runs at 100 Hz
  double gravity = 9.81;
};

// docs/model.md §4: Lee geometric tracking controller (RotorS form).
struct LeeParams {
  Vec3d position_gain = {4.0, 4.0, 6.0};
  Vec3d velocity_gain = {4.7, 4.7, 4.7};
  Vec3d attitude_gain = {2.0, 2.3, 0.15};
  Vec3d angular_rate_gain = {0.4, 0.52, 0.18};
  double mass = 2.07675;
  double gravity = 9.81;
  // Lee baseline only. 0: the docs/model.md §4 step reference (position reference at the target from
  // the first step). > 0: the reference moves from the start to the target along the straight
  // segment at this speed (m/s), with the matching velocity reference, as a RotorS trajectory.
  // Default 0.25 m/s, the agents' speed limit: the protocol of Table II's Lee rows (docs/configs.md).
  double reference_speed = 0.25;
  // inertia for the controller model = VehicleParams::inertia (docs/model.md §4 "J as above")
};

// Where training episodes start (docs/navigator.md). fixed: the scenario's start pose, the
// paper's protocol. tank: a start and a yaw drawn each episode over the tank's free space, in
// the medium opposite the episode's first target, and targets over the same space.
enum class StartSampling { fixed, tank };

// docs/model.md §4-§5: action scaling, reward, termination, training goal sampler.
struct TaskParams {
  double step_duration = 0.2;   // one scan, docs/model.md §3
  int max_steps = 500;
  double v_max = 0.25;          // forward speed (a0+1)/2 * v_max
  double vz_max = 0.25;
  double yaw_max = 0.25;        // delta yaw, also the yaw-rate reference
  double arrival_radius = 0.25;
  double reward_arrive = 100.0;
  double reward_collide = -10.0;
  double collision_range = 0.6;
  double floor_margin = 0.1;
  bool teleport_on_arrival = false;   // code's behaviour (option)
  double train_arrival_radius = 0.25; // arrival radius of training episodes (the code used 0.5)
  double progress_reward = 0.0;       // optional shaping in training: k * (d_prev - d) per step (0 = paper)
  // Delay from observation to actuation (s, a whole number of sim.control_dt, below
  // step_duration): for this long into each step the previous action still drives the
  // velocity reference. 0 = huauv's default; the original Gazebo/ROS stack computed actions
  // while the physics ran on in real time (docs/model.md §8).
  double action_latency = 0.0;
  // goal sampler (training)
  Vec2d goal_x = {0.0, 3.9};
  Vec2d goal_y = {-4.0, 3.9};
  Vec2d goal_z_air = {0.5, 3.9};
  Vec2d goal_z_water = {-1.2, -0.2};
  double goal_clear_start = 0.6;
  double goal_clear_previous = 1.0;
  double goal_clear_riser = 1.0;
  // start_sampling: tank (docs/navigator.md): starts and targets keep this distance from the
  // walls and riser surfaces (default: collision_range + arrival_radius, the success maps' cells'),
  // each target keeps goal_clear_previous from the previous one (the first: from the start),
  // horizontally; heights from goal_z_air / goal_z_water; goal_x, goal_y and goal_clear_start
  // are not used.
  StartSampling start_sampling = StartSampling::fixed;
  double tank_clearance = 0.85;
  // A fraction of the tank sampler's points drawn in the band of this width along the walls'
  // clearance limit (a wall picked at random, the other coordinate over the whole range): the
  // success maps' outer ring and corners, where the navigators fail, leave 0.05 m between the
  // arrival radius and the collision range. 0: uniform only (as before the key).
  double tank_edge_fraction = 0.0;
  double tank_edge_band = 1.0;
  // Observation beyond the paper's 26 floats (docs/navigator.md, "Observing the vehicle's
  // state"), appended in this order; both off by default (the paper's observation):
  //   observe_depth: the vehicle's z (m, up positive, the still surface at 0), what a pressure
  //     sensor and an altimeter give: the medium and the height above the floor;
  //   observe_velocity: its velocity in the yaw frame, forward, left and up (m/s), what a DVL
  //     or odometry gives: the momentum that the last action alone does not tell.
  bool observe_depth = false;
  bool observe_velocity = false;
  // Which random streams a training draws from (common/rng_streams.hpp): 2, or 1 for a run made
  // before 2 existed, whose fixed-start goal sampler drew the wind's numbers. A stored config
  // without the key reads as 1 (schema.hpp, kStoredDefaults), so old runs keep their streams.
  int rng_streams = 2;
};

enum class Method { lee, ddpg, sac, td3 };
enum class CriticLoss { huber, mse };
enum class AgentNoise { ou, gaussian };
// Input precision of the networks' large products in the updates (rl/gemm.hpp).
enum class Precision { fp32, bf16 };
// Hindsight Experience Replay (Andrychowicz et al. 2017; docs/navigator.md): which achieved
// positions of an episode's target segment replace its target. none: off (the paper).
enum class HerStrategy { none, future, final_goal, episode };

struct HerParams {
  HerStrategy strategy = HerStrategy::none;
  int k = 4;  // relabelled copies per transition (future, episode); final stores one
};

// docs/model.md §6 (issue 3): networks and optimisation. Paper preset is the default.
struct AgentParams {
  std::vector<int> actor_hidden = {512, 512, 512};
  std::vector<int> critic_hidden = {512, 512, 512};
  double actor_lr = 1e-3;
  double critic_lr = 1e-3;
  // The actor's and critics' learning rates fall linearly over the training's episodes, from
  // actor_lr / critic_lr at the first to this fraction of them after the last (train.episodes
  // of the run; rl/agent.hpp, set_lr_scale). 1: constant (the paper). SAC's alpha_lr stays.
  double lr_decay_to = 1.0;
  double alpha_lr = 1e-3;       // SAC temperature; 0 keeps alpha fixed at init_alpha
  double gamma = 0.99;
  // Left out of a config: the method's default_tau(), filled in when the config is resolved, so
  // a loaded config always holds the value that runs (lib/rl applies the same default to
  // params built in code).
  std::optional<double> tau;
  int batch_size = 256;
  int buffer_size = 50000;
  int warmup = 1024;            // updates start once the buffer holds more than this
  double updates_per_step = 1.0;
  int arrival_repeats = 3;      // arrival transitions pushed this many times
  bool mirror_augmentation = false;  // also store each transition reflected in y (docs/mirror_augmentation.md)
  HerParams her{};              // goal relabelling at episode end (docs/navigator.md)
  double grad_clip = 0.0;       // 0 = off (global L2 norm)
  // Left out of a config: default_critic_loss(), as tau.
  std::optional<CriticLoss> critic_loss;
  // DDPG exploration (TD3 always uses Gaussian noise of noise_sigma, Fujimoto 2018)
  AgentNoise noise = AgentNoise::ou;
  double noise_theta = 0.15;
  double noise_sigma = 0.3;
  double noise_sigma_min = 0.05;
  double noise_decay = 0.999;   // sigma multiplied per episode
  // SAC
  double init_alpha = 0.2;
  double target_entropy = -3.0;
  // TD3
  int policy_delay = 2;
  double target_noise = 0.2;
  double target_noise_clip = 0.5;
  // bf16: the updates' hidden-layer products (forward, weight and input gradients) take BF16
  // inputs, rounded to nearest even, with fp32 accumulation (AVX512_BF16; refused where the CPU
  // lacks it). Weights, Adam, targets, losses, the buffer and acting stay fp32. It changes the
  // results, so it is an agent key, dumped and part of the identity, not a compute one
  // (docs/speed.md, "BF16 updates").
  Precision precision = Precision::fp32;
};

struct TrainParams {
  int episodes = 1000;
  int eval_every = 10;          // every 10th episode is a deterministic evaluation episode
  int checkpoint_every = 50;
  // > 0: also keep a copy of the checkpoint every this many episodes, as checkpoints/epNNNNN.bin,
  // to evaluate the policy along training (the authors saved one every 20 episodes and tested
  // a chosen one). An output option only: not part of the config identity that resume checks.
  int keep_checkpoints_every = 0;
  bool log_steps = false;       // per-step actions and positions in the HDF5 file
};

struct EvalParams {
  int trials = 100;
  // false (docs/model.md §5): the DDPG/TD3 actor without noise, the SAC mean action through tanh.
  // true: act as in a training episode, which is what the authors' published scripts did in
  // their test runs (is_training stays True): SAC samples its policy, DDPG and TD3 add their
  // exploration noise at noise_sigma. The noise stream of trial i comes from its seed S + i.
  bool explore = false;
  double noise_sigma = 0.075;  // the authors' DDPG script's OU max_sigma, its test-time value
  // true: the whole test of the authors' scripts, which restart from the saved networks and run
  // the test trials through their training loop (experiment/train/continued_training.hpp): trials
  // 0, 10, 20, ... act deterministically; the others act as in training (as `explore`), are
  // stored, and update the networks once per step once the fresh buffer passes the warmup.
  bool continue_training = false;
  // SAC's temperature when continue_training restarts the learner: the authors' 1 (their
  // log_alpha starts at 0), or 0 to keep the checkpoint's.
  double restart_alpha = 1.0;
};

// How to run, not what: no part of an experiment's identity. Parsed and checked like any key,
// but never dumped (config show, the stored config, a checkpoint's identity), because results
// are bit-identical for every value (rl/gemm.hpp).
struct ComputeParams {
  int threads = 1;  // threads of the update arithmetic (--threads)
  // > 0 (--fill-cores N): a training shares N cores evenly with the other trainings running
  // beside it in its parent directory, N / (1 + others) threads, and never fewer than `threads`.
  int fill_cores = 0;
};

// Built-in scenarios (docs/model.md §1), parsed from the compiled-in configs/scenarios/env{1,2}.yaml.
Scenario scenario_env1();
Scenario scenario_env2();

struct ExperimentConfig {
  Method method = Method::lee;
  std::uint64_t seed = 0;
  Scenario scenario = scenario_env1();
  SimParams sim;
  VehicleParams vehicle;
  MediumParams medium;
  WindParams wind;
  CurrentParams current;
  SensorParams sensor;
  LeeParams lee;
  TaskParams task;
  AgentParams agent;
  TrainParams train;
  EvalParams eval;
  ComputeParams compute;
};

// The per-method defaults of the agent keys a config leaves out (docs/model.md §6): DDPG tau 0.001 and
// a Huber critic loss (the authors' code), SAC and TD3 tau 0.01 and MSE.
inline double default_tau(Method m) { return m == Method::ddpg ? 0.001 : 0.01; }
inline CriticLoss default_critic_loss(Method m) { return m == Method::ddpg ? CriticLoss::huber : CriticLoss::mse; }

}  // namespace huauv
