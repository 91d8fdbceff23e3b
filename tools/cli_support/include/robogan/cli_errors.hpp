// The terminals' error convention (robogan, robogan-train, robogan-kit): a command throws UsageError
// (exit 2) or Failure (exit 1) with one line naming the input and the problem, and
// parse_and_run prints it as "PROGRAM: LINE". Header-only: link robogan_cli_support.
#pragma once

#include <CLI/CLI.hpp>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>

namespace robogan::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Adds to every option of app and its subcommands, beside its own checks: no option takes an
// empty value (`--model "$UNSET"` must not quietly mean the default model), nor one that is an
// option of its command (`--run-dir $UNSET --resume` must not start a run in ./--resume; CLI11
// takes the next word whatever it is), an unsigned one
// takes a whole number in range (CLI11 reads "-1" as 2^64 - 1 and saturates an overflow), and a
// real one a finite number (NaN passes every CLI::Range).
inline void add_value_checks(CLI::App& app) {
  const CLI::Validator non_empty([](std::string& v) { return v.empty() ? std::string("must not be empty") : std::string(); }, "",
                                 "non-empty");
  const CLI::Validator whole_number(
      [](std::string& v) {
        std::uint64_t x = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        return ec == std::errc() && end == v.data() + v.size() ? std::string()
                                                               : "\"" + v + "\": expected a whole number from 0 to 18446744073709551615";
      },
      "", "whole-number");
  const CLI::Validator finite(
      [](std::string& v) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        return std::isfinite(x) ? std::string() : "\"" + v + "\": expected a finite number";
      },
      "", "finite");
  const CLI::App* command = &app;
  const CLI::Validator not_an_option(
      [command](std::string& v) {
        // "-1" and "-.5" are values; "-h" and "--resume" may be options of this command.
        if (v.size() < 2 || v[0] != '-' || v == "--" || std::isdigit(static_cast<unsigned char>(v[1])) || v[1] == '.')
          return std::string();
        return command->get_option_no_throw(v.substr(0, v.find('='))) != nullptr
                   ? "\"" + v + "\" is an option: the value is missing"
                   : std::string();
      },
      "", "not-an-option");
  for (CLI::Option* o : app.get_options()) {
    if (o->get_type_size_max() == 0) continue;  // a flag
    o->check(non_empty);
    o->check(not_an_option);
    // get_type_name() is the type and then each check's description: "FLOAT:FLOAT in [0 - 2]".
    const std::string type = o->get_type_name();
    if (type.rfind("UINT", 0) == 0) o->check(whole_number);
    if (type.rfind("FLOAT", 0) == 0) o->check(finite);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) add_value_checks(*sub);
}

// An error line goes out in one write: under mpirun, Open MPI's own banner (MPI_ABORT) lands on
// the same terminal, and a line written piece by piece gets that banner inside it. Control
// bytes become '?': an error quotes its input, and a file's escape sequences must not reach the
// terminal (or break the one line).
inline void print_error(const char* program, const std::string& text) {
  std::string line = std::string(program) + ": " + text;
  for (char& c : line)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = '?';
  line += "\n";
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

// Standard output that could not be written (a full disk, a closed pipe end) is a failure, not
// a success with the answer lost.
inline bool flush_standard_output(const char* program) {
  // Output larger than the buffer fails at its own write, before this flush: its errno is
  // still the last one set then (nothing but output follows it), so it names the reason.
  const bool failed_before = !std::cout.good() || std::ferror(stdout);
  const int earlier_errno = failed_before ? errno : 0;
  errno = 0;
  std::cout.flush();
  if (std::cout.good() && std::fflush(stdout) == 0 && !std::ferror(stdout)) return true;
  const int reason = errno ? errno : earlier_errno;
  print_error(program, std::string("cannot write standard output") + (reason ? std::string(": ") + std::strerror(reason) : std::string()));
  return false;
}

// "A subcommand is required" when the word given is not one: name it and the commands there are.
// An option the command does not have, anywhere on the line: named (CLI11 says "A subcommand is
// required" before a command and "The following arguments were not expected: VALUE --name" after).
inline std::string unknown_command_text(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty()) return "";
    if (word[0] == '-') {
      const std::string name = word.substr(0, word.find('='));
      if (name == "-" || name == "--") return "";
      const CLI::Option* known = at->get_option_no_throw(name);
      if (!known) return "unknown option \"" + name + "\"" + (at == &app ? "" : " for " + at->get_name()) + " (see --help)";
      if (known->get_type_size_max() > 0 && name.size() == word.size()) ++i;  // its value is the next word
      continue;
    }
    CLI::App* next = nullptr;
    for (CLI::App* sub : at->get_subcommands([](CLI::App*) { return true; }))
      if (sub->check_name(word)) next = sub;
    if (!next) {
      if (at->get_subcommands([](CLI::App*) { return true; }).empty()) continue;  // a positional value
      std::string names;
      for (CLI::App* sub : at->get_subcommands([](CLI::App*) { return true; })) names += (names.empty() ? "" : ", ") + sub->get_name();
      return names.empty() ? "" : "unknown command \"" + word + "\" (commands: " + names + ")";
    }
    at = next;
  }
  return "";
}

// CLI::Range says "--pairs: Value abc not in range [1 - 4096]" of a value that is no number at
// all, and CLI::IsMember of a number set only "--episodes: abc": say that instead.
inline std::string not_a_number_text(const std::string& what) {
  const auto is_number = [](const std::string& v) {
    char* stop = nullptr;
    std::strtod(v.c_str(), &stop);
    return !v.empty() && stop == v.c_str() + v.size();
  };
  const std::size_t sep = what.find(": ");
  if (what.rfind("--", 0) == 0 && sep != std::string::npos && what.find(' ', sep + 2) == std::string::npos) {  // "--name: VALUE"
    const std::string value = what.substr(sep + 2);
    if (!value.empty()) return what.substr(0, sep) + ": \"" + value + "\" is not a " + (is_number(value) ? "whole number" : "number");
  }
  const std::size_t colon = what.find(": Value "), end = what.find(" not in range");
  if (colon == std::string::npos || end == std::string::npos || end < colon + 8) return "";
  const std::string value = what.substr(colon + 8, end - colon - 8);
  if (is_number(value)) return "";
  return what.substr(0, colon) + ": \"" + value + "\" is not a number";
}

// Parses and runs the subcommand's callback: 0, 1 (failure) or 2 (usage error).
inline int parse_and_run(CLI::App& app, int argc, char** argv, const char* program) {
  add_value_checks(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e) == 0 && flush_standard_output(program) ? 0 : 1;  // help that went nowhere is no success
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e) == 0 && flush_standard_output(program) ? 0 : 1;
  } catch (const CLI::ParseError& e) {
    std::string text = not_a_number_text(e.what());
    if (text.empty()) text = unknown_command_text(app, argc, argv);
    print_error(program, text.empty() ? e.what() : text);
    return 2;
  } catch (const UsageError& e) {
    print_error(program, e.what());
    return 2;
  } catch (const std::exception& e) {
    print_error(program, e.what());
    return 1;
  }
  return flush_standard_output(program) ? 0 : 1;
}

}  // namespace robogan::cli
