#include "baselines/q_learning.hpp"

#include <set>

#include "gan/train_config.hpp"
#include "nn/port_softmax.hpp"
#include "nn/state_io.hpp"

namespace robogan::baselines {

namespace {
constexpr double kValuePerM = 0.1;  // the value network's unit is 10 m
}

nn::Vec partial_one_hot(const Design& d, int filled) {
  nn::Vec v = nn::Vec::Zero(nn::kLogits);
  for (int p = 0; p < filled; ++p) v(p * kModuleTypeCount + static_cast<int>(d.ports[static_cast<std::size_t>(p)])) = 1.0;
  return v;
}

QLearning::QLearning(const BaselineConfig& config)
    : LearnedBaseline(config), v_(seeded_discriminator(config_, 0x0A1E0001)), opt_(v_.params(), config_.adam) {}

std::vector<Design> QLearning::rollout(const Mat& maps, std::span<const int> terrain_of, double epsilon,
                                       const ModuleLimits& limits, Rng& rng) {
  const std::size_t n = terrain_of.size();
  std::vector<Design> designs(n);
  std::vector<std::array<int, kModuleTypeCount>> used(n, std::array<int, kModuleTypeCount>{});
  std::vector<int> after_terrain;
  for (std::size_t i = 0; i < n; ++i) after_terrain.insert(after_terrain.end(), kModuleTypeCount, terrain_of[i]);
  for (int p = 0; p < kPortCount; ++p) {
    Mat x(nn::kLogits, static_cast<Eigen::Index>(n * kModuleTypeCount));
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < kModuleTypeCount; ++a) {
        Design d = designs[i];
        d.ports[static_cast<std::size_t>(p)] = static_cast<Module>(a);
        x.col(static_cast<Eigen::Index>(i * kModuleTypeCount) + a) = partial_one_hot(d, p + 1);
      }
    const Mat v = v_.forward(maps, after_terrain, x);
    for (std::size_t i = 0; i < n; ++i) {
      int allowed[kModuleTypeCount], count = 0, best = 0;
      for (int a = 0; a < kModuleTypeCount; ++a)
        if (a == 0 || used[i][static_cast<std::size_t>(a)] < limits.max[static_cast<std::size_t>(a)]) allowed[count++] = a;
      for (int k = 1; k < count; ++k)
        if (v(0, static_cast<Eigen::Index>(i * kModuleTypeCount) + allowed[k]) >
            v(0, static_cast<Eigen::Index>(i * kModuleTypeCount) + allowed[best]))
          best = k;
      const int a = rng.bernoulli(epsilon) ? allowed[rng.below(static_cast<std::uint32_t>(count))] : allowed[best];
      designs[i].ports[static_cast<std::size_t>(p)] = static_cast<Module>(a);
      ++used[i][static_cast<std::size_t>(a)];
    }
  }
  nn::zero_grad(v_.params());
  return designs;
}

void QLearning::remember(std::uint64_t terrain_seed, const Design& design, double j_m) {
  Replay e{terrain_seed, gan::encoder_input(terrain_from_seed(terrain_seed), config_.net), design, j_m};
  if (replay_.size() < static_cast<std::size_t>(config_.q_replay)) {
    replay_.push_back(std::move(e));
  } else {
    replay_[replay_next_] = std::move(e);
    replay_next_ = (replay_next_ + 1) % replay_.size();
  }
}

