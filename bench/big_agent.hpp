#pragma once
// A champion file with one root team of many learners (issue 31: a 300,000-learner team used to hang
// every reader), built in memory from a small valid agent so that no huge file is committed. Shared
// by bench_loader (load time per learner) and make_big_agent (a file for timing the CLI).

#include <cstdint>
#include <string>

#include "tpg/envs/registry.hpp"
#include "tpg/io/files.hpp"

namespace tpg::bench {

/// The text of `base` (a tpg-agent file with a discrete action space and the ops add, sub, mul,
/// div) with its root team replaced by one team holding `learners` atomic learners (ids 1 ...
/// learners; the team's id is learners + 1). Every bid program is one instruction
/// `r0 = r0 op input[id % inputs]` (op: add, sub, mul, div by id); the actions alternate over the
/// action space.
inline std::string big_team_agent_text(const std::string& base, std::uint32_t learners) {
  AgentFile f = read_agent_file(base);
  const EnvInfo env = env_info(f.config.env);
  const std::uint32_t inputs = static_cast<std::uint32_t>(env.observation.dim);
  const std::int64_t actions = env.action.n;
  Graph g;
  Team team;
  team.meta.uid = std::uint64_t{learners} + 1;
  team.fitness = 0.0;
  team.learners.reserve(learners);
  for (std::uint32_t k = 1; k <= learners; ++k) {
    Learner L;
    L.bid.instructions.push_back(Instruction{k % inputs, 0, static_cast<Op>(k % 4), Mode::kInput, 0});
    L.action_type = ActionType::kAtomic;
    L.atomic = static_cast<std::int64_t>(k) % actions;
    L.meta.uid = k;
    g.place_learner(k, std::move(L));
    team.learners.push_back(k);
  }
  g.place_team(learners + 1, std::move(team));
  g.rebuild_counts();
  f.graph = std::move(g);
  f.root = learners + 1;
  return agent_file_json(f, env);
}

}  // namespace tpg::bench
