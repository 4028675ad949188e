// Every stream id of Rng::derive(seed, id), grouped by the seed it is derived from. Streams of
// one seed need distinct ids, or two purposes draw the same numbers; derive is a bijection of
// the id for a fixed seed, so distinct ids are distinct streams. Checked per group by
// tests/test_common_rng_streams.cpp. Before task.rng_streams 2 the fixed-start goal sampler
// shared the wind's id 101 (issue 31, section 4); kGoalsV1 keeps it for the runs made then.
#pragma once
#include <cstdint>

namespace huauv::rng_stream {

// --- From the run seed (`seed`, `huauv train --seed S`) ---
constexpr std::uint64_t kAgent = 1;  // the training agent's seed
// Episode e's seed is derive(S, episode(e)): 7, 23, 39, ... (never kAgent: 7 + 16 e != 1 mod 16).
constexpr std::uint64_t kEpisodeBase = 7;
constexpr std::uint64_t kEpisodeStride = 16;
constexpr std::uint64_t episode(std::uint64_t e) { return kEpisodeBase + kEpisodeStride * e; }

// --- From an agent's seed (rl/ddpg, td3, sac: derive(S, kAgent) in training, 0 for an agent a
// checkpoint then overwrites, derive(eval seed, kRestart) for eval.continue_training) ---
constexpr std::uint64_t kAgentInit = 0;    // initial weights
constexpr std::uint64_t kAgentReplay = 1;  // replay minibatch sampling
constexpr std::uint64_t kAgentNoise = 2;   // exploration noise
constexpr std::uint64_t kAgentUpdate = 3;  // TD3 target-policy noise, SAC's reparameterisation

// --- From the seed of a simulator reset: a training episode's seed, or an evaluation trial's ---
constexpr std::uint64_t kWind = 101;
constexpr std::uint64_t kCurrent = 102;
constexpr std::uint64_t kSensor = 103;

// --- From a training episode's seed (NavEnv::reset_training, the HER relabeller), beside the
// simulator's three ---
constexpr std::uint64_t kGoalsV1 = 101;  // task.rng_streams 1: the fixed-start goal sampler, = kWind
constexpr std::uint64_t kTank = 104;     // task.start_sampling tank: start, then targets
constexpr std::uint64_t kHer = 105;      // agent.her's relabelled goals
constexpr std::uint64_t kGoals = 107;    // task.rng_streams 2: the fixed-start goal sampler

// --- From an evaluation seed: trial i of `eval --seed T` resets the simulator with T + i, so T is
// also trial 0's seed, and `select`'s validation seed is the seed of its first trial ---
constexpr std::uint64_t kValidation = 106;    // `huauv select`'s validation pairs
constexpr std::uint64_t kPolicyNoise = 201;   // a trial's policy noise (eval.explore, continued training)
constexpr std::uint64_t kRestart = 301;       // eval.continue_training's restarted agent, from T

}  // namespace huauv::rng_stream
