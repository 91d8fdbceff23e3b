// The virtual module kit of robogan-kit, as a model: modules speaking the robogan CAN protocol
// (runtime/can/PROTOCOL.md), the commands that change them, and the script that times those
// commands. It sends through a FrameSink and never reads a clock: the drivers (live_driver.cpp on
// a SocketCAN bus, log_driver.cpp on a virtual clock) say what time it is.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "robogan/can/protocol.hpp"

namespace robogan::kit {

namespace can = robogan::can;
using can::TimeUs;

enum class Verb : std::uint8_t { kFail, kRecover, kStop, kStart, kRestart, kRemove, kInsert, kClone, kUnclone, kSleep, kQuit };
const char* to_string(Verb v);

struct Command {
  Verb verb = Verb::kQuit;
  int node = 0;
  long value = 0;                       // fail: error code; sleep: ms
  std::optional<can::ModuleType> type;  // clone
  std::string text;                     // the line without its comment, as logged
};

// One command line; nullopt for blank lines and comments. Throws std::invalid_argument.
std::optional<Command> parse_command(const std::string& line);
// "leg:4,wheel:2,legwheel:2" -> types in node order. Throws cli::UsageError.
std::vector<can::ModuleType> parse_kit(const std::string& spec);

// The checked command line.
struct Setup {
  std::string iface, kit_spec, script_path, log_path;
  std::vector<can::ModuleType> types;
  int first_node = 1, period_ms = 100, duration_ms = 0;
  std::uint64_t seed = 1;
  std::vector<Command> script;
  int last_node() const { return first_node + static_cast<int>(types.size()) - 1; }
};
// The --script file's commands, their nodes checked against the kit. Throws cli::Failure.
std::vector<Command> read_script(const Setup& setup);

// "1700000000.250000 what" on stdout: the kit's event log; with set_json_events(true) one
// JSON object a line instead, {"time_us": 1700000000250000, "event": "what"}.
void set_json_events(bool on);
// Events are stamped with t, the kit's own clock, unless clocks are set: the live driver
// schedules on CLOCK_MONOTONIC (a wall-clock step stalls no heartbeat) and shows its times on the
// wall clock, each as long ago as on the monotonic one.
void set_event_clocks(TimeUs (*kit_now_us)(), TimeUs (*shown_now_us)());
void log_event(TimeUs t, const std::string& what);
// The first event: "kit leg:4 on can0, nodes 1-4, period 100 ms".
std::string start_text(const Setup& setup);

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // False when the frame was not sent (the module's last heartbeat time stays).
  virtual bool send(const can::Frame& frame, TimeUs now_us) = 0;
};

class Kit {
 public:
  // The modules of setup, heartbeat phases drawn from setup.seed after start_us.
  Kit(const Setup& setup, TimeUs start_us, FrameSink& sink);

  bool has_node(int node) const;
  // Applies a command other than sleep at now_us and logs it; false for quit.
  bool apply(const Command& c, TimeUs now_us);
  // Sends the heartbeats due at now_us; returns the time of the next one.
  TimeUs tick(TimeUs now_us);

 private:
  struct Module {
    int node = 0;
    can::ModuleType type = can::ModuleType::kLeg;
    can::NmtState state = can::NmtState::kBootUp;  // boot-up is sent once, then operational
    can::Health health = can::Health::kOk;
    std::uint8_t counter = 0;
    bool present = true;
    bool clone = false;
    TimeUs next_due_us = 0;
    TimeUs last_sent_us = 0;
  };
  void emergency(const Module& m, std::uint16_t code, TimeUs now_us);

  FrameSink& sink_;
  std::vector<Module> modules_;
  TimeUs period_us_;
};

// The script's commands in order, each after the sleeps before it.
class Script {
 public:
  Script(std::vector<Command> commands, TimeUs start_us) : commands_(std::move(commands)), due_us_(start_us) {}
  // Runs the commands due at now_us; false once one was quit.
  bool run_due(Kit& kit, TimeUs now_us);
  bool done() const { return pos_ >= commands_.size(); }
  // The earlier of wake_us and the next command's time.
  TimeUs wake(TimeUs wake_us) const { return !done() && due_us_ < wake_us ? due_us_ : wake_us; }
  // When the next command is due, or the last sleep ends once every command ran.
  TimeUs due_us() const { return due_us_; }

 private:
  std::vector<Command> commands_;
  std::size_t pos_ = 0;
  TimeUs due_us_;
};

}  // namespace robogan::kit
