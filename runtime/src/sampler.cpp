#include "robogan/runtime/sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "robogan/runtime/arena_plan.hpp"
#include "constrained.hpp"
#include "kernels.hpp"
#include "robogan/hedge.hpp"
#include "robogan/model_format.hpp"
#include "robogan/random.hpp"

namespace robogan::runtime {

namespace {

// The generator prior's weight: the model's, as far as the limits leave the generator its mass
// (rank_by_head says why): times mass^0.05, 1 with every module available, 0.3 where the limits
// leave 1e-11 of it, the exponent chosen on the validation terrains (models/default.md).
constexpr double kPriorMassExponent = 0.05;
float prior_weight_within(const Model& m, double feasible_mass) {
  return m.head_prior_weight_m() * static_cast<float>(std::pow(std::clamp(feasible_mass, 0.0, 1.0), kPriorMassExponent));
}

constexpr int kLogits = kPortCount * kModuleTypeCount;
constexpr int kSeenWords = kDesignCount / 64;

// Bump layout with 16-byte aligned blocks.
struct Layout {
  std::size_t end = 0;
  template <typename T>
  std::size_t take(std::size_t count) {
    const std::size_t at = end;
    end += (count * sizeof(T) + kModelAlignment - 1) / kModelAlignment * kModelAlignment;
    return at;
  }
};

std::size_t sz(int v) { return static_cast<std::size_t>(v); }

// Streams of a query's seed: latent draws, then the draws that pick designs.
constexpr std::uint64_t kLatentStream = 1;
constexpr std::uint64_t kDesignStream = 2;

const Design& design_of(const RankedDesign& r) { return r.design; }

}  // namespace

ArenaPlan plan_arena(const Model& m, int max_samples) {
  ArenaPlan p;
  Layout a;
  const std::size_t k = sz(max_samples);
  p.feature = a.take<float>(sz(m.feature_dim()));
  p.first_base = a.take<float>(sz(m.mlp(0).out_features));
  p.query_base = a.take<float>(sz(m.mlp(0).out_features));
  p.latent = a.take<float>(sz(m.latent_dim()) * k);
  p.probs = a.take<float>(k * kLogits);
  p.log_probs = a.take<float>(k * kLogits);
  p.chosen = a.take<std::uint16_t>(k);
  p.drawn = a.take<std::uint16_t>(k);
  p.candidates = a.take<std::uint16_t>(2 * k);
  p.mass = a.take<double>(2 * k);
  p.seen = a.take<std::uint64_t>(kSeenWords);
  p.dp_max = a.take<double>(sz((kPortCount + 1) * kMaxLimitStates));
  p.dp_sum = a.take<double>(sz((kPortCount + 1) * kMaxLimitStates));
  p.dp_uniform = a.take<double>(sz((kPortCount + 1) * kMaxLimitStates));
  const int head_width = m.has_head() ? m.head_hidden().out_features : 0;
  p.head_feature = a.take<float>(m.has_head() ? sz(m.head_encoder().out_features) : 0);
  p.head_base = a.take<float>(sz(head_width));
  p.head_ports = a.take<float>(sz(kLogits * head_width));
  p.head_partial = a.take<float>(sz((kPortCount + 1) * head_width));
  p.head_scores = a.take<float>(m.has_head() ? sz(kDesignCount) : 0);

  // Encoder scratch (both trunks, one after the other): the height map and each conv output
  // alternate between ping and pong.
  std::size_t activation = sz(m.cells_x() * m.cells_y()), columns = 0;
  auto trunk = [&](const ConvLayer& c) {
    activation = std::max(activation, sz(c.out_channels * c.out_h * c.out_w));
    columns = std::max(columns, sz(c.in_channels * c.kernel * c.kernel * c.out_h * c.out_w));
  };
  for (int i = 0; i < m.conv_count(); ++i) trunk(m.conv(i));
  for (int i = 0; m.has_head() && i < m.head_conv_count(); ++i) trunk(m.head_conv(i));
  Layout encode = a;
  p.ping = encode.take<float>(activation);
  p.pong = encode.take<float>(activation);
  p.columns = encode.take<float>(columns);
  // Generator scratch over the same bytes.
  int width = 0;
  for (int i = 0; i < m.mlp_count(); ++i) width = std::max(width, m.mlp(i).out_features);
  Layout generate = a;
  p.act_a = generate.take<float>(sz(width) * k);
  p.act_b = generate.take<float>(sz(width) * k);
  p.total_bytes = std::max(encode.end, generate.end);
  return p;
}

float* Sampler::f32(std::size_t offset) const { return reinterpret_cast<float*>(arena_ + offset); }

Status Sampler::init(const Model& model, void* arena, std::size_t arena_bytes, int max_samples) {
  *this = Sampler();
  if (!model.loaded()) return Status::kModelNotLoaded;
  if (max_samples < 1 || max_samples > kMaxLayerWidth) return Status::kBadSampleCount;
  if (arena == nullptr || reinterpret_cast<std::uintptr_t>(arena) % kModelAlignment != 0) return Status::kArenaMisaligned;
  if (arena_bytes < model.arena_bytes(max_samples)) return Status::kArenaTooSmall;
  model_ = &model;
  arena_ = static_cast<unsigned char*>(arena);
  max_samples_ = max_samples;
  plan_ = plan_arena(model, max_samples);
  if (model.has_head()) {
    // The hidden layer's design columns, transposed so that adding a port's module is one
    // contiguous run of H floats.
    const DenseLayer& hidden = model.head_hidden();
    const int features = model.head_encoder().out_features;
    float* ports = f32(plan_.head_ports);
    for (int i = 0; i < kLogits; ++i)
      for (int o = 0; o < hidden.out_features; ++o)
        ports[i * hidden.out_features + o] = hidden.weight[static_cast<long>(o) * hidden.in_features + features + i];
  }
  return Status::kOk;
}

// A trunk of convolutions then its dense layer over the height map in plan.ping; the feature
// goes to `feature`.
void Sampler::run_trunk(const ConvLayer* convs, int count, const DenseLayer& dense, float* feature) {
  const ArenaPlan& plan = plan_;
  float* cur = f32(plan.ping);
  float* next = f32(plan.pong);
  float* cols = f32(plan.columns);
  for (int l = 0; l < count; ++l) {
    const ConvLayer& c = convs[l];
    im2col(cur, c.in_channels, c.in_h, c.in_w, c.kernel, c.stride, c.out_h, c.out_w, cols);
    const int rows = c.in_channels * c.kernel * c.kernel;
    batched_dense(c.weight, rows, c.out_channels, rows, cols, c.out_h * c.out_w, c.bias, c.relu, next);
    std::swap(cur, next);
  }
  // cur holds the trunk's output in [c][y][x] order: the dense layer's input.
  for (int o = 0; o < dense.out_features; ++o) {
    const float v = dense.bias[o] + dot(dense.weight + static_cast<long>(o) * dense.in_features, cur, dense.in_features);
    feature[o] = dense.relu && v < 0.0f ? 0.0f : v;
  }
}

Status Sampler::encode_terrain(const float* heights_m, int cells_x, int cells_y) {
  if (model_ == nullptr) return Status::kModelNotLoaded;
  encoded_ = false;
  if (heights_m == nullptr || cells_x != model_->cells_x() || cells_y != model_->cells_y())
    return Status::kHeightMapSizeMismatch;
  const Model& m = *model_;
  const ArenaPlan& plan = plan_;
  const int cells = cells_x * cells_y;
  auto load_map = [&] {
    float* map = f32(plan.ping);
    for (int i = 0; i < cells; ++i) map[i] = heights_m[i] * m.input_scale_per_m();
  };
  for (int i = 0; i < cells; ++i)
    if (!std::isfinite(heights_m[i])) return Status::kNonFiniteHeight;
  load_map();
  float* t = f32(plan.feature);
  run_trunk(&m.conv(0), m.conv_count(), m.encoder(), t);
  // The first generator layer sees [t, z]: its t half is the same for every z of this terrain.
  const DenseLayer& first = m.mlp(0);
  float* base = f32(plan.first_base);
  for (int o = 0; o < first.out_features; ++o)
    base[o] = first.bias[o] + dot(first.weight + static_cast<long>(o) * first.in_features, t, m.feature_dim());
  if (m.has_head()) {
    load_map();
    float* h = f32(plan.head_feature);
    run_trunk(&m.head_conv(0), m.head_conv_count(), m.head_encoder(), h);
    const DenseLayer& hidden = m.head_hidden();
    float* head_base = f32(plan.head_base);
    for (int o = 0; o < hidden.out_features; ++o)
      head_base[o] = hidden.bias[o] + dot(hidden.weight + static_cast<long>(o) * hidden.in_features, h, m.head_encoder().out_features);
  }
  encoded_ = true;
  return Status::kOk;
}

// Generator on the n latent vectors in plan.latent ([latent][n]) under `limits` (an input of
// an inventory-conditioned model only); fills probs and log_probs.
void Sampler::run_generator(int n, const ModuleLimits& limits) {
  const Model& m = *model_;
  const ArenaPlan& plan = plan_;
  const DenseLayer& first = m.mlp(0);
  // The first layer sees [t, c, z]: an inventory-conditioned model adds the limits' columns
  // W_c c to the terrain's base; a terrain-only one uses the base as it is.
  const int inventory = m.inventory_dim();
  const float* base = f32(plan.first_base);
  if (inventory == kInventoryInputs) {  // the loader admits 0 or kInventoryInputs
    float code[kInventoryInputs];
    inventory_code(limits, code);
    float* query_base = f32(plan.query_base);
    for (int o = 0; o < first.out_features; ++o) {
      const float* w = first.weight + static_cast<long>(o) * first.in_features + m.feature_dim();
      float c = 0.0f;
      for (int i = 0; i < kInventoryInputs; ++i) c += w[i] * code[i];
      query_base[o] = base[o] + c;
    }
    base = query_base;
  }
  float* in = f32(plan.act_a);
  float* out = f32(plan.act_b);
  batched_dense(first.weight + m.feature_dim() + inventory, first.in_features, first.out_features, m.latent_dim(),
                f32(plan.latent), n, base, first.relu, in);
  for (int l = 1; l < m.mlp_count(); ++l) {
    const DenseLayer& d = m.mlp(l);
    batched_dense(d.weight, d.in_features, d.out_features, d.in_features, in, n, d.bias, d.relu, out);
    std::swap(in, out);
  }
  // in: logits [port * 4 + type][n]. Per-port softmax, in double for a stable log.
  float* probs = f32(plan.probs);
  float* log_probs = f32(plan.log_probs);
  for (int k = 0; k < n; ++k)
    for (int p = 0; p < kPortCount; ++p) {
      double logit[kModuleTypeCount];
      double top = -1e300;
      for (int t = 0; t < kModuleTypeCount; ++t) {
        logit[t] = static_cast<double>(in[(p * kModuleTypeCount + t) * n + k]);
        top = std::max(top, logit[t]);
      }
      double sum = 0;
      for (int t = 0; t < kModuleTypeCount; ++t) sum += std::exp(logit[t] - top);
      const double log_sum = std::log(sum);
      for (int t = 0; t < kModuleTypeCount; ++t) {
        const double lp = logit[t] - top - log_sum;
        log_probs[k * kLogits + p * kModuleTypeCount + t] = static_cast<float>(lp);
        probs[k * kLogits + p * kModuleTypeCount + t] = static_cast<float>(std::exp(lp));
      }
    }
}

Status Sampler::probabilities_for_latents(const float* z, int n, float* out, const ModuleLimits& limits) {
  if (model_ == nullptr) return Status::kModelNotLoaded;
  if (!encoded_) return Status::kTerrainNotEncoded;
  if (n < 1 || n > max_samples_) return Status::kBadSampleCount;
  const ArenaPlan& plan = plan_;
  const int latent = model_->latent_dim();
  float* zt = f32(plan.latent);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < latent; ++i) zt[i * n + k] = z[k * latent + i];
  run_generator(n, limits);
  std::memcpy(out, f32(plan.probs), sz(n) * kLogits * sizeof(float));
  samples_ = 0;  // the per-sample accessors describe queries only
  return Status::kOk;
}

