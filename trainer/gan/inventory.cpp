#include "gan/inventory.hpp"

namespace robogan::gan {

std::string_view inventory_kind_name(InventoryKind k) {
  switch (k) {
    case InventoryKind::kAllAvailable: return "all";
    case InventoryKind::kOneMissing: return "one-missing";
    case InventoryKind::kOneShort: return "one-short";
    case InventoryKind::kTwoShort: return "two-short";
    case InventoryKind::kRandomKit: return "random-kit";
  }
  return "?";
}

namespace {
Module random_type(Rng& rng) { return static_cast<Module>(1 + rng.below(kModuleTypeCount - 1)); }
}  // namespace

ModuleLimits draw_inventory(InventoryKind kind, Rng& rng) {
  ModuleLimits l;
  switch (kind) {
    case InventoryKind::kAllAvailable: break;
    case InventoryKind::kOneMissing: l.set(random_type(rng), 0); break;
    case InventoryKind::kOneShort: l.set(random_type(rng), 1 + static_cast<int>(rng.below(3))); break;
    case InventoryKind::kTwoShort: {
      const Module keep = random_type(rng);  // the one type not limited
      for (int t = 1; t < kModuleTypeCount; ++t)
        if (static_cast<Module>(t) != keep) l.max[t] = static_cast<int>(rng.below(4));
      break;
    }
    case InventoryKind::kRandomKit:  // a kit holds at least one module: an empty one is drawn again
      do {
        for (int t = 1; t < kModuleTypeCount; ++t) l.max[t] = static_cast<int>(rng.below(kPortCount + 1));
      } while (l.none_left());
      break;
  }
  return l;
}

ModuleLimits draw_training_inventory(Rng& rng) {
  return draw_inventory(kInventoryKinds[rng.below(static_cast<std::uint32_t>(kInventoryKinds.size()))], rng);
}

nn::Mat inventory_inputs(std::span<const ModuleLimits> limits) {
  nn::Mat m(kInventoryInputs, static_cast<Eigen::Index>(limits.size()));
  for (std::size_t i = 0; i < limits.size(); ++i) {
    float code[kInventoryInputs];
    inventory_code(limits[i], code);
    for (int r = 0; r < kInventoryInputs; ++r) m(r, static_cast<Eigen::Index>(i)) = code[r];
  }
  return m;
}

Design repair_to_limits(const Design& d, const ModuleLimits& limits, Rng& rng) {
  if (satisfies(d, limits)) return d;
  Design out = d;
  std::array<int, kModuleTypeCount> used = module_counts(out);
  // Ports in a random order (Fisher-Yates), so which of a type's modules go is not biased by port.
  std::array<int, kPortCount> order{0, 1, 2, 3, 4, 5};
  for (int i = kPortCount - 1; i > 0; --i) std::swap(order[i], order[rng.below(static_cast<std::uint32_t>(i + 1))]);
  for (int p : order) {
    const int t = static_cast<int>(out.ports[p]);
    if (t == 0 || used[t] <= limits.max[t]) continue;
    std::array<Module, kModuleTypeCount> room{};
    int n = 0;
    for (int u = 0; u < kModuleTypeCount; ++u)
      if (u == 0 || used[u] < limits.max[u]) room[n++] = static_cast<Module>(u);
    const Module to = room[rng.below(static_cast<std::uint32_t>(n))];
    --used[t];
    ++used[static_cast<int>(to)];
    out.ports[p] = to;
  }
  return out;
}

}  // namespace robogan::gan
