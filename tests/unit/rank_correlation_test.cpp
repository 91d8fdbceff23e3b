// The fidelity command's two measures: Spearman's rho with tied ranks, and how good the cheap
// setting's first choice is by the reference.
#include "sim/rank_correlation.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace robogan::sim {
namespace {

TEST(RankCorrelation, TiesShareTheirAverageRank) {
  const std::vector<double> v{3.0, 1.0, 3.0, 2.0};
  EXPECT_EQ(average_ranks(v), (std::vector<double>{3.5, 1.0, 3.5, 2.0}));
}

TEST(RankCorrelation, SpearmanSeesOrderNotScale) {
  const std::vector<double> a{0.1, 0.5, 2.0, 9.0, 10.0};
  const std::vector<double> squared{0.01, 0.25, 4.0, 81.0, 100.0};
  const std::vector<double> reversed{10.0, 9.0, 2.0, 0.5, 0.1};
  EXPECT_DOUBLE_EQ(spearman(a, squared), 1.0);
  EXPECT_DOUBLE_EQ(spearman(a, reversed), -1.0);
  // One swapped neighbour pair of five: 1 - 6 * 2 / (5 * 24).
  const std::vector<double> swapped{0.5, 0.1, 2.0, 9.0, 10.0};
  EXPECT_NEAR(spearman(a, swapped), 0.9, 1e-12);
  EXPECT_EQ(spearman(a, std::vector<double>(5, 1.0)), 0.0);  // a constant side carries no order
}

TEST(RankCorrelation, TopChoiceRatioScoresTheCheapFavouriteByTheReference) {
  const std::vector<double> reference{4.0, 10.0, 8.0};
  EXPECT_DOUBLE_EQ(top_choice_ratio(std::vector<double>{1.0, 3.0, 2.0}, reference), 1.0);
  EXPECT_DOUBLE_EQ(top_choice_ratio(std::vector<double>{1.0, 2.0, 3.0}, reference), 0.8);
  // A high rank correlation can still pick badly at the top, which is why both are checked.
  EXPECT_DOUBLE_EQ(top_choice_ratio(std::vector<double>{5.0, 2.0, 1.0}, reference), 0.4);
  EXPECT_EQ(top_choice_ratio(std::vector<double>{}, std::vector<double>{}), 0.0);
  // Where nothing moves forward, picking the reference's best is still the best choice.
  EXPECT_EQ(top_choice_ratio(std::vector<double>{1.0, 2.0}, std::vector<double>{-1.0, 0.0}), 1.0);
  EXPECT_EQ(top_choice_ratio(std::vector<double>{2.0, 1.0}, std::vector<double>{-1.0, 0.0}), 0.0);
}

}  // namespace
}  // namespace robogan::sim