Status Sampler::query(const QueryOptions& options, RankedDesign* out, int capacity, int* written, QueryStats* stats) {
  if (written) *written = 0;
  if (model_ == nullptr) return Status::kModelNotLoaded;
  if (!encoded_) return Status::kTerrainNotEncoded;
  const int n = options.samples;
  if (n < 1 || n > max_samples_) return Status::kBadSampleCount;
  if (capacity < 0 || (capacity > 0 && out == nullptr)) return Status::kBadCount;
  if (options.hedge < 0 || options.hedge > kMaxHedge) return Status::kBadHedge;
  for (int t = 1; t < kModuleTypeCount; ++t) {
    const int v = options.limits.max[static_cast<std::size_t>(t)];
    if (v < 0 || v > kPortCount) return Status::kBadLimits;
  }
  const Model& m = *model_;
  if (options.ranking == Ranking::kPredictedJ && !m.has_head()) return Status::kNoPerformanceHead;
  const bool by_head = options.ranking == Ranking::kPredictedJ || (options.ranking == Ranking::kModelDefault && m.has_head());
  const ArenaPlan& plan = plan_;
  samples_ = 0;

  // Latent samples, drawn sample by sample: z_k[i] is normal draw k * latent_dim + i.
  Rng latent_rng(mix_seed(options.seed, kLatentStream));
  const int latent = m.latent_dim();
  float* zt = f32(plan.latent);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < latent; ++i) zt[i * n + k] = static_cast<float>(latent_rng.normal());
  run_generator(n, options.limits);
  samples_ = n;

  const float* probs = f32(plan.probs);
  const float* log_probs = f32(plan.log_probs);
  auto* chosen = reinterpret_cast<std::uint16_t*>(arena_ + plan.chosen);
  auto* drawn = reinterpret_cast<std::uint16_t*>(arena_ + plan.drawn);
  auto* best = reinterpret_cast<double*>(arena_ + plan.dp_max);
  auto* total = reinterpret_cast<double*>(arena_ + plan.dp_sum);
  const LimitSpace space(options.limits);
  Rng design_rng(mix_seed(options.seed, kDesignStream));

  // The filter mode's fallback: a uniform draw over the feasible designs (uniform port
  // weights through the same programme).
  float uniform[kLogits];
  auto* uniform_total = reinterpret_cast<double*>(arena_ + plan.dp_uniform);
  if (options.mode == ConstraintMode::kFilterFallback) {
    for (float& u : uniform) u = 1.0f / kModuleTypeCount;
    fill_tables(space, nullptr, uniform, nullptr, uniform_total);
  }

  int fallbacks = 0;
  double feasible_mass = 0;
  for (int k = 0; k < n; ++k) {
    const float* pk = probs + k * kLogits;
    const float* lk = log_probs + k * kLogits;
    if (options.mode == ConstraintMode::kExact) {
      fill_tables(space, lk, pk, best, total);
      chosen[k] = static_cast<std::uint16_t>(most_probable(space, lk, best));
      drawn[k] = static_cast<std::uint16_t>(draw_within(space, pk, total, design_rng));
    } else {
      fill_tables(space, nullptr, pk, nullptr, total);
      int index = 0;
      for (int p = 0; p < kPortCount; ++p) {
        double u = design_rng.uniform();
        int pick = kModuleTypeCount - 1;
        for (int t = 0; t < kModuleTypeCount - 1; ++t) {
          u -= static_cast<double>(pk[p * kModuleTypeCount + t]);
          if (u < 0.0) { pick = t; break; }
        }
        index = index * kModuleTypeCount + pick;
      }
      if (!satisfies(design_from_index(index), options.limits)) {
        index = draw_within(space, uniform, uniform_total, design_rng);
        ++fallbacks;
      }
      chosen[k] = drawn[k] = static_cast<std::uint16_t>(index);
    }
    feasible_mass += total[0];
  }
  feasible_mass /= n;

  // A design's mass mean_k P(design | z_k), and how many samples chose it.
  auto mass_of = [&](const Design& d) {
    double sum = 0;
    for (int k = 0; k < n; ++k) {
      const float* pk = probs + k * kLogits;
      double pd = 1.0;
      for (int p = 0; p < kPortCount; ++p) pd *= static_cast<double>(pk[p * kModuleTypeCount + static_cast<int>(d.ports[static_cast<std::size_t>(p)])]);
      sum += pd;
    }
    return sum / n;
  };
  auto describe = [&](RankedDesign& r, double mass_r) {
    r.probability = mass_r;
    r.probability_given_limits = feasible_mass > 0 ? mass_r / feasible_mass : 0.0;
    const int index = design_index(r.design);
    int votes = 0;
    for (int k = 0; k < n; ++k) votes += chosen[k] == index;
    r.chosen_by_samples = votes;
  };

  if (by_head) {
    int kept = 0;
    const int scored = rank_by_head(options.limits, n, feasible_mass, out, capacity, &kept);
    kept = hedge_tail(out, kept, options.hedge, design_of, [&](Module t, RankedDesign* pick) {
      int one = 0;
      const ModuleLimits without = without_type(options.limits, t);
      rank_by_head(without, n, mass_within(without, n), pick, 1, &one);
      pick->hedges = t;
      return one == 1;
    });
    for (int i = 0; i < kept; ++i) describe(out[i], mass_of(out[i].design));
    if (written) *written = kept;
    if (stats) *stats = QueryStats{n, scored, fallbacks, feasible_mass, prior_weight_within(*model_, feasible_mass)};
    return Status::kOk;
  }

  // Distinct candidates, each with its mass.
  auto* seen = reinterpret_cast<std::uint64_t*>(arena_ + plan.seen);
  auto* candidates = reinterpret_cast<std::uint16_t*>(arena_ + plan.candidates);
  auto* mass = reinterpret_cast<double*>(arena_ + plan.mass);
  std::memset(seen, 0, kSeenWords * sizeof(std::uint64_t));
  int count = 0;
  auto add = [&](std::uint16_t d) {
    const std::uint64_t bit = std::uint64_t{1} << (d % 64);
    if (seen[d / 64] & bit) return;
    seen[d / 64] |= bit;
    candidates[count++] = d;
  };
  for (int k = 0; k < n; ++k) {
    add(chosen[k]);
    add(drawn[k]);
  }
  for (int c = 0; c < count; ++c) mass[c] = mass_of(design_from_index(candidates[c]));

  // Rank by mass (ties: lower design index): insertion sort of at most 2K candidates.
  for (int c = 1; c < count; ++c) {
    const std::uint16_t d = candidates[c];
    const double md = mass[c];
    int pos = c;
    for (; pos > 0 && (mass[pos - 1] < md || (mass[pos - 1] == md && candidates[pos - 1] > d)); --pos) {
      candidates[pos] = candidates[pos - 1];
      mass[pos] = mass[pos - 1];
    }
    candidates[pos] = d;
    mass[pos] = md;
  }
  int kept = std::min(count, capacity);
  for (int i = 0; i < kept; ++i) {
    out[i] = RankedDesign{};
    out[i].design = design_from_index(candidates[i]);
    describe(out[i], mass[i]);
  }
  const QueryStats main_stats{n, count, fallbacks, feasible_mass};
  // Without a head a hedge is a query of its own (the arena then holds its samples).
  kept = hedge_tail(out, kept, options.hedge, design_of, [&](Module t, RankedDesign* pick) {
    QueryOptions o = options;
    o.limits = without_type(options.limits, t);
    o.hedge = 0;
    int one = 0;
    const bool ok = query(o, pick, 1, &one) == Status::kOk && one == 1;
    pick->hedges = t;
    return ok;
  });
  // ... so the main query's samples are drawn again (same seed, same samples) and each hedge is
  // described against them, as the rows above it are and as the head's path describes hedges;
  // the arena then holds the main query's samples, as after a query without hedges.
  bool hedged = false;
  for (int i = 0; i < kept; ++i) hedged = hedged || out[i].hedges != Module::kNone;
  if (hedged) {
    QueryOptions again = options;
    again.hedge = 0;
    const Status s = query(again, nullptr, 0, nullptr);
    if (s != Status::kOk) return s;
    for (int i = 0; i < kept; ++i)
      if (out[i].hedges != Module::kNone) describe(out[i], mass_of(out[i].design));
  }
  if (written) *written = kept;
  if (stats) *stats = main_stats;
  return Status::kOk;
}

