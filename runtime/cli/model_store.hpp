// Model files for the terminal: reading one into an aligned buffer and checking it, choosing
// the model of a command (--model FILE | --model-dir DIR | the shipped models/default.rgm),
// and the install directory (model-NNNNNN.rgm, newest = highest number; install keeps the
// previous one so a start-up can fall back when the newest is corrupt).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "robogan/runtime/model.hpp"

namespace robogan::cli {

// A model file's bytes, 16-byte aligned, and the Model that views them (not movable: the
// Model points into the buffer).
struct LoadedModel {
  std::string path;
  std::unique_ptr<std::uint8_t[]> storage;
  std::uint8_t* bytes = nullptr;
  std::size_t size = 0;
  runtime::Model model;
  runtime::Status status = runtime::Status::kModelNotLoaded;
  // "PATH: problem (detail)" when status is not ok.
  std::string error;
};

// Reads and checks; never throws for a bad model (see status and error).
std::unique_ptr<LoadedModel> read_model(const std::string& path);

// Installed models in dir, newest first.
std::vector<std::string> installed_models(const std::string& dir);

// Verifies `file`, writes it atomically as the next model-NNNNNN.rgm in dir (created when
// missing), and removes all but it and the previous one. Returns the new path.
std::string install_model(const std::string& file, const std::string& dir);

// --model FILE | --model-dir DIR, else the shipped default model.
struct ModelChoice {
  std::string file;
  std::string dir;
  void add_to(CLI::App* cmd);
  // The chosen model, loaded; with --model-dir the newest valid one, warning on stderr for
  // each newer one that is corrupt. Throws Failure when there is none.
  std::unique_ptr<LoadedModel> load() const;
};

std::string default_model_path();

}  // namespace robogan::cli
