// robogan-train's RoboGAN commands:
//   train    train a generator (presets, config file, checkpoints, resume)
//   export   the frozen generator as the field runtime's model file
//   quality  the trained generator against random designs and exhaustive ground truth

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "common.hpp"
#include "experiments/emergency_quality.hpp"
#include "experiments/generator_proposer.hpp"
#include "experiments/quality.hpp"
#include "ground_truth.hpp"
#include "gan/export.hpp"
#include "gan/trainer.hpp"
#include "progress.hpp"
#include "robogan/atomic_file.hpp"
#include "robogan/hedge.hpp"
#include "robogan/model_writer.hpp"
#include "robogan/robogan_model_generated.h"
#include "robogan/runtime/model.hpp"
#include "sim/modular_policy.hpp"
#ifdef ROBOGAN_HAVE_MPI
#include "sim/mpi_evaluator.hpp"
#endif

namespace robogan::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::unique_ptr<sim::CachedEvaluator> make_evaluator(const sim::SimConfig& c, int threads) {
  return std::make_unique<sim::CachedEvaluator>(make_batch_evaluator(c, threads));
}

// ---- train ------------------------------------------------------------------------------
// Round-trips exactly, so a resumed run compares with the same numbers.
std::string format_ratio(double r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", r);
  return buf;
}

void append_or_fail(const fs::path& path, const std::string& line) {
  std::ofstream out(path, std::ios::app);
  out << line << std::flush;
  if (!out) throw Failure(path.string() + ": cannot append");
}

// Train's model selection: every checkpoint is scored on validation terrains by the quality
// figure (best of the top 10 over the exhaustive optimum; with an inventory-conditioned generator
// averaged with its answers under limits, experiments::validation_score); the best scoring one
// is kept as best.bin. Its settings live in the run dir (validation.json), so --resume keeps validating.
struct Validation {
  std::string seeds_text;
  std::vector<std::uint64_t> seeds;
  std::vector<Terrain> terrains;
  std::vector<std::vector<double>> tables;
  double best_ratio = -1;
  int best_iteration = 0, last_iteration = 0;

  double score(gan::Generator& g) const { return experiments::validation_score(g, terrains, seeds, tables); }
};

// validation.json's text. Its path is read back by --resume, so one that JSON cannot hold as it
// is (bytes that are not UTF-8) is refused rather than kept with a character replaced.
std::string validation_settings_text(const std::string& seeds, const std::string& ground_truth) {
  try {
    return json{{"seeds", seeds}, {"ground_truth", ground_truth}}.dump();
  } catch (const json::type_error&) {
    throw UsageError("--ground-truth " + ground_truth + ": not a UTF-8 path, which validation.json cannot keep for --resume");
  }
}

