// A cheap stand-in for J: wheels on low terrain, legs on tall terrain, leg-wheels in between.
// Deterministic and instant, so training and search code runs in unit tests without ODE.
#pragma once

#include "robogan/terrain.hpp"
#include "sim/evaluator.hpp"

namespace robogan::testing {

inline double toy_j(const Design& d, const Terrain& t) {
  const auto c = module_counts(d);
  const double h = max_block_height_m(t);
  return c[2] * (1.0 - 5 * h) + c[1] * 5 * h + 0.5 * c[3];
}

class ToyEvaluator final : public sim::Evaluator {
 public:
  std::vector<sim::EvalResult> evaluate(std::span<const sim::EvalJob> jobs, const sim::ProgressFn&) override {
    std::vector<sim::EvalResult> out;
    for (const auto& j : jobs) out.push_back({toy_j(j.design, *j.terrain), sim::StopReason::kTimeUp, 1.0f});
    return out;
  }
  int workers() const override { return 1; }
};

}  // namespace robogan::testing
