// robogan design [--model FILE | --model-dir DIR] (--terrain FILE | --terrain-seed N)
//                [--max leg=2,wheel=4,legwheel=0] [--count K] [--hedge N] [--samples S] [--seed S]
//                [--mode exact|filter] [--json]
//                [--iface can0 [--listen-ms MS] | --inventory-log FILE.log] [--timeout-periods N]
//                [--sheet]
// With --iface (or a candump -L log), the modules available on the CAN bus are the limits (and
// --max, if given, limits further); the modules excluded are listed with the reason.
// --sheet prints each design's assembly sheet (per port the module and its HEBI actuators, the
// counts per type, the modules left over); --json always has it as "assembly".
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "inventory_cmd.hpp"
#include "model_store.hpp"
#include "robogan/hedge.hpp"
#include "robogan/hardware.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/runtime/sampler.hpp"
#include "robogan/terrain_file.hpp"

namespace robogan::cli {

namespace {

using nlohmann::json;

constexpr int kMaxCount = 100;
constexpr int kMaxSamples = 1024;

ModuleLimits parse_limits_or_throw(const std::string& text) {
  ModuleLimits limits;
  std::string_view where;
  const LimitsParseError e = parse_module_limits(text, &limits, &where);
  if (e == LimitsParseError::kOk) return limits;
  throw UsageError("--max \"" + std::string(where) + "\": " + limits_error_reason(e));
}

std::string inventory_text(const Design& d) {
  const auto counts = module_counts(d);
  std::string s;
  for (Module m : {Module::kLeg, Module::kWheel, Module::kLegWheel}) {
    const int n = counts[static_cast<std::size_t>(m)];
    if (n == 0) continue;
    if (!s.empty()) s += ", ";
    s += std::to_string(n) + " " + module_name(m);
  }
  return s.empty() ? "nothing" : s;
}

// The chassis seen from above with each port's module (port layout of design.hpp).
std::string chassis_drawing(const Design& d, const char* indent) {
  auto name = [&d](int port) { return module_name(d.ports[static_cast<std::size_t>(port)]); };
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s            front (+x)\n"
                "%s%9s 0 +------+ 3 %s\n"
                "%s            |      |\n"
                "%s%9s 1 |      | 4 %s\n"
                "%s            |      |\n"
                "%s%9s 2 +------+ 5 %s\n"
                "%s            back\n",
                indent, indent, name(0), name(3), indent, indent, name(1), name(4), indent, indent, name(2), name(5), indent);
  return buf;
}

constexpr Module kModuleTypes[] = {Module::kLeg, Module::kWheel, Module::kLegWheel};
constexpr HebiActuator kActuators[] = {HebiActuator::kX8_9, HebiActuator::kX8_16, HebiActuator::kX5_9, HebiActuator::kX8_3};

// Modules on hand per type, -1 where nothing says (no inventory heard, no --max for the type).
using OnHand = std::array<int, kModuleTypeCount>;

// What building a design takes (robogan/hardware.hpp) and what stays in the inventory.
json assembly_json(const Design& d, const OnHand& on_hand) {
  json ports = json::array();
  for (int p = 0; p < kPortCount; ++p) {
    const Module m = d.ports[static_cast<std::size_t>(p)];
    const ModuleHardware h = module_hardware(m);
    json actuators = json::array();
    for (int j = 0; j < h.joint_count; ++j) {
      const ModuleJoint& mj = h.joints[static_cast<std::size_t>(j)];
      actuators.push_back({{"joint", mj.role}, {"hebi", hebi_name(mj.actuator)}});
    }
    ports.push_back({{"port", p}, {"position", port_position_name(p)}, {"module", module_name(m)}, {"actuators", actuators}});
  }
  const auto counts = module_counts(d);
  const auto act = actuator_counts(d);
  json modules = json::object(), left = json::object(), actuators = json::object();
  for (Module m : kModuleTypes) {
    const int used = counts[static_cast<std::size_t>(m)];
    modules[module_name(m)] = used;
    const int have = on_hand[static_cast<std::size_t>(m)];
    left[module_name(m)] = have < 0 ? json(nullptr) : json(have - used);
  }
  int total = 0;
  for (HebiActuator a : kActuators) {
    actuators[hebi_name(a)] = act[static_cast<std::size_t>(a)];
    total += act[static_cast<std::size_t>(a)];
  }
  return {{"ports", ports}, {"modules", modules}, {"empty_ports", counts[0]}, {"actuators", actuators},
          {"actuators_total", total}, {"left_over", left}};
}

// The sheet as text, from the same JSON.
std::string assembly_text(const json& a, const char* indent) {
  std::string s;
  char line[256];
  std::snprintf(line, sizeof line, "%sport  position      module    HEBI actuators\n", indent);
  s += line;
  for (const json& p : a["ports"]) {
    std::string acts;
    for (const json& x : p["actuators"]) acts += (acts.empty() ? "" : ", ") + x["hebi"].get<std::string>() + " (" + x["joint"].get<std::string>() + ")";
    std::snprintf(line, sizeof line, "%s%4d  %-12s  %-8s  %s\n", indent, p["port"].get<int>(), p["position"].get<std::string>().c_str(),
                  p["module"].get<std::string>().c_str(), acts.empty() ? "-" : acts.c_str());
    s += line;
  }
  std::string mods, acts, left;
  for (Module m : kModuleTypes) {
    mods += (mods.empty() ? "" : ", ") + std::to_string(a["modules"][module_name(m)].get<int>()) + " " + module_name(m);
    const json& l = a["left_over"][module_name(m)];
    left += (left.empty() ? "" : ", ") + std::string(module_name(m)) + " " + (l.is_null() ? "not limited" : std::to_string(l.get<int>()));
  }
  for (HebiActuator x : kActuators)
    acts += (acts.empty() ? "" : ", ") + std::to_string(a["actuators"][hebi_name(x)].get<int>()) + " " + hebi_name(x);
  s += std::string(indent) + "modules: " + mods + "; empty ports " + std::to_string(a["empty_ports"].get<int>()) + "\n";
  s += std::string(indent) + "actuators: " + acts + " (" + std::to_string(a["actuators_total"].get<int>()) + " in all)\n";
  s += std::string(indent) + "left over in the inventory: " + left + "\n";
  return s;
}

ModuleLimits tighter(const ModuleLimits& a, const ModuleLimits& b) {
  ModuleLimits out;
  for (Module m : {Module::kLeg, Module::kWheel, Module::kLegWheel}) out.set(m, std::min(a.limit(m), b.limit(m)));
  return out;
}

std::string module_line(const InventoryModule& m) {
  return "node " + std::to_string(m.node) + " " + module_name(m.type) + ": " + m.reason;
}

struct DesignCmd {
  ModelChoice model;
  std::string terrain_file;
  std::optional<std::uint64_t> terrain_seed;
  std::string max = "";
  int count = 5;
  int hedge = 0;
  int samples = 64;
  std::uint64_t seed = 0;
  std::string mode = "exact";
  std::string rank = "auto";
  bool as_json = false, sheet = false;
  std::string iface, inventory_log;
  InventoryOptions inventory_options;
  const CLI::Option* timeout_periods = nullptr;  // given: needs a bus or a log to time out on

