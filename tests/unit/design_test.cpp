#include <gtest/gtest.h>

#include "robogan/design.hpp"
#include "robogan/module_limits.hpp"

namespace robogan {

TEST(Design, TextRoundTripsForAllDesigns) {
  for (int i = 0; i < kDesignCount; ++i) {
    const Design d = design_from_index(i);
    EXPECT_EQ(design_index(d), i);
    const auto parsed = parse_design(to_string(d));
    ASSERT_TRUE(parsed.has_value());
    EXPECT_EQ(*parsed, d);
  }
}

TEST(Design, ParsesLettersInPortOrder) {
  const auto d = parse_design("lwbnlw");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->ports[0], Module::kLeg);
  EXPECT_EQ(d->ports[1], Module::kWheel);
  EXPECT_EQ(d->ports[2], Module::kLegWheel);
  EXPECT_EQ(d->ports[3], Module::kNone);
}

TEST(Design, MalformedTextGivesOneLineNamingTheInput) {
  std::string err;
  EXPECT_FALSE(parse_design("lwq", &err));
  EXPECT_EQ(err, "design \"lwq\": expected 6 letters from n, l, w, b");
  for (const char* bad : {"", "lllllll", "LLLLLL", "lllll ", "lllllx"}) {
    err.clear();
    EXPECT_FALSE(parse_design(bad, &err)) << bad;
    EXPECT_NE(err.find("design \"" + std::string(bad) + "\""), std::string::npos) << err;
    EXPECT_EQ(err.find('\n'), std::string::npos);
  }
}

TEST(Design, MirrorSwapsLeftAndRightSides) {
  EXPECT_EQ(to_string(mirror(*parse_design("lwbnnn"))), "nnnlwb");
  for (int i = 0; i < kDesignCount; ++i) {
    const Design d = design_from_index(i);
    EXPECT_EQ(mirror(mirror(d)), d);
    EXPECT_EQ(canonical_mirror_index(d), canonical_mirror_index(mirror(d)));
    EXPECT_EQ(module_counts(d), module_counts(mirror(d)));
  }
}

TEST(Design, CornerRuleAdmitsTheAuthorsDesignCount) {
  int valid = 0;
  for (int i = 0; i < kDesignCount; ++i) valid += satisfies_corner_rule(design_from_index(i)) ? 1 : 0;
  EXPECT_EQ(valid, 1296);  // the authors' count (trainer/sim/PHYSICS.md)
  EXPECT_FALSE(satisfies_corner_rule(*parse_design("nlllll")));
  EXPECT_TRUE(satisfies_corner_rule(*parse_design("lnllnl")));
}

TEST(ModuleLimits, ATypeNamedTwiceOrADanglingCommaIsAnError) {
  ModuleLimits l;
  std::string_view where;
  EXPECT_EQ(parse_module_limits("leg=2,leg=3", &l, &where), LimitsParseError::kRepeated);
  EXPECT_EQ(where, "leg=3");
  EXPECT_EQ(parse_module_limits("leg=2,", &l, &where), LimitsParseError::kSyntax);
  EXPECT_EQ(parse_module_limits(",leg=2", &l, &where), LimitsParseError::kSyntax);
  EXPECT_EQ(parse_module_limits("", &l, &where), LimitsParseError::kOk);  // no limits
  EXPECT_TRUE(l.unlimited());
}

TEST(ModuleLimits, ACountIsTheModulesOnHandSoSixOrMoreIsNoLimit) {
  // As a CAN inventory of 8 legs limits nothing on six ports, so does --max leg=8.
  ModuleLimits l;
  std::string_view where;
  ASSERT_EQ(parse_module_limits("leg=8,wheel=6,legwheel=5", &l, &where), LimitsParseError::kOk);
  EXPECT_EQ(l.limit(Module::kLeg), ModuleLimits::kUnlimited);
  EXPECT_EQ(l.limit(Module::kWheel), ModuleLimits::kUnlimited);
  EXPECT_EQ(l.limit(Module::kLegWheel), 5);
  ASSERT_EQ(parse_module_limits("wheel=999999999", &l, &where), LimitsParseError::kOk);
  EXPECT_TRUE(l.unlimited());
  for (const char* bad : {"wheel=1000000000", "wheel=-1", "wheel=1.5", "wheel=+2", "wheel=2 "}) {
    EXPECT_EQ(parse_module_limits(bad, &l, &where), LimitsParseError::kBadCount) << bad;
    EXPECT_EQ(where, bad);
  }
}

TEST(ModuleLimits, FormatsInEachStyle) {
  const ModuleLimits none;
  EXPECT_EQ(format_limits(none, LimitsStyle::kArgument), "");
  EXPECT_EQ(format_limits(none, LimitsStyle::kCounts), "leg=6,wheel=6,legwheel=6");
  EXPECT_EQ(format_limits(none, LimitsStyle::kProse), "none");
  ModuleLimits some;
  ASSERT_EQ(parse_module_limits("legwheel=0,leg=2", &some, nullptr), LimitsParseError::kOk);
  EXPECT_EQ(format_limits(some, LimitsStyle::kArgument), "leg=2,legwheel=0");
  EXPECT_EQ(format_limits(some, LimitsStyle::kCounts), "leg=2,wheel=6,legwheel=0");
  EXPECT_EQ(format_limits(some, LimitsStyle::kProse), "leg <= 2, legwheel <= 0");
  for (LimitsStyle style : {LimitsStyle::kArgument, LimitsStyle::kCounts}) {
    ModuleLimits back;
    ASSERT_EQ(parse_module_limits(format_limits(some, style), &back, nullptr), LimitsParseError::kOk);
    EXPECT_EQ(back.max, some.max);
  }
}

}  // namespace robogan
