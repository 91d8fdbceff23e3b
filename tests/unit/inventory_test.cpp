// Inventories for the inventory-conditioned generator: what each kind draws, and the repair
// that keeps evolution within the limits.
#include <gtest/gtest.h>

#include "gan/inventory.hpp"

namespace robogan::gan {
namespace {

int limited_types(const ModuleLimits& l) {
  int n = 0;
  for (int t = 1; t < kModuleTypeCount; ++t) n += l.max[t] < ModuleLimits::kUnlimited;
  return n;
}

TEST(Inventory, EachKindDrawsWhatItsNameSays) {
  Rng rng(3);
  for (int i = 0; i < 300; ++i) {
    EXPECT_TRUE(draw_inventory(InventoryKind::kAllAvailable, rng).unlimited());
    const ModuleLimits missing = draw_inventory(InventoryKind::kOneMissing, rng);
    EXPECT_EQ(limited_types(missing), 1);
    const ModuleLimits short1 = draw_inventory(InventoryKind::kOneShort, rng);
    EXPECT_EQ(limited_types(short1), 1);
    const ModuleLimits two = draw_inventory(InventoryKind::kTwoShort, rng);
    EXPECT_EQ(limited_types(two), 2);
    const ModuleLimits kit = draw_inventory(InventoryKind::kRandomKit, rng);
    for (int t = 1; t < kModuleTypeCount; ++t) {
      if (missing.max[t] < ModuleLimits::kUnlimited) {
        EXPECT_EQ(missing.max[t], 0);
      }
      if (short1.max[t] < ModuleLimits::kUnlimited) {
        EXPECT_GE(short1.max[t], 1);
        EXPECT_LE(short1.max[t], 3);
      }
      if (two.max[t] < ModuleLimits::kUnlimited) {
        EXPECT_LE(two.max[t], 3);
      }
      EXPECT_GE(kit.max[t], 0);
      EXPECT_LE(kit.max[t], kPortCount);
    }
  }
}

TEST(Inventory, ARandomKitHoldsAtLeastOneModule) {
  // 1 in 343 draws of three counts 0-6 is empty: an empty kit is no query (robogan design refuses
  // it) and would count as a perfect answer in quality's figures, so it is drawn again.
  Rng rng(11);
  int all_six = 0;
  for (int i = 0; i < 20000; ++i) {
    const ModuleLimits kit = draw_inventory(InventoryKind::kRandomKit, rng);
    EXPECT_FALSE(kit.none_left()) << "draw " << i;
    all_six += kit.unlimited();
  }
  EXPECT_GT(all_six, 20);  // still every kit, the full one included (1 in 342)
}

TEST(Inventory, CodeIsTheLimitOverSixInTypeOrder) {
  ModuleLimits l;
  l.set(Module::kLeg, 0);
  l.set(Module::kLegWheel, 3);
  const nn::Mat m = inventory_inputs(std::span(&l, 1));
  ASSERT_EQ(m.rows(), kInventoryInputs);
  EXPECT_DOUBLE_EQ(m(0, 0), 0.0);  // leg
  EXPECT_DOUBLE_EQ(m(1, 0), 1.0);  // wheel: unlimited
  EXPECT_DOUBLE_EQ(m(2, 0), 0.5);  // legwheel
}

TEST(Inventory, RepairMakesEveryDesignFeasibleAndTouchesOnlyWhatBreaksTheLimits) {
  Rng rng(7);
  for (int i = 0; i < 3000; ++i) {
    const Design d = design_from_index(static_cast<int>(rng.below(kDesignCount)));
    const ModuleLimits l = draw_training_inventory(rng);
    const Design r = repair_to_limits(d, l, rng);
    EXPECT_TRUE(satisfies(r, l)) << to_string(d) << " -> " << to_string(r);
    if (satisfies(d, l)) {
      EXPECT_EQ(r, d);
    }
    const auto before = module_counts(d), after = module_counts(r);
    for (int p = 0; p < kPortCount; ++p) {
      const int t = static_cast<int>(d.ports[p]);
      // A port changes only if its type was over its limit, and then only as far as the limit.
      if (r.ports[p] != d.ports[p]) {
        EXPECT_GT(before[t], l.max[t]) << to_string(d) << " -> " << to_string(r);
      }
    }
    for (int t = 1; t < kModuleTypeCount; ++t) {
      if (before[t] > l.max[t]) {
        EXPECT_EQ(after[t], l.max[t]) << to_string(d) << " -> " << to_string(r);
      }
    }
  }
}

TEST(Inventory, RepairRepeatsWithTheSeed) {
  ModuleLimits l;
  l.set(Module::kWheel, 1);
  const Design d = *parse_design("wwwwww");
  Rng a(5), b(5);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(repair_to_limits(d, l, a), repair_to_limits(d, l, b));
}

}  // namespace
}  // namespace robogan::gan
