// The experiment suite's pieces: the paper's metrics, emergency constraints, the runtime-backed
// generator queries, aggregation into the tables, the claims, and the pictures.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "experiments/generator_proposer.hpp"
#include "experiments/landscape.hpp"
#include "experiments/plots.hpp"
#include "experiments/report.hpp"
#include "experiments/solution_metrics.hpp"
#include "experiments/suite_methods.hpp"
#include "gan/export.hpp"

namespace robogan::experiments {
namespace {

Design d(const char* s) { return *parse_design(s); }

TEST(Landscape, FamilyIsTheMostCommonModuleType) {
  EXPECT_EQ(module_family(*parse_design("wnwwnw")), "wheel");
  EXPECT_EQ(module_family(*parse_design("llwwll")), "leg");
  EXPECT_EQ(module_family(*parse_design("bbbbbn")), "legwheel");
  EXPECT_EQ(module_family(*parse_design("lwbnnn")), "mixed");
  EXPECT_EQ(module_family(*parse_design("llwwnn")), "mixed");
  EXPECT_EQ(module_family(*parse_design("nnnnnn")), "none");
}

TEST(Landscape, ExpectedBestOfRandomIsExact) {
  // Two designs, J 0 and 1: the best of k draws is 1 unless all k draw the 0.
  const std::vector<double> two{0.0, 1.0};
  EXPECT_NEAR(expected_best_of_random(two, 1), 0.5, 1e-12);
  EXPECT_NEAR(expected_best_of_random(two, 10), 1.0 - std::pow(0.5, 10), 1e-12);
  const std::vector<double> same(4096, 3.0);
  EXPECT_NEAR(expected_best_of_random(same, 10), 3.0, 1e-9);
}

TEST(Landscape, SummaryFindsOptimaFamiliesAndTheBestFixedDesign) {
  // Terrain A: six wheels best; terrain B: six legs best; "bbbbbb" is second on both.
  const int w = design_index(*parse_design("wwwwww")), l = design_index(*parse_design("llllll")),
            b = design_index(*parse_design("bbbbbb"));
  std::vector<double> a(kDesignCount, 0.0), c(kDesignCount, 0.0);
  a[static_cast<std::size_t>(w)] = 10, a[static_cast<std::size_t>(b)] = 8, a[static_cast<std::size_t>(l)] = 1;
  c[static_cast<std::size_t>(l)] = 4, c[static_cast<std::size_t>(b)] = 3.8, c[static_cast<std::size_t>(w)] = 0.5;
  const LandscapeSummary s = summarize_landscape({a, c});
  ASSERT_EQ(s.terrains.size(), 2u);
  EXPECT_EQ(s.terrains[0].optimum_index, w);
  EXPECT_EQ(s.terrains[1].optimum_index, l);
  EXPECT_EQ(s.terrains[1].near_optimal, 2);  // llllll and bbbbbb
  EXPECT_EQ(s.best_fixed_index, b);
  EXPECT_NEAR(s.best_fixed_mean_ratio, (0.8 + 0.95) / 2, 1e-12);
  const std::vector<std::pair<std::string, int>> families{{"leg", 1}, {"wheel", 1}};
  EXPECT_EQ(s.family_histogram, families);
  EXPECT_LT(s.random_best_of_10_mean_ratio, 0.05);
}

TEST(DistinctSolutions, CountsSeedsWithinEpsilonOfTheBest) {
  const std::vector<Design> designs{d("wwwwww"), d("wwwwwl"), d("llllll"), d("wwwwww")};
  const std::vector<double> j{10.0, 9.7, 9.6, 10.0};
  EXPECT_EQ(distinct_solutions(designs, j, 10.0), 3);           // delta 1: every different design counts, repeats do not
  EXPECT_EQ(distinct_solutions(designs, j, 10.0, 0.35), 2);     // llllll is 0.4 m short
  EXPECT_EQ(distinct_solutions(designs, j, 10.0, 0.5, 2), 2);   // wwwwwl is within distance 1 of the better wwwwww
  EXPECT_EQ(distinct_solutions(designs, j, 12.0), 0);           // against a higher optimum none is near
  EXPECT_EQ(distinct_solutions({}, {}, 1.0), 0);
}

TEST(SolutionMetrics, NearOptimalIsWithinHalfAMetreOfTheBest) {
  const std::vector<double> j{10.0, 9.5, 9.49, 3.0};
  EXPECT_EQ(count_near_optimal(j, 10.0), 2);  // 9.5 is in, 9.49 is not
  EXPECT_EQ(count_near_optimal(j, 10.0, 1.0), 3);
  EXPECT_EQ(count_near_optimal({}, 1.0), 0);
  // Distinct solutions count near-optimal seeds the same way.
  const std::vector<Design> designs{d("wwwwww"), d("llllll"), d("bbbbbb"), d("nnnnnn")};
  EXPECT_EQ(distinct_solutions(designs, j, 10.0), count_near_optimal(j, 10.0));
}

TEST(SuiteMethods, TableHasThePapersMethodsOnceEach) {
  std::set<std::string_view> names;
  for (const MethodEntry& m : kMethods) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_NE(m.make, nullptr) << m.name;
  }
  EXPECT_EQ(kMethods.front().name, "random");
  EXPECT_EQ(kMethods.back().name, "robogan-crowding");
  ASSERT_NE(find_method("ga-50"), nullptr);
  EXPECT_EQ(find_method("ga-50")->label, "GA-50");
  EXPECT_EQ(find_method("ga-50")->kind, MethodKind::kSearch);
  EXPECT_EQ(find_method("q-learning")->kind, MethodKind::kRealTime);
  EXPECT_NE(find_method(kBudgetMethod), nullptr);
  EXPECT_EQ(find_method("ga-"), nullptr);
  EXPECT_EQ(find_method("GA-50"), nullptr);  // names, not labels
  EXPECT_EQ(find_method(""), nullptr);
}

TEST(SuiteMethods, TrainingMetricsAreReadByColumnName) {
  // RoboGAN: evaluations per iteration, summed; the mean J of the generated designs.
  const auto gan = read_training_metrics(
      "iteration,evaluations,cache_hits,failures,generated_mean_j_m,generated_best_j_m\n"
      "1,64,0,0,1.5,2\n2,60,4,0,2.5,3\n3,5\n");
  ASSERT_EQ(gan.size(), 2u);  // the short row is no whole row
  EXPECT_EQ(gan[1].iteration, 2);
  EXPECT_EQ(gan[1].evaluations, 124);
  EXPECT_DOUBLE_EQ(gan[1].mean_j_m, 2.5);
  // A learned baseline, its columns in another order: cumulative evaluations.
  const auto baseline = read_training_metrics("mean_j_m,iteration,evaluations\n0.5,1,64\n0.75,2,128\n");
  ASSERT_EQ(baseline.size(), 2u);
  EXPECT_EQ(baseline[1].evaluations, 128);
  EXPECT_DOUBLE_EQ(baseline[1].mean_j_m, 0.75);
  EXPECT_EQ(failed_evaluations(baseline), -1);  // no failures column: not recorded
  EXPECT_EQ(failed_evaluations(gan), 0);
  // A learned baseline resumed from before its failures column: the old rows still count, and
  // the training's failures are then unknown, not 0.
  const auto resumed = read_training_metrics(
      "iteration,evaluations,mean_j_m,best_j_m,loss,wall_s,failures\n1,64,0.5,1,0,1.0\n2,128,0.75,1,0,2.0,3\n");
  ASSERT_EQ(resumed.size(), 2u);
  EXPECT_EQ(resumed[1].failures, 3);
  EXPECT_EQ(failed_evaluations(resumed), -1);
  EXPECT_EQ(failed_evaluations({resumed[1]}), 3);
  EXPECT_TRUE(read_training_metrics("iteration,evaluations,mean_j_m\n").empty());
  EXPECT_THROW(read_training_metrics("iteration,mean_j_m\n1,2\n"), std::runtime_error);
}

TEST(EmergencyLimits, OneTypeLimitedToAtMostThree) {
  std::set<std::string> seen;
  for (std::uint64_t s = 0; s < 200; ++s) {
    Rng rng(s);
    const ModuleLimits l = random_emergency_limits(rng);
    int limited = 0;
    for (int t = 1; t < kModuleTypeCount; ++t)
      if (l.max[static_cast<std::size_t>(t)] < ModuleLimits::kUnlimited) {
        ++limited;
        EXPECT_LE(l.max[static_cast<std::size_t>(t)], 3);
      }
    EXPECT_EQ(limited, 1);
    seen.insert(limits_text(l));
  }
  EXPECT_EQ(seen.size(), 12u);  // 3 types x 4 counts all occur
  EXPECT_EQ(limits_text(ModuleLimits{}), "");
}

TEST(EmergencyLimits, FilterKeepsFeasibleCandidatesElseFallsBack) {
  ModuleLimits l;
  l.set(Module::kWheel, 2);
  Rng rng(1);
  const std::vector<Design> c{d("wwwwww"), d("wwllll"), d("wnnnnw"), d("wwwnnn")};
  const auto kept = filter_or_fallback(c, l, rng);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0], d("wwllll"));
  EXPECT_EQ(kept[1], d("wnnnnw"));
  const std::vector<Design> none{d("wwwwww")};
  const auto fb = filter_or_fallback(none, l, rng);
  ASSERT_EQ(fb.size(), 1u);
  EXPECT_TRUE(satisfies(fb[0], l));
}

