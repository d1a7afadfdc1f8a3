#pragma once
// A policy's graph as Graphviz text (`tpg inspect --dot`, the Python binding's Agent.dot()): root
// team red, other teams pink, learners that won in `trace` dark blue, atomic actions and action
// programs yellow.

#include <string>

#include "tpg/graph/graph.hpp"
#include "tpg/graph/policy.hpp"
#include "tpg/graph/tracer.hpp"

namespace tpg {

std::string policy_dot(const Graph& g, const Policy& p, const RecordingTracer& trace);

}  // namespace tpg
