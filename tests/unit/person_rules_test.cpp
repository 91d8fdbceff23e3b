// The two answers a person gives without robogan when modules run short.
#include <gtest/gtest.h>

#include "experiments/person_rules.hpp"
#include "robogan/random.hpp"

namespace robogan::experiments {
namespace {

ModuleLimits limits(const char* text) {
  ModuleLimits l;
  EXPECT_EQ(parse_module_limits(text, &l, nullptr), LimitsParseError::kOk) << text;
  return l;
}

TEST(PersonRules, FillWithTheMostPlentifulTypeInMirrorPairs) {
  EXPECT_EQ(to_string(fill_most_plentiful(ModuleLimits{})), "wwwwww");
  EXPECT_EQ(to_string(fill_most_plentiful(limits("wheel=0"))), "bbbbbb");
  EXPECT_EQ(to_string(fill_most_plentiful(limits("wheel=0,legwheel=0"))), "llllll");
  // Four wheels at the front and back corners, then two leg-wheels in the middle.
  EXPECT_EQ(to_string(fill_most_plentiful(limits("wheel=4,legwheel=2,leg=1"))), "wbwwbw");
  // Three wheels, three legs: wheels front pair and back left, legs the rest.
  EXPECT_EQ(to_string(fill_most_plentiful(limits("wheel=3,legwheel=0,leg=3"))), "wlwwll");
  EXPECT_EQ(to_string(fill_most_plentiful(limits("wheel=1,legwheel=0,leg=0"))), "wnnnnn");
}

TEST(PersonRules, DropMissingTakesOffWhatIsNotOnHandAndNothingElse) {
  EXPECT_EQ(to_string(drop_missing(*parse_design("wwwwww"), limits("wheel=4"))), "wwwwnn");
  EXPECT_EQ(to_string(drop_missing(*parse_design("lwblwb"), limits("legwheel=1,leg=0"))), "nwbnwn");
  EXPECT_EQ(to_string(drop_missing(*parse_design("lwblwb"), ModuleLimits{})), "lwblwb");
}

TEST(PersonRules, BothAnswersAreAlwaysWithinTheLimits) {
  Rng rng(4);
  for (int i = 0; i < 2000; ++i) {
    ModuleLimits l;
    for (int t = 1; t < kModuleTypeCount; ++t) l.max[t] = static_cast<int>(rng.below(kPortCount + 1));
    EXPECT_TRUE(satisfies(fill_most_plentiful(l), l));
    EXPECT_TRUE(satisfies(drop_missing(design_from_index(static_cast<int>(rng.below(kDesignCount))), l), l));
  }
}

}  // namespace
}  // namespace robogan::experiments