TEST(GeneratorProposer, AnswersThroughTheRuntimeWithinTheLimits) {
  Rng rng(4);
  gan::Generator g(gan::NetConfig{}, rng);
  GeneratorProposer p(gan::fold_generator(g), 32);
  const Terrain t = terrain_from_seed(1001);
  double q = 0;
  const auto free = p.propose(t, 10, 7, ModuleLimits{}, true, &q);
  EXPECT_EQ(free.size(), 10u);
  EXPECT_GT(q, 0.0);
  EXPECT_EQ(p.propose(t, 10, 7, ModuleLimits{}, true), free);  // same seed, same answer
  std::set<int> s;
  for (const Design& x : free) s.insert(design_index(x));
  EXPECT_EQ(s.size(), free.size());
  ModuleLimits l;
  l.set(Module::kLeg, 0);
  l.set(Module::kLegWheel, 1);
  for (const bool exact : {true, false})
    for (const Design& x : p.propose(t, 10, 7, l, exact)) EXPECT_TRUE(satisfies(x, l)) << to_string(x);
}

RunRecord rec(const std::string& m, std::uint64_t terrain, int run, double j, double opt) {
  RunRecord r;
  r.method = m;
  r.terrain_seed = terrain;
  r.run = run;
  r.max_j_m = j;
  r.optimum_m = opt;
  r.regret_m = opt - j;
  r.distinct = run + 1;
  r.emergency_optimum_m = opt;
  r.emergency_filter_j_m = j / 2;
  r.query_s = 0.001 * (run + 1);
  r.top = {"wwwwww"};
  return r;
}

