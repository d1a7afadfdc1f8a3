#pragma once
// The observation entries an agent can read (issue 34): the input operands of its effective code.
// The episode runner hands them to environments that can write part of an observation only
// (ObservesSparsely, tpg/envs/env.hpp: ViZDoom then renders only those pixels), so an agent's
// decisions, and every result, are the same as with full observations.

#include <cstdint>
#include <span>
#include <vector>

#include "tpg/graph/policy.hpp"

namespace tpg {

/// Appends the inputs `p`'s programs read (bid and action programs of every learner it reaches, or
/// the GP program) to `out`, unsorted. An instruction whose op ignores its source (neg) reads nothing.
void append_observed_inputs(const Policy& p, std::vector<std::uint32_t>& out);

/// The inputs `p` reads, sorted and distinct: Policy::inputs where make_policy filled it, else
/// computed into `scratch`.
std::span<const std::uint32_t> observed_inputs(const Policy& p, std::vector<std::uint32_t>& scratch);

/// Sorts `inputs` and drops repeats.
void sort_distinct(std::vector<std::uint32_t>& inputs);

/// Whether episode runners give environments the agent's inputs (default true). Off, every
/// observation is written in full; tests and benchmarks switch it to compare. Process-wide.
bool sparse_observations();
void set_sparse_observations(bool on);

}  // namespace tpg
