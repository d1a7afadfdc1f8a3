// The MPI evaluation backend (include/tpg/eval/mpi_backend.hpp). Built only when CMake finds MPI;
// mpi_stub.cpp stands in otherwise.
//
// Protocol (MPI_COMM_WORLD, MPI_BYTE messages; rank 0 and worker w talk in order, as MPI keeps the
// order of messages between a pair):
//   kHello  w -> 0   the worker's thread count (int32)
//   kWork   0 -> w   a unit: batch number, unit number, memory layout and chain cells or start cells
//                    (if any), the
//                    unit's policies (key; the encoding only if w does not hold it), its jobs
//   kResult w -> 0   unit number, results in the unit's job order, the chain's cells after it
//   kError  w -> 0   a message: the unit failed (rank 0 throws it)
//   kStop   0 -> w   leave serve()
// Both sides keep the same cache bookkeeping: a policy is marked with the batch (one evaluate()
// call) that last used it, and when a unit of a new batch arrives, every policy not used in this
// batch or the previous one is dropped, so surviving agents are not resent and the cache stays
// the size of about two populations.

#include <mpi.h>
#include <tbb/concurrent_queue.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <time.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "tpg/eval/mpi_backend.hpp"
#include "tpg/eval/wire.hpp"

namespace tpg::mpi {
namespace {

enum Tag : int { kHello = 1, kWork = 2, kResult = 3, kError = 4, kStop = 5 };

/// A unit as a worker holds it while a task plays it.
struct Unit {
  std::uint64_t id = 0;
  bool has_memory = false;
  MemoryLayout layout;
  int chain = -1;
  std::vector<std::vector<double>> chains;  ///< the chain's cells (one), when chain >= 0
  std::unique_ptr<std::vector<double>> start;  ///< the cells chain -1 jobs start from (else cold)
  std::vector<Policy> policies;
  std::vector<EvalJob> jobs;
};

Traffic g_traffic;
bool g_stopped = false;

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI error in ") + what);
}

void nap() {  // between polls: a blocked rank must not take a core from the ranks that work
  const timespec t{0, 100000};
  nanosleep(&t, nullptr);
}

/// Waits for a message with `tag` (any tag if tag < 0) from `source` (any if < 0), polling.
MPI_Status wait_message(int source, int tag) {
  MPI_Status st;
  for (;;) {
    int flag = 0;
    check(MPI_Iprobe(source < 0 ? MPI_ANY_SOURCE : source, tag < 0 ? MPI_ANY_TAG : tag, MPI_COMM_WORLD, &flag, &st),
          "MPI_Iprobe");
    if (flag) return st;
    nap();
  }
}

std::vector<char> receive(const MPI_Status& st) {
  int n = 0;
  check(MPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  std::vector<char> buf(static_cast<std::size_t>(n));
  check(MPI_Recv(buf.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  return buf;
}

int world_size() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

class MpiBackend final : public EvaluationBackend {
 public:
  // Sends still in flight when the backend goes (an error unwinding to MPI_Abort) keep their
  // buffers: MPI may still read them.
  ~MpiBackend() override {
    if (!sends_.empty()) new std::deque<Send>(std::move(sends_));  // deliberately never freed
  }

  explicit MpiBackend(int threads) : local_(make_tbb_backend(threads)), workers_(world_size() - 1) {
    // Every worker says how many threads it runs: its units are that many jobs.
    threads_.assign(static_cast<std::size_t>(workers_) + 1, 1);
    cache_.resize(threads_.size());
    cache_batch_.assign(threads_.size(), 0);
    for (int k = 0; k < workers_; ++k) {
      const MPI_Status st = wait_message(-1, kHello);
      const std::vector<char> b = receive(st);
      wire::Reader r(b);
      threads_[static_cast<std::size_t>(st.MPI_SOURCE)] = std::max(1, r.get<std::int32_t>());
    }
  }

  int max_threads() const {
    int t = 1;
    for (int w = 1; w <= workers_; ++w) t = std::max(t, threads_[static_cast<std::size_t>(w)]);
    return t;
  }

  bool distributed() const override { return workers_ > 0; }
  int threads() const override {
    int t = 0;
    for (int w = 1; w <= workers_; ++w) t += threads_[static_cast<std::size_t>(w)];
    return workers_ ? t : local_->threads();
  }

  void evaluate(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out,
                const MemoryBank& memory) override {
    if (workers_ == 0) return local_->evaluate(policies, jobs, out, memory);
    ++batch_;
    policies_ = policies;
    jobs_ = jobs;
    memory_ = &memory;
    encoded_.assign(policies.size(), {});
    keys_.assign(policies.size(), {});
    build_groups();
    std::size_t total_units = 0;
    std::map<std::uint64_t, std::vector<std::size_t>> pending;  // unit number -> job indices
    std::map<std::uint64_t, int> pending_chain;
    std::vector<int> in_flight(threads_.size(), 0);
    auto send_next = [&](int w) {
      std::vector<std::size_t> unit;
      int chain = -1;
      if (!next_unit(unit, chain)) return false;
      const std::uint64_t id = ++unit_seq_;
      send_unit(w, id, unit, chain);
      pending[id] = std::move(unit);
      pending_chain[id] = chain;
      ++in_flight[static_cast<std::size_t>(w)];
      ++total_units;
      return true;
    };
    // Two units in flight per worker thread: the next ones wait in the worker's queue while it plays.
    for (int round = 0; round < 2 * max_threads(); ++round)
      for (int w = 1; w <= workers_; ++w)
        if (in_flight[static_cast<std::size_t>(w)] < 2 * threads_[static_cast<std::size_t>(w)]) send_next(w);
    while (!pending.empty()) {
      const MPI_Status st = wait_message(-1, -1);
      const std::vector<char> b = receive(st);
      g_traffic.bytes_received += b.size();
      const int w = st.MPI_SOURCE;
      if (st.MPI_TAG == kError) {
        wire::Reader r(b);
        throw std::runtime_error("evaluation failed on MPI rank " + std::to_string(w) + ": " + r.get_string());
      }
      if (st.MPI_TAG != kResult) throw std::runtime_error("unexpected MPI message from rank " + std::to_string(w));
      wire::Reader r(b);
      const std::uint64_t id = r.get<std::uint64_t>();
      const auto it = pending.find(id);
      if (it == pending.end()) throw std::runtime_error("MPI rank " + std::to_string(w) + " returned an unknown unit");
      const std::uint64_t n = r.get<std::uint64_t>();
      if (n != it->second.size()) throw std::runtime_error("MPI result of the wrong size");
      for (std::size_t k = 0; k < n; ++k) out[it->second[k]] = wire::get_result(r);
      const int chain = pending_chain[id];
      if (chain >= 0) (*memory.chains)[static_cast<std::size_t>(chain)] = r.get_vector<double>();
      pending.erase(it);
      pending_chain.erase(id);
      --in_flight[static_cast<std::size_t>(w)];
      finish_sends(false);
      send_next(w);
    }
    finish_sends(true);
    g_traffic.units += total_units;
    g_traffic.jobs += jobs.size();
  }

 private:
  // Memory runs: each chain's jobs in job order are one unit, every chain -1 job is its own (as the
  // thread backend groups them). Without memory the queue is the jobs in order, cut per request.
  void build_groups() {
    groups_.clear();
    next_group_ = 0;
    next_job_ = 0;
    if (memory_->layout) groups_ = memory_groups(jobs_, *memory_);
  }

  bool next_unit(std::vector<std::size_t>& unit, int& chain) {
    chain = -1;
    if (memory_->layout) {
      if (next_group_ == groups_.size()) return false;
      unit = groups_[next_group_++];
      const std::int32_t c = jobs_[unit.front()].memory_chain;
      chain = c;
      return true;
    }
    if (next_job_ == jobs_.size()) return false;
    unit.assign(1, next_job_++);
    return true;
  }

  const std::vector<char>& encoding(std::uint32_t p) {
    if (encoded_[p].empty()) {
      wire::Writer w;
      wire::put_policy(w, policies_[p]);
      encoded_[p] = std::move(w.bytes());
      keys_[p] = wire::policy_key(encoded_[p]);
    }
    return encoded_[p];
  }

  void send_unit(int w, std::uint64_t id, const std::vector<std::size_t>& unit, int chain) {
    auto& cache = cache_[static_cast<std::size_t>(w)];
    if (cache_batch_[static_cast<std::size_t>(w)] != batch_) {  // the worker evicts alike on receipt
      for (auto it = cache.begin(); it != cache.end();) it = it->second + 1 < batch_ ? cache.erase(it) : std::next(it);
      cache_batch_[static_cast<std::size_t>(w)] = batch_;
    }
    wire::Writer m;
    m.put(batch_);
    m.put(id);
    m.put<std::uint8_t>(memory_->layout ? 1 : 0);
    if (memory_->layout) {
      wire::put_layout(m, *memory_->layout);
      m.put<std::int32_t>(chain >= 0 ? 0 : -1);
      if (chain >= 0) {
        std::vector<double> cells = (*memory_->chains)[static_cast<std::size_t>(chain)];
        cells.resize(memory_->layout->cells(), 0.0);
        m.put_vector(cells);
      } else {
        m.put<std::uint8_t>(memory_->start ? 1 : 0);  // the start of chain -1 jobs (else cold)
        if (memory_->start) m.put_vector(*memory_->start);
      }
    }
    // The unit's distinct policies, in first-use order; jobs name them by position.
    std::vector<std::uint32_t> distinct;
    std::unordered_map<std::uint32_t, std::uint32_t> local;
    for (std::size_t i : unit) {
      const std::uint32_t p = jobs_[i].agent.index;
      if (local.emplace(p, static_cast<std::uint32_t>(distinct.size())).second) distinct.push_back(p);
    }
    m.put<std::uint64_t>(distinct.size());
    for (std::uint32_t p : distinct) {
      const std::vector<char>& e = encoding(p);
      const wire::PolicyKey k = keys_[p];
      m.put(k.hash);
      m.put(k.size);
      const bool held = cache.count(k) > 0;
      m.put<std::uint8_t>(held ? 0 : 1);
      if (!held) {
        m.put_bytes(e);
        ++g_traffic.policies_sent;
        g_traffic.policy_bytes_sent += e.size();
      } else {
        ++g_traffic.policies_cached;
      }
      cache[k] = batch_;
    }
    m.put<std::uint64_t>(unit.size());
    for (std::size_t i : unit) {
      EvalJob j = jobs_[i];
      j.agent.index = local.at(j.agent.index);
      j.memory_chain = chain >= 0 ? 0 : -1;
      wire::put_job(m, j);
    }
    sends_.push_back({MPI_REQUEST_NULL, std::move(m.bytes())});
    Send& s = sends_.back();
    g_traffic.bytes_sent += s.buf.size();
    check(MPI_Isend(s.buf.data(), static_cast<int>(s.buf.size()), MPI_BYTE, w, kWork, MPI_COMM_WORLD, &s.req),
          "MPI_Isend");
  }

  // Frees the buffers of completed sends (all of them, waiting, at the end of a batch).
  void finish_sends(bool all) {
    for (auto it = sends_.begin(); it != sends_.end();) {
      int flag = 0;
      if (all)
        check(MPI_Wait(&it->req, MPI_STATUS_IGNORE), "MPI_Wait");
      else
        check(MPI_Test(&it->req, &flag, MPI_STATUS_IGNORE), "MPI_Test");
      it = all || flag ? sends_.erase(it) : std::next(it);
    }
  }

  struct Send {
    MPI_Request req;
    std::vector<char> buf;
  };

  std::unique_ptr<EvaluationBackend> local_;
  int workers_;
  std::vector<int> threads_;  // per rank (index 0 unused)
  std::vector<std::unordered_map<wire::PolicyKey, std::uint64_t, wire::PolicyKeyHash>> cache_;  // key -> last batch
  std::vector<std::uint64_t> cache_batch_;
  std::uint64_t batch_ = 0, unit_seq_ = 0;
  std::span<const Policy> policies_;
  std::span<const EvalJob> jobs_;
  const MemoryBank* memory_ = nullptr;
  std::vector<std::vector<char>> encoded_;
  std::vector<wire::PolicyKey> keys_;
  std::vector<std::vector<std::size_t>> groups_;
  std::size_t next_group_ = 0, next_job_ = 0;
  std::deque<Send> sends_;
};

}  // namespace

bool available() { return true; }

World init() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  }
  World w;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

std::unique_ptr<EvaluationBackend> make_backend(int threads) { return std::make_unique<MpiBackend>(threads); }

void serve(int threads) {
  // The main thread does all MPI calls (MPI_THREAD_FUNNELED) and the cache bookkeeping; each unit
  // runs as a task on `threads` threads and hands its encoded result back through a queue, so a long
  // episode holds one thread, not the rank.
  // Units are enqueued into an arena whose slots are all for TBB's worker threads (the main thread
  // never plays), and the global pool is raised to match (by default it holds cores - 1 workers).
  const int slots = threads > 0 ? threads : tbb::info::default_concurrency();
  tbb::global_control pool(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(slots) + 1);
  tbb::task_arena arena(slots, 0);
  {
    wire::Writer h;
    h.put<std::int32_t>(slots);
    check(MPI_Send(h.bytes().data(), static_cast<int>(h.bytes().size()), MPI_BYTE, 0, kHello, MPI_COMM_WORLD),
          "MPI_Send");
  }
  struct Entry {
    wire::OwnedPolicy policy;
    std::uint64_t batch = 0;
  };
  struct Done {
    int tag;
    std::vector<char> bytes;
  };
  std::unordered_map<wire::PolicyKey, Entry, wire::PolicyKeyHash> cache;
  tbb::concurrent_queue<Done> done;
  tbb::enumerable_thread_specific<std::unique_ptr<EpisodeRunner>> runners;
  tbb::enumerable_thread_specific<std::vector<double>> colds;
  std::uint64_t current = 0;
  int running = 0;
  auto send_done = [&] {
    Done d;
    bool any = false;
    while (done.try_pop(d)) {
      check(MPI_Send(d.bytes.data(), static_cast<int>(d.bytes.size()), MPI_BYTE, 0, d.tag, MPI_COMM_WORLD),
            "MPI_Send");
      --running;
      any = true;
    }
    return any;
  };
  for (;;) {
    const bool sent = send_done();
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
    if (!flag) {
      if (!sent) nap();
      continue;
    }
    const std::vector<char> b = receive(st);
    if (st.MPI_TAG == kStop) {  // rank 0 stops only with no unit out, but be sure
      while (running > 0)
        if (!send_done()) nap();
      return;
    }
    auto unit = std::make_shared<Unit>();
    try {
      wire::Reader r(b);
      const std::uint64_t batch = r.get<std::uint64_t>();
      unit->id = r.get<std::uint64_t>();
      if (batch != current) {  // rank 0 starts a batch only when the last one's units are all back
        for (auto it = cache.begin(); it != cache.end();) it = it->second.batch + 1 < batch ? cache.erase(it) : std::next(it);
        current = batch;
      }
      if (r.get<std::uint8_t>()) {
        unit->layout = wire::get_layout(r);
        unit->has_memory = true;
        unit->chain = r.get<std::int32_t>();
        if (unit->chain >= 0)
          unit->chains.push_back(r.get_vector<double>());
        else if (r.get<std::uint8_t>())
          unit->start = std::make_unique<std::vector<double>>(r.get_vector<double>());
      }
      const std::uint64_t np = r.get<std::uint64_t>();
      for (std::uint64_t k = 0; k < np; ++k) {
        wire::PolicyKey key;
        key.hash = r.get<std::uint64_t>();
        key.size = r.get<std::uint64_t>();
        if (r.get<std::uint8_t>()) {
          const std::span<const char> e = r.get_bytes();
          wire::Reader pr(e);
          cache[key] = Entry{wire::get_policy(pr), batch};
        }
        const auto it = cache.find(key);
        if (it == cache.end()) throw std::runtime_error("a unit names a policy this worker does not hold");
        it->second.batch = batch;
        unit->policies.push_back(it->second.policy.policy);  // its code stays in the cache entry
      }
      const std::uint64_t nj = r.get<std::uint64_t>();
      for (std::uint64_t k = 0; k < nj; ++k) unit->jobs.push_back(wire::get_job(r));
    } catch (const std::exception& e) {
      wire::Writer err;
      err.put_string(e.what());
      done.push({kError, std::move(err.bytes())});
      ++running;
      continue;
    }
    ++running;
    arena.enqueue([&, unit] {
      {
        Done d{kResult, {}};
        try {
          MemoryBank bank;
          if (unit->has_memory) {
            bank.layout = &unit->layout;
            bank.chains = &unit->chains;
            bank.start = unit->start.get();
          }
          wire::Writer out;
          out.put(unit->id);
          out.put<std::uint64_t>(unit->jobs.size());
          std::unique_ptr<EpisodeRunner>& runner = runners.local();
          for (const EvalJob& j : unit->jobs)
            wire::put_result(out, run_job(unit->policies[j.agent.index], j, bank, runner, colds.local()));
          if (unit->chain >= 0) out.put_vector(unit->chains[0]);
          d.bytes = std::move(out.bytes());
        } catch (const std::exception& e) {
          wire::Writer err;
          err.put_string(e.what());
          d = Done{kError, std::move(err.bytes())};
        }
        done.push(std::move(d));
      }
    });
  }
}

void stop_workers() {
  if (g_stopped) return;
  g_stopped = true;
  const int size = world_size();
  char nothing = 0;
  for (int w = 1; w < size; ++w) MPI_Send(&nothing, 0, MPI_BYTE, w, kStop, MPI_COMM_WORLD);
}

void finalize() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

void abort(int code) { MPI_Abort(MPI_COMM_WORLD, code); }

const Traffic& traffic() { return g_traffic; }

}  // namespace tpg::mpi
