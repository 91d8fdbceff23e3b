// Module inventories for an inventory-conditioned generator: the kinds a field team meets (a
// type ran out, one or two types short, a random kit), the distribution training draws them
// from, the network input for a batch of them, and the repair that keeps evolution within one.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "nn/layers.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/random.hpp"

namespace robogan::gan {

enum class InventoryKind : std::uint8_t {
  kAllAvailable,  // no limit
  kOneMissing,    // one type at 0
  kOneShort,      // one type at 1-3
  kTwoShort,      // two types at 0-3 each
  kRandomKit,     // every type at 0-6
};
inline constexpr std::array<InventoryKind, 5> kInventoryKinds{InventoryKind::kAllAvailable, InventoryKind::kOneMissing,
                                                               InventoryKind::kOneShort, InventoryKind::kTwoShort,
                                                               InventoryKind::kRandomKit};
std::string_view inventory_kind_name(InventoryKind k);  // "all", "one-missing", ...

ModuleLimits draw_inventory(InventoryKind kind, Rng& rng);
// Training's distribution: each kind with probability 1/5.
ModuleLimits draw_training_inventory(Rng& rng);

// inventory_code of each entry as network input columns (kInventoryInputs x n).
nn::Mat inventory_inputs(std::span<const ModuleLimits> limits);

// The design with every module beyond its type's limit moved to a type that still has room
// (possibly none), ports and replacement types drawn from rng; a feasible design is unchanged.
Design repair_to_limits(const Design& d, const ModuleLimits& limits, Rng& rng);

}  // namespace robogan::gan
