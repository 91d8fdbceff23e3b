#include "robogan/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace robogan {
namespace {
constexpr std::string_view kTempSuffix = ".tmp.XXXXXX";  // mkstemp fills in the X's
}  // namespace

std::optional<std::string> read_file(const std::string& path, std::string* error) {
  // A directory opens as an empty stream: say what it is instead of "0 bytes" somewhere later.
  // (Pipes stay readable: `--limits <(...)` composes in a shell.)
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    if (error) *error = path + ": is a directory";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = path + ": cannot open: " + std::strerror(errno);
    return std::nullopt;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    if (error) *error = path + ": read error";
    return std::nullopt;
  }
  return ss.str();
}

std::optional<std::string> read_file(const std::string& path, std::string* error, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (error) *error = path + ": cannot open: " + std::strerror(errno);
    return std::nullopt;
  }
  if (!S_ISREG(st.st_mode)) {
    if (error) *error = path + ": not a regular file";
    return std::nullopt;
  }
  if (auto too_large = oversize_error(path, max_bytes)) {
    if (error) *error = *too_large;
    return std::nullopt;
  }
  return read_file(path, error);
}

std::optional<std::string> oversize_error(const std::string& path, std::uintmax_t max_bytes, const std::string& limit_text) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  const auto bytes = static_cast<std::uintmax_t>(st.st_size);
  if (bytes <= max_bytes) return std::nullopt;
  return path + ": " + byte_size_text(bytes) + ", more than the " + byte_size_text(max_bytes) + " " + limit_text + "; not read";
}

std::string byte_size_text(std::uintmax_t bytes) {
  char b[48];
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) std::snprintf(b, sizeof b, "%ju MiB", bytes >> 20);
  else if (bytes >= 1000000) std::snprintf(b, sizeof b, "%.1f MB", static_cast<double>(bytes) / 1e6);
  else std::snprintf(b, sizeof b, "%ju bytes", bytes);
  return b;
}

bool read_line_at_most(std::istream& in, std::size_t max_chars, std::string* line) {
  line->clear();
  for (int c = in.get(); c != std::char_traits<char>::eof(); c = in.get()) {
    if (c == '\n') return true;
    line->push_back(static_cast<char>(c));
    if (line->size() > max_chars) return true;
  }
  return !line->empty();
}

bool write_file_atomic(const std::string& path, std::string_view data, std::string* error) {
  std::string tmp = path + std::string(kTempSuffix);
  // Reports errno of the failed call, not of the cleanup after it.
  auto fail = [&](const std::string& what, int fd) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    if (error) *error = path + ": " + what + ": " + std::strerror(err);
    return false;
  };
  const int fd = mkstemp(tmp.data());
  if (fd < 0) {
    if (error) *error = path + ": cannot create temporary file: " + std::strerror(errno);
    return false;
  }
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail("write failed", fd);
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) return fail("cannot set permissions", fd);  // mkstemp made it 0600
  if (::fsync(fd) != 0) return fail("fsync failed", fd);
  if (::close(fd) != 0) return fail("close failed", -1);
  if (::rename(tmp.c_str(), path.c_str()) != 0) return fail("rename failed", -1);
  // The rename is durable only once the directory is: a failure here is a failed write too (the
  // new file is in place, so nothing is unlinked).
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd < 0 || ::fsync(dfd) != 0) {
    const int err = errno;
    if (dfd >= 0) ::close(dfd);
    if (error) *error = path + ": fsync of its directory failed: " + std::strerror(err);
    return false;
  }
  ::close(dfd);
  return true;
}

bool sync_file(const std::string& path, std::string* error) {
  const int fd = ::open(path.c_str(), O_WRONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    if (error) *error = path + ": fsync failed: " + std::strerror(err);
    return false;
  }
  if (::close(fd) != 0) {
    if (error) *error = path + ": close failed: " + std::strerror(errno);
    return false;
  }
  return true;
}

void remove_interrupted_writes(const std::string& dir) {
  namespace fs = std::filesystem;
  constexpr std::size_t kStem = kTempSuffix.size() - 6;  // ".tmp." before the six random characters
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const auto at = name.rfind(kTempSuffix.substr(0, kStem));
    if (at != std::string::npos && name.size() == at + kTempSuffix.size() && entry.is_regular_file(ec)) fs::remove(entry.path(), ec);
  }
}

}  // namespace robogan
