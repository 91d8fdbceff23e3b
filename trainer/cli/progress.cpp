#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace robogan::cli {

Progress::Progress(std::string label)
    : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()), last_() {}

void Progress::finish() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

void Progress::update(std::size_t done, std::size_t total) {
  if (!enabled_ || total == 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(200)) return;  // at most 5 redraws a second
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "\r%s %zu/%zu (%3.0f%%) %.0f s elapsed, ETA %.0f s   ", label_.c_str(), done, total,
               100.0 * static_cast<double>(done) / static_cast<double>(total), elapsed, eta);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace robogan::cli
