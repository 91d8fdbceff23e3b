#include "model_fixtures.hpp"

#include <cmath>
#include <cstring>

#include "robogan/random.hpp"

namespace robogan::testing {

namespace {

std::vector<float> uniform(Rng& rng, std::size_t n, double a) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.uniform(-a, a));
  return v;
}

ConvWeights conv(Rng& rng, int in, int out, double gain, int kernel = 3, int stride = 2) {
  const double a = gain * std::sqrt(3.0 / (in * kernel * kernel));
  return ConvWeights{in, out, kernel, stride, true, uniform(rng, static_cast<std::size_t>(out * in * kernel * kernel), a),
                     uniform(rng, static_cast<std::size_t>(out), 0.1)};
}

DenseWeights dense(Rng& rng, int in, int out, bool relu, double gain) {
  const double a = gain * std::sqrt(3.0 / in);
  return DenseWeights{in, out, relu, uniform(rng, static_cast<std::size_t>(in) * static_cast<std::size_t>(out), a),
                      uniform(rng, static_cast<std::size_t>(out), 0.1)};
}

}  // namespace

GeneratorWeights random_default_generator(std::uint64_t seed, double gain) {
  Rng rng(mix_seed(seed, 0x6e7));
  GeneratorWeights g;
  g.height_map.input_scale_per_m = 10.0f;
  g.convs = {conv(rng, 1, 32, gain), conv(rng, 32, 32, gain)};
  g.encoder_dense = dense(rng, 32 * 13 * 5, 64, true, gain);
  g.feature_dim = 64;
  g.latent_dim = 64;
  g.mlp = {dense(rng, 128, 64, true, gain), dense(rng, 64, 64, true, gain), dense(rng, 64, 64, true, gain),
           dense(rng, 64, 24, false, gain)};
  g.training.seed = seed;
  g.training.preset = "random-test-weights";
  return g;
}

GeneratorWeights random_conditioned_generator(std::uint64_t seed, double gain) {
  GeneratorWeights g = random_default_generator(seed, gain);
  Rng rng(mix_seed(seed, 0x1417E));
  g.inventory_dim = kInventoryInputs;
  g.mlp[0] = dense(rng, 128 + kInventoryInputs, 64, true, gain);
  g.training.preset = "random-test-weights, inventory-conditioned";
  return g;
}

GeneratorWeights random_headed_generator(std::uint64_t seed, double gain) {
  GeneratorWeights g = random_default_generator(seed, gain);
  Rng rng(mix_seed(seed, 0x4EAD));
  HeadWeights h;
  h.convs = {conv(rng, 1, 16, gain), conv(rng, 16, 16, gain)};
  h.encoder_dense = dense(rng, 16 * 13 * 5, 32, false, gain);
  h.layers = {dense(rng, 32 + kPortCount * kModuleTypeCount, 256, true, gain), dense(rng, 256, 1, false, gain)};
  g.head = std::move(h);
  g.training.preset = "random-test-weights, performance head";
  return g;
}

GeneratorWeights random_tiny_generator(std::uint64_t seed) {
  Rng rng(mix_seed(seed, 0x71));
  GeneratorWeights g;
  g.height_map.input_scale_per_m = 10.0f;
  g.convs = {conv(rng, 1, 2, 1.5, 3, 4), conv(rng, 2, 2, 1.5, 1, 2)};
  g.encoder_dense = dense(rng, 2 * 3 * 7, 4, true, 1.5);
  g.feature_dim = 4;
  g.latent_dim = 3;
  g.mlp = {dense(rng, 7, 8, true, 1.5), dense(rng, 8, 24, false, 1.5)};
  return g;
}

namespace {

// Direct "same" convolution, zero padding k/2: in [c][h][w].
std::vector<double> reference_conv(const ConvWeights& c, const std::vector<double>& in, int h, int w, int* out_h, int* out_w) {
  const int k = c.kernel, pad = k / 2, s = c.stride;
  const int oh = (h + 2 * pad - k) / s + 1, ow = (w + 2 * pad - k) / s + 1;
  std::vector<double> out(static_cast<std::size_t>(c.out_channels * oh * ow));
  for (int o = 0; o < c.out_channels; ++o)
    for (int y = 0; y < oh; ++y)
      for (int x = 0; x < ow; ++x) {
        double acc = c.bias[static_cast<std::size_t>(o)];
        for (int i = 0; i < c.in_channels; ++i)
          for (int ky = 0; ky < k; ++ky)
            for (int kx = 0; kx < k; ++kx) {
              const int iy = y * s + ky - pad, ix = x * s + kx - pad;
              if (iy < 0 || iy >= h || ix < 0 || ix >= w) continue;
              acc += static_cast<double>(c.weight[static_cast<std::size_t>(((o * c.in_channels + i) * k + ky) * k + kx)]) *
                     in[static_cast<std::size_t>((i * h + iy) * w + ix)];
            }
        out[static_cast<std::size_t>((o * oh + y) * ow + x)] = c.relu ? std::max(acc, 0.0) : acc;
      }
  *out_h = oh;
  *out_w = ow;
  return out;
}

std::vector<double> reference_dense(const DenseWeights& d, const std::vector<double>& in) {
  std::vector<double> out(static_cast<std::size_t>(d.out_features));
  for (int o = 0; o < d.out_features; ++o) {
    double acc = d.bias[static_cast<std::size_t>(o)];
    for (int i = 0; i < d.in_features; ++i)
      acc += static_cast<double>(d.weight[static_cast<std::size_t>(o) * static_cast<std::size_t>(d.in_features) + static_cast<std::size_t>(i)]) *
             in[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(o)] = d.relu ? std::max(acc, 0.0) : acc;
  }
  return out;
}

}  // namespace