struct TrainCmd {
  std::string preset = "default", config_file, run_dir, validate_seeds, ground_truth, controller;
  bool crowding = false, resume = false, as_json = false;
  CLI::Option* preset_option = nullptr;
  int threads = 0;
  std::optional<int> iterations;
  std::optional<std::uint64_t> seed;
  DirLock lock;  // held from before the first write to the run dir until exit

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("train", "Train a RoboGAN generator; checkpoints into --run-dir, resumable.");
    preset_option = c->add_option("--preset", preset, "named settings: default, quick, or paper (the paper's method as written)")->check(CLI::IsMember({"default", "quick", "paper"}));
    c->add_option("--config", config_file, "JSON file of settings over the preset (see README)");
    c->add_flag("--crowding", crowding, "evolve with deterministic crowding instead of the classical GA");
    c->add_option("--controller", controller,
                  "the robots' controller in training: tripod (the default) or learned[=FILE] (default: the shipped "
                  "controller.rgc); the run dir keeps the policy, and its J, tables and model name it");
    c->add_option("--run-dir", run_dir, "directory for config.json, checkpoint.bin, metrics.csv")->required();
    c->add_flag("--resume", resume, "continue the run in --run-dir from its checkpoint");
    c->add_option("--threads", threads, "simulation worker processes (default: one per core)")->check(CLI::Range(1, 256));
    add_mpi_options(c);
    c->add_option("--iterations", iterations, "override the number of iterations")->check(CLI::Range(1, 10000000));
    // A config file holds the seed as a JSON number, exact to 2^53: a larger one could not be resumed.
    c->add_option("--seed", seed, "override the training seed (0 to 2^53)")->check(CLI::Range(std::uint64_t{0}, std::uint64_t{1} << 53));
    c->add_option("--validate-seeds", validate_seeds,
                  "score each checkpoint on these terrains as `quality` does and keep the best as best.bin, e.g. 2001-2015");
    c->add_option("--ground-truth", ground_truth,
                  "with --validate-seeds: directory of exhaustive tables; missing ones are computed and written there");
    c->add_flag("--json", as_json, "print a JSON summary at the end");
    c->callback([this] { run(); });
  }

  void refuse_a_run_in(const fs::path& dir) const {
    if (fs::exists(dir / "checkpoint.bin"))
      throw UsageError("run dir " + run_dir + " already holds a run: pass --resume to continue it, or choose another --run-dir");
    // A fresh run replaces the files of one cut short before its first checkpoint (it writes
    // config.json first); in a directory of no run they are someone's own (a kept best.bin, the
    // shipped controller.rgc of --run-dir models), never removed.
    if (fs::exists(dir / "config.json")) return;
    for (const char* name : {"metrics.csv", kRunControllerFile, "validation.json", "validation.csv", "best.bin"})
      if (fs::exists(dir / name))
        throw UsageError("run dir " + run_dir + " holds " + name + " but no run (no config.json): choose another --run-dir");
  }

  std::unique_ptr<gan::Trainer> start_fresh(const fs::path& dir) {
    lock_for_new_run(lock, dir, "train", [&] { refuse_a_run_in(dir); });
    gan::TrainConfig config = *gan::preset_config(preset);
    if (!config_file.empty()) {
      try {
        gan::apply_config_json(read_or_fail(config_file, "config"), "config " + config_file, config);
      } catch (const Failure&) {
        throw;
      } catch (const std::exception& e) {
        throw Failure(e.what());
      }
    }
    if (crowding) config.evolution.crowding = true;
    if (iterations) config.iterations = *iterations;
    if (seed) config.seed = *seed;
    if (!controller.empty()) {
      apply_controller(controller, config);
    } else if (config.controller == sim::ControllerKind::kLearned) {
      throw UsageError("config " + config_file + " names the learned policy " + config.policy_hash +
                       ": pass --controller learned=FILE with that policy");
    }
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Failure("run dir " + run_dir + ": " + ec.message());
    // Absolute, so that --resume from another directory finds the same tables; made before any
    // file is, so that a path it cannot keep leaves the directory as it was.
    const std::string validation_text =
        validate_seeds.empty() ? "" : validation_settings_text(validate_seeds, fs::absolute(ground_truth).string()) + "\n";
    lock_for_new_run(lock, dir, "train", [&] { refuse_a_run_in(dir); });
    // config.json first: it is what marks the directory as a run's, so a start cut short at any
    // later file can be started again (refuse_a_run_in).
    write_or_fail(dir / "config.json", gan::config_to_json(config));
    if (config.controller == sim::ControllerKind::kLearned) {
      save_run_policy(dir);
    } else {
      fs::remove(dir / kRunControllerFile);
    }
    write_or_fail(dir / "metrics.csv", gan::metrics_csv_header());
    fs::remove(dir / "validation.json");
    fs::remove(dir / "best.bin");
    if (!validate_seeds.empty()) {
      write_or_fail(dir / "validation.json", validation_text);
      write_or_fail(dir / "validation.csv", "iteration,validation_score\n");
    }
    return std::make_unique<gan::Trainer>(config);
  }

  std::unique_ptr<gan::Trainer> resume_run(const fs::path& dir) {
    if (preset_option->count() > 0 || !config_file.empty() || crowding || iterations || seed || !validate_seeds.empty() ||
        !ground_truth.empty() || !controller.empty())
      throw UsageError("--resume continues with the run's own settings: drop --preset, --config, --crowding, --iterations, "
                       "--seed, --validate-seeds, --ground-truth and --controller");
    if (fs::is_directory(dir)) lock = lock_run_dir(dir, "train --resume");  // else load_trainer names what is missing
    auto trainer = load_trainer(run_dir);
    remove_interrupted_writes(dir);
    // Keep the metrics of the iterations the checkpoint holds; later rows are redone.
    const std::string metrics_path = (dir / "metrics.csv").string();
    std::string kept = gan::metrics_csv_header();
    for (const std::string& row : metrics_rows_for_resume(metrics_path, trainer->iteration())) kept += row;
    write_or_fail(metrics_path, kept);
    if (fs::exists(dir / "validation.json")) {
      const std::string path = (dir / "validation.json").string();
      const json v = json::parse(read_or_fail(path, "validation settings"), nullptr, false);
      if (!v.is_object() || !v.contains("seeds") || !v["seeds"].is_string() || !v.contains("ground_truth") || !v["ground_truth"].is_string())
        throw Failure("validation settings " + path + ": expected {\"seeds\": \"...\", \"ground_truth\": \"...\"}");
      validate_seeds = v["seeds"].get<std::string>();
      ground_truth = v["ground_truth"].get<std::string>();
    }
    return trainer;
  }

  // The validation terrains and tables, and the scores of the checkpoints so far (a resumed run
  // keeps those up to its checkpoint; later ones are redone, bit for bit).
  // SIGINT between two tables ends the run there (each table is minutes of simulation).
  Validation load_validation(const fs::path& dir, const gan::TrainConfig& config, sim::Evaluator& pool, int iteration,
                             const std::atomic<bool>& stop) {
    Validation v;
    v.seeds_text = validate_seeds;
    v.seeds = parse_seed_range(validate_seeds, "--validate-seeds");
    for (std::uint64_t s : v.seeds) {
      if (stop)
        throw Failure("interrupted with " + std::to_string(v.tables.size()) + " of " + std::to_string(v.seeds.size()) +
                      " validation tables in " + ground_truth + "; " +
                      (resume ? "continue with --resume" : "run the same command again to continue (no iteration was run)"));
      v.terrains.push_back(terrain_from_seed(s));
      v.tables.push_back(exhaustive_table(ground_truth, s, config, v.terrains.back(), [&]() -> sim::Evaluator& { return pool; }));
    }
    const std::string path = (dir / "validation.csv").string();
    std::string kept = "iteration,validation_score\n";
    for (const std::string& row : iteration_rows_up_to(path, iteration)) {
      kept += row;
      const int it = std::atoi(row.c_str());
      const double r = std::atof(row.c_str() + row.find(',') + 1);
      if (r > v.best_ratio) v.best_ratio = r, v.best_iteration = it;
      v.last_iteration = it;
    }
    write_or_fail(path, kept);
    return v;
  }

  void run() {
    // First: a signal from the moment the run dir exists is a stop, never a kill mid-setup. Before
    // the evaluator too: under MPI it installs its own SIGTERM handler, which must win.
    const std::atomic<bool>& stop = stop_on_signals();
    const fs::path dir(run_dir);
    if (!resume && validate_seeds.empty() != ground_truth.empty())
      throw UsageError("--validate-seeds and --ground-truth go together");
    if (!resume && !validate_seeds.empty()) parse_seed_range(validate_seeds, "--validate-seeds");  // before the run dir exists
    auto trainer = resume ? resume_run(dir) : start_fresh(dir);
    const gan::TrainConfig& config = trainer->config();
    const std::string checkpoint_path = (dir / "checkpoint.bin").string();
    auto evaluator = make_evaluator(config.sim_config(), threads);
    std::optional<Validation> validation;
    if (!validate_seeds.empty()) validation = load_validation(dir, config, *evaluator, trainer->iteration(), stop);
    int saved = trainer->iteration();  // the iteration the checkpoint on disk holds
    auto checkpoint = [&] {
      const std::string bytes = trainer->save_checkpoint();
      const int it = trainer->iteration();
      // Validation only where an uninterrupted run validates: a checkpoint made on SIGINT between
      // two of them must not add a score (and maybe a best.bin) the straight run never has.
      const bool on_grid = it % config.checkpoint_every == 0 || trainer->finished();
      if (validation && on_grid && it > validation->last_iteration) {
        // best.bin before checkpoint.bin: a run killed between the two redoes this iteration
        // and writes the same best.bin again.
        const double r = validation->score(trainer->generator());
        append_or_fail(dir / "validation.csv", std::to_string(it) + "," + format_ratio(r) + "\n");
        validation->last_iteration = it;
        if (r > validation->best_ratio) {
          write_or_fail(dir / "best.bin", bytes);
          validation->best_ratio = r;
          validation->best_iteration = it;
        }
      }
      // The rows appended so far reach the disk before the checkpoint that counts them.
      for (const char* log : {"metrics.csv", "validation.csv"}) {
        std::string err;
        if (fs::exists(dir / log) && !sync_file((dir / log).string(), &err)) throw Failure(err);
      }
      write_or_fail(checkpoint_path, bytes);
      saved = it;
    };
    if (!resume) checkpoint();  // iteration 0, so --resume works from the first moment

    std::ofstream metrics(dir / "metrics.csv", std::ios::app);
    if (!metrics) throw Failure("metrics " + (dir / "metrics.csv").string() + ": cannot open for appending");
    const int start = trainer->iteration();
    auto run_iterations = [&] {
      Progress progress("train");
      trainer->run(*evaluator, stop, [&](const gan::IterationMetrics& m) {
        metrics << gan::metrics_csv_row(m) << std::flush;
        if (!metrics) throw Failure("metrics " + (dir / "metrics.csv").string() + ": cannot append");
        if (m.iteration % config.checkpoint_every == 0 || m.iteration == config.iterations) checkpoint();
        progress.update(static_cast<std::size_t>(m.iteration - start), static_cast<std::size_t>(config.iterations - start));
      });
    };
    // The state in memory is mid-iteration; the checkpoint on disk is the one to continue from.
    const auto resumable = [&](const char* what) {
      return std::string(what) + "; " + checkpoint_path + " holds iteration " + std::to_string(saved) + ": continue with --resume";
    };
    try {
      run_iterations();
    } catch (const sim::WorkerFailure& e) {
      throw Failure(resumable(e.what()));
#ifdef ROBOGAN_HAVE_MPI
    } catch (const sim::RankFailure& e) {
      throw sim::RankFailure(resumable(e.what()) + ", with any number of ranks");
#endif
    }
    checkpoint();
    const bool stopped = !trainer->finished();
    if (as_json) {
      std::cout << json_text(json{{"run_dir", run_dir},
                        {"iterations", trainer->iteration()},
                        {"finished", !stopped},
                        {"evaluations", trainer->total_evaluations()},
                        {"cache_hits", trainer->total_cache_hits()},
                        {"wall_s", trainer->wall_s()},
                        {"generated_mean_j_m", trainer->last_generated_mean_j()},
                        {"state_digest", trainer->state_digest()},
                        // null until a checkpoint has been validated (best.bin exists; iteration 0 never is)
                        {"best_iteration", validation && validation->best_iteration > 0 ? json(validation->best_iteration) : json()},
                        {"best_validation_ratio", validation && validation->best_iteration > 0 ? json(validation->best_ratio) : json()}})
                << "\n";
    } else if (!stopped) {
      std::printf("trained %d iterations in %.0f s: %lld evaluations, %lld cache hits; run dir %s\n", trainer->iteration(),
                  trainer->wall_s(), trainer->total_evaluations(), trainer->total_cache_hits(), run_dir.c_str());
      if (validation)
        std::printf("best on validation terrains %s: iteration %d, ratio %.3f (best.bin)\n", validation->seeds_text.c_str(),
                    validation->best_iteration, validation->best_ratio);
    }
    if (stopped)
      throw Failure("interrupted after iteration " + std::to_string(trainer->iteration()) + "; checkpoint saved, continue with --resume");
  }
};

