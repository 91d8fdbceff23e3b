#include <cstdio>
#include <string>

#include "drivers.hpp"
#include "robogan/atomic_file.hpp"
#include "robogan/can/candump_log.hpp"
#include "robogan/cli_errors.hpp"

namespace robogan::kit {

namespace {

// Lines go to the log's temporary as they come, in 64-KiB pieces: a long script takes no memory.
class LogSink : public FrameSink {
 public:
  explicit LogSink(const Setup& setup) : setup_(setup) {
    std::string err;
    if (!file_.open(setup.log_path, &err)) throw cli::Failure(err);
    buffer_.reserve(kPiece);
  }
  bool send(const can::Frame& frame, TimeUs now_us) override {
    can::LogRecord r;
    r.time_us = now_us;
    std::snprintf(r.iface, sizeof r.iface, "%s", setup_.iface.c_str());
    r.frame = frame;
    char line[128];
    const std::size_t n = can::format_candump_line(r, line, sizeof line);
    // No longer than what a field computer reads back.
    if (bytes_ + n + 1 > can::kMaxLogBytes)
      throw cli::Failure("--log " + setup_.log_path + ": the log would pass " + byte_size_text(can::kMaxLogBytes) +
                         ", more than robogan reads from a candump log: shorten the script or set --duration-ms");
    buffer_.append(line, n);
    buffer_.push_back('\n');
    bytes_ += n + 1;
    if (buffer_.size() >= kPiece) flush();
    return true;
  }
  // The whole log, atomically: a failure before this leaves no half log.
  void commit() {
    if (bytes_ == 0)  // inventory --replay refuses an empty log: say so here, where it is made
      throw cli::Failure("--log " + setup_.log_path + ": the script ended before the first frame; no log written");
    flush();
    std::string err;
    if (!file_.commit(&err)) throw cli::Failure(err);
  }

 private:
  static constexpr std::size_t kPiece = 64 * 1024;
  void flush() {
    std::string err;
    if (!file_.write(buffer_, &err)) throw cli::Failure(err);
    buffer_.clear();
  }
  const Setup& setup_;
  AtomicFileWriter file_;
  std::string buffer_;
  std::size_t bytes_ = 0;
};

}  // namespace

void run_log(const Setup& setup) {
  const TimeUs start_us = 1700000000LL * 1000000;
  const TimeUs end_us = setup.duration_ms ? start_us + setup.duration_ms * 1000LL : 0;
  log_event(start_us, start_text(setup));
  LogSink sink(setup);
  Kit kit(setup, start_us, sink);
  Script script(setup.script, start_us);
  catch_stop_signals();
  // Jump from event to event: a command, a heartbeat or the end.
  for (TimeUs now_us = start_us;;) {
    // A long log takes seconds: stopped, it leaves no log and no temporary (the sink discards it).
    if (stop_requested()) throw cli::Failure("--log " + setup.log_path + ": interrupted; no log written");
    if (!script.run_due(kit, now_us) || (end_us && now_us >= end_us)) break;
    TimeUs wake_us = script.wake(kit.tick(now_us));
    if (script.done() && !end_us) {  // script over without quit, once its last sleep has passed
      if (now_us >= script.due_us()) break;
      if (script.due_us() < wake_us) wake_us = script.due_us();
    }
    if (end_us && end_us < wake_us) wake_us = end_us;
    now_us = wake_us;
  }
  sink.commit();
}

}  // namespace robogan::kit
