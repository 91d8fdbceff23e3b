// robogan-train head-data and head-train: the performance head (README, Emergency answers), a
// small network that predicts J from the terrain and the design, trained on the simulator's own
// evaluations and shipped in the model file to rank the designs a query may use.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "robogan/atomic_file.hpp"
#include "common.hpp"
#include "gan/head_samples.hpp"
#include "gan/performance_head.hpp"
#include "progress.hpp"

namespace robogan::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct HeadDataCmd {
  std::string out;
  int terrains = 1200;
  gan::HeadChunkSpec spec;
  int threads = 0;
  bool as_json = false;
  SimOptions sim;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("head-data", "J of random designs on many training terrains, the performance head's data: "
                                              "chunk files in --out, resumable (run it again to continue or extend).");
    c->add_option("--out", out, "directory of the chunk files")->required();
    c->add_option("--terrains", terrains, "training terrains in all (whole chunks)")->check(CLI::Range(1, 1000000))->capture_default_str();
    c->add_option("--chunk-terrains", spec.terrains, "terrains per chunk file")->check(CLI::Range(1, 1000))->capture_default_str();
    c->add_option("--designs-per-terrain", spec.designs_per_terrain, "random designs per terrain")
        ->check(CLI::Range(1, kDesignCount))
        ->capture_default_str();
    c->add_option("--seed", spec.seed, "seed of the terrains and designs")->capture_default_str();
    c->add_option("--threads", threads, "simulation worker processes (default: one per core)")->check(CLI::Range(1, 256));
    add_mpi_options(c);
    sim.add_to(c);
    c->add_flag("--json", as_json, "machine-readable summary");
    c->callback([this] { run(); });
  }

  void run() {
    const sim::SimConfig config = sim.config();
    const std::string identity = sim::j_identity(config);
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw Failure("head-data: cannot create " + out + ": " + ec.message());
    const DirLock lock = lock_run_dir(out, "head-data");  // two at once would overwrite each other's chunks
    remove_interrupted_writes(out, std::chrono::seconds(0), "head-samples-");  // a killed run's chunk
    const int chunks = (terrains + spec.terrains - 1) / spec.terrains;
    std::vector<int> missing;
    for (int c = 0; c < chunks; ++c) {
      const fs::path path = fs::path(out) / gan::chunk_file_name(c);
      if (!fs::exists(path)) {
        missing.push_back(c);
        continue;
      }
      gan::HeadChunk have;
      try {
        have = gan::parse_chunk_csv(read_or_fail(path, "head-data"), path.string());
      } catch (const std::runtime_error& e) {
        throw Failure(std::string("head-data: ") + e.what() + " (delete the file to remake it)");
      }
      if (have.j_identity != identity) {
        throw Failure("head-data: " + path.string() + " holds J of \"" + have.j_identity + "\", not \"" + identity +
                      "\"; use another --out");
      }
      if (have.spec.chunk != c)  // a copied chunk: its samples are another chunk's
        throw Failure("head-data: " + path.string() + " holds chunk " + std::to_string(have.spec.chunk) + ", not " +
                      std::to_string(c) + " (delete the file to remake it)");
      if (!gan::same_data_set(have.spec, spec))
        throw Failure("head-data: " + path.string() + " was made with " + gan::spec_text(have.spec) + ", not " + gan::spec_text(spec));
    }
    const std::atomic<bool>& stop = stop_on_signals();
    std::unique_ptr<sim::Evaluator> pool;
    const std::size_t per_chunk = static_cast<std::size_t>(spec.terrains) * static_cast<std::size_t>(spec.designs_per_terrain);
    const std::size_t total = per_chunk * missing.size();
    std::size_t done = 0;
    int written = 0;
    {
      Progress progress("head-data");
      for (int c : missing) {
        if (stop) break;
        if (!pool) pool = make_batch_evaluator(config, threads);
        gan::HeadChunkSpec s = spec;
        s.chunk = c;
        std::vector<gan::HeadSample> rows = gan::chunk_jobs(s);
        std::vector<Terrain> fields;
        for (int k = 0; k < s.terrains; ++k) fields.push_back(terrain_from_seed(gan::head_terrain_seed(s.seed, c, k)));
        std::vector<sim::EvalJob> jobs;
        for (std::size_t i = 0; i < rows.size(); ++i) jobs.push_back({rows[i].design, &fields[i / static_cast<std::size_t>(s.designs_per_terrain)]});
        const auto res = pool->evaluate(jobs, [&](std::size_t d, std::size_t) { progress.update(done + d, total); });
        for (std::size_t i = 0; i < rows.size(); ++i) {
          if (sim::is_failure(res[i].reason)) {
            throw Failure("head-data: " + to_string(rows[i].design) + " on terrain " + std::to_string(rows[i].terrain_seed) +
                          " failed (" + sim::stop_reason_name(res[i].reason) + ")");
          }
          rows[i].j_m = res[i].distance_m;
        }
        write_or_fail(fs::path(out) / gan::chunk_file_name(c), gan::chunk_csv(s, identity, rows));
        done += per_chunk;
        ++written;
      }
    }
    const int have = chunks - static_cast<int>(missing.size()) + written;
    if (as_json) {
      std::cout << json_text(json{{"out", out}, {"j_identity", identity}, {"chunks", chunks}, {"chunks_complete", have},
                        {"chunks_written", written}, {"samples", static_cast<std::size_t>(have) * per_chunk},
                        {"interrupted", have < chunks}})
                << "\n";
    } else {
      std::printf("%s: %d of %d chunks (%zu samples), %d written now\n", out.c_str(), have, chunks,
                  static_cast<std::size_t>(have) * per_chunk, written);
    }
    if (have < chunks)
      throw Failure("interrupted with " + std::to_string(have) + " of " + std::to_string(chunks) + " chunks in " + out +
                    "; run the same command again to continue");
  }
};