  void run() const {
    // Inputs first, so a usage problem is reported before any file is read.
    const ModuleLimits max_limits = parse_limits_or_throw(max);
    ModuleLimits limits = max_limits;
    if (!terrain_seed && terrain_file.empty()) throw UsageError("one of --terrain FILE or --terrain-seed N is required");
    if (hedge >= count) throw UsageError("--hedge " + std::to_string(hedge) + ": must be less than --count (" + std::to_string(count) + ")");
    if (timeout_periods && timeout_periods->count() > 0 && iface.empty() && inventory_log.empty())
      throw UsageError("--timeout-periods needs --iface or --inventory-log");
    std::optional<LiveInventory> inventory;
    if (!iface.empty() || !inventory_log.empty()) {
      LiveInventory inv;
      std::string err;
      const bool ok = iface.empty() ? read_inventory_log(inventory_log, inventory_options, &inv, &err)
                                    : read_live_inventory(iface, inventory_options, &inv, &err);
      if (!ok) throw Failure(err);
      limits = tighter(limits, inv.limits());
      inventory = std::move(inv);
    }
    // Named by where the zeros come from: --max alone, the bus alone, or the two together.
    if (limits.none_left()) {
      const std::string bus = inventory ? (iface.empty() ? inventory_log : iface) : "";
      const bool max_alone = max_limits.none_left();
      const std::string source = !inventory || max_alone ? "--max " + max
                                 : inventory->limits().none_left() ? bus + ": no module available"
                                                                  : "--max " + max + " with the modules of " + bus;
      throw Failure(source + ": limits " + format_limits(limits, LimitsStyle::kProse) + " leave no module to build with");
    }
    const auto lm = model.load();
    Terrain terrain;
    if (terrain_seed) {
      terrain = terrain_from_seed(*terrain_seed);
    } else {
      std::string err;
      auto t = load_terrain_file(terrain_file, &err);
      if (!t) throw Failure(err);
      terrain = std::move(*t);
    }
    const HeightMap map = rasterize(terrain);
    // The sheet's "left over": the modules heard on the bus, else the --max counts.
    OnHand on_hand{-1, -1, -1, -1};
    for (Module mm : kModuleTypes) {
      const auto t = static_cast<std::size_t>(mm);
      if (inventory) on_hand[t] = inventory->available[t];
      else if (limits.limit(mm) < ModuleLimits::kUnlimited) on_hand[t] = limits.limit(mm);
    }

    // Start-up allocation: the arena, then a query that allocates nothing.
    const runtime::Model& m = lm->model;
    const std::size_t arena_bytes = m.arena_bytes(samples);
    auto arena_storage = std::make_unique<std::uint8_t[]>(arena_bytes + 16);
    auto* arena = arena_storage.get() + (16 - reinterpret_cast<std::uintptr_t>(arena_storage.get()) % 16) % 16;
    runtime::Sampler sampler;
    runtime::Status s = sampler.init(m, arena, arena_bytes, samples);
    if (s != runtime::Status::kOk) throw Failure(std::string("sampler: ") + runtime::to_string(s));
    std::vector<runtime::RankedDesign> designs(static_cast<std::size_t>(count));
    runtime::QueryOptions q;
    q.samples = samples;
    q.limits = limits;
    q.seed = seed;
    q.hedge = hedge;
    q.mode = mode == "filter" ? runtime::ConstraintMode::kFilterFallback : runtime::ConstraintMode::kExact;
    q.ranking = rank == "probability" ? runtime::Ranking::kProbability
                : rank == "predicted" ? runtime::Ranking::kPredictedJ
                                      : runtime::Ranking::kModelDefault;
    if (q.ranking == runtime::Ranking::kPredictedJ && !m.has_head())
      throw UsageError("--rank predicted: " + lm->path + " has no performance head");
    const bool by_head = q.ranking == runtime::Ranking::kPredictedJ || (q.ranking == runtime::Ranking::kModelDefault && m.has_head());
    runtime::QueryStats stats;
    int written = 0;
    const auto start = std::chrono::steady_clock::now();
    s = sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY);
    if (s == runtime::Status::kOk) s = sampler.query(q, designs.data(), count, &written, &stats);
    const auto end = std::chrono::steady_clock::now();
    const std::string where = terrain_seed ? "terrain seed " + std::to_string(*terrain_seed) : "terrain file " + terrain_file;
    if (s != runtime::Status::kOk) throw Failure(where + ": " + runtime::to_string(s));
    const double timing_us = std::chrono::duration<double, std::micro>(end - start).count();

