// Whole-file reads and crash-safe writes: a write goes to a temporary file beside the target,
// is fsync'd, renamed over the target, and the directory is fsync'd, so a reader sees either
// the old file or the new one, never a part. The temporary is "<path>.tmp.XXXXXX"; a process
// killed mid-write (kill -9) leaves it behind for remove_interrupted_writes.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>

namespace robogan {

// No input of robogan comes near it (a checkpoint is 8 MB): a larger one, or an endless stream
// such as /dev/zero, is refused once that much is read instead of filling the memory.
inline constexpr std::uintmax_t kMaxReadBytes = std::uintmax_t{256} << 20;
// The whole of a file, a pipe or a device, up to kMaxReadBytes.
std::optional<std::string> read_file(const std::string& path, std::string* error);
// The same for files that must stay small: a file larger than max_bytes, or not a regular file,
// is refused before anything is read ("PATH: 163577856 bytes, more than the 8388608 allowed").
std::optional<std::string> read_file(const std::string& path, std::string* error, std::uintmax_t max_bytes);
// "156.0 MB", "8 MiB": sizes in messages.
std::string byte_size_text(std::uintmax_t bytes);
// When path is a regular file larger than max_bytes, the one-line refusal
// "PATH: 300 MiB, more than the 256 MiB <limit_text>; not read"; otherwise nothing (a missing
// file is for the reader to report).
std::optional<std::string> oversize_error(const std::string& path, std::uintmax_t max_bytes,
                                          const std::string& limit_text = "allowed");
// One line of a text input, without its newline, read no further than max_chars + 1 characters:
// a longer line (a binary file, /dev/zero) stops there, so line->size() > max_chars says so before
// it takes memory. False at the end of the input with nothing read.
bool read_line_at_most(std::istream& in, std::size_t max_chars, std::string* line);
// A path that is a directory, device or pipe is refused ("PATH: is a character device, not a
// file; nothing written"); a symbolic link is written through: its file is replaced, the link kept.
bool write_file_atomic(const std::string& path, std::string_view data, std::string* error);
// The same for a file written in pieces (a long log): each write() goes to the temporary as it
// comes, so nothing is held in memory; commit() makes it the file as write_file_atomic does. A
// writer destroyed or failed before commit removes its temporary and leaves the old file. Each
// call returns false with *error naming the path and what failed.
class AtomicFileWriter {
 public:
  AtomicFileWriter() = default;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  ~AtomicFileWriter();
  bool open(const std::string& path, std::string* error);
  bool write(std::string_view data, std::string* error);
  bool commit(std::string* error);

 private:
  bool fail(const std::string& what, std::string* error);
  bool not_open(std::string* error) const;
  void discard();
  std::string path_, target_, tmp_;  // target_: path_, or the file a link at path_ names
  int fd_ = -1;
};
// fsync of a file that is appended to (a run's metrics.csv), before the checkpoint that counts
// its rows is written: after a power cut the rows are on disk if the checkpoint is.
bool sync_file(const std::string& path, std::string* error);
// Removes the temporaries that interrupted writes left in dir (not its subdirectories): a
// resumed job's first step. For a directory no other process is writing to; in one that others
// may share (a ground-truth directory), min_age spares those written to more recently, since a
// write's temporary lives for the moments of one write. A name_prefix keeps to the temporaries
// of those files (model-, head-samples-), where a directory also holds others' files.
void remove_interrupted_writes(const std::string& dir, std::chrono::seconds min_age = std::chrono::seconds(0),
                               std::string_view name_prefix = {});

}  // namespace robogan
