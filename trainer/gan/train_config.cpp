#include "gan/train_config.hpp"

#include "robogan/json_parse.hpp"
#include "robogan/module_limits.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace robogan::gan {

using nlohmann::json;

sim::SimConfig TrainConfig::sim_config() const {
  sim::SimConfig c;
  c.duration_s = duration_s;
  c.dt_s = dt_s;
  sim::set_episodes(c, episodes);
  c.controller = controller;
  if (controller == sim::ControllerKind::kLearned) {
    const std::size_t n = std::min(policy_hash.size(), c.policy_hash.size() - 1);
    std::copy_n(policy_hash.begin(), n, c.policy_hash.begin());
  }
  return c;
}

std::optional<TrainConfig> preset_config(const std::string& name) {
  TrainConfig c;
  c.preset = name;
  // Sized for the 30-minute budget on 2 cores; what it reaches is in models/default.md.
  // Tuned on this machine (models/default.md): three GA generations make the "real" batch
  // clearly better than the generated one; five network updates per evaluated batch learn from
  // it faster; four random immigrants per terrain keep the wheel designs in sight, which the
  // generator's own samples had lost by the time evolution could find them; a type swap in a
  // quarter of the children lets evolution cross between module families (evolution.hpp).
  c.iterations = 300;
  c.evolution.generations = 3;
  c.updates_per_iteration = 5;
  c.immigrants_per_terrain = 4;
  c.g_adam.lr = 5e-4;
  c.d_adam.lr = 5e-4;
  if (name == "default") {
    // The terrain-only networks: with the inventory as a condition too ("inventory_conditioned",
    // inventory.hpp) the 300 iterations gained 0.015 under limits and lost 0.15 without them on
    // the test terrains (models/default.md), so it is not the default yet.
    c.evolution.type_swap_rate = 0.25;
    return c;
  }
  if (name == "paper") {
    // The paper's method as written: one GA generation per iteration, one discriminator and one
    // generator step, no immigrants, no type swap, the terrain as the only condition.
    c.evolution.generations = 1;
    c.updates_per_iteration = 1;
    c.immigrants_per_terrain = 0;
    return c;
  }
  if (name == "quick") {
    // A smoke-sized run: short single episodes, a faster learning rate, the terrain-only networks.
    c.iterations = 120;
    c.evolution.generations = 1;
    c.updates_per_iteration = 1;
    c.immigrants_per_terrain = 0;
    c.episodes = 1;
    c.duration_s = 5.0;
    c.g_adam.lr = 2e-3;
    c.d_adam.lr = 2e-3;
    c.checkpoint_every = 5;
    return c;
  }
  return std::nullopt;
}

namespace {

template <typename T>
void take(const json& j, const char* key, T& into, const std::string& source, double lo, double hi) {
  if (!j.contains(key)) return;
  const json& v = j.at(key);
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) throw std::runtime_error(source + ": \"" + key + "\" must be true or false");
    into = v.get<bool>();
  } else {
    if (!v.is_number()) throw std::runtime_error(source + ": \"" + key + "\" must be a number");
    const double x = v.get<double>();
    if (!(x >= lo && x <= hi))
      throw std::runtime_error(source + ": \"" + key + "\" = " + v.dump() + " is outside [" + json(lo).dump() + ", " +
                               json(hi).dump() + "]");
    if constexpr (std::is_integral_v<T>) {
      if (x != static_cast<double>(static_cast<long long>(x))) throw std::runtime_error(source + ": \"" + key + "\" must be an integer");
    }
    into = static_cast<T>(x);
  }
}

}  // namespace

