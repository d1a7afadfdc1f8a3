#pragma once
// The binary messages of distributed evaluation (issue 18; docs/distributed.md): policies, jobs,
// results and memory layouts as compact byte strings. Plain field-by-field encoding in the host's
// byte order (every rank of one job runs the same binary on the same architecture); no padding
// byte is ever copied, so equal agents encode to equal bytes and their keys match across ranks.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tpg/core/memory.hpp"
#include "tpg/eval/job.hpp"
#include "tpg/graph/policy.hpp"

namespace tpg::wire {

class Writer {
 public:
  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>);
    const std::size_t n = buf_.size();
    buf_.resize(n + sizeof v);
    std::memcpy(buf_.data() + n, &v, sizeof v);
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    for (const T& x : v) put(x);
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf_.insert(buf_.end(), s.begin(), s.end());
  }
  void put_bytes(std::span<const char> b) {
    put<std::uint64_t>(b.size());
    buf_.insert(buf_.end(), b.begin(), b.end());
  }
  std::vector<char>& bytes() { return buf_; }

 private:
  std::vector<char> buf_;
};

/// Reads what Writer wrote; a short or malformed message throws std::runtime_error.
class Reader {
 public:
  explicit Reader(std::span<const char> b) : b_(b) {}
  template <class T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, b_.data() + p_, sizeof v);
    p_ += sizeof v;
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    const std::uint64_t n = get<std::uint64_t>();
    need(n * sizeof(T));
    std::vector<T> v(n);
    for (T& x : v) x = get<T>();
    return v;
  }
  std::string get_string() {
    const std::uint64_t n = get<std::uint64_t>();
    need(n);
    std::string s(b_.data() + p_, n);
    p_ += n;
    return s;
  }
  std::span<const char> get_bytes() {
    const std::uint64_t n = get<std::uint64_t>();
    need(n);
    const std::span<const char> s = b_.subspan(p_, n);
    p_ += n;
    return s;
  }
  bool done() const { return p_ == b_.size(); }

 private:
  void need(std::uint64_t n) const {
    if (n > b_.size() - p_) throw std::runtime_error("truncated evaluation message");
  }
  std::span<const char> b_;
  std::size_t p_ = 0;
};

/// A policy decoded on a worker: the flat Policy with its code in storage it owns.
struct OwnedPolicy {
  Policy policy;
  std::vector<ExecInstruction> code;
  OwnedPolicy() = default;
  OwnedPolicy(const OwnedPolicy&) = delete;
  OwnedPolicy& operator=(const OwnedPolicy&) = delete;
  OwnedPolicy(OwnedPolicy&&) = default;  // the code's buffer moves with it, pointers stay valid
  OwnedPolicy& operator=(OwnedPolicy&&) = default;
};

/// Everything a Policy holds, its effective code included (the genome beyond it is not needed).
void put_policy(Writer& w, const Policy& p);
OwnedPolicy get_policy(Reader& r);

/// The key a policy is cached by on workers: a 64-bit hash of its encoding and the encoding's length.
/// Two different agents of the same encoded length collide with probability 2^-64 per pair; a run
/// sends some 10^6 distinct agents, so about 10^-8 over a run: accepted (a full-content check would
/// send every agent again).
struct PolicyKey {
  std::uint64_t hash = 0;
  std::uint64_t size = 0;
  bool operator==(const PolicyKey&) const = default;
};
PolicyKey policy_key(std::span<const char> encoded);
struct PolicyKeyHash {
  std::size_t operator()(const PolicyKey& k) const { return static_cast<std::size_t>(k.hash ^ (k.size * 0x9e3779b97f4a7c15ULL)); }
};

void put_job(Writer& w, const EvalJob& j);
EvalJob get_job(Reader& r);
void put_result(Writer& w, const EvalResult& res);
EvalResult get_result(Reader& r);
void put_layout(Writer& w, const MemoryLayout& m);
MemoryLayout get_layout(Reader& r);

}  // namespace tpg::wire
