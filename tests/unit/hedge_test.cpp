// Hedged answers (shared/include/robogan/hedge.hpp): which module type a list relies on, and the
// tail that hedges it, on hand-made lists.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "robogan/design.hpp"
#include "robogan/hedge.hpp"

namespace robogan {
namespace {

Design d(const char* text) { return *parse_design(text); }

std::vector<Design> designs(std::initializer_list<const char*> texts) {
  std::vector<Design> out;
  for (const char* t : texts) out.push_back(d(t));
  return out;
}

Module relied_on(const std::vector<Design>& list) {
  Reliance r;
  for (const Design& x : list) r.add(x);
  return r.most_relied_on();
}

TEST(Hedge, AListReliesOnTheTypeEveryDesignUsesMost) {
  EXPECT_EQ(relied_on({}), Module::kNone);
  EXPECT_EQ(relied_on(designs({"wwwwww", "wwwwwn", "nwwwwn"})), Module::kWheel);
  // Every design has legs and wheels; the one with fewest wheels has 2, with fewest legs 1.
  EXPECT_EQ(relied_on(designs({"wwllll", "wwwwwl"})), Module::kWheel);
  // A tie on the fewest (2 each) goes to the type with more modules in all.
  EXPECT_EQ(relied_on(designs({"wwbbbb", "wwwwbb"})), Module::kWheel);
  EXPECT_EQ(relied_on(designs({"wwbbbb", "wwbbbb"})), Module::kLegWheel);
  // Each type is missing from some design: nothing left to hedge.
  EXPECT_EQ(relied_on(designs({"wwwwww", "bbbbbb"})), Module::kNone);
  EXPECT_EQ(relied_on(designs({"nnnnnn"})), Module::kNone);
}

TEST(Hedge, WithoutTypeAllowsNoneOfItAndKeepsTheOtherLimits) {
  ModuleLimits l;
  l.set(Module::kLeg, 2);
  const ModuleLimits w = without_type(l, Module::kWheel);
  EXPECT_EQ(w.limit(Module::kWheel), 0);
  EXPECT_EQ(w.limit(Module::kLeg), 2);
  EXPECT_EQ(w.limit(Module::kLegWheel), ModuleLimits::kUnlimited);
}

// best_without answers from a fixed ranking: its best design without the type.
struct FromRanking {
  std::vector<Design> ranking;
  std::vector<Module> asked;
  bool operator()(Module t, Design* pick) {
    asked.push_back(t);
    for (const Design& x : ranking)
      if (satisfies(x, without_type(ModuleLimits{}, t))) {
        *pick = x;
        return true;
      }
    return false;
  }
};

std::vector<std::string> hedged(std::vector<Design> list, int slots, FromRanking& best) {
  const int n = hedge_tail(list.data(), static_cast<int>(list.size()), slots, [](const Design& x) -> const Design& { return x; },
                           [&](Module t, Design* pick) { return best(t, pick); });
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(to_string(list[static_cast<std::size_t>(i)]));
  return out;
}

TEST(Hedge, TheLastSlotsDoWithoutWhatTheListReliesOnThenTheRankingResumes) {
  FromRanking best{designs({"wwwwww", "wwwwwn", "bbbbbb", "llllll", "bbbbbn"}), {}};
  const std::vector<Design> list = designs({"wwwwww", "wwwwwn", "wwwwnn", "nwwwwn", "wnwwwn"});
  // One hedge: the list relies on wheels, so the last slot is the best design without them.
  FromRanking one = best;
  EXPECT_EQ(hedged(list, 1, one), (std::vector<std::string>{"wwwwww", "wwwwwn", "wwwwnn", "nwwwwn", "bbbbbb"}));
  EXPECT_EQ(one.asked, std::vector<Module>{Module::kWheel});
  // Two: after bbbbbb every type is missing from some design, so the list's own next answer follows.
  FromRanking two = best;
  EXPECT_EQ(hedged(list, 2, two), (std::vector<std::string>{"wwwwww", "wwwwwn", "wwwwnn", "bbbbbb", "nwwwwn"}));
  EXPECT_EQ(two.asked, std::vector<Module>{Module::kWheel});
  // The ranking's answers skip a hedge already placed.
  FromRanking three = best;
  EXPECT_EQ(hedged(designs({"wwwwww", "bbbwww", "bbbbbb", "wwwwwn"}), 2, three),
            (std::vector<std::string>{"wwwwww", "bbbwww", "bbbbbb", "wwwwwn"}));
  // A list relying on two types gets a hedge for each, the one relied on most first (3 wheels at
  // fewest against 2 leg-wheels), then the other, which the first hedge relies on too.
  FromRanking four = best;
  EXPECT_EQ(hedged(designs({"wwwbbb", "wwwwbb", "wwbbbb", "wbbbbb"}), 2, four),
            (std::vector<std::string>{"wwwbbb", "wwwwbb", "bbbbbb", "wwwwww"}));
  EXPECT_EQ(four.asked, (std::vector<Module>{Module::kWheel, Module::kLegWheel}));
}

TEST(Hedge, TheEmptyChassisIsNoHedge) {
  // Limits that leave legs only: every answer relies on legs, and the best design without them
  // is the empty chassis, which is never an answer; the ranking's own answers keep the slots.
  struct OnlyEmpty {
    bool operator()(Module, Design* pick) const {
      *pick = Design{};
      return true;
    }
  };
  std::vector<Design> list = designs({"llllll", "nlllll", "lllnll", "llnlll"});
  const int n = hedge_tail(list.data(), static_cast<int>(list.size()), 1, [](const Design& x) -> const Design& { return x; }, OnlyEmpty{});
  ASSERT_EQ(n, 4);
  EXPECT_EQ(to_string(list[3]), "llnlll");
}

TEST(Hedge, ShortListsAndNoSlotsAreLeftAlone) {
  FromRanking best{designs({"bbbbbb"}), {}};
  const std::vector<Design> list = designs({"wwwwww", "wwwwwn"});
  EXPECT_EQ(hedged(list, 0, best), (std::vector<std::string>{"wwwwww", "wwwwwn"}));
  EXPECT_EQ(hedged(list, 2, best), (std::vector<std::string>{"wwwwww", "wwwwwn"}));
  EXPECT_TRUE(best.asked.empty());
}

}  // namespace
}  // namespace robogan
