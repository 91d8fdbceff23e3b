// The `robogan` terminal's command groups. Each group is one .cpp file exposing a registration
// function that adds its subcommands to the app; main.cpp lists them in kCommandGroups.
// To add a group: declare its function here,
// add it to kCommandGroups in main.cpp and its file to runtime/CMakeLists.txt.
//
// A subcommand's callback reports problems by throwing UsageError (exit 2) or Failure (exit 1)
// with one line naming the input and the problem; main.cpp prints it as "robogan: LINE".
#pragma once

#include <CLI/CLI.hpp>

#include "robogan/cli_errors.hpp"
#include "robogan/json_output.hpp"

namespace robogan::cli {


using RegisterCommands = void (*)(CLI::App& app);

void register_design_commands(CLI::App& app);  // design_cmd.cpp: robogan design
void register_model_commands(CLI::App& app);   // model_cmd.cpp: robogan model info|verify|install
void register_inventory_command(CLI::App& app);  // inventory_cmd.cpp: robogan inventory

}  // namespace robogan::cli
