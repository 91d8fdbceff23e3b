// robogan-kit: a virtual module kit on a SocketCAN bus. Impersonates leg, wheel and leg-wheel
// modules speaking the robogan CAN protocol (runtime/can/PROTOCOL.md): a boot-up heartbeat, then
// heartbeats every period, emergencies on faults. Commands, from stdin or a --script file, change
// them while it runs; each executed command is logged on stdout with its time.
// With --log FILE.log it sends nothing: it runs the --script on a virtual clock and writes the
// frames as a candump -L log (deterministic, instant, no bus), for fixtures and demonstrations.
// Exit codes: 0 success, 1 failure (interface, script file), 2 usage error.
#include <CLI/CLI.hpp>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "robogan/can/candump_log.hpp"
#include "robogan/can/protocol.hpp"
#include "robogan/can/socketcan.hpp"
#include "robogan/random.hpp"

namespace {

namespace can = robogan::can;
using can::TimeUs;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

volatile sig_atomic_t g_stop = 0;
void on_stop_signal(int) { g_stop = 1; }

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

struct Command {
  std::string verb;  // fail recover stop start restart remove insert clone unclone sleep quit
  int node = 0;
  long value = 0;    // fail: error code; sleep: ms
  std::optional<can::ModuleType> type;  // clone
  std::string text;
};

std::string time_text(TimeUs t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld.%06lld", static_cast<long long>(t / 1000000), static_cast<long long>(t % 1000000));
  return buf;
}

// "leg:4,wheel:2,legwheel:2" -> types in order.
std::vector<can::ModuleType> parse_kit(const std::string& spec) {
  std::vector<can::ModuleType> types;
  std::stringstream items(spec);
  std::string item;
  const std::string where = "--kit \"" + spec + "\": ";
  while (std::getline(items, item, ',')) {
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos) throw UsageError(where + "expected TYPE:COUNT, got \"" + item + "\"");
    const std::string name = item.substr(0, colon), count = item.substr(colon + 1);
    can::ModuleType type;
    if (!can::parse_module_type(name.data(), name.size(), &type))
      throw UsageError(where + "unknown module type \"" + name + "\" (expected leg, wheel, legwheel)");
    if (count.empty() || count.size() > 3 || count.find_first_not_of("0123456789") != std::string::npos ||
        std::stoi(count) > can::kMaxNode)
      throw UsageError(where + "bad count \"" + count + "\" (expected 0-127)");
    types.insert(types.end(), static_cast<std::size_t>(std::stoi(count)), type);
  }
  if (types.empty()) throw UsageError(where + "no modules");
  return types;
}

// One command line; empty verb for blank lines and comments. Throws std::invalid_argument.
Command parse_command(const std::string& line) {
  Command c;
  c.text = line.substr(0, line.find('#'));
  std::istringstream in(c.text);
  if (!(in >> c.verb)) {
    c.verb.clear();
    return c;
  }
  auto want_node = [&] {
    std::string n;
    if (!(in >> n) || n.find_first_not_of("0123456789") != std::string::npos || n.size() > 3)
      throw std::invalid_argument(c.verb + ": expected a node id");
    c.node = std::stoi(n);
  };
  if (c.verb == "fail") {
    want_node();
    std::string code = "0x5000";
    in >> code;
    char* end = nullptr;
    c.value = std::strtol(code.c_str(), &end, 16);
    if (*end != '\0' || c.value <= 0 || c.value > 0xFFFF)
      throw std::invalid_argument("fail: bad error code \"" + code + "\" (expected hex 0x0001-0xFFFF)");
  } else if (c.verb == "recover" || c.verb == "stop" || c.verb == "start" || c.verb == "restart" ||
             c.verb == "remove" || c.verb == "insert" || c.verb == "unclone") {
    want_node();
  } else if (c.verb == "clone") {
    want_node();
    std::string t;
    if (in >> t) {
      can::ModuleType type;
      if (!can::parse_module_type(t.data(), t.size(), &type))
        throw std::invalid_argument("clone: unknown module type \"" + t + "\"");
      c.type = type;
    }
  } else if (c.verb == "sleep") {
    if (!(in >> c.value) || c.value < 0 || c.value > 3600000) throw std::invalid_argument("sleep: expected milliseconds");
  } else if (c.verb != "quit") {
    throw std::invalid_argument("unknown command \"" + c.verb + "\" (fail, recover, stop, start, restart, remove, insert, clone, unclone, sleep, quit)");
  }
  std::string extra;
  if (in >> extra) throw std::invalid_argument(c.verb + ": unexpected \"" + extra + "\"");
  return c;
}

