#include "kit.hpp"

#include <signal.h>
#include <nlohmann/json.hpp>

#include "drivers.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "robogan/atomic_file.hpp"
#include "robogan/cli_errors.hpp"
#include "robogan/random.hpp"

namespace robogan::kit {

namespace {

constexpr const char* kVerbNames[] = {"fail",    "recover", "stop",  "start", "restart", "remove",
                                      "insert",  "clone",   "unclone", "sleep", "quit"};

std::string time_text(TimeUs t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld.%06lld", static_cast<long long>(t / 1000000), static_cast<long long>(t % 1000000));
  return buf;
}

}  // namespace

const char* to_string(Verb v) { return kVerbNames[static_cast<int>(v)]; }

std::optional<Command> parse_command(const std::string& line) {
  Command c;
  c.text = line.substr(0, line.find('#'));
  std::istringstream in(c.text);
  std::string verb;
  if (!(in >> verb)) return std::nullopt;
  int v = 0;
  while (v <= static_cast<int>(Verb::kQuit) && verb != kVerbNames[v]) ++v;
  if (v > static_cast<int>(Verb::kQuit))
    throw std::invalid_argument("unknown command \"" + verb + "\" (fail, recover, stop, start, restart, remove, insert, clone, unclone, sleep, quit)");
  c.verb = static_cast<Verb>(v);
  auto want_node = [&] {
    std::string n;
    if (!(in >> n) || n.find_first_not_of("0123456789") != std::string::npos || n.size() > 3)
      throw std::invalid_argument(verb + ": expected a node id");
    c.node = std::stoi(n);
  };
  switch (c.verb) {
    case Verb::kFail: {
      want_node();
      std::string code = "0x5000";
      in >> code;
      char* end = nullptr;
      c.value = std::strtol(code.c_str(), &end, 16);
      if (*end != '\0' || c.value <= 0 || c.value > 0xFFFF)
        throw std::invalid_argument("fail: bad error code \"" + code + "\" (expected hex 0x0001-0xFFFF)");
      break;
    }
    case Verb::kClone: {
      want_node();
      std::string t;
      if (in >> t) {
        can::ModuleType type;
        if (!can::parse_module_type(t.data(), t.size(), &type))
          throw std::invalid_argument("clone: unknown module type \"" + t + "\"");
        c.type = type;
      }
      break;
    }
    case Verb::kSleep:
      if (!(in >> c.value) || c.value < 0 || c.value > 3600000) throw std::invalid_argument("sleep: expected milliseconds, 0 to 3600000");
      break;
    case Verb::kQuit: break;
    default: want_node();  // recover stop start restart remove insert unclone
  }
  std::string extra;
  if (in >> extra) throw std::invalid_argument(verb + ": unexpected \"" + extra + "\"");
  return c;
}

std::vector<can::ModuleType> parse_kit(const std::string& spec) {
  std::vector<can::ModuleType> types;
  std::stringstream items(spec);
  std::string item;
  const std::string where = "--kit \"" + spec + "\": ";
  while (std::getline(items, item, ',')) {
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos) throw cli::UsageError(where + "expected TYPE:COUNT, got \"" + item + "\"");
    const std::string name = item.substr(0, colon), count = item.substr(colon + 1);
    can::ModuleType type;
    if (!can::parse_module_type(name.data(), name.size(), &type))
      throw cli::UsageError(where + "unknown module type \"" + name + "\" (expected leg, wheel, legwheel)");
    if (count.empty() || count.size() > 3 || count.find_first_not_of("0123456789") != std::string::npos ||
        std::stoi(count) > can::kMaxNode)
      throw cli::UsageError(where + "bad count \"" + count + "\" (expected 0-127)");
    types.insert(types.end(), static_cast<std::size_t>(std::stoi(count)), type);
  }
  if (types.empty()) throw cli::UsageError(where + "no modules");
  return types;
}

