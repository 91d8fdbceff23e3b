// Hedged answers (README, Hedged answers): the last slots of a ranked list of designs go to
// designs that do without the module type the list relies on most, so that a shortage of that
// type leaves a ready second choice. Used by the runtime's Sampler (QueryOptions::hedge) and by
// the experiment suite for the methods that do not answer through it. C++17, header-only,
// allocation-free.
#pragma once

#include <array>

#include "robogan/design.hpp"
#include "robogan/module_limits.hpp"

namespace robogan {

// Reliance tracks the designs of a list; most_relied_on() is the type every
// one of them uses, with the most modules in the design that uses fewest (a shortage down to
// fewer than that many would leave none of them buildable); ties: more modules in all, then
// leg, wheel, legwheel. kNone when each type is missing from some design (the list is covered).
inline constexpr int kMaxHedge = kModuleTypeCount - 1;  // after one hedge per type the list is covered
struct Reliance {
  std::array<int, kModuleTypeCount> fewest{kPortCount, kPortCount, kPortCount, kPortCount};
  std::array<int, kModuleTypeCount> total{};
  int designs = 0;

  void add(const Design& d) {
    std::array<int, kModuleTypeCount> used{};
    for (Module m : d.ports) ++used[static_cast<int>(m)];
    for (int t = 0; t < kModuleTypeCount; ++t) {
      fewest[t] = used[t] < fewest[t] ? used[t] : fewest[t];
      total[t] += used[t];
    }
    ++designs;
  }
  Module most_relied_on() const {
    int best = 0;
    for (int t = 1; t < kModuleTypeCount; ++t) {
      if (designs == 0 || fewest[t] == 0) continue;
      if (best == 0 || fewest[t] > fewest[best] || (fewest[t] == fewest[best] && total[t] > total[best])) best = t;
    }
    return static_cast<Module>(best);
  }
};

// `limits` with no module of type t.
inline ModuleLimits without_type(ModuleLimits limits, Module t) {
  limits.set(t, 0);
  return limits;
}

// Replaces the last `hedge` (at most kMaxHedge) of out[0 .. kept) and returns the new count;
// design_of(out[i]) is an element's design, best_without(t, &pick) writes the best-ranked answer
// without type t and says whether there is one. While the list relies on a type, the next slot
// is its hedge; once it relies on none, the ranking's own answers fill the rest, skipping hedges
// already placed. A hedge never repeats an answer above it (they all use t, it uses none). A list
// of no more than `hedge` answers is left as it is.
template <class T, class DesignOf, class BestWithout>
int hedge_tail(T* out, int kept, int hedge, DesignOf&& design_of, BestWithout&& best_without) {
  if (hedge <= 0 || kept <= hedge) return kept;
  if (hedge > kMaxHedge) hedge = kMaxHedge;
  const int fixed = kept - hedge;
  Reliance reliance;
  for (int i = 0; i < fixed; ++i) reliance.add(design_of(out[i]));
  T picks[kMaxHedge];
  int picked = 0, next = fixed;
  auto placed = [&](const Design& d) {
    for (int j = 0; j < picked; ++j)
      if (design_of(picks[j]) == d) return true;
    return false;
  };
  while (picked < hedge) {
    const Module t = reliance.most_relied_on();
    // The empty chassis is no hedge: it is what is left when the limits allow one type only.
    if (t == Module::kNone || !best_without(t, &picks[picked]) || design_of(picks[picked]) == Design{}) {
      while (next < kept && placed(design_of(out[next]))) ++next;
      if (next == kept) break;
      picks[picked] = out[next++];
    }
    reliance.add(design_of(picks[picked++]));
  }
  for (int j = 0; j < picked; ++j) out[fixed + j] = picks[j];
  return fixed + picked;
}

}  // namespace robogan
