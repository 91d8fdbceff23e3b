#include "experiments/quality.hpp"

#include "experiments/emergency_quality.hpp"

#include <algorithm>
#include <optional>

#include "cli/ground_truth.hpp"
#include "gan/design_ranking.hpp"

namespace robogan::experiments {

using nlohmann::json;

namespace {
// Sampled designs draw from the stream one above the mass's: as the published figures drew them.
constexpr std::uint64_t kSampledStreamOffset = 1;
// Random designs: at least the ten of the random best-of-10.
constexpr int kRandomBestOf = 10;

double mean(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  return m / static_cast<double>(v.size());
}
}  // namespace

double quality_ratio(gan::Generator& g, const Terrain& terrain, std::uint64_t terrain_seed, const std::vector<double>& table,
                     const QualitySettings& s) {
  return gan::best_of_top_ratio(gan::design_mass(g, terrain, s.samples, mix_seed(s.seed, terrain_seed)), s.top, table);
}

double emergency_ratio(gan::Generator& g, const Terrain& terrain, std::uint64_t terrain_seed, const std::vector<double>& table,
                       const ModuleLimits& limits, int top, const QualitySettings& s) {
  const gan::DesignMass m = gan::design_mass(g, terrain, s.samples, mix_seed(s.seed, terrain_seed), limits);
  std::vector<int> feasible;
  for (int i = 0; i < kDesignCount; ++i)
    if (satisfies(design_from_index(i), limits)) feasible.push_back(i);
  const std::size_t k = std::min(feasible.size(), static_cast<std::size_t>(top));
  std::partial_sort(feasible.begin(), feasible.begin() + static_cast<std::ptrdiff_t>(k), feasible.end(), [&](int a, int b) {
    const double ma = m.mass[static_cast<std::size_t>(a)], mb = m.mass[static_cast<std::size_t>(b)];
    return ma > mb || (ma == mb && a < b);
  });
  double best = 0;
  for (std::size_t i = 0; i < k; ++i) best = std::max(best, table[static_cast<std::size_t>(feasible[i])]);
  const double opt = constrained_optimum(table, limits);
  return opt > 0 ? best / opt : 1.0;
}

double validation_score(gan::Generator& g, std::span<const Terrain> terrains, std::span<const std::uint64_t> seeds,
                        const std::vector<std::vector<double>>& tables) {
  double plain = 0, limited = 0;
  int n_limited = 0;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    plain += quality_ratio(g, terrains[i], seeds[i], tables[i]);
    if (g.config.inventory_inputs == 0) continue;
    for (const EmergencyQuery& q : random_emergency_queries({seeds[i]}, 4, /*seed=*/1)) {
      if (q.limits.unlimited()) continue;
      limited += emergency_ratio(g, terrains[i], seeds[i], tables[i], q.limits);
      ++n_limited;
    }
  }
  plain /= static_cast<double>(seeds.size());
  return n_limited == 0 ? plain : 0.5 * (plain + limited / n_limited);
}

json quality(gan::Trainer& trainer, std::span<const std::uint64_t> terrain_seeds, const std::string& ground_truth,
             sim::CachedEvaluator& evaluator, const QualitySettings& s,
             const std::function<void(std::size_t, std::size_t)>& progress) {
  gan::Trainer untrained(trainer.config());  // the same initialisation, before any step
  json rows = json::array();
  double sum_ratio = 0, sum_model = 0, sum_random = 0, sum_opt = 0, sum_mean_trained = 0, sum_mean_untrained = 0, sum_mean_random = 0;
  Rng rng(s.seed);
  for (std::uint64_t seed : terrain_seeds) {
    const Terrain terrain = terrain_from_seed(seed);
    std::optional<std::vector<double>> table;
    if (!ground_truth.empty()) {
      table = cli::exhaustive_table(ground_truth, seed, trainer.config(), terrain, [&]() -> sim::Evaluator& { return evaluator; });
      for (int i = 0; i < kDesignCount; ++i)
        evaluator.insert({design_from_index(i), &terrain}, {(*table)[static_cast<std::size_t>(i)], sim::StopReason::kTimeUp, 0.f});
    }
    const gan::DesignMass mass = gan::design_mass(trainer.generator(), terrain, s.samples, mix_seed(s.seed, seed));
    const std::vector<Design> proposals = gan::top_designs(mass, s.top);
    const std::uint64_t sampled_seed = mix_seed(s.seed, seed + kSampledStreamOffset);
    const std::vector<Design> from_trained = gan::sample_designs(trainer.generator(), terrain, s.sampled, sampled_seed);
    const std::vector<Design> from_untrained = gan::sample_designs(untrained.generator(), terrain, s.sampled, sampled_seed);
    std::vector<Design> random;
    for (int i = 0; i < std::max(s.sampled, kRandomBestOf); ++i) random.push_back(design_from_index(static_cast<int>(rng.below(kDesignCount))));
    auto j_of = [&](const std::vector<Design>& ds) {
      const std::vector<int> zero(ds.size(), 0);
      return gan::score(evaluator, ds, zero, {&terrain, 1}).j_m;
    };
    const auto j_prop = j_of(proposals), j_tr = j_of(from_trained), j_un = j_of(from_untrained), j_rand = j_of(random);
    const double best_model = *std::max_element(j_prop.begin(), j_prop.end());
    const double best_random = *std::max_element(j_rand.begin(), j_rand.begin() + kRandomBestOf);
    json top = json::array();
    for (std::size_t i = 0; i < proposals.size(); ++i)
      top.push_back({{"design", to_string(proposals[i])},
                     {"mass", mass.mass[static_cast<std::size_t>(design_index(proposals[i]))]},
                     {"j_m", j_prop[i]}});
    json row = {{"terrain_seed", seed},
                {"model_best_of_top_m", best_model},
                {"random_best_of_10_m", best_random},
                {"mean_j_trained_m", mean(j_tr)},
                {"mean_j_untrained_m", mean(j_un)},
                {"mean_j_random_m", mean(j_rand)},
                {"top_designs", top}};
    sum_model += best_model;
    sum_random += best_random;
    sum_mean_trained += mean(j_tr);
    sum_mean_untrained += mean(j_un);
    sum_mean_random += mean(j_rand);
    if (table) {
      const auto best = std::max_element(table->begin(), table->end());
      const double ratio = gan::best_of_top_ratio(mass, s.top, *table);  // best_model / optimum, as quality_ratio
      row["optimum_m"] = *best;
      row["optimum_design"] = to_string(design_from_index(static_cast<int>(best - table->begin())));
      row["ratio"] = ratio;
      row["model_near_optimal"] = count_near_optimal(j_prop, *best, s.near_m);
      row["true_near_optimal"] = count_near_optimal(*table, *best, s.near_m);
      sum_ratio += ratio;
      sum_opt += *best;
    }
    rows.push_back(row);
    if (progress) progress(rows.size(), terrain_seeds.size());
  }
  const double n = static_cast<double>(terrain_seeds.size());
  json summary = {{"terrains", terrain_seeds.size()}, {"top", s.top},
                  {"mean_model_best_of_top_m", sum_model / n}, {"mean_random_best_of_10_m", sum_random / n},
                  {"mean_j_trained_m", sum_mean_trained / n}, {"mean_j_untrained_m", sum_mean_untrained / n},
                  {"mean_j_random_m", sum_mean_random / n}, {"per_terrain", rows}};
  if (!ground_truth.empty()) {
    summary["mean_optimum_m"] = sum_opt / n;
    summary["mean_ratio"] = sum_ratio / n;
  }
  return summary;
}

}  // namespace robogan::experiments
