// robogan: the field terminal. Designs a modular robot for a terrain from a trained generator
// model, within the modules on hand.
//   design   ranked designs for a terrain (design_cmd.cpp)
//   model    info, verify and install model files (model_cmd.cpp)
//   inventory  modules heard on the CAN bus or in a candump -L log (inventory_cmd.cpp)
// Exit codes: 0 success, 1 failure, 2 usage error.
#include <iostream>

#include "commands.hpp"

namespace {

// Every command group, in --help order (commands.hpp says how to add one).
constexpr robogan::cli::RegisterCommands kCommandGroups[] = {
    robogan::cli::register_design_commands,
    robogan::cli::register_model_commands,
    robogan::cli::register_inventory_command,
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"robogan: design a modular robot for a terrain, within the modules on hand"};
  app.require_subcommand(1);
  for (const auto add_group : kCommandGroups) add_group(app);
  return robogan::cli::parse_and_run(app, argc, argv, "robogan");
}
