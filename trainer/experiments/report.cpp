#include "experiments/report.hpp"

// GCC 12 warns falsely on `"literal" + std::string` once inlined (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "experiments/solution_metrics.hpp"
#include "robogan/design.hpp"

namespace robogan::experiments {

using nlohmann::json;

namespace {
json num(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
double num_of(const json& j, const char* key) { return j.at(key).is_null() ? kNaN : j.at(key).get<double>(); }

std::string fmt(const char* f, double x) {
  if (!std::isfinite(x)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}
std::string pm(const Stat& s, const char* f = "%.2f") {
  if (s.n == 0 || !std::isfinite(s.mean)) return "–";
  return fmt(f, s.mean) + " ± " + fmt(f, s.sd);
}
std::string seconds(double s) {
  if (!std::isfinite(s)) return "–";
  if (s < 1e-3) return fmt("%.0f µs", s * 1e6);
  if (s < 1) return fmt("%.2f ms", s * 1e3);
  return fmt("%.1f s", s);
}
}  // namespace

json to_json(const RunRecord& r) {
  return json{{"method", r.method},
              {"train_seed", r.train_seed},
              {"terrain_seed", r.terrain_seed},
              {"run", r.run},
              {"max_j_m", r.max_j_m},
              {"candidates", r.candidates},
              {"distinct", r.distinct},
              {"near_optimal_found", r.near_optimal_found},
              {"optimum_m", r.optimum_m},
              {"true_near_optimal", r.true_near_optimal},
              {"regret_m", r.regret_m},
              {"limits", r.limits},
              {"emergency_optimum_m", r.emergency_optimum_m},
              {"emergency_filter_j_m", num(r.emergency_filter_j_m)},
              {"emergency_constrained_j_m", num(r.emergency_constrained_j_m)},
              {"kit_limits", r.kit_limits},
              {"kit_optimum_m", r.kit_optimum_m},
              {"kit_filter_j_m", num(r.kit_filter_j_m)},
              {"kit_constrained_j_m", num(r.kit_constrained_j_m)},
              {"query_s", num(r.query_s)},
              {"evaluations", r.evaluations},
              {"top", r.top}};
}

RunRecord run_from_json(const json& j) {
  RunRecord r;
  r.method = j.at("method").get<std::string>();
  r.train_seed = j.at("train_seed").get<int>();
  r.terrain_seed = j.at("terrain_seed").get<std::uint64_t>();
  r.run = j.at("run").get<int>();
  r.max_j_m = j.at("max_j_m").get<double>();
  r.candidates = j.at("candidates").get<int>();
  r.distinct = j.at("distinct").get<int>();
  r.near_optimal_found = j.at("near_optimal_found").get<int>();
  r.optimum_m = j.at("optimum_m").get<double>();
  r.true_near_optimal = j.at("true_near_optimal").get<int>();
  r.regret_m = j.at("regret_m").get<double>();
  r.limits = j.at("limits").get<std::string>();
  r.emergency_optimum_m = j.at("emergency_optimum_m").get<double>();
  r.emergency_filter_j_m = num_of(j, "emergency_filter_j_m");
  r.emergency_constrained_j_m = num_of(j, "emergency_constrained_j_m");
  r.kit_limits = j.at("kit_limits").get<std::string>();
  r.kit_optimum_m = j.at("kit_optimum_m").get<double>();
  r.kit_filter_j_m = num_of(j, "kit_filter_j_m");
  r.kit_constrained_j_m = num_of(j, "kit_constrained_j_m");
  r.query_s = num_of(j, "query_s");
  r.evaluations = j.at("evaluations").get<long long>();
  r.top = j.at("top").get<std::vector<std::string>>();
  for (const std::string& d : r.top)  // the report parses them: a damaged record is refused here
    if (!parse_design(d)) throw nlohmann::json::other_error::create(501, "\"" + d.substr(0, 20) + "\" in top is not a design", &j);
  return r;
}

std::string runs_csv(const std::vector<RunRecord>& runs) {
  std::string out =
      "method,train_seed,terrain_seed,run,max_j_m,candidates,distinct,near_optimal_found,optimum_m,true_near_optimal,regret_m,limits,"
      "emergency_optimum_m,emergency_filter_j_m,emergency_constrained_j_m,kit_limits,kit_optimum_m,kit_filter_j_m,"
      "kit_constrained_j_m,query_s,evaluations,top\n";
  char line[640];
  for (const RunRecord& r : runs) {
    std::string top;
    for (const auto& t : r.top) {
      if (!top.empty()) top += ' ';
      top += t;
    }
    // Limits hold commas: quoted.
    std::snprintf(line, sizeof line, "%s,%d,%llu,%d,%.6f,%d,%d,%d,%.6f,%d,%.6f,\"%s\",%.6f,%.6f,%.6f,\"%s\",%.6f,%.6f,%.6f,%.9f,%lld,%s\n",
                  r.method.c_str(), r.train_seed, static_cast<unsigned long long>(r.terrain_seed), r.run, r.max_j_m, r.candidates,
                  r.distinct, r.near_optimal_found, r.optimum_m, r.true_near_optimal, r.regret_m, r.limits.c_str(),
                  r.emergency_optimum_m, r.emergency_filter_j_m, r.emergency_constrained_j_m, r.kit_limits.c_str(), r.kit_optimum_m,
                  r.kit_filter_j_m, r.kit_constrained_j_m, r.query_s, r.evaluations, top.c_str());
    out += line;
  }
  return out;
}

namespace {
double mean_of(const std::vector<double>& x) {
  double m = 0;
  for (double v : x) m += v / static_cast<double>(x.size());
  return m;
}
double sd_of(const std::vector<double>& x) {
  const double m = mean_of(x);
  double v = 0;
  for (double e : x) v += (e - m) * (e - m) / static_cast<double>(x.size());
  return std::sqrt(v);
}

// Per (training seed, run): the mean over terrains; per seed, mean and sd over runs; then over seeds
// (Stat). The query-to-query spread is per (training seed, terrain), over runs.
Stat over_runs(const std::vector<const RunRecord*>& rs, double (*value)(const RunRecord&)) {
  std::map<int, std::map<int, std::pair<double, int>>> by_seed_run;
  std::map<std::pair<int, std::uint64_t>, std::vector<double>> by_seed_terrain;
  for (const RunRecord* r : rs) {
    const double v = value(*r);
    if (!std::isfinite(v)) continue;
    auto& [sum, n] = by_seed_run[r->train_seed][r->run];
    sum += v;
    ++n;
    by_seed_terrain[{r->train_seed, r->terrain_seed}].push_back(v);
  }
  Stat s;
  if (by_seed_run.empty()) return s;
  std::vector<double> seed_means, seed_sds, query_sds;
  for (const auto& [seed, by_run] : by_seed_run) {
    std::vector<double> means;
    for (const auto& [run, sn] : by_run) means.push_back(sn.first / sn.second);
    seed_means.push_back(mean_of(means));
    seed_sds.push_back(sd_of(means));
    s.n += static_cast<int>(means.size());
  }
  for (const auto& [key, values] : by_seed_terrain) query_sds.push_back(sd_of(values));
  s.seeds = static_cast<int>(seed_means.size());
  s.mean = mean_of(seed_means);
  s.query_sd = mean_of(query_sds);
  s.sd = s.seeds > 1 ? sd_of(seed_means) : mean_of(seed_sds);
  return s;
}
}  // namespace

std::vector<MethodSummary> summarise(const std::vector<MethodInfo>& methods, const std::vector<RunRecord>& runs) {
  std::vector<MethodSummary> out;
  for (const MethodInfo& m : methods) {
    MethodSummary s;
    s.info = m;
    std::vector<const RunRecord*> rs;
    std::vector<double> q;
    for (const RunRecord& r : runs)
      if (r.method == m.name) {
        rs.push_back(&r);
        if (std::isfinite(r.query_s)) q.push_back(r.query_s);
        s.evaluations_mean += static_cast<double>(r.evaluations);
      }
    s.runs = static_cast<int>(rs.size());
    if (!rs.empty()) s.evaluations_mean /= static_cast<double>(rs.size());
    s.max_j = over_runs(rs, [](const RunRecord& r) { return r.max_j_m; });
    s.distinct = over_runs(rs, [](const RunRecord& r) { return static_cast<double>(r.distinct); });
    s.near_optimal_found = over_runs(rs, [](const RunRecord& r) { return static_cast<double>(r.near_optimal_found); });
    s.regret = over_runs(rs, [](const RunRecord& r) { return r.regret_m; });
    s.emergency_filter = over_runs(rs, [](const RunRecord& r) { return r.emergency_filter_j_m; });
    s.emergency_constrained = over_runs(rs, [](const RunRecord& r) { return r.emergency_constrained_j_m; });
    s.emergency_filter_regret = over_runs(rs, [](const RunRecord& r) { return r.emergency_optimum_m - r.emergency_filter_j_m; });
    s.emergency_constrained_regret =
        over_runs(rs, [](const RunRecord& r) { return r.emergency_optimum_m - r.emergency_constrained_j_m; });
    s.kit_filter = over_runs(rs, [](const RunRecord& r) { return r.kit_filter_j_m; });
    s.kit_constrained = over_runs(rs, [](const RunRecord& r) { return r.kit_constrained_j_m; });
    s.kit_constrained_regret = over_runs(rs, [](const RunRecord& r) { return r.kit_optimum_m - r.kit_constrained_j_m; });
    for (const TrainingInfo& t : m.trainings)
      s.training_evaluations += static_cast<double>(t.evaluations) / static_cast<double>(m.trainings.size());
    if (!q.empty()) {
      std::sort(q.begin(), q.end());
      const std::size_t h = q.size() / 2;
      s.query_s_median = q.size() % 2 ? q[h] : 0.5 * (q[h - 1] + q[h]);
    }
    s.runtime_s = s.query_s_median;
    if (!m.real_time) {
      double timed_s = 0, timed_sims = 0;
      for (const RunRecord* r : rs)
        if (std::isfinite(r->query_s) && r->evaluations > 0) timed_s += r->query_s, timed_sims += static_cast<double>(r->evaluations);
      s.runtime_s = timed_sims > 0 ? timed_s / timed_sims * s.evaluations_mean : kNaN;
    }
    out.push_back(s);
  }
  return out;
}

namespace {
// The paper's Tables I and II (NaN: not given).
struct PaperFigures {
  const char* name;
  double max_j_m, max_j_sd, distinct, distinct_sd, emergency_m, emergency_sd, runtime_min, runtime_sd;
};
constexpr PaperFigures kPaper[] = {
    {"random", 0.72, 0.64, kNaN, kNaN, 0.63, 0.69, kNaN, kNaN},
    {"ga-20", 4.21, 1.43, 1.8, 0.8, kNaN, kNaN, 25.4, 0.7},
    {"ga-50", 5.63, 0.34, 2.0, 1.4, kNaN, kNaN, 71.9, 1.3},
    {"ga-crowding", 5.33, 0.25, 6.4, 1.3, kNaN, kNaN, 97.6, 2.1},
    {"fit2form", 4.03, 0.91, 1.2, 0.2, 2.55, 1.31, kNaN, kNaN},
    {"q-learning", 4.31, 0.26, 2.7, 0.9, 3.10, 0.92, kNaN, kNaN},
    {"molgan", 3.82, 0.55, 1.8, 0.3, 2.93, 1.00, kNaN, kNaN},
    {"robogan", 5.10, 0.42, 2.2, 0.7, 3.77, 1.18, 0.003, kNaN},
    {"robogan-crowding", 5.73, 0.22, 5.8, 1.5, 5.36, 0.52, 0.003, kNaN},
};
const PaperFigures* paper_of(const std::string& name) {
  for (const PaperFigures& p : kPaper)
    if (name == p.name) return &p;
  return nullptr;
}
// A row the claims quote, which kPaper has.
const PaperFigures& paper(const char* name) { return *paper_of(name); }
// The most any of the paper's baselines kept under its emergency constraints.
double paper_best_baseline_emergency_m() {
  double best = 0;
  for (const PaperFigures& p : kPaper)
    if (std::string(p.name).rfind("robogan", 0) != 0 && std::isfinite(p.emergency_m)) best = std::max(best, p.emergency_m);
  return best;
}

const MethodSummary* find(const std::vector<MethodSummary>& s, const std::string& name) {
  for (const auto& m : s)
    if (m.info.name == name) return &m;
  return nullptr;
}
}  // namespace

std::vector<Claim> check_claims(const std::vector<MethodSummary>& s) {
  std::vector<Claim> out;
  const MethodSummary* crowd = find(s, "robogan-crowding");
  const MethodSummary* ga50 = find(s, "ga-50");
  if (!crowd) return out;
  if (ga50) {
    Claim c{"RoboGAN-crowding's quality is at least GA-50's (paper: " + fmt("%.2f", paper("robogan-crowding").max_j_m) + " vs " +
                fmt("%.2f", paper("ga-50").max_j_m) + " m)", crowd->max_j.mean >= ga50->max_j.mean,
            "max distance " + pm(crowd->max_j) + " m against " + pm(ga50->max_j) + " m"};
    out.push_back(c);
  }
  {
    double single = 0;
    std::string names;
    for (const char* n : {"fit2form", "q-learning"})
      if (const MethodSummary* m = find(s, n)) {
        single = std::max(single, m->distinct.mean);
        if (!names.empty()) names += ", ";
        names += m->info.label;
        names += " " + pm(m->distinct, "%.1f");
      }
    // "Far more": at least twice the best single-design learner.
    out.push_back({"RoboGAN-crowding finds far more distinct solutions than the single-design learners (at least twice as "
                   "many; paper: " + fmt("%.1f", paper("robogan-crowding").distinct) + " against " + fmt("%.1f", paper("fit2form").distinct) +
                       " and " + fmt("%.1f", paper("q-learning").distinct) + ")",
                   crowd->distinct.mean >= 2 * single, "RoboGAN-crowding " + pm(crowd->distinct, "%.1f") + "; " + names});
  }
  for (const bool exact : {false, true}) {
    auto value = [&](const MethodSummary& m) { return exact ? m.emergency_constrained.mean : m.emergency_filter.mean; };
    bool best = true;
    std::string others;
    for (const auto& m : s) {
      if (!m.info.real_time || &m == crowd || !std::isfinite(value(m))) continue;
      if (value(m) > value(*crowd)) best = false;
      if (!others.empty()) others += ", ";
      others += m.info.label;
      others += " " + fmt("%.2f", value(m));
    }
    out.push_back({std::string("RoboGAN-crowding is the best real-time method under emergency constraints (") +
                       (exact ? "each method queried with the limits: the runtime's constrained sampler" : "the paper's filter and random fallback") +
                       "; paper: " + fmt("%.2f", paper("robogan-crowding").emergency_m) + " m against at most " +
                       fmt("%.2f", paper_best_baseline_emergency_m()) + " m)",
                   best, "RoboGAN-crowding " + fmt("%.2f", value(*crowd)) + " m; " + others});
  }
  if (ga50) {
    const double ratio = ga50->runtime_s / crowd->query_s_median;
    out.push_back({"A RoboGAN query is at least 10,000x faster than a GA-50 search (paper: " +
                       fmt("%g", paper("robogan-crowding").runtime_min) + " min against " + fmt("%.1f", paper("ga-50").runtime_min) + " min)",
                   std::isfinite(ratio) && ratio >= 1e4,
                   "GA-50 " + seconds(ga50->runtime_s) + " (one core; timed run scaled to the mean simulations), RoboGAN-crowding " +
                       seconds(crowd->query_s_median) + " (runtime query, median): " + fmt("%.3g", ratio) + "x"});
  }
  return out;
}

std::vector<Claim> check_goals(const std::vector<MethodSummary>& s) {
  std::vector<Claim> out;
  auto is_robogan = [](const MethodSummary& m) { return m.info.name == "robogan" || m.info.name == "robogan-crowding"; };
  const std::pair<const char*, Stat MethodSummary::*> columns[] = {{"max distance", &MethodSummary::max_j},
                                                                   {"emergency constraints, filter", &MethodSummary::emergency_filter},
                                                                   {"emergency constraints, constrained query", &MethodSummary::emergency_constrained},
                                                                   {"random inventory, constrained query", &MethodSummary::kit_constrained}};
  for (const auto& [what, member] : columns) {
    const MethodSummary *ours = nullptr, *theirs = nullptr;
    for (const auto& m : s) {
      if (!m.info.real_time || !std::isfinite((m.*member).mean)) continue;
      const MethodSummary*& best = is_robogan(m) ? ours : theirs;
      if (!best || (m.*member).mean > (best->*member).mean) best = &m;
    }
    if (!ours || !theirs) continue;
    const Stat &a = ours->*member, &b = theirs->*member;
    const double margin = a.mean - b.mean, spread = std::max(a.sd, b.sd);
    out.push_back({std::string("RoboGAN is the best real-time method on ") + what + " by more than the training-seed spread",
                   margin > spread,
                   ours->info.label + " " + pm(a) + " m, the best other " + theirs->info.label + " " + pm(b) + " m: ahead by " +
                       fmt("%.2f", margin) + " m, spread " + fmt("%.2f", spread) + " m"});
  }
  if (const MethodSummary* crowd = find(s, "robogan-crowding")) {
    const MethodSummary* best_other = nullptr;
    for (const auto& m : s)
      if (m.info.real_time && &m != crowd && (!best_other || m.near_optimal_found.mean > best_other->near_optimal_found.mean))
        best_other = &m;
    if (best_other)
      out.push_back({"RoboGAN-crowding finds the most near-optimal distinct designs of any real-time method",
                     crowd->near_optimal_found.mean > best_other->near_optimal_found.mean,
                     "RoboGAN-crowding " + pm(crowd->near_optimal_found, "%.1f") + ", the best other " + best_other->info.label + " " +
                         pm(best_other->near_optimal_found, "%.1f")});
  }
  return out;
}

namespace {
// "1001-1010", or "7, 1001-1002" when the seeds are not one run of consecutive numbers.
std::string seed_list(const std::vector<std::uint64_t>& seeds) {
  if (seeds.empty()) return "none";
  std::string out;
  for (std::size_t i = 0; i < seeds.size();) {
    std::size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    out += (out.empty() ? "" : ", ") + std::to_string(seeds[i]) + (j > i ? "-" + std::to_string(seeds[j]) : "");
    i = j + 1;
  }
  return out;
}

std::string protocol_markdown(const Protocol& p, const std::vector<TerrainTruth>& terrains) {
  const std::string near = fmt("%g", kNearOptimal_m);
  std::vector<std::uint64_t> test;
  for (const TerrainTruth& t : terrains) test.push_back(t.seed);
  const std::string seeds = seed_list(test);
  return "Protocol (paper §V): " + std::to_string(terrains.size()) + " test terrains (seeds " + seeds +
         ", never used in training: training terrains have bit 63 of their seed set), " + std::to_string(p.runs) +
         " independent runs each, controller `" + p.controller + "`, J = " + std::to_string(p.episodes) + " episode(s) of " +
         fmt("%.0f", p.duration_s) + " s at dt " + fmt("%.3f", p.dt_s) + " s. Real-time methods propose " +
         std::to_string(p.candidates) + " designs per query; the learned generators answer through the field runtime (" +
         std::to_string(p.samples) + " latent samples" +
         (p.robogan_head ? "; RoboGAN's and RoboGAN-crowding's ranked by a performance head trained on each run's own "
                           "evaluations after its training, no simulation beyond the budget (the default; `--no-robogan-head` ranks by "
                           "the generator alone)"
                         : "") +
         "), Q-learning greedily then epsilon-greedily (epsilon " +
         fmt("%g", p.q_query_epsilon) + "), random sampling with " + std::to_string(p.candidates) + " uniform designs" +
         (p.hedge > 0 ? "; every real-time method hedges: the last " + std::to_string(p.hedge) +
                            " of its proposals each do without the module type its proposals above rely on most, its own best "
                            "answer without that type (beyond the paper, `--hedge " + std::to_string(p.hedge) + "`)"
                      : "") +
         ". The searches run " + std::to_string(p.ga_iterations) +
         " generations from uniform random designs (GA-20 and GA-50: classical GA, population 20 and 50; GA-crowding: "
         "deterministic crowding, population 50). Every design is scored by the terrain's exhaustive table (J of all " +
         std::to_string(kDesignCount) +
         " designs by the same simulator), so regret = optimum - achieved is exact; the searches' runtime is measured on the "
         "first run of the first terrain with the real simulator on one core. Learned methods train on fresh training "
         "terrains; RoboGAN trains " + std::to_string(p.robogan_iterations) + " iterations, and the others' budget is its simulator evaluations (table below; RoboGAN-crowding's run stops when it has "
         "spent it). Distinct solutions: the CEC 2013 niching benchmark's how_many_goptima (delta = 1, epsilon = " + near +
         " m of the set's best); near-optimal found: the same within " + near +
         " m of the terrain's optimum. Emergency constraints: per (terrain, run) one random module type limited to 0-3, "
         "the same for every method; \"filter\" keeps the proposals within the limits, else one random feasible design "
         "(the paper's way); \"constrained query\" asks the method itself under the limits (runtime's exact constrained "
         "sampler; masked Q-learning; random feasible designs). Random inventory: per (terrain, run) also one inventory "
         "of the emergency-answers kinds (one type missing, one short, two short, a random kit, in turn by run), the same "
         "for every method, each queried under it its own way. Training seeds: every learned method trains " +
         std::to_string(p.train_seeds) + " time(s), seed k = the suite's seed + k, with seed k's RoboGAN evaluations as "
         "its budget; each is queried at its checkpoint that scored best on the validation terrains (" + seed_list(p.validation_terrains) +
         ", never the test terrains) by one rule for all: per terrain the best of the candidates over the optimum, averaged "
         "with the best answer under four random inventories over the best design within them. Figures: for a learned "
         "method the mean over training seeds of (mean over runs of the terrain-averaged value) ± its standard deviation "
         "over training seeds; for the others, ± over runs (of the terrain-averaged value). The query-to-query spread is in its own table.";
}

std::string paper_pm(double mean, double sd, const char* f = "%.2f") {
  if (!std::isfinite(mean)) return "–";
  return std::isfinite(sd) ? fmt(f, mean) + " ± " + fmt(f, sd) : fmt(f, mean);
}
}  // namespace

std::string report_markdown(const ReportInputs& in) {
  std::string md = std::string("# robogan experiment suite \"paper\"") + (in.protocol.quick ? " (--quick smoke run)" : "") +
                   "\n\n" + protocol_markdown(in.protocol, in.terrains) + "\n\n";
  md += "Wall time of the suite's sessions on this machine: " + fmt("%.0f", in.wall_s) + " s (" + fmt("%.1f", in.wall_s / 60) +
        " min). Each learned method's training time is in the budget table; a training run or exhaustive table that was "
        "already in place when the suite started is not redone, and its time is not in the session figure.\n\n";

  md += "## Table I: real-time methods\n\n";
  md += "The paper's figures (its Table I, on its own simulator, terrains and neural controller) are beside ours.\n\n";
  md += "| Method | Max distance travelled (m) ↑ | paper | # distinct solutions ↑ | paper | Max dist., emergency constraints, "
        "filter (m) ↑ | paper | … constrained query (m) ↑ | Random inventory, constrained query (m) ↑ | Regret (m) ↓ | "
        "Regret, emergency, filter (m) ↓ | Near-optimal found ↑ | Query time ↓ |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : in.summary) {
    if (!m.info.real_time) continue;
    const PaperFigures* p = paper_of(m.info.name);
    md += "| " + m.info.label + " | " + pm(m.max_j) + " | " + (p ? paper_pm(p->max_j_m, p->max_j_sd) : "–") + " | " +
          pm(m.distinct, "%.1f") + " | " + (p ? paper_pm(p->distinct, p->distinct_sd, "%.1f") : "–") + " | " +
          pm(m.emergency_filter) + " | " + (p ? paper_pm(p->emergency_m, p->emergency_sd) : "–") + " | " +
          pm(m.emergency_constrained) + " | " + pm(m.kit_constrained) + " | " + pm(m.regret) + " | " +
          pm(m.emergency_filter_regret) + " | " + pm(m.near_optimal_found, "%.1f") + " | " + seconds(m.query_s_median) + " |\n";
  }
  md += "\n## Table II: all methods, with the searches\n\n";
  md += "Avg. runtime of a search: its timed run's seconds per simulation (one run on the test terrain of median block "
        "height, one core, the real simulator) times its mean "
        "simulations per query; of a real-time method: the median query. The paper's runtimes are minutes on its 8-core "
        "desktop with PyBullet.\n\n";
  md += "| Method | Max distance travelled (m) ↑ | paper | # distinct solutions ↑ | paper | Avg. runtime ↓ | paper | "
        "Simulations per query | Regret (m) ↓ | Near-optimal found ↑ |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : in.summary) {
    const PaperFigures* p = paper_of(m.info.name);
    md += "| " + m.info.label + " | " + pm(m.max_j) + " | " + (p ? paper_pm(p->max_j_m, p->max_j_sd) : "–") + " | " +
          pm(m.distinct, "%.1f") + " | " + (p ? paper_pm(p->distinct, p->distinct_sd, "%.1f") : "–") + " | " +
          seconds(m.runtime_s) + " | " + (p && std::isfinite(p->runtime_min) ? paper_pm(p->runtime_min, p->runtime_sd, "%g") + " min" : "–") +
          " | " + fmt("%.0f", m.evaluations_mean) + " | " + pm(m.regret) + " | " + pm(m.near_optimal_found, "%.1f") + " |\n";
  }
  md += "\n## Query-to-query spread\n\nHow much another query on the same terrain differs: the standard deviation over runs "
        "on one terrain with one training seed, averaged over terrains and seeds.\n\n| Method | Training seeds | Max distance (m) | # distinct | Emergency, "
        "filter (m) | Emergency, constrained query (m) | Random inventory, constrained query (m) |\n|---|---|---|---|---|---|---|\n";
  auto spread = [](const Stat& x, const char* f = "%.2f") { return fmt(f, x.query_sd); };
  for (const auto& m : in.summary)
    md += "| " + m.info.label + " | " + std::to_string(m.max_j.seeds) + " | " + spread(m.max_j) + " | " + spread(m.distinct, "%.1f") +
          " | " + spread(m.emergency_filter) + " | " + spread(m.emergency_constrained) + " | " + spread(m.kit_constrained) + " |\n";
  md += "\n## Training budget (simulator evaluations) and the chosen checkpoints\n\n| Method | Training seed | Evaluations | "
        "Iterations | Chosen checkpoint (iteration) | Its validation score | Wall time | Failed evaluations |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : in.summary)
    for (std::size_t k = 0; k < m.info.trainings.size(); ++k) {
      const TrainingInfo& t = m.info.trainings[k];
      md += "| " + m.info.label + " | " + std::to_string(k) + " | " + std::to_string(t.evaluations) + " | " +
            std::to_string(t.iterations) + " | " + std::to_string(t.chosen_iteration) + " | " + fmt("%.3f", t.chosen_score) + " | " +
            seconds(t.wall_s) + " | " + (t.failures < 0 ? std::string("not recorded") : std::to_string(t.failures)) + " |\n";
    }
  md += "\n## Ground truth: each test terrain's exhaustive optimum\n\n| Terrain seed | Max block height (m) | Optimum | J (m) | "
        "Designs within " + fmt("%g", kNearOptimal_m) + " m |";
  for (const auto& m : in.summary) md += " " + m.info.label + " |";
  md += "\n|---|---|---|---|---|";
  for (std::size_t i = 0; i < in.summary.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& t : in.terrains) {
    md += "| " + std::to_string(t.seed) + " | " + fmt("%.3f", t.max_height_m) + " | `" + t.optimum_design + "` | " +
          fmt("%.2f", t.optimum_m) + " | " + std::to_string(t.near_optimal) + " |";
    for (const auto& m : in.summary) {
      double sum = 0;
      int n = 0;
      for (const auto& r : in.runs)
        if (r.method == m.info.name && r.terrain_seed == t.seed) sum += r.max_j_m, ++n;
      md += " " + (n ? fmt("%.2f", sum / n) : std::string("–")) + " |";
    }
    md += "\n";
  }
  md += "\nMethod columns: mean over runs (and training seeds) of the best candidate's J on that terrain, m.\n";

