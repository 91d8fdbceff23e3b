// The terminals' error convention (robogan, robogan-train, robogan-kit): a command throws UsageError
// (exit 2) or Failure (exit 1) with one line naming the input and the problem, and
// parse_and_run prints it as "PROGRAM: LINE". Header-only: link robogan_cli_support.
#pragma once

#include <CLI/CLI.hpp>

#include <iostream>
#include <stdexcept>

namespace robogan::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parses and runs the subcommand's callback: 0, 1 (failure) or 2 (usage error).
inline int parse_and_run(CLI::App& app, int argc, char** argv, const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace robogan::cli