TEST(Summary, MeansOverTerrainsThenSpreadOverRuns) {
  // Run 0: terrains give 4 and 6 (mean 5); run 1: 6 and 8 (mean 7) -> 6 +- 1.
  const std::vector<RunRecord> runs{rec("a", 1, 0, 4, 10), rec("a", 2, 0, 6, 10), rec("a", 1, 1, 6, 10), rec("a", 2, 1, 8, 10),
                                    rec("b", 1, 0, 1, 10)};
  const auto s = summarise({{"a", "A", true}, {"b", "B", false}, {"c", "C", true}}, runs);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].max_j.mean, 6.0);
  EXPECT_DOUBLE_EQ(s[0].max_j.sd, 1.0);
  EXPECT_DOUBLE_EQ(s[0].regret.mean, 4.0);
  EXPECT_DOUBLE_EQ(s[0].emergency_filter.mean, 3.0);
  EXPECT_TRUE(std::isnan(s[0].emergency_constrained.mean));  // never measured
  EXPECT_NEAR(s[0].query_s_median, 0.0015, 1e-12);
  EXPECT_EQ(s[0].runs, 4);
  EXPECT_EQ(s[1].max_j.n, 1);
  EXPECT_EQ(s[2].runs, 0);
  // A search is timed on one run and scaled by simulations: run 1 took 2 ms for 4 simulations.
  std::vector<RunRecord> search{rec("g", 1, 0, 4, 10), rec("g", 1, 1, 4, 10)};
  search[0].query_s = kNaN;
  search[0].evaluations = 8;
  search[1].evaluations = 4;
  EXPECT_NEAR(summarise({{"g", "G", false}}, search)[0].runtime_s, 0.002 / 4 * 6, 1e-12);
  EXPECT_TRUE(std::isnan(s[2].max_j.mean));
}

