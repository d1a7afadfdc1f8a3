#include "tpg/eval/observed_inputs.hpp"

#include <algorithm>
#include <atomic>

namespace tpg {
namespace {

std::atomic<bool> g_sparse{true};

}  // namespace

void append_observed_inputs(const Policy& p, std::vector<std::uint32_t>& out) {
  if (p.inputs_known)
    out.insert(out.end(), p.inputs.begin(), p.inputs.end());
  else
    append_program_inputs(p, out);
}

std::span<const std::uint32_t> observed_inputs(const Policy& p, std::vector<std::uint32_t>& scratch) {
  if (p.inputs_known) return p.inputs;
  scratch.clear();
  append_program_inputs(p, scratch);
  sort_distinct(scratch);
  return scratch;
}

void sort_distinct(std::vector<std::uint32_t>& inputs) {
  std::sort(inputs.begin(), inputs.end());
  inputs.erase(std::unique(inputs.begin(), inputs.end()), inputs.end());
}

bool sparse_observations() { return g_sparse.load(std::memory_order_relaxed); }
void set_sparse_observations(bool on) { g_sparse.store(on, std::memory_order_relaxed); }

}  // namespace tpg
