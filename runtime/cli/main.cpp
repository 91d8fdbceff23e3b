// robogan: the field runtime's command line.
//   inventory   modules heard on the CAN bus, or in a candump -L log
// Exit codes: 0 success, 1 failure, 2 usage error.
#include <CLI/CLI.hpp>

#include <iostream>

#include "inventory_cmd.hpp"

int main(int argc, char** argv) {
  CLI::App app{"robogan: the field runtime"};
  app.require_subcommand(1);
  robogan::cli::register_inventory_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "robogan: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "robogan: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