TEST(Summary, SpreadIsOverTrainingSeedsAndQuerySpreadApart) {
  // Seed 0: runs give 4 and 6 (mean 5, sd 1); seed 1: runs give 8 and 8 (mean 8, sd 0).
  std::vector<RunRecord> runs{rec("a", 1, 0, 4, 10), rec("a", 1, 1, 6, 10), rec("a", 1, 0, 8, 10), rec("a", 1, 1, 8, 10)};
  runs[2].train_seed = runs[3].train_seed = 1;
  MethodInfo a{"a", "A", true};
  a.trainings = {{100, 1.0, 3, 2, 0.5}, {300, 1.0, 3, 3, 0.6}};
  const MethodSummary s = summarise({a}, runs)[0];
  EXPECT_DOUBLE_EQ(s.max_j.mean, 6.5);
  EXPECT_DOUBLE_EQ(s.max_j.sd, 1.5);      // over the two seeds' means, 5 and 8
  EXPECT_DOUBLE_EQ(s.max_j.query_sd, 0.5);  // within a seed: 1 and 0
  EXPECT_EQ(s.max_j.seeds, 2);
  EXPECT_EQ(s.max_j.n, 4);
  EXPECT_DOUBLE_EQ(s.training_evaluations, 200.0);
  // One seed: the spread is over runs, as the paper's.
  runs.resize(2);
  const MethodSummary one = summarise({a}, runs)[0];
  EXPECT_DOUBLE_EQ(one.max_j.sd, 1.0);
  EXPECT_DOUBLE_EQ(one.max_j.query_sd, 1.0);
  // Two terrains whose runs cancel: the terrain-averaged value is 6 in both runs, yet another query
  // on either terrain differs by 2 m.
  const std::vector<RunRecord> cancel{rec("a", 1, 0, 4, 10), rec("a", 1, 1, 6, 10), rec("a", 2, 0, 8, 10), rec("a", 2, 1, 6, 10)};
  const MethodSummary c = summarise({a}, cancel)[0];
  EXPECT_DOUBLE_EQ(c.max_j.sd, 0.0);
  EXPECT_DOUBLE_EQ(c.max_j.query_sd, 1.0);
}