// ---- export -----------------------------------------------------------------------------
constexpr const char* kBestHelp = "use best.bin, the checkpoint that scored best on train's --validate-seeds, not the last";
const char* checkpoint_file(bool best) { return best ? "best.bin" : "checkpoint.bin"; }

// The generator of a model file as the writer's weights: what export --model re-exports with a
// new performance head. `m` has passed the runtime's loader.
GeneratorWeights generator_of(const runtime::Model& m) {
  namespace fm = robogan::model;
  const fm::Model& f = *m.flatbuffer();
  auto floats = [](const flatbuffers::Vector<float>* v) { return std::vector<float>(v->begin(), v->end()); };
  auto dense = [&](const fm::Dense* d) {
    return DenseWeights{d->in_features(), d->out_features(), d->relu(), floats(d->weight()), floats(d->bias())};
  };
  GeneratorWeights w;
  w.height_map.input_scale_per_m = f.height_map()->input_scale_per_m();
  for (const fm::Conv2d* c : *f.convs())
    w.convs.push_back(ConvWeights{c->in_channels(), c->out_channels(), c->kernel(), c->stride(), c->relu(), floats(c->weight()),
                                  floats(c->bias())});
  w.encoder_dense = dense(f.encoder_dense());
  w.feature_dim = f.feature_dim();
  w.latent_dim = f.latent_dim();
  w.inventory_dim = f.inventory_dim();
  for (const fm::Dense* d : *f.mlp()) w.mlp.push_back(dense(d));
  if (const fm::TrainingInfo* t = f.training()) {
    auto str = [](const flatbuffers::String* x) { return x ? x->str() : std::string(); };
    w.training = TrainingRecord{t->seed(), str(t->preset()), str(t->config_json()), t->iterations(), t->evaluations(),
                                t->cache_hits(), t->wall_s(), t->final_mean_j_m(), t->crowding(), str(t->j_identity())};
  }
  return w;
}

