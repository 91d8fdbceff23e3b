// Q-learning design baseline (paper §V-B, its ref. [5]): a design is built by filling the six ports
// one after another; a value network scores each partial design that an action would produce
// (its "afterstate": the ports filled so far as one-hot, the rest all zero), and the policy takes
// the best-scoring action, epsilon-greedily while training. Reward is J of the finished design,
// with no discount. Targets: V(design after port p) <- max_a V(design after port p + 1 = a) for
// p < 5, and J for the finished design; finished designs are replayed from a buffer.
// The value network is the discriminator's architecture with a linear output in units of 10 m.
#pragma once

#include "baselines/learned_baseline.hpp"

namespace robogan::baselines {

// The one-hot columns of the first `filled` ports of d; the remaining ports are all zero.
nn::Vec partial_one_hot(const Design& d, int filled);

class QLearning final : public LearnedBaseline {
 public:
  explicit QLearning(const BaselineConfig& config);
  std::string_view name() const override { return "q-learning"; }
  // The greedy design first, then epsilon-greedy ones (config.q_query_epsilon), all distinct.
  std::vector<Design> propose(const HeightMap& height_map, int k, std::uint64_t seed, const ModuleLimits& limits) override;

 private:
  StepResult train_step(const gan::TerrainBatch& batch, sim::Evaluator& evaluator, Rng& rng) override;
  void write_state(nn::ByteWriter& w) const override;
  void read_state(nn::ByteReader& r) override;
  // One design per entry of terrain_of, ports filled in order, epsilon-greedy within the limits.
  std::vector<Design> rollout(const Mat& maps, std::span<const int> terrain_of, double epsilon, const ModuleLimits& limits,
                              Rng& rng);
  double update(Rng& rng);  // one value step on a replay minibatch; returns its mean squared error

  struct Replay {
    std::uint64_t terrain_seed = 0;
    nn::Vec map;  // the network input of that terrain
    Design design;
    double j_m = 0;
  };
  void remember(std::uint64_t terrain_seed, const Design& design, double j_m);

  gan::Discriminator v_;
  nn::Adam opt_;
  std::vector<Replay> replay_;
  std::size_t replay_next_ = 0;  // ring position once the buffer is full
};

}  // namespace robogan::baselines
