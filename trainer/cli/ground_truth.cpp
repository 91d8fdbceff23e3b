#include "ground_truth.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <filesystem>
#include <optional>
#include <sstream>

#include "common.hpp"
#include "progress.hpp"
#include "robogan/atomic_file.hpp"

namespace robogan::cli {

namespace fs = std::filesystem;

// The file name of one terrain's exhaustive table under a J (its episodes, duration, controller).
std::string table_name(std::uint64_t seed, const gan::TrainConfig& c) {
  std::string name = "exhaustive-seed" + std::to_string(seed) + "-e" + std::to_string(c.episodes);
  if (c.duration_s != 20.0 || c.dt_s != 0.02) {
    char extra[64];
    std::snprintf(extra, sizeof extra, "-d%g-dt%g", c.duration_s, c.dt_s);
    name += extra;
  }
  // A learned policy's tables are named by its hash too.
  if (c.controller != sim::ControllerKind::kTripod)
    name += std::string("-") + sim::controller_name(c.controller) + (c.policy_hash.empty() ? "" : "-" + c.policy_hash);
  return name + ".csv";
}

namespace {

// J by design index and the identity of the J it holds, from the first line "# j: ..." (tables
// written before identities were recorded have none).
struct Table {
  std::vector<double> j;
  std::string j_identity;
};

// nullopt when the file does not exist; throws Failure on a damaged table. Lines may end in
// CRLF (a table passed through another system's editor).
std::optional<Table> read_table(const std::string& path) {
  std::string err;
  const auto text_read = read_file(path, &err);
  if (!text_read) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return std::nullopt;
    throw Failure("ground truth " + err);  // there but unreadable (a directory, no permission): never recompute over it
  }
  std::string text = *text_read;
  text.erase(std::remove(text.begin(), text.end(), '\r'), text.end());
  Table t{std::vector<double>(kDesignCount, std::nan("")), ""};
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (line.rfind(kTableIdentityPrefix, 0) == 0) {
    t.j_identity = line.substr(std::string_view(kTableIdentityPrefix).size());
    std::getline(in, line);  // the column header
  }
  int rows = 0;
  const auto damaged = [&](const std::string& what) {
    return Failure("ground truth " + path + ": row " + std::to_string(rows + 1) + ": " + what + "; delete it to recompute");
  };
  // A write cut short ends without its newline (tables are replaced whole, so only damage does that).
  if (!text.empty() && text.back() != '\n') throw Failure("ground truth " + path + ": its last line has no end (cut short); delete it to recompute");
  while (std::getline(in, line)) {
    if (line.empty()) continue;  // a blank line an editor left at the end
    std::stringstream ls(line);
    std::string rank, design, dist, stop, sim_time;
    std::getline(ls, rank, ',');
    std::getline(ls, design, ',');
    std::getline(ls, dist, ',');
    std::getline(ls, stop, ',');
    std::getline(ls, sim_time, ',');
    bool known_stop = false;
    for (int r = 0; r <= static_cast<int>(sim::StopReason::kWorkerFailed); ++r)
      known_stop = known_stop || stop == sim::stop_reason_name(static_cast<sim::StopReason>(r));
    if (!known_stop) throw damaged("stop \"" + stop + "\" is not a stop reason");
    double sim_s = 0;
    const auto [t_end, t_ec] = std::from_chars(sim_time.data(), sim_time.data() + sim_time.size(), sim_s);
    if (sim_time.empty() || t_ec != std::errc() || t_end != sim_time.data() + sim_time.size() || !(sim_s >= 0))
      throw damaged("sim_time_s \"" + sim_time + "\" is not a time in seconds");
    const auto d = parse_design(design);
    if (!d) throw damaged("bad design \"" + design + "\"");
    double j = 0;
    const auto [end, ec] = std::from_chars(dist.data(), dist.data() + dist.size(), j);
    if (dist.empty() || ec != std::errc() || end != dist.data() + dist.size() || !std::isfinite(j) || std::fabs(j) > sim::kMaxPlausibleJ_m)
      throw damaged("distance \"" + dist + "\" is not a J in metres");
    // Written by a build that kept a failed worker's 0 as a J.
    if (stop == sim::stop_reason_name(sim::StopReason::kWorkerFailed)) throw damaged("design " + design + " holds no J (its worker failed)");
    double& slot = t.j[static_cast<std::size_t>(design_index(*d))];
    if (!std::isnan(slot)) throw damaged("design " + design + " appears twice");
    slot = j;
    ++rows;
  }
  if (rows != kDesignCount) throw Failure("ground truth " + path + ": " + std::to_string(rows) + " rows, expected 4096");
  return t;
}

// nullopt when missing or of another J (said on stderr).
std::optional<std::vector<double>> current_table(const std::string& path, const std::string& identity) {
  auto t = read_table(path);
  if (!t) return std::nullopt;
  if (t->j_identity == identity) return std::move(t->j);
  std::fprintf(stderr, "robogan-train: ground truth %s holds J of \"%s\", not \"%s\": recomputing it\n", path.c_str(),
               t->j_identity.empty() ? "an unrecorded simulator" : t->j_identity.c_str(), identity.c_str());
  return std::nullopt;
}

}  // namespace


std::string table_identity(const gan::TrainConfig& c) { return sim::j_identity(c.sim_config()); }

std::vector<double> exhaustive_table(const std::string& dir, std::uint64_t seed, const gan::TrainConfig& c,
                                     const Terrain& terrain, const std::function<sim::Evaluator&()>& pool) {
  const std::string path = (fs::path(dir) / table_name(seed, c)).string();
  const std::string identity = table_identity(c);
  // A table's write killed mid-way (kill -9) left a temporary; the directory may be shared by
  // commands writing tables now, so only temporaries an hour old go (none, where it is read-only).
  remove_interrupted_writes(dir, std::chrono::hours(1), "exhaustive-seed");
  if (auto t = current_table(path, identity)) return *t;
  // Before minutes of simulation: a table that cannot be kept is an error now.
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir) || ::access(dir.c_str(), W_OK) != 0)
    throw Failure("ground truth " + dir + ": not a writable directory (" + path + " is missing and would be computed there)");
  std::vector<sim::EvalJob> jobs;
  for (int i = 0; i < kDesignCount; ++i) jobs.push_back({design_from_index(i), &terrain});
  std::vector<sim::EvalResult> res;
  {
    Progress progress("exhaustive seed " + std::to_string(seed));
    res = pool().evaluate(jobs, [&](std::size_t d, std::size_t n) { progress.update(d, n); });
  }
  // A failed job's 0 would stand in the table as that design's J for every later use of it.
  refuse_worker_failures(jobs, res, "ground truth " + path + " not written");
  std::vector<double> j(kDesignCount);
  for (int i = 0; i < kDesignCount; ++i) j[static_cast<std::size_t>(i)] = res[static_cast<std::size_t>(i)].distance_m;
  const std::string csv = exhaustive_csv(res, gan::rank_order(j), identity);

  write_or_fail(path, csv);
  return j;
}

}  // namespace robogan::cli
