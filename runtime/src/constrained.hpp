// Exact design search under module limits. Given z the six ports are independent, so the most
// probable design within the limits, and a draw from the distribution restricted to them, come
// from a dynamic programme over ports with the counts used so far as state (counts of the
// limited types only; at port p at most p modules are placed, which keeps it small).
#pragma once

#include <cstdint>

#include "robogan/runtime/arena_plan.hpp"
#include "robogan/design.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/random.hpp"

namespace robogan::runtime {

// Count state space of a set of limits.
struct LimitSpace {
  int limit[kModuleTypeCount] = {};   // max count of a tracked type; none is never tracked
  int stride[kModuleTypeCount] = {};  // state index step of one more module; 0 when untracked

  explicit LimitSpace(const ModuleLimits& limits) {
    int s = 1;
    for (int t = kModuleTypeCount - 1; t >= 1; --t) {
      limit[t] = limits.max[static_cast<std::size_t>(t)];
      if (limit[t] < kPortCount) {
        stride[t] = s;
        s *= limit[t] + 1;
      } else {
        limit[t] = 0;  // untracked
      }
    }
  }
  bool tracked(int t) const { return stride[t] != 0; }
  // Counts (of the tracked types) of a state index.
  int count(int state, int t) const { return tracked(t) ? (state / stride[t]) % (limit[t] + 1) : 0; }
  // The state after placing type t, or -1 when that breaks the limit.
  int after(int state, int t) const {
    if (!tracked(t)) return state;
    return count(state, t) < limit[t] ? state + stride[t] : -1;
  }
};

// Calls fn(state) for every state reachable after `placed` ports: counts summing to <= placed.
template <typename Fn>
void for_each_state(const LimitSpace& space, int placed, Fn&& fn) {
  const int l1 = space.tracked(1) ? space.limit[1] : 0;
  const int l2 = space.tracked(2) ? space.limit[2] : 0;
  const int l3 = space.tracked(3) ? space.limit[3] : 0;
  for (int a = 0; a <= l1 && a <= placed; ++a)
    for (int b = 0; b <= l2 && a + b <= placed; ++b)
      for (int c = 0; c <= l3 && a + b + c <= placed; ++c)
        fn(a * space.stride[1] + b * space.stride[2] + c * space.stride[3]);
}

// Backward tables for one z: best[p][s] = max log-probability of ports p..5 from state s,
// total[p][s] = their summed probability (both over completions within the limits).
// log_probs and probs are [port][type]; tables are [kPortCount + 1][kMaxLimitStates].
inline void fill_tables(const LimitSpace& space, const float* log_probs, const float* probs, double* best, double* total) {
  constexpr int S = kMaxLimitStates;
  for_each_state(space, kPortCount, [&](int s) {
    if (best) best[kPortCount * S + s] = 0.0;
    total[kPortCount * S + s] = 1.0;
  });
  for (int p = kPortCount - 1; p >= 0; --p) {
    for_each_state(space, p, [&](int s) {
      double bmax = -1e300, sum = 0.0;
      for (int t = 0; t < kModuleTypeCount; ++t) {
        const int next = space.after(s, t);
        if (next < 0) continue;
        if (best) {
          const double v = static_cast<double>(log_probs[p * kModuleTypeCount + t]) + best[(p + 1) * S + next];
          if (v > bmax) bmax = v;
        }
        sum += static_cast<double>(probs[p * kModuleTypeCount + t]) * total[(p + 1) * S + next];
      }
      if (best) best[p * S + s] = bmax;
      total[p * S + s] = sum;
    });
  }
}

// The most probable design within the limits (ties: the lower module type).
inline int most_probable(const LimitSpace& space, const float* log_probs, const double* best) {
  constexpr int S = kMaxLimitStates;
  int state = 0, index = 0;
  for (int p = 0; p < kPortCount; ++p) {
    int pick = 0, pick_next = state;  // none, the state unchanged, should every value be NaN
    double bmax = -1e300;
    for (int t = 0; t < kModuleTypeCount; ++t) {
      const int next = space.after(state, t);
      if (next < 0) continue;
      const double v = static_cast<double>(log_probs[p * kModuleTypeCount + t]) + best[(p + 1) * S + next];
      if (v > bmax) { bmax = v; pick = t; pick_next = next; }
    }
    state = pick_next;
    index = index * kModuleTypeCount + pick;
  }
  return index;
}

// A draw from the distribution restricted to the limits (probs need not sum to 1).
inline int draw_within(const LimitSpace& space, const float* probs, const double* total, Rng& rng) {
  constexpr int S = kMaxLimitStates;
  int state = 0, index = 0;
  for (int p = 0; p < kPortCount; ++p) {
    double u = rng.uniform() * total[p * S + state];
    int pick = -1, pick_next = 0;
    for (int t = 0; t < kModuleTypeCount; ++t) {
      const int next = space.after(state, t);
      if (next < 0) continue;
      pick = t;  // the last allowed type takes any rounding remainder
      pick_next = next;
      u -= static_cast<double>(probs[p * kModuleTypeCount + t]) * total[(p + 1) * S + next];
      if (u < 0.0) break;
    }
    state = pick_next;
    index = index * kModuleTypeCount + pick;
  }
  return index;
}

}  // namespace robogan::runtime
