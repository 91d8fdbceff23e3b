#include "mpi_evaluator.hpp"

#include <mpi.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>
#include <thread>
#include <type_traits>
#include <unordered_map>

#include "modular_policy.hpp"

namespace robogan::sim {

namespace {

enum Tag : int { kContext = 1, kBatch, kResults, kAlive, kStop };

using Clock = std::chrono::steady_clock;

// Results travel as raw bytes; every rank runs the same binary (README: Scale-out).
static_assert(std::is_trivially_copyable_v<SimConfig> && std::is_trivially_copyable_v<EvalResult>);

bool g_initialised = false, g_broken = false;
int g_rank = 0, g_size = 1;

// SIGTERM while an MpiEvaluator exists: noted here, then passed on to whatever handler was there
// before (the trainer's checkpoint-and-stop flag). Under mpirun it means the job ends within a
// second, too soon to finish the iteration. SIGINT keeps its meaning (stop after this iteration).
volatile sig_atomic_t g_terminated = 0;
struct sigaction g_previous_term{};
int g_evaluators = 0;
extern "C" void on_terminate(int sig) {
  g_terminated = 1;
  const struct sigaction& prev = g_previous_term;
  if (prev.sa_handler != SIG_DFL && prev.sa_handler != SIG_IGN && !(prev.sa_flags & SA_SIGINFO)) prev.sa_handler(sig);
}

[[noreturn]] void fail(const std::string& message) {
  g_broken = true;
  throw RankFailure(message);
}

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  fail(std::string("MPI: ") + what + ": " + std::string(text, static_cast<std::size_t>(len)));
}

// Little append/consume byte buffer for the context and batch messages.
struct Writer {
  std::vector<char> bytes;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof v);
  }
};
struct Reader {
  const std::vector<char>& bytes;
  std::size_t at = 0;
  template <class T>
  T get() {
    if (at + sizeof(T) > bytes.size()) fail("MPI: truncated message");
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
};

void put_terrain(Writer& w, const Terrain& t) {
  w.put(t.params.seed);
  w.put(t.params.max_height_m);
  w.put(t.params.min_spacing_m);
  w.put(t.params.block_side_min_m);
  w.put(t.params.block_side_max_m);
  w.put(static_cast<std::uint8_t>(t.params.flat));
  w.put(static_cast<std::uint32_t>(t.blocks.size()));
  for (const Block& b : t.blocks) {
    w.put(b.x_m);
    w.put(b.y_m);
    w.put(b.size_x_m);
    w.put(b.size_y_m);
    w.put(b.height_m);
  }
}

Terrain get_terrain(Reader& r) {
  Terrain t;
  t.params.seed = r.get<std::uint64_t>();
  t.params.max_height_m = r.get<double>();
  t.params.min_spacing_m = r.get<double>();
  t.params.block_side_min_m = r.get<double>();
  t.params.block_side_max_m = r.get<double>();
  t.params.flat = r.get<std::uint8_t>() != 0;
  t.blocks.resize(r.get<std::uint32_t>());
  for (Block& b : t.blocks) {
    b.x_m = r.get<double>();
    b.y_m = r.get<double>();
    b.size_x_m = r.get<double>();
    b.size_y_m = r.get<double>();
    b.height_m = r.get<double>();
  }
  return t;
}

void put_policy(Writer& w, const ModularPolicy& p) {
  const std::string bytes = serialize_policy(p);
  w.put(static_cast<std::uint32_t>(bytes.size()));
  w.bytes.insert(w.bytes.end(), bytes.begin(), bytes.end());
}

ModularPolicy get_policy(Reader& r, const char* what) {
  std::string bytes(r.get<std::uint32_t>(), '\0');
  for (char& ch : bytes) ch = r.get<char>();
  std::string err;
  auto p = parse_policy(bytes, &err);
  if (!p) fail(std::string("MPI: ") + what + ": " + err);
  return std::move(*p);
}

// A batch entry: design index, terrain slot, policy slot (kNoPolicy: the context's controller).
constexpr std::size_t kJobBytes = 6;
constexpr std::uint16_t kNoPolicy = 0xffff;

std::vector<char> receive(const MPI_Status& probed) {
  int count = 0;
  check(MPI_Get_count(&probed, MPI_BYTE, &count), "get_count");
  std::vector<char> buf(static_cast<std::size_t>(count));
  check(MPI_Recv(buf.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "recv");
  return buf;
}

// Longer than one turn of rank 0's loop can take on a busy machine: beyond it the job was stopped.
constexpr std::chrono::seconds kStallSlack{2};

// Polls instead of blocking: Open MPI's blocking calls spin a core, which an idle worker (while
// rank 0 trains) or rank 0 (while workers simulate) must not take from the simulation.
class Backoff {
 public:
  void reset() { wait_ = std::chrono::microseconds(20); }
  void pause(std::chrono::microseconds max) {
    std::this_thread::sleep_for(wait_);
    wait_ = std::min(max, wait_ * 2);
  }

 private:
  std::chrono::microseconds wait_{20};
};

// Sends that complete in the background; buffers live until MPI is done with them.
class Outbox {
 public:
  Outbox() = default;
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;
  // Left by an exception with sends in flight: MPI may still read their buffers, so they must not
  // be freed. A live receiver takes them within moments; what is still pending after a second is
  // left to the process's end (which follows: the command failed) rather than freed under MPI.
  ~Outbox() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (!pending_.empty() && std::chrono::steady_clock::now() < until) {
      int done = 0;
      if (MPI_Test(&pending_.front().request, &done, MPI_STATUS_IGNORE) != MPI_SUCCESS) break;
      if (done) pending_.pop_front();
      else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!pending_.empty()) new std::deque<Pending>(std::move(pending_));  // NOLINT: kept alive on purpose
  }
  void send(std::vector<char> bytes, int dest, int tag) {
    auto& p = pending_.emplace_back();
    p.bytes = std::move(bytes);
    check(MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD, &p.request), "isend");
    reap();
  }
  void reap() {
    while (!pending_.empty()) {
      int done = 0;
      check(MPI_Test(&pending_.front().request, &done, MPI_STATUS_IGNORE), "test");
      if (!done) return;
      pending_.pop_front();
    }
  }
  void drain() {
    Backoff wait;
    while (!pending_.empty()) {
      reap();
      if (!pending_.empty()) wait.pause(std::chrono::milliseconds(2));
    }
  }

