#include "model_store.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "robogan/atomic_file.hpp"
#include "robogan/dir_lock.hpp"
#include "robogan/model_format.hpp"
#include "robogan/runtime/model_file.hpp"

#ifndef ROBOGAN_DATA_FROM_BIN
#define ROBOGAN_DATA_FROM_BIN "../share/robogan"
#endif
#ifndef ROBOGAN_SYSTEM_MODEL_DIR
#define ROBOGAN_SYSTEM_MODEL_DIR "/var/lib/robogan/models"
#endif

namespace robogan::cli {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kPrefix = "model-";
constexpr std::string_view kSuffix = ".rgm";
constexpr int kDigits = 6;
constexpr long kMaxSequence = 999999;

// The NNNNNN of model-NNNNNN.rgm, or -1 for any other name (temporary files included).
long sequence_of(const std::string& name) {
  if (name.size() != kPrefix.size() + kDigits + kSuffix.size() || name.compare(0, kPrefix.size(), kPrefix) != 0 ||
      name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0)
    return -1;
  long n = 0;
  for (std::size_t i = kPrefix.size(); i < kPrefix.size() + kDigits; ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    n = n * 10 + (name[i] - '0');
  }
  return n;
}

// Creates the missing levels of dir readable by all (0755 whatever the umask): the service and
// `robogan design` run as other users than the `sudo robogan model install` that made it.
void make_model_dir(const std::string& dir) {
  std::error_code ec;
  fs::path made;
  for (const fs::path& part : fs::path(dir)) {
    made /= part;
    if (fs::is_directory(made, ec)) continue;
    if (::mkdir(made.c_str(), 0755) == 0) {
      ::chmod(made.c_str(), 0755);  // only what was made here: mkdir's mode is cut by the umask
      continue;
    }
    const int err = errno;
    if (err == EEXIST && fs::is_directory(made, ec)) continue;  // made meanwhile by another install
    throw Failure(dir + ": cannot create model directory" + (made == fs::path(dir) ? std::string() : " " + made.string()) + ": " +
                  (err == EEXIST ? std::string("not a directory") : std::strerror(err)));
  }
}

std::string load_error(const LoadedModel& m) {
  std::string s = m.path + ": " + runtime::to_string(m.status);
  if (m.status != runtime::Status::kFileOpenFailed && m.model.detail()[0] != '\0')
    s += std::string(" (") + m.model.detail() + ")";
  return s;
}

}  // namespace

std::string default_model_dir() {
  const char* env = std::getenv("ROBOGAN_MODEL_DIR");
  return env && *env ? env : ROBOGAN_SYSTEM_MODEL_DIR;
}

std::string shipped_model_path() {
  // The program's own file (Linux; qemu-user answers for the emulated program).
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return {};
  self[n] = '\0';
  return (fs::path(self).parent_path() / ROBOGAN_DATA_FROM_BIN / "default.rgm").lexically_normal().string();
}

std::unique_ptr<LoadedModel> read_model(const std::string& path) {
  auto m = std::make_unique<LoadedModel>();
  m->path = path;
  std::size_t size = 0;
  m->status = runtime::model_file_size(path.c_str(), &size);
  if (m->status == runtime::Status::kOk) {
    m->storage = std::make_unique<std::uint8_t[]>(size + kModelAlignment);
    const auto base = reinterpret_cast<std::uintptr_t>(m->storage.get());
    m->bytes = m->storage.get() + (kModelAlignment - base % kModelAlignment) % kModelAlignment;
    m->status = runtime::read_model_file(path.c_str(), m->bytes, size, &m->size);
  }
  if (m->status == runtime::Status::kOk) m->status = m->model.load(m->bytes, m->size);
  if (m->status == runtime::Status::kFileOpenFailed) m->error = path + ": cannot open model file (missing, unreadable or not a file)";
  else if (m->status == runtime::Status::kFileTooLarge) {
    const char* limit = "a model file may be";
    m->error = oversize_error(path, runtime::kMaxModelBytes, limit)
                   .value_or(path + ": model file, more than the " + byte_size_text(runtime::kMaxModelBytes) + " " + limit + "; not read");
  }
  else if (m->status != runtime::Status::kOk) m->error = load_error(*m);
  return m;
}