class Kit {
 public:
  Kit(can::CanLink& link, std::vector<Module> modules, int period_ms)
      : link_(link), modules_(std::move(modules)), period_us_(period_ms * 1000LL) {}

  bool has_node(int node) const {
    for (const Module& m : modules_)
      if (m.node == node && !m.clone) return true;
    return false;
  }

  // Applies a command at now_us; returns false for quit.
  bool apply(const Command& c, TimeUs now_us) {
    std::string note;
    if (c.verb == "quit") {
      log(now_us, "quit");
      return false;
    }
    for (Module& m : modules_) {
      if (m.node != c.node) continue;
      if (c.verb == "unclone") continue;
      if (m.clone && c.verb != "remove") continue;
      if (c.verb == "fail") {
        m.health = can::Health::kFault;
        emergency(m, static_cast<std::uint16_t>(c.value));
      } else if (c.verb == "recover") {
        m.health = can::Health::kOk;
        emergency(m, 0);
      } else if (c.verb == "stop") {
        m.state = can::NmtState::kStopped;
      } else if (c.verb == "start") {
        m.state = can::NmtState::kOperational;
      } else if (c.verb == "restart" || (c.verb == "insert" && !m.present)) {
        m.present = true;
        m.health = can::Health::kOk;
        m.state = can::NmtState::kBootUp;
        m.counter = 0;
        m.next_due_us = now_us;
      } else if (c.verb == "remove") {
        if (m.present && m.last_sent_us) note = " last_heartbeat=" + time_text(m.last_sent_us);
        m.present = false;
      }
    }
    if (c.verb == "unclone") {
      std::erase_if(modules_, [&](const Module& m) { return m.clone && m.node == c.node; });
    } else if (c.verb == "clone") {
      for (const Module& m : modules_) {
        if (m.node != c.node || m.clone) continue;
        Module twin = m;
        twin.clone = true;
        twin.present = true;
        if (c.type) twin.type = *c.type;
        twin.counter = static_cast<std::uint8_t>(m.counter + 100);  // its own alive counter
        twin.state = can::NmtState::kOperational;
        twin.next_due_us = now_us + period_us_ / 2;
        modules_.push_back(twin);
        break;
      }
    }
    log(now_us, c.text + note);
    return true;
  }

  // Sends the heartbeats due at now_us; returns the time of the next one.
  TimeUs tick(TimeUs now_us) {
    TimeUs next = now_us + period_us_;
    for (Module& m : modules_) {
      if (!m.present) continue;
      if (now_us >= m.next_due_us) {
        can::Heartbeat hb{static_cast<std::uint8_t>(m.node), m.state, m.type, m.health, m.counter,
                          static_cast<std::uint16_t>(period_us_ / 1000)};
        if (send(can::encode(hb))) m.last_sent_us = now_us;
        ++m.counter;
        if (m.state == can::NmtState::kBootUp) m.state = can::NmtState::kOperational;
        m.next_due_us += period_us_;
        if (m.next_due_us <= now_us) m.next_due_us = now_us + period_us_;
      }
      if (m.next_due_us < next) next = m.next_due_us;
    }
    return next;
  }

  void log(TimeUs t, const std::string& what) {
    std::cout << time_text(t) << " " << what << std::endl;
  }

 private:
  void emergency(const Module& m, std::uint16_t code) {
    if (!m.present) return;
    can::Emergency em{static_cast<std::uint8_t>(m.node), code, static_cast<std::uint8_t>(code ? 0x01 : 0x00), m.type, {}};
    send(can::encode(em));
  }

  bool send(const can::Frame& f) {
    if (log_file_) {
      can::LogRecord r;
      r.time_us = log_now_us_;
      std::snprintf(r.iface, sizeof r.iface, "%s", log_iface_.c_str());
      r.frame = f;
      char line[128];
      const std::size_t n = can::format_candump_line(r, line, sizeof line);
      std::fwrite(line, 1, n, log_file_);
      std::fputc('\n', log_file_);
      return true;
    }
    const can::CanStatus s = link_.send(f);
    if (s == can::CanStatus::kOk || s == can::CanStatus::kTxQueueFull) return s == can::CanStatus::kOk;
    if (!link_lost_) log(can::realtime_now_us(), std::string(link_.iface()) + ": " + can::to_string(s) + "; retrying");
    link_lost_ = true;
    return false;
  }

