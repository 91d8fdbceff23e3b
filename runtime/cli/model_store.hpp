// Model files for the terminal: reading one into an aligned buffer and checking it, choosing
// the model of a command (--model FILE | --model-dir DIR | the newest installed in the model
// directory | the shipped default.rgm), and the install directory (model-NNNNNN.rgm, newest =
// highest number; install keeps the previous one so a start-up can fall back when the newest
// is corrupt).
//
// Nothing here knows the source tree: the model directory is $ROBOGAN_MODEL_DIR, else the
// system's (ROBOGAN_SYSTEM_MODEL_DIR, /var/lib/robogan/models), and the shipped model lies at
// ROBOGAN_DATA_FROM_BIN (../share/robogan) from the directory of the running program.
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

// Installed models in dir, newest first (none for a missing dir). A dir that exists but cannot
// be listed sets *unreadable to "DIR: cannot list the installed models: REASON".
std::vector<std::string> installed_models(const std::string& dir, std::string* unreadable);

// Verifies `file`, writes it atomically as the next model-NNNNNN.rgm in dir (created 0755 when
// missing), and removes all but it and the newest valid one before it, the fallback. The same
// bytes as the newest installed model install nothing (already set): a retried install keeps
// the real fallback.
struct Installed {
  std::string path;
  std::string previous;  // the fallback kept, "" when dir held no valid model
  bool already = false;
};
Installed install_model(const std::string& file, const std::string& dir);

// --model FILE | --model-dir DIR, else the newest valid model of default_model_dir(), else the
// shipped model.
struct ModelChoice {
  std::string file;
  std::string dir;
  void add_to(CLI::App* cmd);
  // The chosen model, loaded; from a directory the newest valid one, warning on stderr for
  // each newer one that is corrupt. Throws Failure when there is none.
  std::unique_ptr<LoadedModel> load() const;
};

// $ROBOGAN_MODEL_DIR when set and not empty, else the system model directory.
std::string default_model_dir();
// The model shipped with this program: <its directory>/ROBOGAN_DATA_FROM_BIN/default.rgm
// (empty when the program's own path cannot be read).
std::string shipped_model_path();

}  // namespace robogan::cli