TEST(Claims, HeldOrNotByTheFigures) {
  auto make = [](const char* name, bool rt, double j, double distinct, double emergency, double q) {
    MethodSummary m;
    m.info = {name, name, rt};
    m.max_j = {j, 0.1, 2};
    m.distinct = {distinct, 0.1, 2};
    m.emergency_filter = {emergency, 0.1, 2};
    m.emergency_constrained = {emergency, 0.1, 2};
    m.query_s_median = q;
    m.runtime_s = q;
    return m;
  };
  std::vector<MethodSummary> s{make("ga-50", false, 5.6, 2, kNaN, 100), make("fit2form", true, 4, 1.2, 2.5, 1e-3),
                               make("q-learning", true, 4.3, 2.7, 3.1, 1e-3), make("robogan-crowding", true, 5.7, 5.8, 5.3, 1e-3)};
  auto claims = check_claims(s);
  ASSERT_EQ(claims.size(), 5u);
  for (const auto& c : claims) EXPECT_TRUE(c.held) << c.text << ": " << c.evidence;
  // Each claim quotes the paper's Tables I and II, as the committed reports do.
  const char* quoted[] = {"(paper: 5.73 vs 5.63 m)", "paper: 5.8 against 1.2 and 2.7)",
                          "; paper: 5.36 m against at most 3.10 m)", "; paper: 5.36 m against at most 3.10 m)",
                          "(paper: 0.003 min against 71.9 min)"};
  for (int i = 0; i < 5; ++i) EXPECT_NE(claims[i].text.find(quoted[i]), std::string::npos) << claims[i].text;
  s[3].max_j.mean = 5.5;   // below GA-50
  s[3].distinct.mean = 5;  // less than twice Q-learning's 2.7
  s[3].query_s_median = 0.02;  // 5,000x faster only
  claims = check_claims(s);
  EXPECT_FALSE(claims[0].held);
  EXPECT_FALSE(claims[1].held);
  EXPECT_TRUE(claims[2].held);
  EXPECT_FALSE(claims[4].held);
}

TEST(Goals, RoboGanMustLeadByMoreThanTheSeedSpread) {
  auto make = [](const char* name, double j, double sd, double near) {
    MethodSummary m;
    m.info = {name, name, true};
    m.max_j = {j, sd, 4};
    m.emergency_filter = m.emergency_constrained = m.kit_constrained = {j, sd, 4};
    m.near_optimal_found = {near, 0.1, 4};
    return m;
  };
  std::vector<MethodSummary> s{make("q-learning", 5.0, 0.2, 1.0), make("robogan", 5.5, 0.3, 0.5), make("robogan-crowding", 5.1, 0.1, 2.0)};
  auto goals = check_goals(s);
  ASSERT_EQ(goals.size(), 5u);
  for (const auto& g : goals) EXPECT_TRUE(g.held) << g.text << ": " << g.evidence;  // 0.5 m ahead, spread 0.3 m
  s[1].max_j.sd = 0.6;  // now within RoboGAN's own seed spread
  s[2].near_optimal_found.mean = 0.9;
  goals = check_goals(s);
  EXPECT_FALSE(goals[0].held);
  EXPECT_TRUE(goals[1].held);
  EXPECT_FALSE(goals[4].held);
}

TEST(Records, JsonRoundTripKeepsMissingFiguresMissing) {
  RunRecord r = rec("ga-50", 1003, 2, 5.5, 6);
  r.emergency_filter_j_m = kNaN;
  r.limits = "wheel=1";
  const RunRecord back = run_from_json(nlohmann::json::parse(to_json(r).dump()));
  EXPECT_EQ(back.method, "ga-50");
  EXPECT_EQ(back.terrain_seed, 1003u);
  EXPECT_EQ(back.limits, "wheel=1");
  EXPECT_DOUBLE_EQ(back.max_j_m, 5.5);
  EXPECT_TRUE(std::isnan(back.emergency_filter_j_m));
  EXPECT_EQ(back.top, r.top);
  EXPECT_THROW(run_from_json(nlohmann::json{{"method", "x"}}), nlohmann::json::exception);
  nlohmann::json bad_top = to_json(r);
  bad_top["top"] = {"wwwwww", "xyz"};
  EXPECT_THROW(run_from_json(bad_top), nlohmann::json::exception);
  const std::string csv = runs_csv({r});
  EXPECT_NE(csv.find("ga-50,0,1003,2,5.500000"), std::string::npos);
}

