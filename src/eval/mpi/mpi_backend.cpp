// The MPI evaluation backend (include/tpg/eval/mpi_backend.hpp). Built only when CMake finds MPI;
// mpi_stub.cpp stands in otherwise.
//
// Protocol (MPI_COMM_WORLD, MPI_BYTE messages; rank 0 and worker w talk in order, as MPI keeps the
// order of messages between a pair):
//   kHello  w -> 0   the worker's thread count (int32)
//   kWork   0 -> w   a unit: batch number, unit number, memory layout and chain cells (if any), the
//                    unit's policies (key; the encoding only if w does not hold it), its jobs
//   kResult w -> 0   unit number, results in the unit's job order, the chain's cells after it
//   kError  w -> 0   a message: the unit failed (rank 0 throws it)
//   kStop   0 -> w   leave serve()
// Both sides keep the same cache bookkeeping: a policy is marked with the batch (one evaluate()
// call) that last used it, and when a unit of a new batch arrives, every policy not used in this
// batch or the previous one is dropped, so surviving agents are not resent and the cache stays
// the size of about two populations.

#include <mpi.h>

#include <time.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "tpg/eval/mpi_backend.hpp"
#include "tpg/eval/wire.hpp"

namespace tpg::mpi {
namespace {

enum Tag : int { kHello = 1, kWork = 2, kResult = 3, kError = 4, kStop = 5 };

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
    std::size_t done = 0, total_units = 0;
    std::map<std::uint64_t, std::vector<std::size_t>> pending;  // unit number -> job indices
    std::map<std::uint64_t, int> pending_chain;
    std::vector<int> in_flight(threads_.size(), 0);
    auto send_next = [&](int w) {
      std::vector<std::size_t> unit;
      int chain = -1;
      if (!next_unit(w, unit, chain)) return false;
      const std::uint64_t id = ++unit_seq_;
      send_unit(w, id, unit, chain);
      pending[id] = std::move(unit);
      pending_chain[id] = chain;
      ++in_flight[static_cast<std::size_t>(w)];
      ++total_units;
      return true;
    };
    // Two units in flight per worker: the next one waits in the worker's queue while it plays.
    for (int round = 0; round < 2; ++round)
      for (int w = 1; w <= workers_; ++w) send_next(w);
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
      ++done;
      finish_sends(false);
      send_next(w);
    }
    finish_sends(true);
    g_traffic.units += total_units;
    g_traffic.jobs += jobs.size();
    (void)done;
  }

 private:
  // Memory runs: each chain's jobs in job order are one unit, every chain -1 job is its own (as the
  // thread backend groups them). Without memory the queue is the jobs in order, cut per request.
  void build_groups() {
    groups_.clear();
    next_group_ = 0;
    next_job_ = 0;
    if (!memory_->layout) return;
    std::vector<std::int64_t> group_of_chain(memory_->chains ? memory_->chains->size() : 0, -1);
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
      const std::int32_t c = jobs_[i].memory_chain;
      if (c < 0) {
        groups_.push_back({i});
        continue;
      }
      if (!memory_->chains || static_cast<std::size_t>(c) >= memory_->chains->size())
        throw std::invalid_argument("evaluation job " + std::to_string(jobs_[i].job_id) + " names memory chain " +
                                    std::to_string(c) + ", which the batch does not have");
      if (group_of_chain[static_cast<std::size_t>(c)] < 0) {
        group_of_chain[static_cast<std::size_t>(c)] = static_cast<std::int64_t>(groups_.size());
        groups_.emplace_back();
      }
      groups_[static_cast<std::size_t>(group_of_chain[static_cast<std::size_t>(c)])].push_back(i);
    }
  }

  bool next_unit(int w, std::vector<std::size_t>& unit, int& chain) {
    chain = -1;
    if (memory_->layout) {
      if (next_group_ == groups_.size()) return false;
      unit = groups_[next_group_++];
      const std::int32_t c = jobs_[unit.front()].memory_chain;
      chain = c;
      return true;
    }
    if (next_job_ == jobs_.size()) return false;
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(threads_[static_cast<std::size_t>(w)]),
                                                jobs_.size() - next_job_);
    unit.clear();
    for (std::size_t k = 0; k < n; ++k) unit.push_back(next_job_++);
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
  const std::unique_ptr<EvaluationBackend> local = make_tbb_backend(threads);
  {
    wire::Writer h;
    h.put<std::int32_t>(local->threads());
    check(MPI_Send(h.bytes().data(), static_cast<int>(h.bytes().size()), MPI_BYTE, 0, kHello, MPI_COMM_WORLD),
          "MPI_Send");
  }
  struct Entry {
    wire::OwnedPolicy policy;
    std::uint64_t batch = 0;
  };
  std::unordered_map<wire::PolicyKey, Entry, wire::PolicyKeyHash> cache;
  std::uint64_t current = 0;
  for (;;) {
    const MPI_Status st = wait_message(0, -1);
    const std::vector<char> b = receive(st);
    if (st.MPI_TAG == kStop) return;
    std::uint64_t id = 0;
    try {
      wire::Reader r(b);
      const std::uint64_t batch = r.get<std::uint64_t>();
      id = r.get<std::uint64_t>();
      if (batch != current) {
        for (auto it = cache.begin(); it != cache.end();) it = it->second.batch + 1 < batch ? cache.erase(it) : std::next(it);
        current = batch;
      }
      MemoryLayout layout;
      std::vector<std::vector<double>> chains;
      MemoryBank bank;
      int chain = -1;
      if (r.get<std::uint8_t>()) {
        layout = wire::get_layout(r);
        bank.layout = &layout;
        chain = r.get<std::int32_t>();
        if (chain >= 0) chains.push_back(r.get_vector<double>());
        bank.chains = &chains;
      }
      const std::uint64_t np = r.get<std::uint64_t>();
      std::vector<Policy> policies;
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
        policies.push_back(it->second.policy.policy);
      }
      const std::uint64_t nj = r.get<std::uint64_t>();
      std::vector<EvalJob> jobs;
      for (std::uint64_t k = 0; k < nj; ++k) jobs.push_back(wire::get_job(r));
      std::vector<EvalResult> results(jobs.size());
      local->evaluate(policies, jobs, results, bank);
      wire::Writer out;
      out.put(id);
      out.put<std::uint64_t>(results.size());
      for (const EvalResult& res : results) wire::put_result(out, res);
      if (chain >= 0) out.put_vector(chains[0]);
      check(MPI_Send(out.bytes().data(), static_cast<int>(out.bytes().size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD),
            "MPI_Send");
    } catch (const std::exception& e) {
      wire::Writer err;
      err.put_string(e.what());
      MPI_Send(err.bytes().data(), static_cast<int>(err.bytes().size()), MPI_BYTE, 0, kError, MPI_COMM_WORLD);
    }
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
