#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "drivers.hpp"
#include "robogan/can/candump_log.hpp"
#include "robogan/cli_errors.hpp"

namespace robogan::kit {

namespace {

class LogSink : public FrameSink {
 public:
  LogSink(std::FILE* out, const std::string& iface) : out_(out), iface_(iface) {}
  bool send(const can::Frame& frame, TimeUs now_us) override {
    can::LogRecord r;
    r.time_us = now_us;
    std::snprintf(r.iface, sizeof r.iface, "%s", iface_.c_str());
    r.frame = frame;
    char line[128];
    const std::size_t n = can::format_candump_line(r, line, sizeof line);
    std::fwrite(line, 1, n, out_);
    std::fputc('\n', out_);
    return true;
  }

 private:
  std::FILE* out_;
  const std::string& iface_;
};

}  // namespace

void run_log(const Setup& setup) {
  const TimeUs start_us = 1700000000LL * 1000000;
  const TimeUs end_us = setup.duration_ms ? start_us + setup.duration_ms * 1000LL : 0;
  log_event(start_us, start_text(setup));
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(setup.log_path.c_str(), "w"), std::fclose);
  if (!out) throw cli::Failure(setup.log_path + ": cannot write: " + std::strerror(errno));
  LogSink sink(out.get(), setup.iface);
  Kit kit(setup, start_us, sink);
  Script script(setup.script, start_us);
  // Jump from event to event: a command, a heartbeat or the end.
  for (TimeUs now_us = start_us;;) {
    if (!script.run_due(kit, now_us) || (end_us && now_us >= end_us)) break;
    TimeUs wake_us = script.wake(kit.tick(now_us));
    if (script.done() && !end_us) break;  // script over without quit
    if (end_us && end_us < wake_us) wake_us = end_us;
    now_us = wake_us;
  }
  if (std::fflush(out.get()) != 0 || std::ferror(out.get()))
    throw cli::Failure(setup.log_path + ": write failed: " + std::strerror(errno));
}

}  // namespace robogan::kit
