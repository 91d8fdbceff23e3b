#include "robogan/dir_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>

namespace robogan {

namespace {

// " robogan-train (pid N, train)" from the holder's "N robogan-train train", or " process" when
// it had not yet written it.
std::string holder_of(int fd) {
  char text[160] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string s(text, n > 0 ? static_cast<std::size_t>(n) : 0);
  if (const auto nl = s.find('\n'); nl != std::string::npos) s.resize(nl);
  const auto a = s.find(' ');
  const auto b = a == std::string::npos ? a : s.find(' ', a + 1);
  if (b == std::string::npos) return " process";
  const std::string_view v(s), pid = v.substr(0, a), program = v.substr(a + 1, b - a - 1), command = v.substr(b + 1);
  std::string out(" ");
  out.append(program).append(" (pid ").append(pid).append(", ").append(command).append(")");
  return out;
}

}  // namespace

bool DirLock::lock(const std::filesystem::path& dir, const std::string& program, const std::string& command, Mode mode,
                   std::string* error) {
  if (fd_ >= 0) ::close(fd_);
  const std::string path = (dir / kDirLockFile).string();
  // O_CLOEXEC: nothing exec'd holds it; forked simulation workers share it and die with us.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    if (error) *error = path + ": cannot open the directory's lock: " + std::strerror(errno);
    return false;
  }
  while (::flock(fd_, LOCK_EX | (mode == Mode::kTry ? LOCK_NB : 0)) != 0) {
    if (errno == EINTR) continue;
    const int err = errno;
    const std::string who = err == EWOULDBLOCK ? holder_of(fd_) : std::string();
    ::close(fd_);
    fd_ = -1;
    if (error)
      *error = err == EWOULDBLOCK ? dir.string() + " is in use by another" + who + ": wait for it to end or choose another directory"
                                  : path + ": cannot lock the directory: " + std::strerror(err);
    return false;
  }
  const std::string me = std::to_string(::getpid()) + " " + program + " " + command + "\n";
  // Only what a refused process shows: a failure here does not weaken the lock.
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t written = ::pwrite(fd_, me.data(), me.size(), 0);
    (void)written;
  }
  return true;
}

DirLock::DirLock(DirLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

DirLock& DirLock::operator=(DirLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock; the file stays, so no other process races its removal
}

}  // namespace robogan
