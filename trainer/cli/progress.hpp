// A progress line with ETA on stderr, shown only when stderr is a terminal (quiet when piped).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace robogan::cli {

class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress() { finish(); }
  void update(std::size_t done, std::size_t total);
  // Ends the line if one was drawn, before a result is printed; later updates draw a new one.
  void finish();

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace robogan::cli
