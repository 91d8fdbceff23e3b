// robogan model info FILE | verify FILE | install FILE --dir DIR
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "model_store.hpp"
#include "robogan/robogan_model_generated.h"

namespace robogan::cli {

namespace {

using nlohmann::json;

std::string layer_text(const runtime::DenseLayer& d) {
  return std::to_string(d.in_features) + "->" + std::to_string(d.out_features) + (d.relu ? " relu" : "");
}

json model_json(const LoadedModel& lm) {
  const runtime::Model& m = lm.model;
  json convs = json::array();
  for (int i = 0; i < m.conv_count(); ++i) {
    const runtime::ConvLayer& c = m.conv(i);
    convs.push_back({{"in_channels", c.in_channels}, {"out_channels", c.out_channels}, {"kernel", c.kernel},
                     {"stride", c.stride}, {"relu", c.relu}, {"out_h", c.out_h}, {"out_w", c.out_w}});
  }
  json mlp = json::array();
  for (int i = 0; i < m.mlp_count(); ++i)
    mlp.push_back({{"in_features", m.mlp(i).in_features}, {"out_features", m.mlp(i).out_features}, {"relu", m.mlp(i).relu}});
  char crc[9];
  std::snprintf(crc, sizeof crc, "%08x", m.crc32());
  json j{{"file", lm.path},
         {"bytes", m.file_bytes()},
         {"crc32", crc},
         {"schema_version", m.schema_version()},
         {"terrain_version", m.flatbuffer()->terrain_version()},
         {"height_map", {{"cells_x", m.cells_x()}, {"cells_y", m.cells_y()}, {"input_scale_per_m", m.input_scale_per_m()}}},
         {"convs", convs},
         {"encoder", {{"in_features", m.encoder().in_features}, {"out_features", m.encoder().out_features}}},
         {"feature_dim", m.feature_dim()},
         {"latent_dim", m.latent_dim()},
         {"inventory_dim", m.inventory_dim()},
         {"mlp", mlp},
         {"performance_head", m.has_head() ? json{{"feature_dim", m.head_encoder().out_features},
                                                  {"hidden", m.head_hidden().out_features},
                                                  {"convs", m.head_conv_count()},
                                                  {"prior_weight_m", m.head_prior_weight_m()}}
                                           : json(nullptr)},
         {"parameters", m.parameter_count()},
         {"arena_bytes_64_samples", m.arena_bytes(64)}};
  if (const auto* t = m.flatbuffer()->training()) {
    j["training"] = {{"seed", t->seed()},
                     {"preset", t->preset() ? t->preset()->str() : ""},
                     {"iterations", t->iterations()},
                     {"evaluations", t->evaluations()},
                     {"cache_hits", t->cache_hits()},
                     {"wall_s", t->wall_s()},
                     {"final_mean_j_m", t->final_mean_j_m()},
                     {"crowding", t->crowding()},
                     {"j_identity", t->j_identity() ? t->j_identity()->str() : ""},
                     {"config_json", t->config_json() ? t->config_json()->str() : ""}};
  }
  return j;
}

void print_info(const LoadedModel& lm) {
  const runtime::Model& m = lm.model;
  std::printf("%s: robogan model, %zu bytes, CRC32 %08x, schema version %u\n", lm.path.c_str(), m.file_bytes(), m.crc32(),
              m.schema_version());
  std::printf("  terrains      version %u\n", m.flatbuffer()->terrain_version());
  std::printf("  height map    %d x %d cells, input scale %g per m\n", m.cells_x(), m.cells_y(),
              static_cast<double>(m.input_scale_per_m()));
  for (int i = 0; i < m.conv_count(); ++i) {
    const runtime::ConvLayer& c = m.conv(i);
    std::printf("  conv %d        %d->%d channels, %dx%d stride %d%s, %dx%d -> %dx%d\n", i, c.in_channels, c.out_channels,
                c.kernel, c.kernel, c.stride, c.relu ? " relu" : "", c.in_w, c.in_h, c.out_w, c.out_h);
  }
  std::printf("  encoder       %s (feature %d)\n", layer_text(m.encoder()).c_str(), m.feature_dim());
  std::printf("  latent        %d\n", m.latent_dim());
  std::printf("  inventory     %s\n", m.inventory_dim() > 0 ? "3 inputs: the answer is conditioned on the module limits"
                                                             : "none: limits only filter the answer (the paper's generator)");
  for (int i = 0; i < m.mlp_count(); ++i) std::printf("  generator %d   %s\n", i, layer_text(m.mlp(i)).c_str());
  if (m.has_head()) {
    for (int i = 0; i < m.head_conv_count(); ++i) {
      const runtime::ConvLayer& c = m.head_conv(i);
      std::printf("  head conv %d   %d->%d channels, %dx%d stride %d%s\n", i, c.in_channels, c.out_channels, c.kernel, c.kernel,
                  c.stride, c.relu ? " relu" : "");
    }
    std::printf("  head          encoder %s, hidden %s, output %s: predicted J ranks the designs within the limits\n",
                layer_text(m.head_encoder()).c_str(), layer_text(m.head_hidden()).c_str(), layer_text(m.head_output()).c_str());
    std::printf("  head prior    %g m per nat of the generator's per-port probability\n", static_cast<double>(m.head_prior_weight_m()));
  } else {
    std::printf("  head          none: designs are ranked by probability\n");
  }
  std::printf("  parameters    %zu\n  arena         %zu bytes for 64 latent samples\n", m.parameter_count(), m.arena_bytes(64));
  if (const auto* t = m.flatbuffer()->training()) {
    std::printf("  training      seed %llu, preset \"%s\", %d iterations, %lld evaluations (%lld cache hits), %.0f s\n",
                static_cast<unsigned long long>(t->seed()), t->preset() ? t->preset()->c_str() : "", t->iterations(),
                static_cast<long long>(t->evaluations()), static_cast<long long>(t->cache_hits()), t->wall_s());
    std::printf("  final mean J  %.3f m%s\n", t->final_mean_j_m(), t->crowding() ? " (crowding)" : "");
    if (t->j_identity()) std::printf("  J             %s\n", t->j_identity()->c_str());
  }
}

struct ModelCmds {
  std::string info_file, verify_file, install_file, install_dir;
  bool info_json = false, verify_json = false, install_json = false;
};

}  // namespace

void register_model_commands(CLI::App& app) {
  auto s = std::make_shared<ModelCmds>();
  auto* model = app.add_subcommand("model", "Inspect, verify and install model files.");
  model->require_subcommand(1);

  auto* info = model->add_subcommand("info", "Architecture, sizes and training record of a model file.");
  info->add_option("FILE", s->info_file, "model file (.rgm)")->required();
  info->add_flag("--json", s->info_json, "print JSON");
  info->callback([s] {
    const auto m = read_model(s->info_file);
    if (m->status != runtime::Status::kOk) throw Failure(m->error);
    if (s->info_json) std::cout << json_text(model_json(*m)) << "\n";
    else print_info(*m);
  });

  auto* verify = model->add_subcommand("verify", "Check a model file completely; exit 0 only when it is valid.");
  verify->add_option("FILE", s->verify_file, "model file (.rgm)")->required();
  verify->add_flag("--json", s->verify_json, "print JSON {file, valid, status, detail}");
  verify->callback([s] {
    const auto m = read_model(s->verify_file);
    const bool ok = m->status == runtime::Status::kOk;
    if (s->verify_json) {
      std::cout << json_text(json{{"file", m->path}, {"valid", ok}, {"status", runtime::status_name(m->status)},
                        {"detail", ok ? "" : m->error}})
                << "\n";
    } else if (ok) {
      std::printf("%s: valid (%zu bytes, CRC32 %08x, schema version %u)\n", m->path.c_str(), m->size, m->model.crc32(),
                  m->model.schema_version());
    }
    if (!ok) throw Failure(m->error);
  });

  auto* install = model->add_subcommand(
      "install", "Verify a model file and install it as the newest model of DIR, by default the model directory that `robogan design` reads first (atomic write; the previous one is kept).");
  install->add_option("FILE", s->install_file, "model file (.rgm)")->required();
  install->add_option("--dir", s->install_dir, "model directory, as given to --model-dir (default: " + default_model_dir() + ")");
  install->add_flag("--json", s->install_json, "print JSON {installed, previous, already_installed}");
  install->callback([s] {
    if (s->install_dir.empty()) s->install_dir = default_model_dir();
    const Installed done = install_model(s->install_file, s->install_dir);
    if (s->install_json) {
      std::cout << json_text(json{{"installed", done.path},
                        {"previous", done.previous.empty() ? json() : json(done.previous)},
                        {"already_installed", done.already}})
                << "\n";
    } else {
      std::printf("%s %s%s%s\n", done.already ? "already installed as" : "installed", done.path.c_str(),
                  done.previous.empty() ? "" : "; previous kept: ", done.previous.c_str());
    }
  });
}

}  // namespace robogan::cli
