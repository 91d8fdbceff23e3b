// Test models and a reference forward pass for the field runtime's tests and benchmark.
//   random_default_generator(seed): the default architecture with random weights
//   reference_port_probabilities:   the generator in plain double precision, written
//                                   independently of the runtime's kernels (direct loops)
//   AlignedBytes:                   file bytes at a chosen offset from a 16-byte boundary
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "robogan/design.hpp"
#include "robogan/model_writer.hpp"
#include "robogan/module_limits.hpp"

namespace robogan::testing {

// Convs 1->32 and 32->32 (3x3, stride 2: 50x20 -> 25x10 -> 13x5), encoder dense 2080->64,
// latent 64, generator 128->64->64->64->24. Weights ~ U(-a, a), a = gain * sqrt(3 / fan_in).
GeneratorWeights random_default_generator(std::uint64_t seed, double gain = 1.5);
// The same conditioned on the module inventory (inventory_dim 3: generator 131->64->...).
GeneratorWeights random_conditioned_generator(std::uint64_t seed, double gain = 1.5);

// The default generator with a performance head: convs 1->16, 16->16 (3x3, stride 2), encoder
// 1040->32, hidden 56->256 (ReLU), output 256->1.
GeneratorWeights random_headed_generator(std::uint64_t seed, double gain = 1.5);

// A small valid architecture (about 2 kB of weights) for fuzzing seeds: convs 1->2 (3x3,
// stride 4) and 2->2 (1x1, stride 2), encoder 42->4, latent 3, generator 7->8->24.
GeneratorWeights random_tiny_generator(std::uint64_t seed);

// P(type | z) per port, [port][type], for a height map (row-major, cells_x fastest) and z
// (and the limits, for an inventory-conditioned model).
std::array<double, kPortCount * kModuleTypeCount> reference_port_probabilities(const GeneratorWeights& g,
                                                                               const std::vector<float>& heights_m,
                                                                               const std::vector<double>& z,
                                                                               const ModuleLimits& limits = {});

// The performance head's J of design d on a height map, in plain double precision.
double reference_predicted_j(const GeneratorWeights& g, const std::vector<float>& heights_m, const Design& d);

// The runtime's latent draws for a query seed (sampler.hpp): sample k is draws k*L .. k*L+L-1,
// rounded to float as the runtime stores them.
std::vector<std::vector<double>> runtime_latents(std::uint64_t seed, int samples, int latent_dim);

double design_probability(const std::array<double, kPortCount * kModuleTypeCount>& probs, const Design& d);

// A copy of `bytes` starting `misalign` bytes past a 16-byte boundary.
class AlignedBytes {
 public:
  explicit AlignedBytes(const std::string& bytes, std::size_t misalign = 0);
  std::uint8_t* data() { return storage_.data() + start_; }
  std::size_t size() const { return size_; }

 private:
  std::vector<std::uint8_t> storage_;
  std::size_t start_ = 0;
  std::size_t size_ = 0;
};

}  // namespace robogan::testing
