#include "tpg/evolve/variation.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cassert>
#include <optional>
#include <utility>

namespace tpg {

VariationContext make_variation_context(const RunConfig& config, const EnvInfo& env) {
  VariationContext v;
  v.evo = config.evo;
  v.algorithm = config.algorithm;
  v.action = config.algorithm == Algorithm::kGp ? ActionKind::kProgram : config.action;
  v.action_space = env.action;
  v.num_inputs = static_cast<std::uint32_t>(env.observation.dim);
  v.act_atom = config.algorithm == Algorithm::kSbb ? 1.0 : config.evo.act_atom;
  const std::vector<Op> ops = resolve_ops(config.ops);

  if (v.action == ActionKind::kDiscrete) {
    if (env.action.kind != SpaceKind::kDiscrete && env.action.kind != SpaceKind::kMultiButton)
      throw ConfigError(
          fmt::format("action = \"discrete\" (TPGd atomic actions) needs a Discrete or MultiButton action space, but "
                      "{} has {}; use action = \"program\"",
                      env.id, env.action.describe()));
    v.num_atomic = env.action.n;
  }
  const std::uint32_t outputs =
      static_cast<std::uint32_t>(env.action.kind == SpaceKind::kDiscrete ? 1 : env.action.dim);
  if (v.action == ActionKind::kProgram && config.evo.actProg_regs < outputs)
    throw ConfigError(fmt::format(
        "actProg_regs = {} is smaller than the action size of {} ({}); the thesis requires actProg_regs >= |A|",
        config.evo.actProg_regs, env.id, outputs));

  // The indexed memory has L columns of MaxReg = prog_regs cells (tpg-semantics.md section 7); a read's
  // src addresses a cell, so with the memory on src ranges over the cells too.
  const std::uint32_t cells = config.memory.on() ? config.memory.columns * config.evo.prog_regs : 0;
  v.bid_shape = ProgramShape{v.num_inputs, config.evo.prog_regs, 1, config.registers, cells};
  v.act_shape = ProgramShape{v.num_inputs, config.evo.actProg_regs, outputs, config.registers, cells};
  auto variation = [&](std::uint32_t regs, std::uint32_t max_init) {
    ProgramVariation pv;
    pv.ops = ops;
    pv.num_registers = regs;
    pv.src_range = std::max({v.num_inputs, regs, cells});
    pv.max_init = max_init;
    pv.inst_del = config.evo.inst_del;
    pv.inst_add = config.evo.inst_add;
    pv.inst_swp = config.evo.inst_swp;
    pv.inst_mut = config.evo.inst_mut;
    pv.prog_max = config.evo.prog_max;
    pv.loop = config.evo.mutation_loop;
    return pv;
  };
  v.bid_variation = variation(config.evo.prog_regs, config.evo.prog_maxInit);
  v.act_variation = variation(config.evo.actProg_regs, config.evo.actProg_maxInit);
  return v;
}

Learner random_learner(const VariationContext& v, Rng& rng, std::int64_t atomic_action, GenomeMeta meta) {
  Learner L;
  L.bid.instructions = random_program(v.bid_variation, rng);
  compile(L.bid, v.bid_shape);
  if (v.action == ActionKind::kDiscrete) {
    L.action_type = ActionType::kAtomic;
    L.atomic = atomic_action;
  } else {
    L.action_type = ActionType::kProgram;
    L.action_program.instructions = random_program(v.act_variation, rng);
    compile(L.action_program, v.act_shape);
  }
  L.meta = meta;
  return L;
}

void initial_population(Graph& g, const VariationContext& v, std::uint64_t seed, Purpose purpose,
                        std::uint64_t stream_generation, Provenance provenance, std::uint32_t created_gen) {
  for (std::uint32_t i = 0; i < v.evo.N; ++i) {
    Rng rng = make_stream(seed, purpose, stream_generation, i);
    const std::uint32_t size =
        v.evo.team_min + static_cast<std::uint32_t>(rng.index(v.evo.team_maxInit - v.evo.team_min + 1));
    Team team;
    std::int64_t first_action = 0;
    for (std::uint32_t k = 0; k < size; ++k) {
      std::int64_t a = 0;
      if (v.action == ActionKind::kDiscrete) {
        a = static_cast<std::int64_t>(rng.index(static_cast<std::size_t>(v.num_atomic)));
        // The second learner differs from the first, so every team starts with two distinct actions.
        if (k == 0) first_action = a;
        if (k == 1 && v.num_atomic > 1 && a == first_action)
          a = (a + 1 + static_cast<std::int64_t>(rng.index(static_cast<std::size_t>(v.num_atomic - 1)))) % v.num_atomic;
      }
      GenomeMeta meta{g.next_uid(), created_gen, 0, provenance};
      team.learners.push_back(g.add_learner(random_learner(v, rng, a, meta)));
    }
    team.meta = GenomeMeta{g.next_uid(), created_gen, 0, provenance};
    g.add_team(std::move(team));
  }
}

std::uint32_t mutation_rounds(const Rampancy& r, std::uint32_t g, Rng& rng) {
  if (r.freq == 0 || g == 0 || g % r.freq != 0) return 1;
  return static_cast<std::uint32_t>(rng.integers(r.r_min, static_cast<std::int64_t>(r.r_max) + 1));
}

TeamId clone_team(Graph& g, TeamId parent, std::uint32_t generation) {
  Team child;
  child.learners = g.team(parent).learners;
  child.meta = GenomeMeta{g.next_uid(), generation, g.team(parent).meta.uid, g.team(parent).meta.provenance};
  return g.add_team(std::move(child));
}

bool keeps_distinct_actions(const VariationContext& v) {
  return v.action == ActionKind::kDiscrete && v.evo.distinct_actions == DistinctActions::kKept;
}

namespace {

// An action's identity for the distinct-actions rule: (0, value) for an atomic action, (1, target)
// for a team pointer (TPGd learners hold no action programs).
std::pair<int, std::int64_t> action_key(const Learner& L) {
  return L.action_type == ActionType::kTeam ? std::pair<int, std::int64_t>{1, L.team}
                                            : std::pair<int, std::int64_t>{0, L.atomic};
}

}  // namespace

std::size_t distinct_actions(const Graph& g, TeamId t, std::size_t skip) {
  const auto& ls = g.team(t).learners;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ls.size(); ++i) {
    if (i == skip) continue;
    const auto key = action_key(g.learner(ls[i]));
    bool seen = false;
    for (std::size_t j = 0; j < i && !seen; ++j) seen = j != skip && action_key(g.learner(ls[j])) == key;
    n += !seen;
  }
  return n;
}