// The generator's mass within the limits, mean_k P(design within the limits | z_k).
double Sampler::mass_within(const ModuleLimits& limits, int n) {
  const LimitSpace space(limits);
  auto* total = reinterpret_cast<double*>(arena_ + plan_.dp_sum);
  double mass = 0;
  for (int k = 0; k < n; ++k) {
    fill_tables(space, nullptr, f32(plan_.probs) + k * kLogits, nullptr, total);
    mass += total[0];
  }
  return mass / n;
}

// Every design within the limits, scored by the performance head: a depth-first walk over the
// ports keeps the hidden layer's input sum after each port (plan.head_partial), so a design costs
// its last port's sum, a ReLU and the output's dot product. The best `capacity` land in out, best
// first (ties: lower design index, the walk's order). Returns the number of designs scored.
int Sampler::rank_by_head(const ModuleLimits& limits, int n, double feasible_mass, RankedDesign* out, int capacity,
                          int* kept) {
  const Model& m = *model_;
  const int width = m.head_hidden().out_features;
  const float* ports = f32(plan_.head_ports);
  float* partial = f32(plan_.head_partial);
  float* scores = f32(plan_.head_scores);
  const float* w_out = m.head_output().weight;
  const float b_out = m.head_output().bias[0];
  // The generator as a prior: per port and type, prior_weight_m x log of its probability averaged
  // over the query's latent samples. It counts as far as the limits leave the generator its
  // mass (prior_weight_within): where they leave almost none (no wheels, no leg-wheels), its
  // choice among what is left is one it was never trained to make, and it ranked one-leg designs
  // above six legs that the head rated 3 m better (models/default.md: The prior under limits).
  float prior[kLogits] = {};
  const float weight = prior_weight_within(m, feasible_mass);
  if (weight > 0.0f) {
    const float* probs = f32(plan_.probs);
    for (int i = 0; i < kLogits; ++i) {
      double mean = 0;
      for (int k = 0; k < n; ++k) mean += static_cast<double>(probs[k * kLogits + i]);
      prior[i] = weight * static_cast<float>(std::log(std::max(mean / n, 1e-30)));
    }
  }
  int remaining[kModuleTypeCount] = {kPortCount, 0, 0, 0};
  for (int t = 1; t < kModuleTypeCount; ++t) remaining[t] = std::min(limits.max[static_cast<std::size_t>(t)], kPortCount);
  std::memcpy(partial, f32(plan_.head_base), sz(width) * sizeof(float));
  int scored = 0, count = 0;
  capacity = std::min(capacity, kDesignCount);
  auto offer = [&](int index, float predicted, float score) {
    ++scored;
    if (capacity == 0 || (count == capacity && !(score > scores[count - 1]))) return;
    int pos = count < capacity ? count++ : capacity - 1;
    for (; pos > 0 && scores[pos - 1] < score; --pos) {
      out[pos] = out[pos - 1];
      scores[pos] = scores[pos - 1];
    }
    out[pos] = RankedDesign{};
    out[pos].design = design_from_index(index);
    out[pos].predicted_j_m = predicted;
    scores[pos] = score;
  };
  // Iterative walk: index holds the types of ports 0..p-1, choice[p] the type port p tries,
  // prior_sum[p] the prior of ports 0..p-1.
  int choice[kPortCount];
  float prior_sum[kPortCount + 1];
  int p = 0, index = 0;
  choice[0] = -1;
  prior_sum[0] = 0.0f;
  while (p >= 0) {
    const float* acc = partial + static_cast<long>(p) * width;
    if (p == kPortCount - 1) {  // the last port: score each type it may take, then back up
      for (int t = 0; t < kModuleTypeCount; ++t) {
        if (remaining[t] == 0) continue;
        const float* col = ports + static_cast<long>(p * kModuleTypeCount + t) * width;
        const float predicted = b_out + relu_sum_dot(acc, col, w_out, width);
        offer(index * kModuleTypeCount + t, predicted, predicted + prior_sum[p] + prior[p * kModuleTypeCount + t]);
      }
      --p;
      index /= kModuleTypeCount;
      continue;
    }
    if (choice[p] >= 0) ++remaining[choice[p]];  // give back the type tried last at this port
    int t = choice[p] + 1;
    while (t < kModuleTypeCount && remaining[t] == 0) ++t;
    if (t == kModuleTypeCount) {
      --p;
      index /= kModuleTypeCount;
      continue;
    }
    choice[p] = t;
    --remaining[t];
    const float* col = ports + static_cast<long>(p * kModuleTypeCount + t) * width;
    float* next = partial + static_cast<long>(p + 1) * width;
    for (int o = 0; o < width; ++o) next[o] = acc[o] + col[o];
    prior_sum[p + 1] = prior_sum[p] + prior[p * kModuleTypeCount + t];
    index = index * kModuleTypeCount + t;
    choice[++p] = -1;
  }
  *kept = count;
  return scored;
}

float Sampler::latent(int k, int i) const {
  const ArenaPlan& plan = plan_;
  return f32(plan.latent)[i * samples_ + k];
}

const float* Sampler::port_probabilities(int k) const {
  const ArenaPlan& plan = plan_;
  return f32(plan.probs) + k * kLogits;
}

Design Sampler::chosen_design(int k) const {
  const ArenaPlan& plan = plan_;
  return design_from_index(reinterpret_cast<const std::uint16_t*>(arena_ + plan.chosen)[k]);
}

}  // namespace robogan::runtime