TEST(Report, MarkdownHasBothTablesEveryMethodAndTheClaims) {
  ReportInputs in;
  in.protocol.quick = true;
  in.protocol.candidates = 10;
  in.runs = {rec("robogan-crowding", 1, 0, 5, 6), rec("ga-50", 1, 0, 5.5, 6)};
  in.summary = summarise({{"ga-50", "GA-50", false}, {"robogan-crowding", "RoboGAN-crowding", true}}, in.runs);
  in.terrains = {{1, 0.05, "wwwwww", 6, 3}};
  in.pictures = {"max_distance.png"};
  const std::string md = report_markdown(in);
  for (const char* s : {"(--quick smoke run)", "1 test terrains (seeds 1, never used", "random sampling with 10 uniform designs",
                        "within 0.5 m of the terrain's optimum", "Designs within 0.5 m", "## Table I", "## Table II", "GA-50",
                        "RoboGAN-crowding", "| 1 | 0.050 | `wwwwww` | 6.00 | 3 |", "| 5.73 ± 0.22 |", "| 71.9 ± 1.3 min |",
                        "## Query-to-query spread", "## Our goals for RoboGAN (issue 18)",
                        "**Not held**", "![max_distance.png](max_distance.png)"})
    EXPECT_NE(md.find(s), std::string::npos) << s;
  // A reader must see from the report alone whether RoboGAN's rows were ranked by a head.
  EXPECT_EQ(md.find("--robogan-head"), std::string::npos);
  in.protocol.robogan_head = true;
  EXPECT_NE(report_markdown(in).find("performance head trained on each run's own evaluations"), std::string::npos);
  // Likewise whether the proposals were hedged, and how many.
  EXPECT_EQ(md.find("hedges"), std::string::npos);
  in.protocol.hedge = 2;
  EXPECT_NE(report_markdown(in).find("every real-time method hedges: the last 2 of its proposals"), std::string::npos);
  // Test terrains that are not one run of seeds are listed as they are, not as first-last.
  in.terrains = {{7, 0.05, "wwwwww", 6, 3}, {1001, 0.1, "wwwwww", 6, 3}, {1002, 0.1, "wwwwww", 6, 3}};
  EXPECT_NE(report_markdown(in).find("3 test terrains (seeds 7, 1001-1002, never used"), std::string::npos);
}

bool is_png(const std::string& bytes) { return bytes.size() > 100 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0; }

TEST(Plots, ChartsAreWrittenAsPngEvenWithMissingBars) {
  BarChart bars;
  bars.title = "t";
  bars.categories = {"a", "b"};
  bars.series = {{"s", {1.0, kNaN}, {0.1, kNaN}, 0x336699}};
  bars.reference = 2;
  EXPECT_TRUE(is_png(bar_chart_png(bars)));
  BarChart taller = bars;  // the picture draws the data: another value, another image
  taller.series[0].value[0] = 1.5;
  EXPECT_NE(bar_chart_png(taller), bar_chart_png(bars));
  LineChart lines;
  lines.series = {{"x", {0, 1, 2}, {0, 1, 0.5}, 0x336699}, {"empty", {}, {}, 0}};
  EXPECT_TRUE(is_png(line_chart_png(lines)));
  LineChart bent = lines;
  bent.series[0].y[2] = 0.9;
  EXPECT_NE(line_chart_png(bent), line_chart_png(lines));
  LineChart gaps = lines;  // a diverged point is a gap in its line, and the axes end at the finite data
  gaps.series[0].x.insert(gaps.series[0].x.begin() + 1, std::numeric_limits<double>::infinity());
  gaps.series[0].y.insert(gaps.series[0].y.begin() + 1, kNaN);
  EXPECT_TRUE(is_png(line_chart_png(gaps)));
  EXPECT_TRUE(is_png(designs_png({{terrain_from_seed(1001), "c", {{d("wwwwww"), 3.0}, {d("lnlnln"), 1.0}}}})));
  EXPECT_TRUE(is_png(designs_png({})));
}

}  // namespace
}  // namespace robogan::experiments