namespace {

// Deleting (or re-pointing) a learner must not take the team below two distinct actions, nor below
// what it has if it already has fewer (a one-action TPGd space, a file made elsewhere).
bool keeps_two_actions_without(const Graph& g, TeamId t, std::size_t position) {
  return distinct_actions(g, t, position) >= std::min<std::size_t>(2, distinct_actions(g, t));
}

// A uniform draw from 0..n-1 leaving out the values in `excluded` (sorted, distinct, each < n);
// with one excluded value c it is the draw "index(n - 1), then skip c" of an ordinary TPGd action
// mutation. Returns -1 when nothing is left.
std::int64_t draw_action_except(std::int64_t n, std::vector<std::int64_t> excluded, Rng& rng) {
  std::sort(excluded.begin(), excluded.end());
  excluded.erase(std::unique(excluded.begin(), excluded.end()), excluded.end());
  const std::int64_t left = n - static_cast<std::int64_t>(excluded.size());
  if (left <= 0) return -1;
  auto a = static_cast<std::int64_t>(rng.index(static_cast<std::size_t>(left)));
  for (std::int64_t x : excluded)
    if (a >= x) ++a;
  return a;
}

std::size_t atomic_count(const Graph& g, TeamId t) {
  std::size_t n = 0;
  for (LearnerId l : g.team(t).learners) n += g.learner(l).is_atomic();
  return n;
}

// Action mutation (section 3): with act_atom (or always, for the team's last atomic learner) the
// action becomes / stays atomic, else a pointer to a different team from the team pool.
// With distinct_actions = "kept" (thesis-text), when every other learner of the team shares one
// action X, the new action must differ from X, so the team keeps two distinct actions; when no such
// action exists (two atomic actions, the other being X) the action stays as it is.
void mutate_action(Graph& g, TeamId t, std::size_t position, const Pools& pools, const VariationContext& v,
                   Rng& rng) {
  const LearnerId l = g.team(t).learners[position];
  Learner& L = g.learner(l);
  const bool last_atomic = L.is_atomic() && atomic_count(g, t) == 1;
  // The one action all other learners share, if the rule binds.
  std::optional<std::pair<int, std::int64_t>> other;
  if (keeps_distinct_actions(v) && distinct_actions(g, t, position) == 1) {
    const auto& ls = g.team(t).learners;
    other = action_key(g.learner(ls[position == 0 ? 1 : 0]));
  }
  if (last_atomic || rng.flip(v.act_atom)) {
    if (v.action == ActionKind::kDiscrete) {
      std::vector<std::int64_t> excluded;
      if (L.action_type == ActionType::kAtomic && v.num_atomic > 1) excluded.push_back(L.atomic);
      if (other && other->first == 0) excluded.push_back(other->second);
      const std::int64_t a = draw_action_except(v.num_atomic, excluded, rng);
      if (a < 0) return;
      g.clear_learner_team(l);
      L.action_type = ActionType::kAtomic;
      L.atomic = a;
    } else if (L.action_type == ActionType::kProgram) {
      // Thesis 3.2: a 50/50 chance that the existing action program is modified.
      if (rng.flip(0.5)) {
        mutate_program(L.action_program.instructions, v.act_variation, rng);
        compile(L.action_program, v.act_shape);
      }
    } else {
      g.clear_learner_team(l);
      L.action_type = ActionType::kProgram;
      L.action_program.instructions = random_program(v.act_variation, rng);
      compile(L.action_program, v.act_shape);
    }
    return;
  }
  // A different team from the pool, never the team being built.
  std::vector<TeamId> candidates;
  candidates.reserve(pools.teams.size());
  for (TeamId c : pools.teams)
    if (c != t && !(L.action_type == ActionType::kTeam && c == L.team) &&
        !(other && other->first == 1 && other->second == c))
      candidates.push_back(c);
  if (candidates.empty()) return;
  const TeamId target = candidates[rng.index(candidates.size())];
  L.action_program = Program{};
  g.set_learner_team(l, target);
}

}  // namespace

