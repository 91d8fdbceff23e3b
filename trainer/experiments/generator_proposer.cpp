#include "experiments/generator_proposer.hpp"

#include <chrono>
#include <cstring>
#include <stdexcept>

namespace robogan::experiments {

GeneratorProposer::GeneratorProposer(std::string_view model_file, int samples) : samples_(samples) {
  model_bytes_.resize((model_file.size() + 15) / 16);
  std::memcpy(model_bytes_.data(), model_file.data(), model_file.size());
  runtime::Status s = model_.load(reinterpret_cast<const std::uint8_t*>(model_bytes_.data()), model_file.size());
  if (s != runtime::Status::kOk)
    throw std::runtime_error(std::string("the runtime refuses the model: ") + runtime::to_string(s) + " (" + model_.detail() + ")");
  arena_.resize(model_.arena_bytes(samples) / 16 + 1);
  s = sampler_.init(model_, arena_.data(), arena_.size() * 16, samples);
  if (s != runtime::Status::kOk) throw std::runtime_error(std::string("runtime sampler: ") + runtime::to_string(s));
}

std::vector<Design> GeneratorProposer::propose(const Terrain& terrain, int k, std::uint64_t seed, const ModuleLimits& limits,
                                               bool exact, double* query_s, int hedge) {
  const HeightMap map = rasterize(terrain);  // the runtime is given the height map: timed from there
  std::vector<runtime::RankedDesign> ranked(static_cast<std::size_t>(k));
  runtime::QueryOptions q;
  q.samples = samples_;
  q.limits = limits;
  q.seed = seed;
  q.hedge = hedge;
  q.mode = exact ? runtime::ConstraintMode::kExact : runtime::ConstraintMode::kFilterFallback;
  int written = 0;
  const auto t0 = std::chrono::steady_clock::now();
  runtime::Status s = sampler_.encode_terrain(map.data(), kMapCellsX, kMapCellsY);
  if (s == runtime::Status::kOk) s = sampler_.query(q, ranked.data(), k, &written);
  const auto t1 = std::chrono::steady_clock::now();
  if (s != runtime::Status::kOk) throw std::runtime_error(std::string("runtime query: ") + runtime::to_string(s));
  if (query_s) *query_s = std::chrono::duration<double>(t1 - t0).count();
  std::vector<Design> out;
  for (int i = 0; i < written; ++i) out.push_back(ranked[static_cast<std::size_t>(i)].design);
  return out;
}

}  // namespace robogan::experiments
