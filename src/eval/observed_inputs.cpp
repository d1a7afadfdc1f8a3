#include "tpg/eval/observed_inputs.hpp"

#include <algorithm>
#include <atomic>

namespace tpg {
namespace {

std::atomic<bool> g_sparse{true};

void append_program(const ExecInstruction* code, std::uint32_t n, std::vector<std::uint32_t>& out) {
  // The fused code is 2 * op + mode; mode 1 reads in[src]. Memory ops are lowered with mode 0.
  constexpr std::uint8_t kNegInput = 2 * static_cast<std::uint8_t>(Op::kNeg) + 1;
  for (std::uint32_t i = 0; i < n; ++i)
    if ((code[i].code & 1u) != 0 && code[i].code != kNegInput) out.push_back(code[i].src);
}

}  // namespace

void append_observed_inputs(const Policy& p, std::vector<std::uint32_t>& out) {
  for (const Policy::LearnerNode& L : p.learners) {
    if (L.bid != nullptr) append_program(L.bid, L.bid_len, out);
    if (L.act != nullptr) append_program(L.act, L.act_len, out);
  }
}

void sort_distinct(std::vector<std::uint32_t>& inputs) {
  std::sort(inputs.begin(), inputs.end());
  inputs.erase(std::unique(inputs.begin(), inputs.end()), inputs.end());
}

bool sparse_observations() { return g_sparse.load(std::memory_order_relaxed); }
void set_sparse_observations(bool on) { g_sparse.store(on, std::memory_order_relaxed); }

}  // namespace tpg