 public:
  bool link_lost_ = false;
  std::FILE* log_file_ = nullptr;  // --log: frames go here, stamped with log_now_us_
  TimeUs log_now_us_ = 0;
  std::string log_iface_;

 private:
  can::CanLink& link_;
  std::vector<Module> modules_;
  TimeUs period_us_;
};

int run(int argc, char** argv) {
  CLI::App app{"robogan-kit: virtual robogan modules on a SocketCAN bus (for demonstrations and tests)"};
  std::string iface, kit_spec, script_path, log_path;
  int first_node = 1, period_ms = 100, duration_ms = 0;
  std::uint64_t seed = 1;
  app.add_option("--iface", iface, "SocketCAN interface, e.g. vcan0")->required();
  app.add_option("--kit", kit_spec, "modules in node order, e.g. leg:4,wheel:2,legwheel:2")->required();
  app.add_option("--first-node", first_node, "node id of the first module")->check(CLI::Range(1, 127));
  app.add_option("--period-ms", period_ms, "heartbeat period")->check(CLI::Range(static_cast<int>(can::kMinPeriodMs), static_cast<int>(can::kMaxPeriodMs)));
  app.add_option("--script", script_path, "commands to run (one a line, 'sleep MS' between); default: read stdin");
  app.add_option("--duration-ms", duration_ms, "stop after this long (0 = until quit, SIGINT or SIGTERM)")->check(CLI::Range(0, 86400000));
  app.add_option("--seed", seed, "seed of the modules' heartbeat phases");
  app.add_option("--log", log_path, "send nothing: run --script on a virtual clock from 1700000000 s and write the frames as a candump -L log");
  app.footer("commands: fail N [CODE] | recover N | stop N | start N | restart N | remove N | insert N |\n"
             "          clone N [TYPE] (a second module on node N) | unclone N | sleep MS | quit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "robogan-kit: " << e.what() << "\n";
    return 2;
  }
  const std::vector<can::ModuleType> types = parse_kit(kit_spec);
  if (first_node + static_cast<int>(types.size()) - 1 > can::kMaxNode)
    throw UsageError("--kit \"" + kit_spec + "\": " + std::to_string(types.size()) + " modules from node " +
                     std::to_string(first_node) + " exceed node id 127");

  std::vector<Command> script;
  if (!script_path.empty()) {
    std::ifstream in(script_path);
    if (!in) throw std::runtime_error(script_path + ": cannot open: " + std::strerror(errno));
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      try {
        Command c = parse_command(line);
        if (c.verb.empty()) continue;
        if (c.verb != "sleep" && c.verb != "quit" && (c.node < first_node || c.node >= first_node + static_cast<int>(types.size())))
          throw std::invalid_argument(c.verb + ": node " + std::to_string(c.node) + " is not in the kit");
        script.push_back(c);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(script_path + ":" + std::to_string(number) + ": " + e.what());
      }
    }
  }

  if (!log_path.empty() && script_path.empty()) throw UsageError("--log needs --script (the virtual clock runs the script)");
  if (iface.size() > 15) throw UsageError("--iface \"" + iface + "\": interface names have at most 15 characters");
  can::CanLink link;
  if (log_path.empty()) {
    const can::CanStatus opened = link.open(iface.c_str(), {false, false});
    if (opened != can::CanStatus::kOk) throw std::runtime_error(iface + ": " + can::to_string(opened));
    link.set_retry_ms(period_ms);
  }

  robogan::Rng rng(seed);
  const TimeUs start_us = log_path.empty() ? can::realtime_now_us() : 1700000000LL * 1000000;
  std::vector<Module> modules;
  for (std::size_t i = 0; i < types.size(); ++i) {
    Module m;
    m.node = first_node + static_cast<int>(i);
    m.type = types[i];
    m.next_due_us = start_us + rng.below(static_cast<std::uint32_t>(period_ms)) * 1000LL;
    modules.push_back(m);
  }
  Kit kit(link, std::move(modules), period_ms);

  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  kit.log(start_us, "kit " + kit_spec + " on " + iface + ", nodes " + std::to_string(first_node) + "-" +
                        std::to_string(first_node + static_cast<int>(types.size()) - 1) + ", period " +
                        std::to_string(period_ms) + " ms");

  const TimeUs end_us = duration_ms ? start_us + duration_ms * 1000LL : 0;
  std::size_t script_pos = 0;
  TimeUs script_due_us = start_us;
  // Runs the script commands due at now_us; false once it has quit.
  auto run_due_commands = [&](TimeUs now_us) {
    while (script_pos < script.size() && now_us >= script_due_us) {
      const Command& c = script[script_pos++];
      if (c.verb == "sleep") {
        script_due_us = now_us + c.value * 1000;
        kit.log(now_us, c.text);
      } else if (!kit.apply(c, now_us)) {
        return false;
      }
    }
    return true;
  };
  if (!log_path.empty()) {  // virtual clock: jump from event to event
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(log_path.c_str(), "w"), std::fclose);
    if (!out) throw std::runtime_error(log_path + ": cannot write: " + std::strerror(errno));
    kit.log_file_ = out.get();
    kit.log_iface_ = iface;
    for (TimeUs now_us = start_us;;) {
      kit.log_now_us_ = now_us;
      if (!run_due_commands(now_us) || (end_us && now_us >= end_us)) break;
      TimeUs wake_us = kit.tick(now_us);
      if (script_pos < script.size() && script_due_us < wake_us) wake_us = script_due_us;
      if (script_pos >= script.size() && !end_us) break;  // script over without quit
      if (end_us && end_us < wake_us) wake_us = end_us;
      now_us = wake_us;
    }
    if (std::fflush(out.get()) != 0 || std::ferror(out.get())) throw std::runtime_error(log_path + ": write failed: " + std::strerror(errno));
    return 0;
  }
  bool read_stdin = script_path.empty();
  std::string pending;
  while (!g_stop) {
    TimeUs now_us = can::realtime_now_us();
    if (!run_due_commands(now_us)) return 0;
    const TimeUs next_us = kit.tick(now_us);
    if (end_us && now_us >= end_us) break;
    // Drive link-loss detection and reconnection (a send-only socket still sees ENETDOWN).
    can::Frame ignored;
    TimeUs t_us;
    const can::LinkEvent ev = link.poll(&ignored, &t_us, 0);
    if (ev == can::LinkEvent::kReconnected) {
      kit.log(can::realtime_now_us(), iface + ": link up");
      kit.link_lost_ = false;
    } else if ((ev == can::LinkEvent::kDown || ev == can::LinkEvent::kGone) && !kit.link_lost_) {
      kit.log(can::realtime_now_us(), iface + ": link " + (ev == can::LinkEvent::kGone ? "gone" : "down") + "; retrying");
      kit.link_lost_ = true;
    }
    now_us = can::realtime_now_us();
    TimeUs wake_us = next_us;
    if (script_pos < script.size() && script_due_us < wake_us) wake_us = script_due_us;
    if (end_us && end_us < wake_us) wake_us = end_us;
    if (link.state() != can::LinkState::kUp && now_us + 20000 < wake_us) wake_us = now_us + 20000;
    const int wait_ms = wake_us > now_us ? static_cast<int>((wake_us - now_us + 999) / 1000) : 0;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, read_stdin ? 1 : 0, wait_ms) > 0 && (p.revents & (POLLIN | POLLHUP))) {
      char buf[512];
      const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
      if (n <= 0) {
        read_stdin = false;  // EOF: keep running, stop reading
        continue;
      }
      pending.append(buf, static_cast<std::size_t>(n));
      for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
        const std::string line = pending.substr(0, nl);
        pending.erase(0, nl + 1);
        try {
          const Command c = parse_command(line);
          if (c.verb.empty()) continue;
          if (c.verb == "sleep") {
            ::poll(nullptr, 0, static_cast<int>(c.value));
            continue;
          }
          if (c.verb != "quit" && !kit.has_node(c.node)) throw std::invalid_argument(c.verb + ": node " + std::to_string(c.node) + " is not in the kit");
          if (!kit.apply(c, can::realtime_now_us())) return 0;
        } catch (const std::invalid_argument& e) {
          std::cerr << "robogan-kit: stdin: " << e.what() << "\n";
        }
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "robogan-kit: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "robogan-kit: " << e.what() << "\n";
    return 1;
  }
}