std::vector<Command> read_script(const Setup& setup) {
  std::vector<Command> script;
  std::ifstream in(setup.script_path);
  if (!in) throw cli::Failure(setup.script_path + ": cannot open: " + std::strerror(errno));
  std::string line;
  int number = 1;
  errno = 0;  // what a failed read leaves there is that read's reason
  // A script line is a few words; a longer one (a binary file, /dev/zero) is refused before it
  // takes memory.
  constexpr std::size_t kMaxScriptLine = 256;
  for (; read_line_at_most(in, kMaxScriptLine, &line); ++number) {
    if (line.size() > kMaxScriptLine)
      throw cli::Failure(setup.script_path + ":" + std::to_string(number) + ": line longer than " + std::to_string(kMaxScriptLine) +
                         " characters: not a kit script");
    try {
      std::optional<Command> c = parse_command(line);
      if (!c) continue;
      if (c->verb != Verb::kSleep && c->verb != Verb::kQuit && (c->node < setup.first_node || c->node > setup.last_node()))
        throw std::invalid_argument(std::string(to_string(c->verb)) + ": node " + std::to_string(c->node) + " is not in the kit");
      script.push_back(std::move(*c));
    } catch (const std::invalid_argument& e) {
      throw cli::Failure(setup.script_path + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  // The loop ends on a failed read; only at the end of the file is that the script's end (a
  // directory opens, and its first read fails).
  if (!in.eof())
    throw cli::Failure(setup.script_path + ": read error" + (errno ? std::string(": ") + std::strerror(errno) : std::string()));
  return script;
}

namespace {
bool g_json_events = false;
TimeUs (*g_kit_clock)() = nullptr;    // with g_shown_clock: set_event_clocks
TimeUs (*g_shown_clock)() = nullptr;
// A time of the kit's clock as the events show it: as long ago on the shown clock.
TimeUs shown(TimeUs t) { return g_kit_clock ? g_shown_clock() - (g_kit_clock() - t) : t; }
}  // namespace

void set_json_events(bool on) { g_json_events = on; }
void set_event_clocks(TimeUs (*kit_now_us)(), TimeUs (*shown_now_us)()) {
  g_kit_clock = kit_now_us;
  g_shown_clock = shown_now_us;
}

namespace {
volatile sig_atomic_t g_stop = 0;
void on_stop_signal(int) { g_stop = 1; }
}  // namespace

void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool stop_requested() { return g_stop != 0; }

void log_event(TimeUs t, const std::string& what) {
  t = shown(t);
  if (g_json_events) std::cout << nlohmann::json{{"time_us", t}, {"event", what}}.dump() << std::endl;
  else std::cout << time_text(t) << " " << what << std::endl;
}

std::string start_text(const Setup& setup) {
  return "kit " + setup.kit_spec + " on " + setup.iface + ", nodes " + std::to_string(setup.first_node) + "-" +
         std::to_string(setup.last_node()) + ", period " + std::to_string(setup.period_ms) + " ms";
}

Kit::Kit(const Setup& setup, TimeUs start_us, FrameSink& sink) : sink_(sink), period_us_(setup.period_ms * 1000LL) {
  Rng rng(setup.seed);
  for (std::size_t i = 0; i < setup.types.size(); ++i) {
    Module m;
    m.node = setup.first_node + static_cast<int>(i);
    m.type = setup.types[i];
    m.next_due_us = start_us + rng.below(static_cast<std::uint32_t>(setup.period_ms)) * 1000LL;
    modules_.push_back(m);
  }
}

bool Kit::has_node(int node) const {
  for (const Module& m : modules_)
    if (m.node == node && !m.clone) return true;
  return false;
}

bool Kit::apply(const Command& c, TimeUs now_us) {
  if (c.verb == Verb::kQuit) {
    log_event(now_us, "quit");
    return false;
  }
  std::string note;
  for (Module& m : modules_) {
    if (m.node != c.node || c.verb == Verb::kUnclone || (m.clone && c.verb != Verb::kRemove)) continue;
    switch (c.verb) {
      case Verb::kFail:
        m.health = can::Health::kFault;
        emergency(m, static_cast<std::uint16_t>(c.value), now_us);
        break;
      case Verb::kRecover:
        m.health = can::Health::kOk;
        emergency(m, 0, now_us);
        break;
      case Verb::kStop: m.state = can::NmtState::kStopped; break;
      case Verb::kStart: m.state = can::NmtState::kOperational; break;
      case Verb::kInsert:
        if (m.present) break;
        [[fallthrough]];
      case Verb::kRestart:
        m.present = true;
        m.health = can::Health::kOk;
        m.state = can::NmtState::kBootUp;
        m.counter = 0;
        m.next_due_us = now_us;
        break;
      case Verb::kRemove:
        if (m.present && m.last_sent_us) note = " last_heartbeat=" + time_text(shown(m.last_sent_us));
        m.present = false;
        break;
      default: break;
    }
  }
  if (c.verb == Verb::kUnclone) {
    std::erase_if(modules_, [&](const Module& m) { return m.clone && m.node == c.node; });
  } else if (c.verb == Verb::kClone) {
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
  log_event(now_us, c.text + note);
  return true;
}

TimeUs Kit::tick(TimeUs now_us) {
  TimeUs next = now_us + period_us_;
  for (Module& m : modules_) {
    if (!m.present) continue;
    if (now_us >= m.next_due_us) {
      const can::Heartbeat hb{static_cast<std::uint8_t>(m.node), m.state, m.type, m.health, m.counter,
                              static_cast<std::uint16_t>(period_us_ / 1000)};
      if (sink_.send(can::encode(hb), now_us)) m.last_sent_us = now_us;
      ++m.counter;
      if (m.state == can::NmtState::kBootUp) m.state = can::NmtState::kOperational;
      m.next_due_us += period_us_;
      if (m.next_due_us <= now_us) m.next_due_us = now_us + period_us_;
    }
    if (m.next_due_us < next) next = m.next_due_us;
  }
  return next;
}

void Kit::emergency(const Module& m, std::uint16_t code, TimeUs now_us) {
  if (!m.present) return;
  const can::Emergency em{static_cast<std::uint8_t>(m.node), code, static_cast<std::uint8_t>(code ? 0x01 : 0x00), m.type, {}};
  sink_.send(can::encode(em), now_us);
}

bool Script::run_due(Kit& kit, TimeUs now_us) {
  while (!done() && now_us >= due_us_) {
    const Command& c = commands_[pos_++];
    if (c.verb == Verb::kSleep) {
      due_us_ = now_us + c.value * 1000;
      log_event(now_us, c.text);
    } else if (!kit.apply(c, now_us)) {
      return false;
    }
  }
  return true;
}

}  // namespace robogan::kit