    if (as_json) {
      json out = json::array();
      for (int i = 0; i < written; ++i) {
        const runtime::RankedDesign& r = designs[static_cast<std::size_t>(i)];
        const auto c = module_counts(r.design);
        out.push_back({{"rank", i + 1},
                       {"design", to_string(r.design)},
                       {"predicted_j_m", by_head ? json(r.predicted_j_m) : json(nullptr)},
                       {"probability", r.probability},
                       {"probability_given_limits", r.probability_given_limits},
                       {"chosen_by_samples", r.chosen_by_samples},
                       {"hedges", r.hedges == Module::kNone ? json(nullptr) : json(module_name(r.hedges))},
                       {"inventory", {{"leg", c[1]}, {"wheel", c[2]}, {"legwheel", c[3]}}},
                       {"assembly", assembly_json(r.design, on_hand)}});
      }
      json lim = json::object();
      for (Module mm : {Module::kLeg, Module::kWheel, Module::kLegWheel})
        if (limits.limit(mm) < ModuleLimits::kUnlimited) lim[module_name(mm)] = limits.limit(mm);
      json inv = nullptr;
      if (inventory) {
        json excluded = json::array();
        for (const InventoryModule& e : inventory->excluded())
          excluded.push_back({{"node", e.node}, {"type", module_name(e.type)}, {"reason", e.reason}});
        const can::TypeCounts& a = inventory->available;
        inv = {{"source", inventory->source},
               {"available", {{"leg", a[1]}, {"wheel", a[2]}, {"legwheel", a[3]}}},
               {"modules", inventory->modules.size()},
               {"excluded", excluded}};
      }
      std::cout << json_text(json{{"model", lm->path},
                        {"inventory", inv},
                        {"terrain", terrain_seed ? json(*terrain_seed) : json(terrain_file)},
                        {"limits", lim},
                        {"mode", mode},
                        {"ranking", by_head ? "predicted_j" : "probability"},
                        {"samples", samples},
                        {"seed", seed},
                        {"hedge", hedge},
                        {"designs", out},
                        {"candidates", stats.candidates},
                        {"fallbacks", stats.fallbacks},
                        {"feasible_mass", stats.feasible_mass},
                        {"prior_weight_m", by_head ? json(stats.prior_weight_m) : json(nullptr)},
                        {"timing_us", timing_us}})
                << "\n";
      return;
    }
    if (inventory) {
      const std::vector<InventoryModule> excluded = inventory->excluded();
      const can::TypeCounts& a = inventory->available;
      std::printf("inventory from %s: %zu modules heard, available leg=%d,wheel=%d,legwheel=%d; excluded %zu%s\n",
                  inventory->source.c_str(), inventory->modules.size(), a[1], a[2], a[3], excluded.size(), excluded.empty() ? "" : ":");
      for (const InventoryModule& e : excluded) std::printf("  %s\n", module_line(e).c_str());
    }
    std::printf("%s, limits: %s; %d latent samples, seed %llu, %s mode; %.0f us\n", where.c_str(), format_limits(limits, LimitsStyle::kProse).c_str(),
                samples, static_cast<unsigned long long>(seed), mode.c_str(), timing_us);
    std::printf("generator probability of a design within the limits: %.3f\n", stats.feasible_mass);
    if (by_head && m.head_prior_weight_m() > 0)
      std::printf("ranked by the performance head's score over all %d designs within the limits: predicted J plus %.2g m per nat "
                  "(the model's %.2g times that probability to the power 0.05) of the generator's log-probability of each "
                  "port's module\n",
                  stats.candidates, static_cast<double>(stats.prior_weight_m), static_cast<double>(m.head_prior_weight_m()));
    else if (by_head)
      std::printf("ranked by the performance head's predicted J over all %d designs within the limits\n", stats.candidates);
    std::printf("\nrank  design  %sprobability  within limits  uses\n", by_head ? "predicted J  " : "");
    for (int i = 0; i < written; ++i) {
      const runtime::RankedDesign& r = designs[static_cast<std::size_t>(i)];
      char predicted[32] = "";
      if (by_head) std::snprintf(predicted, sizeof predicted, "%9.2f m  ", static_cast<double>(r.predicted_j_m));
      std::printf("%4d  %s  %s%11.4f  %13.4f  %s%s%s\n", i + 1, to_string(r.design).c_str(), predicted, r.probability,
                  r.probability_given_limits, inventory_text(r.design).c_str(), r.hedges == Module::kNone ? "" : "; hedge: no ",
                  r.hedges == Module::kNone ? "" : module_name(r.hedges));
      std::printf("%s\n", chassis_drawing(r.design, "      ").c_str());
      if (sheet) std::printf("%s\n", assembly_text(assembly_json(r.design, on_hand), "      ").c_str());
    }
  }
};

}  // namespace