void apply_config_json(const std::string& text, const std::string& source, TrainConfig& c) {
  json j;
  try {
    j = parse_json_unique_keys(text);
  } catch (const RepeatedJsonKey& e) {
    throw std::runtime_error(source + ": " + e.what());
  } catch (const json::parse_error& e) {
    throw std::runtime_error(source + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  } catch (const json::exception&) {  // e.g. a number beyond a double (1e400)
    throw std::runtime_error(source + ": a number in it is out of range");
  }
  if (!j.is_object()) throw std::runtime_error(source + ": expected a JSON object of training settings");
  // The settings are the keys config_to_json writes, so every config.json a run wrote reads back.
  static const json known = json::parse(config_to_json(TrainConfig{}));
  for (const auto& [key, value] : j.items()) {
    if (!known.contains(key) && key != "controller" && key != "policy_hash") throw std::runtime_error(source + ": unknown setting \"" + key + "\"");
  }
  if (j.contains("preset")) {
    if (!j["preset"].is_string()) throw std::runtime_error(source + ": \"preset\" must be a string");
    auto p = preset_config(j["preset"].get<std::string>());
    if (!p) throw std::runtime_error(source + ": unknown preset \"" + j["preset"].get<std::string>() + "\"");
    c = *p;
  }
  take(j, "seed", c.seed, source, 0, 9.007199254740992e15);
  take(j, "iterations", c.iterations, source, 1, 1e7);
  take(j, "terrains_per_iteration", c.terrains_per_iteration, source, 1, 64);
  take(j, "designs_per_terrain", c.designs_per_terrain, source, 2, 1024);
  take(j, "bgan_samples", c.bgan_samples, source, 1, 1000);
  take(j, "updates_per_iteration", c.updates_per_iteration, source, 1, 1000);
  take(j, "immigrants_per_terrain", c.immigrants_per_terrain, source, 0, 1023);
  if (c.immigrants_per_terrain >= c.designs_per_terrain)
    throw std::runtime_error(source + ": \"immigrants_per_terrain\" must be below \"designs_per_terrain\" (" + std::to_string(c.designs_per_terrain) + ")");
  take(j, "reward_weight", c.reward_weight, source, 0, 1);
  take(j, "crowding", c.evolution.crowding, source, 0, 1);
  take(j, "generations", c.evolution.generations, source, 0, 100);
  take(j, "crossover_p", c.evolution.crossover_p, source, 0, 1);
  take(j, "mutation_rate", c.evolution.mutation_rate, source, 0, 1);
  take(j, "type_swap_rate", c.evolution.type_swap_rate, source, 0, 1);
  take(j, "g_lr", c.g_adam.lr, source, 1e-7, 1);
  take(j, "d_lr", c.d_adam.lr, source, 1e-7, 1);
  double beta1 = c.g_adam.beta1;
  take(j, "beta1", beta1, source, 0, 0.999);
  c.g_adam.beta1 = c.d_adam.beta1 = beta1;
  take(j, "feature_dim", c.net.feature_dim, source, 1, 1024);
  take(j, "conv_channels", c.net.conv_channels, source, 1, 256);
  take(j, "conv_stride", c.net.conv_stride, source, 1, 4);
  take(j, "hidden", c.net.hidden, source, 1, 4096);
  take(j, "hidden_layers", c.net.hidden_layers, source, 1, 16);
  bool conditioned = c.net.inventory_inputs > 0;
  take(j, "inventory_conditioned", conditioned, source, 0, 1);
  c.net.inventory_inputs = conditioned ? kInventoryInputs : 0;
  take(j, "episodes", c.episodes, source, 1, 8);
  if (c.episodes != 1 && c.episodes != 2 && c.episodes != 4 && c.episodes != 8)
    throw std::runtime_error(source + ": \"episodes\" must be 1, 2, 4 or 8");
  take(j, "duration_s", c.duration_s, source, 0.1, 600);
  take(j, "dt_s", c.dt_s, source, 1e-4, 0.05);
  take(j, "checkpoint_every", c.checkpoint_every, source, 1, 1e7);
  if (j.contains("controller")) {
    const json& v = j["controller"];
    const auto kind = v.is_string() ? sim::parse_controller(v.get<std::string>()) : std::nullopt;
    if (!kind) throw std::runtime_error(source + ": \"controller\" must be \"tripod\" or \"learned\"");
    c.controller = *kind;
    c.policy_hash.clear();
  }
  if (j.contains("policy_hash")) {
    const json& v = j["policy_hash"];
    const std::string h = v.is_string() ? v.get<std::string>() : "";
    if (h.size() != 8 || h.find_first_not_of("0123456789abcdef") != std::string::npos)
      throw std::runtime_error(source + ": \"policy_hash\" must be 8 hex digits");
    c.policy_hash = h;
  }
  if ((c.controller == sim::ControllerKind::kLearned) != !c.policy_hash.empty())
    throw std::runtime_error(source + ": \"policy_hash\" goes with \"controller\": \"learned\", and only with it");
}

std::string config_to_json(const TrainConfig& c) {
  json j = {{"preset", c.preset},
                  {"seed", c.seed},
                  {"iterations", c.iterations},
                  {"terrains_per_iteration", c.terrains_per_iteration},
                  {"designs_per_terrain", c.designs_per_terrain},
                  {"bgan_samples", c.bgan_samples},
                  {"updates_per_iteration", c.updates_per_iteration},
                  {"immigrants_per_terrain", c.immigrants_per_terrain},
                  {"reward_weight", c.reward_weight},
                  {"crowding", c.evolution.crowding},
                  {"generations", c.evolution.generations},
                  {"crossover_p", c.evolution.crossover_p},
                  {"mutation_rate", c.evolution.mutation_rate},
                  {"type_swap_rate", c.evolution.type_swap_rate},
                  {"g_lr", c.g_adam.lr},
                  {"d_lr", c.d_adam.lr},
                  {"beta1", c.g_adam.beta1},
                  {"feature_dim", c.net.feature_dim},
                  {"conv_channels", c.net.conv_channels},
                  {"conv_stride", c.net.conv_stride},
                  {"hidden", c.net.hidden},
                  {"hidden_layers", c.net.hidden_layers},
                  {"inventory_conditioned", c.net.inventory_inputs > 0},
                  {"episodes", c.episodes},
                  {"duration_s", c.duration_s},
                  {"dt_s", c.dt_s},
                  {"checkpoint_every", c.checkpoint_every}};
  if (c.controller != sim::ControllerKind::kTripod) {
    j["controller"] = sim::controller_name(c.controller);
    j["policy_hash"] = c.policy_hash;
  }
  return j.dump(2) + "\n";
}

std::uint64_t training_terrain_seed(std::uint64_t run_seed, int iteration, int slot) {
  const std::uint64_t s = mix_seed(mix_seed(run_seed, static_cast<std::uint64_t>(iteration)), 1000 + static_cast<std::uint64_t>(slot));
  return (1ull << 63) | (s >> 1);
}

}  // namespace robogan::gan