std::vector<std::string> installed_models(const std::string& dir, std::string* unreadable) {
  std::vector<std::pair<long, std::string>> found;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  // A directory that is there but cannot be listed (a umask of 077 at install) must not read as
  // one without models: the caller would quietly answer with another model.
  if (ec && ec != std::errc::no_such_file_or_directory && unreadable)
    *unreadable = dir + ": cannot list the installed models: " + ec.message();
  for (const auto& entry : it) {
    const long n = sequence_of(entry.path().filename().string());
    if (n >= 0) found.emplace_back(n, entry.path().string());
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> paths;
  for (auto& f : found) paths.push_back(std::move(f.second));
  return paths;
}

Installed install_model(const std::string& file, const std::string& dir) {
  const auto m = read_model(file);
  if (m->status != runtime::Status::kOk) throw Failure(m->error + "; not installed");
  make_model_dir(dir);
  // From the listing to the cleanup: two installs at once would take the same number.
  DirLock lock;
  std::string lock_error;
  if (!lock.lock(dir, "robogan", "model install", DirLock::Mode::kWait, &lock_error)) throw Failure(lock_error + "; not installed");
  // Only an install writes model files, and it holds the lock: a model's temporary here is one a
  // killed install (or a power cut) left, 0.6-1 MB each.
  remove_interrupted_writes(dir, std::chrono::seconds(0), kPrefix);
  std::string unreadable;
  const std::vector<std::string> before = installed_models(dir, &unreadable);
  if (!unreadable.empty()) throw Failure(unreadable + "; not installed");
  // The same model again would push the real fallback out for a copy of itself.
  if (!before.empty()) {
    const auto newest = read_model(before.front());
    if (newest->status == runtime::Status::kOk && newest->size == m->size && std::equal(m->bytes, m->bytes + m->size, newest->bytes)) {
      Installed same{before.front(), "", true};
      for (std::size_t i = 1; i < before.size() && same.previous.empty(); ++i)
        if (read_model(before[i])->status == runtime::Status::kOk) same.previous = before[i];
      return same;
    }
  }
  const long next = before.empty() ? 1 : sequence_of(fs::path(before.front()).filename().string()) + 1;
  if (next > kMaxSequence)
    throw Failure(before.front() + ": the last model number; remove the installed models to install another; not installed");
  char name[32];
  std::snprintf(name, sizeof name, "model-%0*ld.rgm", kDigits, next);
  const std::string target = (fs::path(dir) / name).string();
  std::string err;
  if (!write_file_atomic(target, std::string_view(reinterpret_cast<const char*>(m->bytes), m->size), &err)) throw Failure(err);
  // Keep the newest valid older model as the fallback; the rest go (a corrupt one too: it
  // could never be a fallback).
  Installed out{target, "", false};
  std::error_code ec;
  for (const std::string& path : before) {
    if (out.previous.empty() && read_model(path)->status == runtime::Status::kOk) out.previous = path;
    else fs::remove(path, ec);
  }
  return out;
}

void ModelChoice::add_to(CLI::App* cmd) {
  auto* f = cmd->add_option("--model", file,
                            "model file (.rgm); default: the newest installed in the model directory (" + default_model_dir() +
                                ", $ROBOGAN_MODEL_DIR), else the shipped " + shipped_model_path());
  auto* d = cmd->add_option("--model-dir", dir, "take the newest valid model installed in DIR (`robogan model install`)");
  f->excludes(d);
}

namespace {

// The newest valid model of dir, warning for each newer corrupt one; null when none is valid.
std::unique_ptr<LoadedModel> newest_valid(const std::vector<std::string>& paths, std::vector<std::string>* skipped) {
  for (const std::string& path : paths) {
    auto m = read_model(path);
    if (m->status == runtime::Status::kOk) {
      for (const std::string& s : *skipped) std::cerr << "robogan: warning: " << s << "; using " << path << "\n";
      return m;
    }
    skipped->push_back(m->error);
  }
  return nullptr;
}

}  // namespace

std::unique_ptr<LoadedModel> ModelChoice::load() const {
  if (!file.empty()) {
    auto m = read_model(file);
    if (m->status != runtime::Status::kOk) throw Failure(m->error);
    return m;
  }
  std::vector<std::string> skipped;
  if (!dir.empty()) {
    std::error_code ec;
    const fs::file_status st = fs::status(dir, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) throw Failure(dir + ": cannot read the model directory: " + ec.message());
    if (!fs::is_directory(st))
      throw Failure(dir + (fs::exists(st) ? ": not a directory (--model-dir takes the directory models are installed in; --model a file)"
                                          : ": model directory does not exist"));
    std::string unreadable;
    const std::vector<std::string> paths = installed_models(dir, &unreadable);
    if (!unreadable.empty()) throw Failure(unreadable);
    if (paths.empty()) throw Failure(dir + ": no installed model (robogan model install FILE --dir " + dir + ")");
    if (auto m = newest_valid(paths, &skipped)) return m;
    throw Failure(dir + ": no valid model; the newest: " + skipped.front());
  }
  // No choice given: the model directory's newest valid model, else the shipped one.
  const std::string model_dir = default_model_dir();
  std::string unreadable;
  if (auto m = newest_valid(installed_models(model_dir, &unreadable), &skipped)) return m;
  if (!unreadable.empty()) skipped.push_back(unreadable);
  const std::string shipped = shipped_model_path();
  for (const std::string& s : skipped) std::cerr << "robogan: warning: " << s << "; using the shipped " << shipped << "\n";
  auto m = read_model(shipped);
  if (m->status == runtime::Status::kOk) return m;
  if (m->status == runtime::Status::kFileOpenFailed)
    throw Failure("no model: none installed in " + model_dir + " and the shipped " + (shipped.empty() ? "default.rgm" : shipped) +
                  " is missing; pass --model FILE or install one (robogan model install FILE)");
  throw Failure(m->error);
}

}  // namespace robogan::cli
