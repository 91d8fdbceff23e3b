// A trained generator queried the way the field queries it: frozen to model-file bytes, loaded by
// the runtime's own loader, sampled by the runtime's Sampler in its arena. RoboGAN, its crowding
// variant and the generator-shaped baselines (Fit2form, MolGAN) all answer through this.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "robogan/design.hpp"
#include "robogan/model_writer.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/runtime/sampler.hpp"
#include "robogan/terrain.hpp"

namespace robogan::experiments {

class GeneratorProposer {
 public:
  // Throws std::runtime_error, with the runtime's status and detail, when the runtime refuses the
  // model file bytes (or the weights written as one).
  GeneratorProposer(std::string_view model_file, int samples);
  GeneratorProposer(const GeneratorWeights& weights, int samples) : GeneratorProposer(model_file_bytes(weights), samples) {}
  GeneratorProposer(const GeneratorProposer&) = delete;  // the sampler points into the buffers
  GeneratorProposer& operator=(const GeneratorProposer&) = delete;
  const runtime::Model& model() const { return model_; }
  // The `k` most probable designs within the limits. exact: the runtime's constrained sampler;
  // otherwise its filter-and-fallback mode; the last `hedge` hedged (runtime::QueryOptions::hedge).
  // Wall time of encode + query in *query_s.
  std::vector<Design> propose(const Terrain& terrain, int k, std::uint64_t seed, const ModuleLimits& limits, bool exact,
                              double* query_s = nullptr, int hedge = 0);

 private:
  struct alignas(16) Block {
    unsigned char b[16];
  };
  std::vector<Block> model_bytes_, arena_;
  runtime::Model model_;
  runtime::Sampler sampler_;
  int samples_;
};

}  // namespace robogan::experiments