MutationStats mutate_team(Graph& g, TeamId t, const Pools& pools, const VariationContext& v, Rng& rng,
                          std::uint32_t generation) {
  MutationStats st;
  const EvolutionParams& p = v.evo;
  // 1. Delete with p, p^2, ... while more than max(2, team_min) learners; never the last atomic one.
  const std::size_t min_size = std::max<std::size_t>(2, p.team_min);
  for (double prob = p.lrnr_del; g.team(t).learners.size() > min_size && rng.flip(prob); prob *= p.lrnr_del) {
    const auto& ls = g.team(t).learners;
    const bool one_atomic = atomic_count(g, t) == 1;
    std::vector<std::size_t> deletable;
    const bool keep_two = keeps_distinct_actions(v);
    for (std::size_t i = 0; i < ls.size(); ++i)
      if (!(one_atomic && g.learner(ls[i]).is_atomic()) && (!keep_two || keeps_two_actions_without(g, t, i)))
        deletable.push_back(i);
    if (deletable.empty()) break;
    g.team_remove_learner_at(t, deletable[rng.index(deletable.size())]);
    ++st.deleted;
  }
  // 2. Add with p, p^2, ... a pool learner not in the team and not pointing at it, up to team_max.
  for (double prob = p.lrnr_add; (p.team_max == 0 || g.team(t).learners.size() < p.team_max) && rng.flip(prob);
       prob *= p.lrnr_add) {
    const auto& ls = g.team(t).learners;
    std::vector<LearnerId> candidates;
    for (LearnerId l : pools.learners) {
      const Learner& L = g.learner(l);
      if (L.action_type == ActionType::kTeam && L.team == t) continue;
      if (std::find(ls.begin(), ls.end(), l) != ls.end()) continue;
      candidates.push_back(l);
    }
    if (candidates.empty()) break;
    g.team_push_learner(t, candidates[rng.index(candidates.size())]);
    ++st.added;
  }
  // 3. Mutate: each learner with lrnr_mut is cloned (the original stays in its other teams) and the
  //    clone's bid program (prog_mut) and/or action (act_mut) change, retried until one fired.
  const bool can_fire = p.prog_mut > 0 || p.act_mut > 0;
  for (std::size_t i = 0; i < g.team(t).learners.size(); ++i) {
    if (!rng.flip(p.lrnr_mut) || !can_fire) continue;
    const LearnerId original = g.team(t).learners[i];
    Learner copy = g.learner(original);
    copy.meta = GenomeMeta{g.next_uid(), generation, copy.meta.uid, copy.meta.provenance};
    const LearnerId clone = g.add_learner(std::move(copy));
    g.team_replace_learner_at(t, i, clone);
    for (bool fired = false; !fired;) {
      if (rng.flip(p.prog_mut)) {
        Learner& L = g.learner(clone);
        mutate_program(L.bid.instructions, v.bid_variation, rng);
        compile(L.bid, v.bid_shape);
        fired = true;
      }
      if (rng.flip(p.act_mut)) {
        mutate_action(g, t, i, pools, v, rng);
        fired = true;
      }
    }
    ++st.mutated;
  }
  return st;
}

}  // namespace tpg