std::array<double, kPortCount * kModuleTypeCount> reference_port_probabilities(const GeneratorWeights& g,
                                                                               const std::vector<float>& heights_m,
                                                                               const std::vector<double>& z,
                                                                               const ModuleLimits& limits) {
  std::vector<double> x(heights_m.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<double>(heights_m[i]) * static_cast<double>(g.height_map.input_scale_per_m);
  int h = g.height_map.cells_y, w = g.height_map.cells_x;
  for (const ConvWeights& c : g.convs) x = reference_conv(c, x, h, w, &h, &w);
  std::vector<double> v = reference_dense(g.encoder_dense, x);
  if (g.inventory_dim > 0) {
    float code[kInventoryInputs];
    inventory_code(limits, code);
    v.insert(v.end(), code, code + kInventoryInputs);
  }
  v.insert(v.end(), z.begin(), z.end());
  for (const DenseWeights& d : g.mlp) v = reference_dense(d, v);
  std::array<double, kPortCount * kModuleTypeCount> p{};
  for (int port = 0; port < kPortCount; ++port) {
    double top = -1e300, sum = 0;
    for (int t = 0; t < kModuleTypeCount; ++t) top = std::max(top, v[static_cast<std::size_t>(port * kModuleTypeCount + t)]);
    for (int t = 0; t < kModuleTypeCount; ++t) sum += std::exp(v[static_cast<std::size_t>(port * kModuleTypeCount + t)] - top);
    for (int t = 0; t < kModuleTypeCount; ++t)
      p[static_cast<std::size_t>(port * kModuleTypeCount + t)] = std::exp(v[static_cast<std::size_t>(port * kModuleTypeCount + t)] - top) / sum;
  }
  return p;
}

double reference_predicted_j(const GeneratorWeights& g, const std::vector<float>& heights_m, const Design& d) {
  std::vector<double> x(heights_m.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<double>(heights_m[i]) * static_cast<double>(g.height_map.input_scale_per_m);
  int h = g.height_map.cells_y, w = g.height_map.cells_x;
  for (const ConvWeights& c : g.head->convs) x = reference_conv(c, x, h, w, &h, &w);
  std::vector<double> v = reference_dense(g.head->encoder_dense, x);
  for (int port = 0; port < kPortCount; ++port)
    for (int t = 0; t < kModuleTypeCount; ++t) v.push_back(static_cast<int>(d.ports[static_cast<std::size_t>(port)]) == t ? 1.0 : 0.0);
  for (const DenseWeights& layer : g.head->layers) v = reference_dense(layer, v);
  return v[0];
}

std::vector<std::vector<double>> runtime_latents(std::uint64_t seed, int samples, int latent_dim) {
  Rng rng(mix_seed(seed, 1));
  std::vector<std::vector<double>> z(static_cast<std::size_t>(samples), std::vector<double>(static_cast<std::size_t>(latent_dim)));
  for (auto& zk : z)
    for (double& v : zk) v = static_cast<double>(static_cast<float>(rng.normal()));
  return z;
}

double design_probability(const std::array<double, kPortCount * kModuleTypeCount>& probs, const Design& d) {
  double p = 1;
  for (int port = 0; port < kPortCount; ++port)
    p *= probs[static_cast<std::size_t>(port * kModuleTypeCount + static_cast<int>(d.ports[static_cast<std::size_t>(port)]))];
  return p;
}

AlignedBytes::AlignedBytes(const std::string& bytes, std::size_t misalign) : storage_(bytes.size() + 32), size_(bytes.size()) {
  const auto base = reinterpret_cast<std::uintptr_t>(storage_.data());
  start_ = (16 - base % 16) % 16 + misalign;
  std::memcpy(storage_.data() + start_, bytes.data(), bytes.size());
}

}  // namespace robogan::testing
