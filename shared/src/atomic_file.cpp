#include "robogan/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>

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
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    if (text.size() + static_cast<std::size_t>(in.gcount()) > kMaxReadBytes) {
      if (error) *error = path + ": more than " + byte_size_text(kMaxReadBytes) + " (no input of robogan is that large); not read";
      return std::nullopt;
    }
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) {
    if (error) *error = path + ": read error";
    return std::nullopt;
  }
  return text;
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
  AtomicFileWriter w;
  return w.open(path, error) && w.write(data, error) && w.commit(error);
}

bool AtomicFileWriter::fail(const std::string& what, std::string* error) {
  const int err = errno;  // of the failed call, not of the cleanup after it
  if (error) *error = path_ + ": " + what + ": " + std::strerror(err);
  discard();
  return false;
}

bool AtomicFileWriter::not_open(std::string* error) const {
  if (error) *error = (path_.empty() ? std::string("AtomicFileWriter") : path_) + ": not open for writing (a failed write ends it)";
  return false;
}

void AtomicFileWriter::discard() {
  if (fd_ >= 0) ::close(fd_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  fd_ = -1;
  tmp_.clear();
}

namespace {

// What a path that is not a regular file is, for the refusal; empty for a file or nothing.
std::string not_a_file(const std::filesystem::file_status& st) {
  namespace fs = std::filesystem;
  switch (st.type()) {
    case fs::file_type::not_found:
    case fs::file_type::regular: return "";
    case fs::file_type::directory: return "a directory";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::fifo: return "a named pipe";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

}  // namespace

bool AtomicFileWriter::open(const std::string& path, std::string* error) {
  namespace fs = std::filesystem;
  discard();
  path_ = path;
  // The rename would put a file where a device, pipe or directory was (as root, /dev/null), or
  // where a link was: refuse the first, write the second's own file, beside it.
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {  // a directory not searchable, a loop of links
    if (error) *error = path + ": cannot write there: " + ec.message();
    return false;
  }
  if (const std::string what = not_a_file(st); !what.empty()) {
    if (error) *error = path + ": is " + what + ", not a file; nothing written";
    return false;
  }
  // Through links (a dangling one too: its file is made), as far as the 40 the kernel follows.
  fs::path target = path;
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(target, ec)); ++hops) {
    const fs::path next = fs::read_symlink(target, ec);
    if (ec) break;
    target = next.is_absolute() ? next : target.parent_path() / next;
  }
  target_ = target.string();
  std::string tmp = target_ + std::string(kTempSuffix);
  fd_ = mkstemp(tmp.data());
  if (fd_ < 0) {
    if (error) *error = path + ": cannot create temporary file: " + std::strerror(errno);
    return false;
  }
  tmp_ = std::move(tmp);
  return true;
}

bool AtomicFileWriter::write(std::string_view data, std::string* error) {
  if (fd_ < 0) return not_open(error);
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail("write failed", error);
    done += static_cast<std::size_t>(n);
  }
  return true;
}

bool AtomicFileWriter::commit(std::string* error) {
  if (fd_ < 0) return not_open(error);
  if (::fchmod(fd_, 0644) != 0) return fail("cannot set permissions", error);  // mkstemp made it 0600
  if (::fsync(fd_) != 0) return fail("fsync failed", error);
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) return fail("close failed", error);
  if (::rename(tmp_.c_str(), target_.c_str()) != 0) return fail("rename failed", error);
  tmp_.clear();  // it is the file now
  // The rename is durable only once the directory is: a failure here is a failed write too (the
  // new file is in place, so nothing is unlinked).
  const auto slash = target_.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : target_.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd < 0 || ::fsync(dfd) != 0) {
    const int err = errno;
    if (dfd >= 0) ::close(dfd);
    if (error) *error = path_ + ": fsync of its directory failed: " + std::strerror(err);
    return false;
  }
  ::close(dfd);
  return true;
}

AtomicFileWriter::~AtomicFileWriter() { discard(); }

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

void remove_interrupted_writes(const std::string& dir, std::chrono::seconds min_age, std::string_view name_prefix) {
  namespace fs = std::filesystem;
  constexpr std::size_t kStem = kTempSuffix.size() - 6;  // ".tmp." before the six random characters
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const auto at = name.rfind(kTempSuffix.substr(0, kStem));
    if (at == std::string::npos || name.size() != at + kTempSuffix.size() || !name.starts_with(name_prefix) ||
        !entry.is_regular_file(ec))
      continue;
    if (min_age.count() > 0) {
      const auto written = entry.last_write_time(ec);
      if (ec || now - written < min_age) continue;  // maybe another process's write in progress
    }
    fs::remove(entry.path(), ec);
  }
}

}  // namespace robogan
