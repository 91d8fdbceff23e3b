// robogan-kit: a virtual module kit on a SocketCAN bus. Impersonates leg, wheel and leg-wheel
// modules speaking the robogan CAN protocol (runtime/can/PROTOCOL.md): a boot-up heartbeat, then
// heartbeats every period, emergencies on faults. Commands, from stdin or a --script file, change
// them while it runs; each executed command is logged on stdout with its time (--json: as JSON lines).
// With --log FILE.log it sends nothing: it runs the --script on a virtual clock and writes the
// frames as a candump -L log (deterministic, instant, no bus), for fixtures and demonstrations.
// kit.hpp is the kit; live_driver.cpp and log_driver.cpp run it.
// Exit codes: 0 success, 1 failure (interface, script file), 2 usage error.
#include <CLI/CLI.hpp>

#include "drivers.hpp"
#include "robogan/cli_errors.hpp"

namespace {

namespace kit = robogan::kit;
namespace can = robogan::can;
using robogan::cli::UsageError;

void run(kit::Setup& s) {
  s.types = kit::parse_kit(s.kit_spec);
  if (s.last_node() > can::kMaxNode)
    throw UsageError("--kit \"" + s.kit_spec + "\": " + std::to_string(s.types.size()) + " modules from node " +
                     std::to_string(s.first_node) + " exceed node id 127");
  if (!s.script_path.empty()) s.script = kit::read_script(s);
  if (!s.log_path.empty() && s.script_path.empty()) throw UsageError("--log needs --script (the virtual clock runs the script)");
  if (s.iface.size() > 15) throw UsageError("--iface \"" + s.iface + "\": interface names have at most 15 characters");
  for (const unsigned char c : s.iface)  // what a Linux interface name (and so a candump -L line) holds
    if (c <= ' ' || c == '/' || c == ':' || c >= 0x7f)
      throw UsageError("--iface \"" + s.iface + "\": not an interface name (no spaces, '/', ':' or control characters)");
  if (s.log_path.empty()) kit::run_live(s);
  else kit::run_log(s);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"robogan-kit: virtual robogan modules on a SocketCAN bus (for demonstrations and tests)"};
  kit::Setup s;
  app.add_option("--iface", s.iface, "SocketCAN interface, e.g. vcan0")->required();
  app.add_option("--kit", s.kit_spec, "modules in node order, e.g. leg:4,wheel:2,legwheel:2")->required();
  app.add_option("--first-node", s.first_node, "node id of the first module")->check(CLI::Range(1, 127));
  app.add_option("--period-ms", s.period_ms, "heartbeat period")->check(CLI::Range(static_cast<int>(can::kMinPeriodMs), static_cast<int>(can::kMaxPeriodMs)));
  app.add_option("--script", s.script_path, "commands to run (one a line, 'sleep MS' between); default: read stdin");
  app.add_option("--duration-ms", s.duration_ms, "stop after this long (0 = until quit, SIGINT or SIGTERM)")->check(CLI::Range(0, 86400000));
  app.add_option("--seed", s.seed, "seed of the modules' heartbeat phases");
  bool json_events = false;
  app.add_flag("--json", json_events, "the event log on stdout as one JSON object a line: {\"time_us\": ..., \"event\": \"...\"}");
  app.add_option("--log", s.log_path, "send nothing: run --script on a virtual clock from 1700000000 s and write the frames as a candump -L log");
  app.footer("commands: fail N [CODE] | recover N | stop N | start N | restart N | remove N | insert N |\n"
             "          clone N [TYPE] (a second module on node N) | unclone N | sleep MS | quit");
  app.callback([&s, &json_events] {
    kit::set_json_events(json_events);
    run(s);
  });
  return robogan::cli::parse_and_run(app, argc, argv, "robogan-kit");
}