 private:
  struct Pending {
    std::vector<char> bytes;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::deque<Pending> pending_;  // a deque: buffers never move while MPI holds them
};

}  // namespace

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

int mpi_init(int* argc, char*** argv) {
  if (!g_initialised) {
    MPI_Init(argc, argv);
    // Errors come back as codes and become RankFailure, not an abort somewhere in the library.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
    g_initialised = true;
  }
  return g_rank;
}

int world_size() { return g_size; }
bool mpi_broken() { return g_broken; }

void mpi_finish() {
  if (!g_initialised) return;
  if (g_rank == 0) {
    Outbox out;
    for (int w = 1; w < g_size; ++w) out.send({}, w, kStop);
    out.drain();
  }
  MPI_Finalize();
  g_initialised = false;
}

void mpi_abort(int status) {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::_Exit(status);  // MPI_Abort does not return; this is for the compiler
}

int mpi_worker_loop() {
  SimConfig config;
  double job_timeout_s = kJobTimeout_s;
  std::vector<Terrain> terrains;
  std::unordered_map<std::uint16_t, ModularPolicy> policies;  // the jobs' own of this call, by slot
  Outbox out;
  Backoff wait;
  for (;;) {
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "iprobe");
    out.reap();
    if (!flag) {
      wait.pause(std::chrono::milliseconds(5));
      continue;
    }
    wait.reset();
    const std::vector<char> msg = receive(st);
    Reader in{msg};
    if (st.MPI_TAG == kStop) break;
    if (st.MPI_TAG == kContext) {
      config = in.get<SimConfig>();
      job_timeout_s = in.get<double>();
      if (in.get<std::uint8_t>() != 0) set_learned_policy(std::make_shared<const ModularPolicy>(get_policy(in, "the context's learned policy")));
      terrains.resize(in.get<std::uint32_t>());
      for (Terrain& t : terrains) t = get_terrain(in);
      policies.clear();
      continue;
    }
    if (st.MPI_TAG != kBatch) continue;
    const auto batch = in.get<std::uint32_t>();
    for (std::uint32_t k = in.get<std::uint32_t>(); k > 0; --k) {
      const auto at = in.get<std::uint16_t>();
      policies.insert_or_assign(at, get_policy(in, "a job's learned policy"));
    }
    std::vector<EvalJob> jobs((msg.size() - in.at) / kJobBytes);
    for (EvalJob& j : jobs) {
      const auto design = in.get<std::uint16_t>();
      const auto slot = in.get<std::uint16_t>();
      const auto policy = in.get<std::uint16_t>();
      if (slot >= terrains.size()) fail("MPI: batch names terrain " + std::to_string(slot) + " of " + std::to_string(terrains.size()));
      const auto known = policies.find(policy);
      if (policy != kNoPolicy && known == policies.end()) fail("MPI: batch names policy " + std::to_string(policy) + ", never sent");
      j = {design_from_index(design), &terrains[slot], policy == kNoPolicy ? nullptr : &known->second};
    }
    // One forked process, as the local pool uses: a crash or a runaway episode scores
    // kWorkerFailed here too instead of taking the rank down.
    ProcessPoolEvaluator pool(config, 1, job_timeout_s);
    auto last_sent = Clock::now();
    const std::vector<EvalResult> results = pool.evaluate(jobs, [&](std::size_t, std::size_t) {
      if (Clock::now() - last_sent < std::chrono::seconds(1)) return;
      last_sent = Clock::now();
      out.send({}, 0, kAlive);
    });
    Writer reply;
    reply.put(batch);
    for (const EvalResult& r : results) reply.put(r);
    out.send(std::move(reply.bytes), 0, kResults);
  }
  out.drain();
  mpi_finish();
  return 0;
}