  md += "\n## The paper's claims on our simulator\n\n";
  for (const Claim& c : check_claims(in.summary))
    md += std::string("- **") + (c.held ? "Held" : "Not held") + "**: " + c.text + ". " + c.evidence + ".\n";
  md += "\n## Our goals for RoboGAN (issue 18)\n\n";
  for (const Claim& c : check_goals(in.summary))
    md += std::string("- **") + (c.held ? "Met" : "Not met") + "**: " + c.text + ". " + c.evidence + ".\n";
  if (!in.pictures.empty()) {
    md += "\n## Pictures\n\n";
    for (const auto& p : in.pictures) md += "![" + p + "](" + p + ")\n\n";
  }
  return md;
}

json summary_json(const ReportInputs& in, const std::vector<Claim>& claims) {
  auto trainings = [](const std::vector<TrainingInfo>& ts) {
    json a = json::array();
    for (const TrainingInfo& t : ts)
      a.push_back({{"evaluations", t.evaluations},
                   {"iterations", t.iterations},
                   {"wall_s", t.wall_s},
                   {"chosen_iteration", t.chosen_iteration},
                   {"chosen_validation_score", num(t.chosen_score)},
                   {"failed_evaluations", t.failures < 0 ? json() : json(t.failures)}});
    return a;
  };
  auto stat = [](const Stat& s) {
    return json{{"mean", num(s.mean)}, {"sd", num(s.sd)}, {"runs", s.n}, {"train_seeds", s.seeds}, {"query_sd", num(s.query_sd)}};
  };
  json methods = json::array();
  for (const auto& m : in.summary)
    methods.push_back({{"method", m.info.name},
                       {"label", m.info.label},
                       {"real_time", m.info.real_time},
                       {"runs", m.runs},
                       {"max_j_m", stat(m.max_j)},
                       {"distinct", stat(m.distinct)},
                       {"near_optimal_found", stat(m.near_optimal_found)},
                       {"regret_m", stat(m.regret)},
                       {"emergency_filter_j_m", stat(m.emergency_filter)},
                       {"emergency_constrained_j_m", stat(m.emergency_constrained)},
                       {"emergency_filter_regret_m", stat(m.emergency_filter_regret)},
                       {"emergency_constrained_regret_m", stat(m.emergency_constrained_regret)},
                       {"query_s_median", num(m.query_s_median)},
                       {"runtime_s", num(m.runtime_s)},
                       {"evaluations_per_query", m.evaluations_mean},
                       {"kit_filter_j_m", stat(m.kit_filter)},
                       {"kit_constrained_j_m", stat(m.kit_constrained)},
                       {"kit_constrained_regret_m", stat(m.kit_constrained_regret)},
                       {"training_evaluations", m.training_evaluations},
                       {"trainings", trainings(m.info.trainings)}});
  json cl = json::array(), goals = json::array();
  for (const Claim& c : claims) cl.push_back({{"claim", c.text}, {"held", c.held}, {"evidence", c.evidence}});
  for (const Claim& c : check_goals(in.summary)) goals.push_back({{"goal", c.text}, {"met", c.held}, {"evidence", c.evidence}});
  json terrains = json::array();
  for (const auto& t : in.terrains)
    terrains.push_back({{"seed", t.seed}, {"max_height_m", t.max_height_m}, {"optimum_design", t.optimum_design}, {"optimum_m", t.optimum_m}, {"near_optimal", t.near_optimal}});
  return json{{"wall_s", in.wall_s}, {"methods", methods}, {"claims", cl}, {"goals", goals}, {"terrains", terrains}};
}

}  // namespace robogan::experiments
