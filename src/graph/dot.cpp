#include "tpg/graph/dot.hpp"

#include <fmt/format.h>

#include <vector>

namespace tpg {

std::string policy_dot(const Graph& g, const Policy& p, const RecordingTracer& trace) {
  std::vector<bool> won(p.learner_ids.size(), false);
  for (const auto& w : trace.wins) won[w.learner] = true;
  std::string s = "digraph tpg {\n  rankdir=TB;\n  node [fontname=\"Helvetica\"];\n";
  for (std::size_t i = 0; i < p.team_ids.size(); ++i)
    s += fmt::format("  T{} [shape=triangle,style=filled,fillcolor=\"{}\",label=\"T{}\"];\n", p.team_ids[i],
                     i == 0 ? "#e05050" : "#f0a0a0", p.team_ids[i]);
  for (std::size_t i = 0; i < p.learner_ids.size(); ++i) {
    const LearnerId l = p.learner_ids[i];
    const Learner& L = g.learner(l);
    s += fmt::format("  L{} [shape=box,style=filled,fillcolor=\"{}\",label=\"L{}\\n{} bid inst\"];\n", l,
                     won[i] ? "#6090e0" : "#c0d0f0", l, L.bid.instructions.size());
    if (L.action_type == ActionType::kTeam) {
      s += fmt::format("  L{} -> T{};\n", l, L.team);
    } else {
      const std::string label = L.action_type == ActionType::kAtomic
                                    ? fmt::format("a={}", L.atomic)
                                    : fmt::format("prog {}", L.action_program.instructions.size());
      s += fmt::format("  A{} [shape=ellipse,style=filled,fillcolor=\"#f0e060\",label=\"{}\"];\n  L{} -> A{};\n", l,
                       label, l, l);
    }
  }
  for (std::size_t i = 0; i < p.team_ids.size(); ++i)
    for (LearnerId l : g.team(p.team_ids[i]).learners) s += fmt::format("  T{} -> L{};\n", p.team_ids[i], l);
  s += "}\n";
  return s;
}

}  // namespace tpg
