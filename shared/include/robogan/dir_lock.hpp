// One writer per directory: an flock(2) on DIR/.lock, so a process killed with -9 leaves no
// stale lock. `train`, `control-train`, `experiment` and `head-data` hold their directory's for
// their whole run and refuse a second writer, which would interleave its rows with the first's,
// overwrite its checkpoint and remove its half-written temporaries as an interrupted write's;
// `robogan model install` waits for another install into the same directory, which would take
// the same model number.
#pragma once

#include <filesystem>
#include <string>

namespace robogan {

class DirLock {
 public:
  enum class Mode { kTry, kWait };
  DirLock() = default;
  DirLock(DirLock&& other) noexcept;
  DirLock& operator=(DirLock&& other) noexcept;
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  ~DirLock();

  // Locks `dir` (which must exist) for `program` and `command` ("robogan-train", "train"), which
  // the lock file shows to a refused process. False with *error when it is held (kTry):
  // "DIR is in use by another robogan-train (pid N, train): wait for it to end or choose another
  // directory"; or, naming DIR/.lock and the reason, when it cannot be made or locked.
  bool lock(const std::filesystem::path& dir, const std::string& program, const std::string& command, Mode mode,
            std::string* error);
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

inline constexpr const char* kDirLockFile = ".lock";

}  // namespace robogan
