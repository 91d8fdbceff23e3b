#include <cstdio>
#include <string>

#include "drivers.hpp"
#include "robogan/atomic_file.hpp"
#include "robogan/can/candump_log.hpp"
#include "robogan/cli_errors.hpp"

namespace robogan::kit {

namespace {

class LogSink : public FrameSink {
 public:
  LogSink(std::string* out, const Setup& setup) : out_(out), setup_(setup) {}
  bool send(const can::Frame& frame, TimeUs now_us) override {
    can::LogRecord r;
    r.time_us = now_us;
    std::snprintf(r.iface, sizeof r.iface, "%s", setup_.iface.c_str());
    r.frame = frame;
    char line[128];
    const std::size_t n = can::format_candump_line(r, line, sizeof line);
    // Held in memory until the atomic write, so bounded by what a field computer reads back.
    if (out_->size() + n + 1 > can::kMaxLogBytes)
      throw cli::Failure("--log " + setup_.log_path + ": the log would pass " + byte_size_text(can::kMaxLogBytes) +
                         ", more than robogan reads from a candump log: shorten the script or set --duration-ms");
    out_->append(line, n);
    out_->push_back('\n');
    return true;
  }

 private:
  std::string* out_;
  const Setup& setup_;
};

}  // namespace

void run_log(const Setup& setup) {
  const TimeUs start_us = 1700000000LL * 1000000;
  const TimeUs end_us = setup.duration_ms ? start_us + setup.duration_ms * 1000LL : 0;
  log_event(start_us, start_text(setup));
  std::string log;  // written whole at the end, atomically: no half log on a failure
  LogSink sink(&log, setup);
  Kit kit(setup, start_us, sink);
  Script script(setup.script, start_us);
  // Jump from event to event: a command, a heartbeat or the end.
  for (TimeUs now_us = start_us;;) {
    if (!script.run_due(kit, now_us) || (end_us && now_us >= end_us)) break;
    TimeUs wake_us = script.wake(kit.tick(now_us));
    if (script.done() && !end_us) {  // script over without quit, once its last sleep has passed
      if (now_us >= script.due_us()) break;
      if (script.due_us() < wake_us) wake_us = script.due_us();
    }
    if (end_us && end_us < wake_us) wake_us = end_us;
    now_us = wake_us;
  }
  std::string err;
  if (!write_file_atomic(setup.log_path, log, &err)) throw cli::Failure(err);
}

}  // namespace robogan::kit