MpiEvaluator::MpiEvaluator(SimConfig config, double job_timeout_s, double rank_timeout_s)
    : config_(config), job_timeout_s_(job_timeout_s), rank_timeout_s_(rank_timeout_s > 0 ? rank_timeout_s : job_timeout_s + 30.0) {
  if (g_rank != 0 || g_size < 2) throw std::logic_error("MpiEvaluator needs rank 0 of a job of two or more ranks");
  if (g_evaluators++ == 0) {
    struct sigaction sa{};
    sa.sa_handler = on_terminate;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, &g_previous_term);
  }
}

MpiEvaluator::~MpiEvaluator() {
  if (--g_evaluators == 0) {
    sigaction(SIGTERM, &g_previous_term, nullptr);
  }
}

std::vector<EvalResult> MpiEvaluator::evaluate(std::span<const EvalJob> jobs, const ProgressFn& progress) {
  std::vector<EvalResult> out(jobs.size());
  if (jobs.empty()) return out;

  // The distinct terrains of this call, each sent once to each worker that gets work.
  Writer context;
  context.put(config_);
  context.put(job_timeout_s_);
  // A learned controller's policy travels with the context: every rank drives with the same one.
  const bool learned = config_.controller == ControllerKind::kLearned && learned_policy();
  context.put(static_cast<std::uint8_t>(learned));
  if (learned) put_policy(context, *learned_policy());
  // The distinct terrains and job policies of this call, by slot (terrains go with the context,
  // policies with the batches).
  std::unordered_map<const Terrain*, std::uint16_t> slot;
  std::vector<const Terrain*> terrains;
  std::unordered_map<const ModularPolicy*, std::uint16_t> policy_slot;
  std::vector<const ModularPolicy*> policies;
  for (const EvalJob& j : jobs) {
    if (!slot.contains(j.terrain)) {
      if (terrains.size() == 0xffff) throw std::invalid_argument("MpiEvaluator: more than 65535 terrains in one batch");
      slot.emplace(j.terrain, static_cast<std::uint16_t>(terrains.size()));
      terrains.push_back(j.terrain);
    }
    if (j.policy != nullptr && !policy_slot.contains(j.policy)) {
      if (policies.size() == kNoPolicy) throw std::invalid_argument("MpiEvaluator: more than 65534 policies in one batch");
      policy_slot.emplace(j.policy, static_cast<std::uint16_t>(policies.size()));
      policies.push_back(j.policy);
    }
  }
  context.put(static_cast<std::uint32_t>(terrains.size()));
  for (const Terrain* t : terrains) put_terrain(context, *t);

  struct Batch {
    std::uint32_t id;
    std::size_t begin, end;
  };
  struct Rank {
    bool has_context = false;
    std::vector<bool> has_policy;  // by slot: sent with an earlier batch of this call
    std::deque<Batch> in_flight;
    Clock::time_point last_heard;
  };
  const int n_workers = g_size - 1;
  std::vector<Rank> ranks(static_cast<std::size_t>(g_size));
  Outbox outbox;
  std::size_t next = 0, done = 0;
  std::uint32_t batch_id = 0;

  auto hand_out = [&](int w) {
    if (next >= jobs.size()) return;
    Rank& r = ranks[static_cast<std::size_t>(w)];
    if (!r.has_context) {
      outbox.send(context.bytes, w, kContext);
      r.has_context = true;
    }
    // Guided self-scheduling: a quarter of each worker's fair share of what is left, so early
    // batches are large (few messages) and the last ones small (ranks finish together).
    const std::size_t left = jobs.size() - next;
    const std::size_t size = std::clamp<std::size_t>(left / (4 * static_cast<std::size_t>(n_workers)), 1, 256);
    // A job's own policy goes with the first batch that needs it on this rank: each policy
    // travels once per rank that runs it, not to every rank (a policy is 33 KB).
    Writer batch;
    batch.put(batch_id);
    std::vector<std::uint16_t> fresh;
    r.has_policy.resize(policies.size());
    for (std::size_t i = next; i < next + size; ++i) {
      if (jobs[i].policy == nullptr) continue;
      const std::uint16_t p = policy_slot.at(jobs[i].policy);
      if (r.has_policy[p]) continue;
      r.has_policy[p] = true;
      fresh.push_back(p);
    }
    batch.put(static_cast<std::uint32_t>(fresh.size()));
    for (std::uint16_t p : fresh) {
      batch.put(p);
      put_policy(batch, *policies[p]);
    }
    for (std::size_t i = next; i < next + size; ++i) {
      batch.put(static_cast<std::uint16_t>(design_index(jobs[i].design)));
      batch.put(slot.at(jobs[i].terrain));
      batch.put(jobs[i].policy == nullptr ? kNoPolicy : policy_slot.at(jobs[i].policy));
    }
    outbox.send(std::move(batch.bytes), w, kBatch);
    if (r.in_flight.empty()) r.last_heard = Clock::now();
    r.in_flight.push_back({batch_id++, next, next + size});
    next += size;
  };
  // Two batches in flight per worker: the next one is there when the current one finishes.
  for (int round = 0; round < 2; ++round) {
    for (int w = 1; w < g_size; ++w) hand_out(w);
  }

  Backoff wait;
  Clock::time_point checked = Clock::now();
  while (done < jobs.size()) {
    if (g_terminated != 0) fail("MPI job ended by SIGTERM while evaluating (mpirun sends it when a rank dies; see its message)");
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "iprobe");
    outbox.reap();
    if (flag) {
      wait.reset();
      const std::vector<char> msg = receive(st);
      Rank& r = ranks[static_cast<std::size_t>(st.MPI_SOURCE)];
      r.last_heard = Clock::now();
      if (st.MPI_TAG != kResults) continue;  // a heartbeat
      Reader in{msg};
      const auto id = in.get<std::uint32_t>();
      if (r.in_flight.empty() || r.in_flight.front().id != id)
        fail("MPI: rank " + std::to_string(st.MPI_SOURCE) + " returned batch " + std::to_string(id) + ", which it does not hold");
      const Batch b = r.in_flight.front();
      r.in_flight.pop_front();
      if (msg.size() != sizeof id + (b.end - b.begin) * sizeof(EvalResult))
        fail("MPI: rank " + std::to_string(st.MPI_SOURCE) + " returned a malformed batch");
      for (std::size_t i = b.begin; i < b.end; ++i) out[i] = in.get<EvalResult>();
      done += b.end - b.begin;
      if (progress) progress(done, jobs.size());
      hand_out(st.MPI_SOURCE);
      continue;
    }
    const auto now = Clock::now();
    const auto stopped = stopped_between(checked, now, kStallSlack);  // silenced every rank: no hang
    for (Rank& r : ranks) r.last_heard += stopped;
    checked = now;
    for (int w = 1; w < g_size; ++w) {
      const Rank& r = ranks[static_cast<std::size_t>(w)];
      if (r.in_flight.empty()) continue;
      const double silent_s = std::chrono::duration<double>(now - r.last_heard).count();
      if (silent_s > rank_timeout_s_) {
        const Batch& b = r.in_flight.front();  // the batch it was working on: the hang is one of its jobs
        fail("MPI rank " + std::to_string(w) + " has sent nothing for " + std::to_string(static_cast<int>(silent_s)) +
             " s while holding work (" + std::to_string(b.end - b.begin) + " jobs from design " + to_string(jobs[b.begin].design) +
             " on terrain seed " + std::to_string(jobs[b.begin].terrain->params.seed) + "): it died or hung");
      }
    }
    wait.pause(std::chrono::milliseconds(2));
  }
  outbox.drain();
  return out;
}

}  // namespace robogan::sim