struct ExportCmd {
  std::string run_dir, out, head_file, model_file;
  float prior_weight_m = gan::kDefaultPriorWeight_m;
  bool as_json = false, best = false;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("export", "Freeze the run's generator (batch norm folded) into a model file for the field runtime.");
    auto* run_opt = c->add_option("--run-dir", run_dir, "training run (its checkpoint)");
    auto* model_opt = c->add_option("--model", model_file, "instead of a run: a model file whose generator is kept and whose "
                                                           "performance head --head replaces (or adds)")
                          ->excludes(run_opt);
    c->add_option("--out", out, "model file to write (.rgm); replaced atomically")->required();
    c->add_flag("--best", best, kBestHelp)->excludes(model_opt);
    auto* head_opt = c->add_option("--head", head_file, "also ship this performance head (from head-train; the same J as the "
                                                        "run's) to rank the designs of a query");
    c->add_option("--head-prior-weight", prior_weight_m,
                  "with --head: rank by predicted J + this x log of the generator's per-port probability (m per nat; 0: "
                  "predicted J alone)")
        ->check(CLI::Range(0.0, 100.0))
        ->capture_default_str()
        ->needs(head_opt);
    c->add_flag("--json", as_json, "machine-readable output");
    c->callback([this] { run(); });
  }

  void run() {
    if (run_dir.empty() && model_file.empty()) throw UsageError("export: one of --run-dir DIR or --model FILE is required");
    if (!model_file.empty() && head_file.empty()) throw UsageError("export --model: --head FILE is required (the head to put in)");
    std::unique_ptr<gan::Trainer> trainer;
    GeneratorWeights weights;
    int iteration = 0;
    if (!model_file.empty()) {
      std::unique_ptr<experiments::GeneratorProposer> source;
      const std::string bytes = read_or_fail(model_file, "model");
      try {
        source = std::make_unique<experiments::GeneratorProposer>(bytes, 1);
      } catch (const std::exception& e) {
        throw Failure("export: model " + model_file + ": " + e.what());
      }
      weights = generator_of(source->model());
      iteration = weights.training.iterations;
    } else {
      trainer = load_trainer(run_dir, checkpoint_file(best));
      weights = gan::export_weights(*trainer);
      iteration = trainer->iteration();
    }
    if (!head_file.empty()) {
      std::string head_identity;
      gan::PerformanceHead head;
      const std::string head_bytes = read_or_fail(head_file, "head");
      try {
        head = gan::parse_head_file(head_bytes, head_file, &head_identity);
      } catch (const std::runtime_error& e) {
        throw Failure(std::string("export: ") + e.what());
      }
      if (head_identity != weights.training.j_identity) {
        throw Failure("export: " + head_file + " predicts J of \"" + head_identity + "\", the run was trained on \"" +
                      weights.training.j_identity + "\"");
      }
      // Both trunks read the one height map of the model file, at its input scale.
      if (static_cast<float>(head.config.net.input_scale_per_m) != weights.height_map.input_scale_per_m) {
        throw Failure("export: " + head_file + " scales heights by " + std::to_string(head.config.net.input_scale_per_m) +
                      " per m, the generator by " + std::to_string(weights.height_map.input_scale_per_m));
      }
      weights.head = gan::head_weights(head);
      weights.head->prior_weight_m = prior_weight_m;
    }
    const std::string bytes = model_file_bytes(weights);
    // The runtime's own loader is the check: nothing it would refuse gets written.
    std::unique_ptr<experiments::GeneratorProposer> loaded;
    try {
      loaded = std::make_unique<experiments::GeneratorProposer>(bytes, 1);
    } catch (const std::exception& e) {
      throw Failure(std::string("export: ") + e.what());
    }
    const runtime::Model& model = loaded->model();
    write_or_fail(out, bytes);
    char crc[9];
    std::snprintf(crc, sizeof crc, "%08x", model.crc32());
    if (as_json) {
      std::cout << json_text(json{{"file", out}, {"bytes", bytes.size()}, {"crc32", crc}, {"parameters", model.parameter_count()},
                        {"iteration", iteration}}) << "\n";
    } else {
      std::printf("wrote %s: %zu bytes, %zu parameters, crc32 %s, generator of iteration %d\n", out.c_str(), bytes.size(),
                  model.parameter_count(), crc, iteration);
    }
  }
};