double QLearning::update(Rng& rng) {
  const int b = std::min<int>(config_.q_minibatch, static_cast<int>(replay_.size()));
  Mat maps(kMapCells, b);
  std::vector<const Replay*> picked;
  for (int k = 0; k < b; ++k) {
    picked.push_back(&replay_[rng.below(static_cast<std::uint32_t>(replay_.size()))]);
    maps.col(k) = picked.back()->map;
  }
  // Targets from the current network: the best next afterstate's value, or J at the end.
  Mat next(nn::kLogits, b * (kPortCount - 1) * kModuleTypeCount);
  std::vector<int> next_terrain;
  for (int k = 0; k < b; ++k)
    for (int p = 1; p < kPortCount; ++p)
      for (int a = 0; a < kModuleTypeCount; ++a) {
        Design d = picked[static_cast<std::size_t>(k)]->design;
        d.ports[static_cast<std::size_t>(p)] = static_cast<Module>(a);
        next.col(static_cast<Eigen::Index>(next_terrain.size())) = partial_one_hot(d, p + 1);
        next_terrain.push_back(k);
      }
  const Mat v_next = v_.forward(maps, next_terrain, next);
  Mat x(nn::kLogits, b * kPortCount), target(1, b * kPortCount);
  std::vector<int> x_terrain;
  for (int k = 0; k < b; ++k)
    for (int p = 0; p < kPortCount; ++p) {
      const Eigen::Index c = static_cast<Eigen::Index>(x_terrain.size());
      x.col(c) = partial_one_hot(picked[static_cast<std::size_t>(k)]->design, p + 1);
      target(0, c) = p + 1 == kPortCount
                         ? kValuePerM * picked[static_cast<std::size_t>(k)]->j_m
                         : v_next.block(0, ((k * (kPortCount - 1)) + p) * kModuleTypeCount, 1, kModuleTypeCount).maxCoeff();
      x_terrain.push_back(k);
    }
  nn::zero_grad(v_.params());
  const Mat v = v_.forward(maps, x_terrain, x);
  const Mat err = v - target;
  v_.backward(2.0 / static_cast<double>(err.size()) * err);
  opt_.step();
  return err.squaredNorm() / static_cast<double>(err.size());
}

LearnedBaseline::StepResult QLearning::train_step(const gan::TerrainBatch& batch, sim::Evaluator& evaluator, Rng& rng) {
  const double epsilon = 1.0 + (config_.q_epsilon_end - 1.0) * progress();
  const std::vector<Design> designs = rollout(batch.maps, batch.terrain_of, epsilon, ModuleLimits{}, rng);
  StepResult r;
  r.j_m = simulate_batch(evaluator, designs, batch, &r.failures);
  for (std::size_t i = 0; i < designs.size(); ++i)
    remember(batch.terrains[static_cast<std::size_t>(batch.terrain_of[i])].params.seed, designs[i], r.j_m[i]);
  for (int u = 0; u < config_.q_updates; ++u) r.loss += update(rng) / config_.q_updates;
  return r;
}

std::vector<Design> QLearning::propose(const HeightMap& height_map, int k, std::uint64_t seed, const ModuleLimits& limits) {
  Rng rng(seed);
  Mat map(kMapCells, 1);
  map.col(0) = gan::encoder_input(height_map, config_.net);
  const std::vector<int> one{0};
  std::vector<Design> out = rollout(map, one, 0.0, limits, rng);
  std::set<int> seen{design_index(out[0])};
  // Exploring draws until k distinct designs (a bounded number of tries: few designs may fit).
  for (int tries = 0; static_cast<int>(out.size()) < k && tries < 64 * k; ++tries) {
    const Design d = rollout(map, one, config_.q_query_epsilon, limits, rng)[0];
    if (seen.insert(design_index(d)).second) out.push_back(d);
  }
  return out;
}

void QLearning::write_state(nn::ByteWriter& w) const {
  auto& self = const_cast<QLearning&>(*this);  // params() hands out mutable pointers; we only read
  nn::write_params(w, self.v_.params());
  nn::write_adam(w, opt_);
  w.u64(replay_.size());
  w.u64(replay_next_);
  for (const Replay& e : replay_) {
    w.u64(e.terrain_seed);
    w.u32(static_cast<std::uint32_t>(design_index(e.design)));
    w.f64(e.j_m);
  }
}

void QLearning::read_state(nn::ByteReader& r) {
  nn::read_params(r, v_.params());
  nn::read_adam(r, opt_);
  const std::uint64_t n = r.u64(), next = r.u64();
  if (n > static_cast<std::uint64_t>(config_.q_replay) || (n > 0 && next >= n)) throw nn::SerializeError("replay buffer out of range");
  replay_.clear();
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t seed = r.u64();
    const std::uint32_t index = r.u32();
    if (index >= static_cast<std::uint32_t>(kDesignCount)) throw nn::SerializeError("replay design out of range");
    const double j = r.f64();
    remember(seed, design_from_index(static_cast<int>(index)), j);
  }
  replay_next_ = static_cast<std::size_t>(next);
}

}  // namespace robogan::baselines
