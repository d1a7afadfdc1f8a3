// The config's opt-in ways to spend fewer training steps (issue 19; docs/semantics.md): the
// no-progress early end, racing and the step budget; shared episodes (exact); restarts; progress
// elites; survivor episodes. All are off in every thesis config; to_toml writes their keys only when they are on.
#include <cmath>

#include "config_internal.hpp"

namespace tpg::config_detail {
namespace {

// The environments a run trains on: the curriculum's tasks, or its one env.
std::vector<EnvSpec> run_envs(const RunConfig& c) {
  return c.curriculum.on() ? c.curriculum.tasks : std::vector<EnvSpec>{c.env};
}

constexpr std::size_t kMaxSnapshots = 64;

// snapshot_env_steps: an array of integers, read as rampancy is; the order and range against
// max_env_steps are checked in check_step_saving.
void read_snapshots(const KeyReader& r, std::vector<std::uint64_t>& out) {
  const toml::node* n = r.find("snapshot_env_steps");
  if (!n) return;
  const std::string_view expect = r.entry("snapshot_env_steps").expect;
  const toml::array* a = n->as_array();
  if (!a || (!a->empty() && !a->is_homogeneous(toml::node_type::integer))) r.wrong_type("snapshot_env_steps", *n, expect);
  if (a->size() > kMaxSnapshots) r.out_of_range("snapshot_env_steps", render(*n), expect);
  out.clear();
  for (const toml::node& v : *a) {
    const std::int64_t s = v.value<std::int64_t>().value_or(0);
    if (s < 1) r.out_of_range("snapshot_env_steps", render(*n), expect);
    out.push_back(static_cast<std::uint64_t>(s));
  }
}

// Survivor episodes (SurvivorEpisodesConfig): a survivor plays slots 0..s-1 of the generation, and its
// record must be able to grow beyond the e episodes it played when new.
void check_survivor_episodes(const KeyReader& r, const RunConfig& c) {
  const SurvivorEpisodesConfig& s = c.survivors;
  if (s.on() != r.has("survivor_episodes_max"))
    r.fail(s.on() ? fmt::format("key 'survivor_episodes' = {} needs survivor_episodes_max (the most episodes a "
                                "root's record holds, more than e = {})",
                                s.survivor_episodes, c.evo.e)
                  : std::string("key 'survivor_episodes_max' is set but survivor_episodes is 0; expected "
                                "survivor_episodes >= 1 (the episodes a survivor plays each generation) or no "
                                "survivor_episodes_max"));
  if (!s.on() && s.survivor_episodes_from_steps != 0)
    r.fail(fmt::format("key 'survivor_episodes_from_steps' = {} is set but survivor_episodes is 0; expected "
                       "survivor_episodes >= 1 or no survivor_episodes_from_steps",
                       s.survivor_episodes_from_steps));
  if (!s.on()) return;
  const std::string v = std::to_string(s.survivor_episodes);
  if (s.survivor_episodes_from_steps != 0 &&
      (c.saving.max_env_steps == 0 || s.survivor_episodes_from_steps >= c.saving.max_env_steps))
    r.out_of_range("survivor_episodes_from_steps", std::to_string(s.survivor_episodes_from_steps),
                   c.saving.max_env_steps == 0
                       ? std::string("0 (from the start) without a step budget; with max_env_steps, less than it")
                       : fmt::format("0 (from the start) or an integer less than max_env_steps = {}",
                                     c.saving.max_env_steps));
  if (s.survivor_episodes > c.evo.e)
    r.out_of_range("survivor_episodes", v, fmt::format("0 (off) or an integer in [1, e] (e = {})", c.evo.e));
  if (s.survivor_episodes_max <= c.evo.e)
    r.out_of_range("survivor_episodes_max", std::to_string(s.survivor_episodes_max),
                   fmt::format("an integer in [e + 1, 65536] (e = {}: a new root's record already holds e)", c.evo.e));
  if (c.curriculum.on())
    r.fail(fmt::format("key 'survivor_episodes' = {} is not allowed in a curriculum run; expected 0 (every root "
                       "replays every generation there)",
                       v));
  if (c.evo.reevaluate_survivors)
    r.fail(fmt::format("key 'survivor_episodes' = {} is not allowed with reevaluate_survivors = true; expected 0 "
                       "(that replaces a survivor's fitness, this adds to its record)",
                       v));
  if (c.evo.G_sbb > 0)
    r.fail(fmt::format("key 'survivor_episodes' = {} is not allowed with SBBr phases (G_sbb = {}); expected G_sbb "
                       "= 0",
                       v, c.evo.G_sbb));
  if (c.memory.on())
    r.fail(fmt::format("key 'survivor_episodes' = {} is not allowed with the indexed memory on; expected 0", v));
}

}  // namespace

void read_step_saving(const KeyReader& r, RunConfig& c) {
  StepSavingConfig& sv = c.saving;
  r.get("no_progress_steps", sv.no_progress_steps);
  r.get("no_progress_distance", sv.no_progress_distance);
  r.get("no_progress_reward", sv.no_progress_reward);
  r.get("racing_episodes", sv.racing_episodes);
  r.get("max_env_steps", sv.max_env_steps);
  read_snapshots(r, sv.snapshot_env_steps);
  r.get("share_episodes", sv.share_episodes);
  r.get("restart_steps", c.restart.restart_steps);
  r.get("restart_below", c.restart.restart_below);
  r.get("progress_elites", c.niche.progress_elites);
  r.get("progress_elites_no_falls", c.niche.progress_elites_no_falls);
  r.get("survivor_episodes", c.survivors.survivor_episodes);
  r.get("survivor_episodes_max", c.survivors.survivor_episodes_max);
  r.get("survivor_episodes_from_steps", c.survivors.survivor_episodes_from_steps);
}

void check_step_saving(const KeyReader& r, const RunConfig& c) {
  const EvolutionParams& p = c.evo;
  const StepSavingConfig& sv = c.saving;
  for (std::string_view key : {"no_progress_distance", "no_progress_reward"})
    if (sv.no_progress_steps == 0 && r.has(key))
      r.fail(fmt::format("key '{}' is set but no_progress_steps is 0; expected no_progress_steps >= 1 (the k of the "
                         "no-progress early end) or no {}",
                         key, key));
  if (sv.no_progress_steps != 0)
    for (const EnvSpec& e : run_envs(c))
      if (!env_reports_progress(e.id))
        r.fail(fmt::format("key 'no_progress_steps' = {} needs an environment that reports progress; \"{}\" does "
                           "not (those that do: BipedalWalker-v3, BipedalWalkerHardcore-v3)",
                           sv.no_progress_steps, e.id));
  if (!sv.snapshot_env_steps.empty()) {
    const std::string expect(r.entry("snapshot_env_steps").expect);
    if (sv.max_env_steps == 0)
      r.fail("key 'snapshot_env_steps' is set but max_env_steps is 0; expected a step budget (the snapshots are "
             "points on the way to it)");
    for (std::size_t i = 0; i < sv.snapshot_env_steps.size(); ++i)
      if (sv.snapshot_env_steps[i] >= sv.max_env_steps || (i > 0 && sv.snapshot_env_steps[i] <= sv.snapshot_env_steps[i - 1]))
        r.out_of_range("snapshot_env_steps", render(*r.find("snapshot_env_steps")), expect);
  }
  if (c.niche.progress_elites != 0) {
    const std::uint32_t kept = p.N - static_cast<std::uint32_t>(std::floor(p.N * p.gap));
    if (c.niche.progress_elites > kept)
      r.out_of_range("progress_elites", std::to_string(c.niche.progress_elites),
                     fmt::format("0 (off) or an integer in [1, N - floor(N * gap)] (= {}: the roots that survive "
                                 "a truncation)",
                                 kept));
    for (const EnvSpec& e : run_envs(c))
      if (!env_reports_progress(e.id))
        r.fail(fmt::format("key 'progress_elites' = {} needs an environment that reports progress; \"{}\" does "
                           "not (those that do: BipedalWalker-v3, BipedalWalkerHardcore-v3)",
                           c.niche.progress_elites, e.id));
  }
  if (c.niche.progress_elites_no_falls) {
    if (c.niche.progress_elites == 0)
      r.fail("key 'progress_elites_no_falls' = true needs progress_elites >= 1 (it changes what the progress "
             "elites count)");
    for (const EnvSpec& e : run_envs(c))
      if (!env_reports_falls(e.id))
        r.fail(fmt::format("key 'progress_elites_no_falls' = true needs an environment that reports falls; \"{}\" "
                           "does not (those that do: BipedalWalker-v3, BipedalWalkerHardcore-v3)",
                           e.id));
  }
  const RestartConfig& rs = c.restart;
  if (rs.on() != r.has("restart_below"))
    r.fail(rs.on() ? fmt::format("key 'restart_steps' = {} needs restart_below (the fitness a population must reach "
                                 "within restart_steps environment steps)",
                                 rs.restart_steps)
                   : std::string("key 'restart_below' is set but restart_steps is 0; expected restart_steps >= 1 (the "
                                 "environment steps a population gets to reach restart_below) or no restart_below"));
  if (rs.on()) {
    const std::string v = std::to_string(rs.restart_steps);
    if (p.G_sbb > 0)
      r.fail(fmt::format("key 'restart_steps' = {} is not allowed with SBBr phases (G_sbb = {}); expected G_sbb = 0", v,
                         p.G_sbb));
    if (c.curriculum.on()) r.fail(fmt::format("key 'restart_steps' = {} is not allowed in a curriculum run; expected 0", v));
    if (c.memory.on())
      r.fail(fmt::format("key 'restart_steps' = {} is not allowed with the indexed memory on; expected 0", v));
  }
  check_survivor_episodes(r, c);
  if (sv.share_episodes && c.memory.on())
    r.fail("key 'share_episodes' = true is not allowed with the indexed memory on; expected false (an "
           "agent's episodes then depend on the memory the agents before it wrote, so agents that choose the same "
           "actions need not see the same observations)");
  if (sv.racing_episodes != 0) {
    const std::string v = std::to_string(sv.racing_episodes);
    if (sv.racing_episodes >= p.e)
      r.out_of_range("racing_episodes", v, fmt::format("0 (off) or an integer in [1, e - 1] (e = {})", p.e));
    if (c.curriculum.on())
      r.fail(fmt::format("key 'racing_episodes' = {} is not allowed in a curriculum run; expected 0 (every root "
                         "replays every generation there, so no survivor's fitness bounds a new agent's)",
                         v));
    if (c.memory.on())
      r.fail(fmt::format("key 'racing_episodes' = {} is not allowed with the indexed memory on; expected 0 (the "
                         "memory's order of episodes would depend on who is raced out)",
                         v));
    if (p.reevaluate_survivors)
      r.fail(fmt::format("key 'racing_episodes' = {} is not allowed with reevaluate_survivors = true; expected 0 "
                         "(survivors' fitness is then not known before the new agents play)",
                         v));
  }
}

void write_step_saving(TomlWriter& w, const RunConfig& c) {
  // Written only when on (or set away from the defaults), so other runs keep their files.
  StepSavingConfig by_choice = c.saving;
  by_choice.share_episodes = false;
  if (!(by_choice == StepSavingConfig{})) {
    const StepSavingConfig& sv = c.saving;
    w.heading("Fewer training steps (opt-in; they change results): no-progress early end, racing");
    w.line("no_progress_steps", w.u(sv.no_progress_steps));
    if (sv.no_progress_steps) w.line("no_progress_distance", w.d(sv.no_progress_distance));
    if (sv.no_progress_reward != 0) w.line("no_progress_reward", w.d(sv.no_progress_reward));
    w.line("racing_episodes", w.u(sv.racing_episodes));
    if (sv.max_env_steps != 0) w.line("max_env_steps", w.u(sv.max_env_steps));
    if (!sv.snapshot_env_steps.empty()) {
      std::string list;
      for (const std::uint64_t s : sv.snapshot_env_steps) list += (list.empty() ? "" : ", ") + w.u(s);
      w.line("snapshot_env_steps", "[" + list + "]");
    }
  }
  if (c.saving.share_episodes) {
    w.heading("Shared episodes (exact: every result as if each agent played alone; fewer env steps)");
    w.line("share_episodes", "true");
  }
  if (c.restart.on()) {
    w.heading("Restarts (opt-in; they change results): a fresh population when one stays below restart_below");
    w.line("restart_steps", w.u(c.restart.restart_steps));
    w.line("restart_below", w.d(c.restart.restart_below));
  }
  if (c.niche.on()) {
    w.heading("Progress elites (opt-in; they change results): the furthest-moving roots survive truncation");
    w.line("progress_elites", w.u(c.niche.progress_elites));
    if (c.niche.progress_elites_no_falls) w.line("progress_elites_no_falls", "true");
  }
  if (c.survivors.on()) {
    w.heading("Survivor episodes (opt-in; they change results): survivors play on, fitness over their record");
    w.line("survivor_episodes", w.u(c.survivors.survivor_episodes));
    w.line("survivor_episodes_max", w.u(c.survivors.survivor_episodes_max));
    if (c.survivors.survivor_episodes_from_steps != 0)
      w.line("survivor_episodes_from_steps", w.u(c.survivors.survivor_episodes_from_steps));
  }
}

}  // namespace tpg::config_detail