// ---- quality ----------------------------------------------------------------------------
struct QualityCmd {
  std::string run_dir, model_file, limits, terrain_seeds = "1001-1020", ground_truth, policy_file;
  experiments::QualitySettings settings;
  int threads = 0, inventories = 8, hedge = 0;
  double min_ratio = 0;
  bool as_json = false, best = false;
  CLI::Option* top_option = nullptr;
  CLI::Option* inventories_option = nullptr;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("quality", "A trained generator on unseen terrains: its top designs against random designs and, "
                                            "with --ground-truth, against each terrain's exhaustive optimum.");
    auto* run_opt = c->add_option("--run-dir", run_dir, "training run (its checkpoint)");
    auto* model_opt = c->add_option("--model", model_file, "with --limits: a model file (.rgm) instead of a run")->excludes(run_opt);
    c->add_option("--policy", policy_file,
                  "with --model of a generator trained with a learned controller: its policy file, for the tables' J "
                  "(default: the shipped controller.rgc; a run dir keeps its own)");
    c->add_option("--limits", limits,
                  "emergency answers: \"random\" (per terrain, all available plus --inventories drawn of each kind: a type "
                  "missing, one short, two short, a random kit) or a FILE of limits, one per line (--max syntax)");
    c->add_option("--hedge", hedge,
                  "with --limits: the last N (0-3) of the proposed designs do without the module type the ones above rely on "
                  "most (README, Hedged answers)")
        ->check(CLI::Range(0, kMaxHedge));
    inventories_option = c->add_option("--inventories", inventories, "with --limits random: limited inventories per terrain")
                             ->check(CLI::Range(1, 1000));
    c->add_option("--terrain-seeds", terrain_seeds, "evaluation terrains, e.g. 1001-1020 (training never uses seeds below 2^63)");
    c->add_option("--ground-truth", ground_truth, "directory of exhaustive tables; missing ones are computed and written there");
    top_option = c->add_option("--top", settings.top, "distinct designs proposed per terrain, by probability mass (with --limits: "
                                                      "feasible designs per query, default 5)")->check(CLI::Range(1, 4096));
    c->add_option("--samples", settings.samples, "latent samples for the probability mass")->check(CLI::Range(1, 100000));
    c->add_option("--sampled", settings.sampled, "designs sampled per terrain for the mean-J comparison")->check(CLI::Range(1, 100000));
    c->add_option("--seed", settings.seed, "seed of the latent samples and random designs");
    c->add_option("--threads", threads, "simulation worker processes")->check(CLI::Range(1, 256));
    add_mpi_options(c);
    c->add_option("--min-ratio", min_ratio, "fail unless the mean of best-of-top / optimum reaches this")->check(CLI::Range(0.0, 1.0));
    c->add_option("--near", settings.near_m,
                  "distinct near-optimal designs: within this many metres of the optimum (the CEC 2013 niching benchmark's accuracy)")
        ->check(CLI::Range(0.0, 1000.0));
    c->add_flag("--best", best, kBestHelp)->excludes(model_opt);
    c->add_flag("--json", as_json, "machine-readable output");
    c->callback([this] { run(); });
  }

  void run() {
    const std::vector<std::uint64_t> seeds = parse_seed_range(terrain_seeds, "--terrain-seeds");
    if (run_dir.empty() && model_file.empty()) throw UsageError("quality: --run-dir (or, with --limits, --model) is required");
    if (hedge > 0 && limits.empty()) throw UsageError("--hedge needs --limits (the answers through the runtime)");
    if (inventories_option->count() > 0 && limits != "random") throw UsageError("--inventories goes with --limits random");
    if (!policy_file.empty() && model_file.empty()) throw UsageError("--policy goes with --model (a run dir keeps its own policy)");
    if (min_ratio > 0 && ground_truth.empty()) throw UsageError("--min-ratio needs --ground-truth");
    if (!limits.empty()) return run_limits(seeds);
    if (!model_file.empty()) throw UsageError("--model needs --limits");
    auto trainer = load_trainer(run_dir, checkpoint_file(best));
    auto evaluator = make_evaluator(trainer->config().sim_config(), threads);
    json summary;
    {
      Progress progress("quality");
      summary = experiments::quality(*trainer, seeds, ground_truth, *evaluator, settings,
                                     [&](std::size_t done, std::size_t total) { progress.update(done, total); });
    }
    summary["run_dir"] = run_dir;
    const double mean_ratio = summary.value("mean_ratio", 0.0);
    if (as_json) {
      std::cout << json_text(summary) << "\n";
    } else {
      std::printf("%-8s %9s %9s %7s %9s %6s %6s  %s\n", "terrain", "optimum", "model", "ratio", "random10", "near", "true", "best proposal");
      // Without --ground-truth there is no optimum: its columns show "-".
      const auto cell = [](const json& r, const char* key, const char* format) {
        char text[32] = "-";
        if (r.contains(key)) std::snprintf(text, sizeof text, format, r[key].get<double>());
        return std::string(text);
      };
      for (const auto& r : summary["per_terrain"]) {
        std::printf("%-8llu %9s %9.3f %7s %9.3f %6s %6s  %s\n", static_cast<unsigned long long>(r["terrain_seed"].get<std::uint64_t>()),
                    cell(r, "optimum_m", "%.3f").c_str(), r["model_best_of_top_m"].get<double>(), cell(r, "ratio", "%.3f").c_str(),
                    r["random_best_of_10_m"].get<double>(), cell(r, "model_near_optimal", "%.0f").c_str(),
                    cell(r, "true_near_optimal", "%.0f").c_str(), r["top_designs"][0]["design"].get<std::string>().c_str());
      }
      std::printf("mean: model best of top %d %.3f m, random best of 10 %.3f m", settings.top,
                  summary["mean_model_best_of_top_m"].get<double>(), summary["mean_random_best_of_10_m"].get<double>());
      if (!ground_truth.empty()) std::printf(", optimum %.3f m, ratio %.3f", summary["mean_optimum_m"].get<double>(), mean_ratio);
      std::printf("\nmean J of sampled designs: trained %.3f m, untrained %.3f m, random %.3f m\n", summary["mean_j_trained_m"].get<double>(),
                  summary["mean_j_untrained_m"].get<double>(), summary["mean_j_random_m"].get<double>());
    }
    if (min_ratio > 0 && mean_ratio < min_ratio)
      throw Failure("quality: mean ratio to the optimum " + std::to_string(mean_ratio) + " is below " + std::to_string(min_ratio));
  }

  static std::vector<ModuleLimits> limits_list(const std::string& path) {
    try {
      return experiments::parse_limits_list(read_or_fail(path, "limits file"), path);
    } catch (const std::invalid_argument& e) {
      throw Failure(e.what());
    }
  }

  // The answers under limits come from the model file through the runtime, as in the field.
  void run_limits(const std::vector<std::uint64_t>& seeds) {
    if (ground_truth.empty()) throw UsageError("--limits needs --ground-truth (the constrained optimum comes from the tables)");
    const std::vector<experiments::EmergencyQuery> queries =
        limits == "random" ? experiments::random_emergency_queries(seeds, inventories, settings.seed)
                           : experiments::listed_emergency_queries(seeds, limits_list(limits));
    gan::TrainConfig config;  // its J is the tables' J: the model's training J, as --run-dir takes it
    std::unique_ptr<experiments::GeneratorProposer> model;
    if (!model_file.empty()) {
      const std::string bytes = read_or_fail(model_file, "model");
      try {
        model = std::make_unique<experiments::GeneratorProposer>(bytes, settings.samples);
      } catch (const std::runtime_error& e) {
        throw Failure("model " + model_file + ": " + e.what());
      }
      const auto* t = model->model().flatbuffer()->training();
      if (t != nullptr && t->config_json() != nullptr) gan::apply_config_json(t->config_json()->str(), model_file, config);
      if (!policy_file.empty() && config.controller != sim::ControllerKind::kLearned)
        throw UsageError("--policy " + policy_file + ": model " + model_file + " was trained with the " +
                         sim::controller_name(config.controller) + " controller, which takes no policy file");
      load_controller_of(config, policy_file, "model " + model_file);
    } else {
      auto trainer = load_trainer(run_dir, checkpoint_file(best));
      config = trainer->config();
      model = std::make_unique<experiments::GeneratorProposer>(gan::export_weights(*trainer), settings.samples);
    }
    // A model records the J it was trained and chosen with: tables of another J do not score it.
    if (!model_file.empty()) {
      const auto* t = model->model().flatbuffer()->training();
      const std::string here = sim::j_identity(config.sim_config());
      if (t != nullptr && t->j_identity() != nullptr && t->j_identity()->str() != here)
        throw Failure("model " + model_file + ": trained with J \"" + t->j_identity()->str() + "\"; this build's J is \"" + here + "\"");
    }
    experiments::EmergencySettings es;
    es.top = top_option->count() > 0 ? settings.top : 5;
    if (hedge >= es.top) throw UsageError("--hedge " + std::to_string(hedge) + ": must be less than --top (" + std::to_string(es.top) + ")");
    std::unique_ptr<sim::CachedEvaluator> evaluator;
    std::vector<std::vector<double>> tables;
    for (std::uint64_t seed : seeds)
      tables.push_back(exhaustive_table(ground_truth, seed, config, terrain_from_seed(seed), [&]() -> sim::Evaluator& {
        if (!evaluator) evaluator = make_evaluator(config.sim_config(), threads);
        return *evaluator;
      }));
    es.seed = settings.seed;
    es.hedge = hedge;
    json summary = experiments::emergency_quality(*model, seeds, tables, queries, es);
    summary["model"] = model_file.empty() ? run_dir : model_file;
    summary["inventory_conditioned"] = model->model().inventory_dim() > 0;
    // --min-ratio checks the limited queries' mean, or every query's when none is limited.
    double mean = 0;
    if (!summary["limited"]["model"].is_null()) {
      mean = summary["limited"]["model"]["mean"].get<double>();
    } else {
      for (const json& q : summary["queries"]) mean += q["model_ratio"].get<double>();
      mean /= static_cast<double>(std::max<std::size_t>(1, summary["queries"].size()));
    }
    if (as_json) {
      std::cout << json_text(summary) << "\n";
    } else {
      std::printf("best of the top %d feasible designs over the constrained optimum (%zu queries on %zu terrains)\n", es.top,
                  queries.size(), seeds.size());
      std::printf("%-12s %7s  %-13s %-13s %-13s\n", "inventory", "queries", "model", "fill-plenty", "drop-missing");
      std::printf("%-12s %7s  %6s %6s %6s %6s %6s %6s\n", "", "", "mean", "worst", "mean", "worst", "mean", "worst");
      auto row = [](const std::string& name, const json& k) {
        if (k["model"].is_null()) return;
        std::printf("%-12s %7d", name.c_str(), k["model"]["queries"].get<int>());
        for (const char* who : {"model", "fill_most_plentiful", "drop_missing"})
          std::printf("  %6.3f %6.3f", k[who]["mean"].get<double>(), k[who]["worst_tenth_mean"].get<double>());
        std::printf("\n");
      };
      for (const auto& [name, k] : summary["by_kind"].items()) row(name, k);
      row("all limited", summary["limited"]);
      std::printf("(worst: the mean of the worst tenth of queries)\n");
    }
    if (min_ratio > 0 && mean < min_ratio)
      throw Failure("quality: mean ratio to the constrained optimum " + std::to_string(mean) + " is below " + std::to_string(min_ratio));
  }
};

}  // namespace

void add_training_commands(CLI::App& app) {
  static TrainCmd train;
  static QualityCmd quality;
  static ExportCmd exporter;
  train.add(app);
  exporter.add(app);
  quality.add(app);
}

}  // namespace robogan::cli
