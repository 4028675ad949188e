#include "experiment/train/her.hpp"

#include <algorithm>
#include <stdexcept>

namespace huauv {

HindsightRelabeller::HindsightRelabeller(const ExperimentConfig& cfg) : task_(cfg.task), her_(cfg.agent.her) {
  if (cfg.task.teleport_on_arrival)
    throw std::invalid_argument("agent.her: cannot relabel with task.teleport_on_arrival");
}

void HindsightRelabeller::record(const Observation& s, const float* a, const Vector3& position, double yaw) {
  HerStep st;
  st.s = s;
  std::copy_n(a, kActDim, st.a.begin());
  st.position = position;
  st.yaw = yaw;
  steps_.push_back(st);
}

void HindsightRelabeller::record_outcome(const Observation& s2, const Vector3& position_after, double yaw_after,
                                         bool collision, bool arrived) {
  HerStep& st = steps_.back();
  st.s2 = s2;
  st.position_after = position_after;
  st.yaw_after = yaw_after;
  st.collision = collision;
  st.arrived = arrived;
}

HerTransition HindsightRelabeller::relabel_step(int i, const Vector3& goal) const {
  const HerStep& st = steps_.at(static_cast<std::size_t>(i));
  HerTransition t;
  t.goal = goal;
  t.s = st.s;
  t.a = st.a;
  target_features(st.position, st.yaw, goal, t.s.data() + 23);
  const TaskReward tr = task_reward(task_, true, st.collision, st.position, st.position_after, goal);
  t.r = static_cast<float>(tr.reward);
  t.arrived = tr.arrived;
  t.terminal = st.collision;
  t.s2 = st.s2;
  // After an arrival the flight's own next observation (a drawn target) stays, as for a real one.
  if (!tr.arrived) target_features(st.position_after, st.yaw_after, goal, t.s2.data() + 23);
  return t;
}

std::vector<HerTransition> HindsightRelabeller::relabel(Rng& rng) const {
  std::vector<HerTransition> out;
  if (her_.strategy == HerStrategy::none) return out;
  const int n = static_cast<int>(steps_.size());
  std::vector<int> goals;  // achieved positions of the segment: steps that did not collide
  for (int b = 0; b < n;) {
    int e = b;
    while (e < n - 1 && !steps_[static_cast<std::size_t>(e)].arrived) ++e;  // segment [b, e]
    goals.clear();
    for (int i = b; i <= e; ++i)
      if (!steps_[static_cast<std::size_t>(i)].collision) goals.push_back(i);
    for (int t = b; t <= e && !goals.empty(); ++t) {
      // The goals at or after t: goals is sorted, so they are its tail from `first`.
      const std::size_t first = static_cast<std::size_t>(std::lower_bound(goals.begin(), goals.end(), t) - goals.begin());
      const auto goal_at = [&](int i) { return steps_[static_cast<std::size_t>(i)].position_after; };
      // A colliding step is terminal with reward_collide whatever the goal, and has no goal at or
      // after it: it takes its goals from the whole segment, so that collisions keep their share
      // of the buffer (without this, future relabelling stores every step k + 1 times but the
      // collisions once, and the critic learns that walls cost little).
      const bool collided = steps_[static_cast<std::size_t>(t)].collision;
      switch (collided && her_.strategy == HerStrategy::future ? HerStrategy::episode : her_.strategy) {
        case HerStrategy::future:
          if (first == goals.size()) break;
          for (int j = 0; j < her_.k; ++j)
            out.push_back(relabel_step(t, goal_at(goals[first + rng.below(goals.size() - first)])));
          break;
        case HerStrategy::episode:
          for (int j = 0; j < her_.k; ++j) out.push_back(relabel_step(t, goal_at(goals[rng.below(goals.size())])));
          break;
        case HerStrategy::final_goal:
          out.push_back(relabel_step(t, goal_at(goals.back())));
          break;
        case HerStrategy::none:
          break;
      }
    }
    b = e + 1;
  }
  return out;
}

void store_relabelled(rl::Agent& agent, int arrival_repeats, const std::optional<YMirror>& mirror,
                      const HerTransition& t) {
  rl::store_transition(agent, arrival_repeats, t.s.data(), t.a.data(), t.r, t.s2.data(), t.arrived, t.terminal);
  if (mirror) {
    const Observation ms = mirror->observation(t.s), ms2 = mirror->observation(t.s2);
    rl::store_transition(agent, arrival_repeats, ms.data(), mirror->action(t.a.data()).data(), t.r, ms2.data(),
                         t.arrived, t.terminal);
  }
}

}  // namespace huauv