struct HeadTrainCmd {
  std::string data_dir, out;
  gan::HeadConfig config;
  bool as_json = false;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("head-train", "Train the performance head on head-data's samples (regression of J); writes "
                                               "the head file for `export --head`, and its fit on held-out terrains.");
    c->add_option("--data", data_dir, "directory of head-data's chunk files")->required();
    c->add_option("--out", out, "head file to write; replaced atomically")->required();
    c->add_option("--steps", config.steps, "Adam steps")->check(CLI::Range(1, 10000000))->capture_default_str();
    c->add_option("--terrains-per-batch", config.terrains_per_batch, "terrains per step (all their samples)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    c->add_option("--lr", config.lr, "Adam's learning rate")->check(CLI::Range(1e-6, 1.0))->capture_default_str();
    c->add_option("--hidden", config.net.hidden, "hidden units")->check(CLI::Range(1, 4096))->capture_default_str();
    c->add_option("--feature-dim", config.net.feature_dim, "terrain feature size")->check(CLI::Range(1, 4096))->capture_default_str();
    c->add_option("--channels", config.net.conv_channels, "channels of the two convolutions")->check(CLI::Range(1, 256))->capture_default_str();
    c->add_option("--validation-fraction", config.validation_fraction, "share of the terrains held out for the fit figures")
        ->check(CLI::Range(0.0, 0.9))
        ->capture_default_str();
    c->add_option("--seed", config.seed, "seed of the initial weights, the split and the batches")->capture_default_str();
    c->add_flag("--json", as_json, "machine-readable output");
    c->callback([this] { run(); });
  }

  void run() {
    gan::HeadData data;
    try {
      data = gan::load_head_data(data_dir);
    } catch (const std::runtime_error& e) {
      throw Failure(std::string("head-train: ") + e.what());
    }
    check_output_path(out, "--out");
    gan::PerformanceHead head(config);
    const auto start = std::chrono::steady_clock::now();
    gan::HeadFit fit;
    {
      Progress progress("head-train");
      try {
        fit = gan::train_head(head, data, [&](int s, int n) { progress.update(static_cast<std::size_t>(s), static_cast<std::size_t>(n)); });
      } catch (const std::runtime_error& e) {
        throw Failure(e.what());
      }
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_or_fail(out, gan::head_file_bytes(head, data.j_identity));
    const bool held_out = fit.validation_terrains > 0;
    if (as_json) {
      std::cout << json_text(json{{"out", out}, {"j_identity", data.j_identity}, {"samples", data.samples()},
                        {"train_terrains", fit.train_terrains}, {"validation_terrains", fit.validation_terrains},
                        {"train_rmse_m", fit.train_rmse_m}, {"validation_rmse_m", held_out ? json(fit.validation_rmse_m) : json(nullptr)},
                        {"validation_spearman", held_out ? json(fit.validation_spearman) : json(nullptr)}, {"wall_s", wall_s}})
                << "\n";
    } else {
      char held[96] = "no terrain held out (too few for --validation-fraction)";
      if (held_out) std::snprintf(held, sizeof held, "%.3f m held out; held-out Spearman %.3f", fit.validation_rmse_m, fit.validation_spearman);
      std::printf("%zu samples on %d + %d held-out terrains: RMSE %.3f m train, %s; %.0f s -> %s\n", data.samples(),
                  fit.train_terrains, fit.validation_terrains, fit.train_rmse_m, held, wall_s, out.c_str());
    }
  }
};

}  // namespace

void add_head_commands(CLI::App& app) {
  static HeadDataCmd data;
  static HeadTrainCmd train;
  data.add(app);
  train.add(app);
}

}  // namespace robogan::cli