void register_design_commands(CLI::App& app) {
  auto cmd = std::make_shared<DesignCmd>();
  auto* c = app.add_subcommand("design", "Ranked designs for a terrain, within the modules on hand.");
  cmd->model.add_to(c);
  auto* tf = c->add_option("--terrain", cmd->terrain_file, "terrain file (JSON; may carry a height_grid)");
  auto* ts = c->add_option("--terrain-seed", cmd->terrain_seed, "terrain drawn from the training distribution");
  tf->excludes(ts);
  c->add_option("--max", cmd->max, "modules on hand, e.g. leg=2,wheel=4,legwheel=0 (types not named, or 6 or more: no limit)");
  c->add_option("--count", cmd->count, "designs to list")->check(CLI::Range(1, kMaxCount));
  c->add_option("--hedge", cmd->hedge,
                "the last N designs (0-3) each do without the module type the designs above rely on most, so a shortage of "
                "it leaves a ready second choice (README, Hedged answers)")
      ->check(CLI::Range(0, kMaxHedge));
  c->add_option("--samples", cmd->samples, "latent samples drawn")->check(CLI::Range(1, kMaxSamples));
  c->add_option("--seed", cmd->seed, "seed of the latent samples and draws");
  c->add_option("--mode", cmd->mode, "exact: most probable designs within the limits; filter: the paper's filter and random fallback")
      ->check(CLI::IsMember({"exact", "filter"}));
  c->add_option("--rank", cmd->rank,
                "auto: by the performance head's predicted J when the model has one, else by probability; probability: the "
                "generator's ranking; predicted: the head's (an error without one)")
      ->check(CLI::IsMember({"auto", "probability", "predicted"}));
  c->add_flag("--json", cmd->as_json, "print JSON: designs [{design, predicted_j_m, probability, ..., assembly}], timing_us");
  c->add_flag("--sheet", cmd->sheet,
              "print each design's assembly sheet: per port the module and its HEBI actuators, counts per type, modules left over");
  auto* iface = c->add_option("--iface", cmd->iface, "take the limits from the modules available on this CAN bus, e.g. can0");
  auto* log = c->add_option("--inventory-log", cmd->inventory_log, "take the limits from the inventory at the end of a candump -L log");
  iface->excludes(log);
  c->add_option("--listen-ms", cmd->inventory_options.listen_ms, "with --iface: listen this long before designing")
      ->check(CLI::Range(1, 600000))
      ->needs(iface);
  cmd->timeout_periods = c->add_option("--timeout-periods", cmd->inventory_options.tracker.timeout_periods,
                                       "with --iface or --inventory-log: a module unseen for this many heartbeat periods is unavailable")
                             ->check(CLI::Range(1, 100));
  c->callback([cmd] { cmd->run(); });
}

}  // namespace robogan::cli
