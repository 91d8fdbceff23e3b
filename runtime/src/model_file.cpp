#include "robogan/runtime/model_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include "robogan/runtime/model.hpp"

namespace robogan::runtime {

namespace {
// Closes on every return path.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

Status regular_size(int fd, std::size_t* bytes) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return Status::kFileOpenFailed;
  if (static_cast<unsigned long long>(st.st_size) > kMaxModelBytes) return Status::kFileTooLarge;
  *bytes = static_cast<std::size_t>(st.st_size);
  return Status::kOk;
}

// O_NONBLOCK: opening a FIFO (or a device) would otherwise wait for a writer before fstat can
// refuse it; on a regular file the flag changes nothing.
int open_for_reading(const char* path) { return ::open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK); }
}  // namespace

Status model_file_size(const char* path, std::size_t* bytes) {
  const Fd f{open_for_reading(path)};
  if (f.fd < 0) return Status::kFileOpenFailed;
  return regular_size(f.fd, bytes);
}

Status read_model_file(const char* path, std::uint8_t* buffer, std::size_t capacity, std::size_t* bytes) {
  *bytes = 0;
  const Fd f{open_for_reading(path)};
  if (f.fd < 0) return Status::kFileOpenFailed;
  std::size_t size = 0;
  const Status s = regular_size(f.fd, &size);
  if (s != Status::kOk) return s;
  if (size > capacity) return Status::kFileTooLarge;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t got = ::read(f.fd, buffer + done, size - done);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return Status::kFileReadFailed;  // an error, or the file shrank under us
    done += static_cast<std::size_t>(got);
  }
  *bytes = done;
  return Status::kOk;
}

}  // namespace robogan::runtime
