// The config's evolution sections: the generation loop and selection (Algorithm 1, thesis 4.4's
// rampancy), the intermittent SBBr phases (thesis 4.2, Algorithms 8-9) and team mutation (thesis
// 2.5.2, 2.6.2), with the limits that keep a population within what a run can hold
// (docs/files.md, "Limits").
#include <array>
#include <limits>

#include "config_internal.hpp"

namespace tpg::config_detail {
namespace {

constexpr std::int64_t kU32Max = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint64_t kMaxEvaluationsPerGeneration = std::uint64_t{1} << 20;  // N x e episodes
constexpr std::uint64_t kMaxInitialInstructions = std::uint64_t{1} << 25;       // initial population
constexpr std::int64_t kMaxRampancy = 1000;

void read_rampancy(const KeyReader& r, Rampancy& out) {
  const toml::node* n = r.find("rampancy");
  if (!n) return;
  const std::string_view expect = r.entry("rampancy").expect;
  const auto* a = n->as_array();
  if (!a || a->size() != 3 || !a->is_homogeneous(toml::node_type::integer)) r.wrong_type("rampancy", *n, expect);
  std::array<std::int64_t, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    v[i] = (*a)[i].as_integer()->get();
    if (v[i] < 0 || v[i] > kU32Max) r.out_of_range("rampancy", render(*n), expect);
  }
  if (v[1] < 1 || v[1] > v[2] || v[2] > kMaxRampancy) r.out_of_range("rampancy", render(*n), expect);
  out = {static_cast<std::uint32_t>(v[0]), static_cast<std::uint32_t>(v[1]), static_cast<std::uint32_t>(v[2])};
}

}  // namespace

void read_evolution(const KeyReader& r, RunConfig& c) {
  EvolutionParams& p = c.evo;
  r.get("N", p.N);
  r.get("G", p.G);
  r.get("gap", p.gap);
  r.get("e", p.e);
  read_rampancy(r, p.rampancy);
  r.get_enum("population", {PopulationMode::kRoots, PopulationMode::kTeams}, p.population);
  r.get_enum("distinct_actions", {DistinctActions::kInitial, DistinctActions::kKept}, p.distinct_actions);
  r.get("reevaluate_survivors", p.reevaluate_survivors);
  r.get("g_hh", p.g_hh);
  r.get("G_sbb", p.G_sbb);
  r.get("g_fail", p.g_fail);
  r.get("n_sbb", p.n_sbb);
  r.get("team_min", p.team_min);
  r.get("team_max", p.team_max);
  r.get("team_maxInit", p.team_maxInit);
  r.get("lrnr_del", p.lrnr_del);
  r.get("lrnr_add", p.lrnr_add);
  r.get("lrnr_mut", p.lrnr_mut);
  r.get("prog_mut", p.prog_mut);
  r.get("act_mut", p.act_mut);
  r.get("act_atom", p.act_atom);
}

void check_evolution(const KeyReader& r, const RunConfig& c) {
  const EvolutionParams& p = c.evo;
  if (std::uint64_t{p.N} * p.e > kMaxEvaluationsPerGeneration)
    r.fail(fmt::format("keys 'N' = {} and 'e' = {} ask for {} episodes per generation; expected N x e <= {} "
                       "(docs/files.md, limits)",
                       r.shown("N", p.N), r.shown("e", p.e), std::uint64_t{p.N} * p.e, kMaxEvaluationsPerGeneration));
  // Upper bound of the initial population's instructions: N teams (or GP programs) of up to
  // team_maxInit learners, each a bid program and (TPGr) an action program.
  const bool gp = c.algorithm == Algorithm::kGp;
  const std::uint64_t per_learner =
      gp ? p.actProg_maxInit : p.prog_maxInit + (c.action == ActionKind::kProgram ? p.actProg_maxInit : 0);
  const std::uint64_t initial = std::uint64_t{p.N} * (gp ? 1 : p.team_maxInit) * per_learner;
  if (initial > kMaxInitialInstructions)
    r.fail(fmt::format("keys 'N' = {}, 'team_maxInit' = {}, 'prog_maxInit' = {} and 'actProg_maxInit' = {} allow an "
                       "initial population of {} instructions; expected at most {} (docs/files.md, limits)",
                       r.shown("N", p.N), r.shown("team_maxInit", p.team_maxInit),
                       r.shown("prog_maxInit", p.prog_maxInit), r.shown("actProg_maxInit", p.actProg_maxInit), initial,
                       kMaxInitialInstructions));
  if (p.team_maxInit < p.team_min)
    r.out_of_range("team_maxInit", r.shown("team_maxInit", p.team_maxInit),
                   fmt::format("an integer >= team_min ({})", p.team_min));
  if (p.team_max != 0 && p.team_max < p.team_maxInit)
    r.out_of_range("team_max", r.shown("team_max", p.team_max),
                   fmt::format("0 (no bound) or an integer >= team_maxInit ({})", p.team_maxInit));
  if (p.G_sbb > 0 && c.algorithm != Algorithm::kTpg)
    r.fail(fmt::format(
        "key 'G_sbb' = {} is not allowed with algorithm = \"{}\"; expected 0 (intermittent SBBr phases feed a "
        "TPG population: TPGr+SBBr is algorithm = \"tpg\" with G_sbb > 0)",
        p.G_sbb, to_string(c.algorithm)));
  if (p.G_sbb > 0 && c.curriculum.on())
    r.fail(fmt::format(
        "keys 'G_sbb' = {} and 'tasks' are both set; expected G_sbb = 0 in a curriculum run (SBBr phases and the "
        "multi-task curriculum are not combined: the thesis uses them in separate studies, chapters 5 and 6)",
        p.G_sbb));
  if (p.G_sbb > 0 && p.n_sbb > p.N)
    r.out_of_range("n_sbb", r.shown("n_sbb", p.n_sbb),
                   fmt::format("an integer in [1, N] (N = {}): the phase's best n_sbb of its N teams", p.N));
  if (c.algorithm == Algorithm::kSbb && p.act_atom != 1.0)
    r.fail(fmt::format("key 'act_atom' = {} is not allowed with algorithm = \"sbb\"; expected 1.0 (SBB has no team "
                       "pointers; leave act_atom out and it is set to 1)",
                       format_double(p.act_atom)));
  // Learner mutation repeats until something changes (thesis 2.5.2): with both at zero it would never end.
  if (p.prog_mut == 0 && p.act_mut == 0)
    r.fail(
        "keys 'prog_mut' = 0 and 'act_mut' = 0 are both zero; expected at least one > 0 (learner mutation "
        "repeats until one of them fires)");
}

void write_evolution(TomlWriter& w, const RunConfig& c) {
  const EvolutionParams& p = c.evo;
  w.heading("Generation loop and selection (Algorithm 1); rampancy = [freq, r_min, r_max] (thesis 4.4)");
  w.line("N", w.u(p.N));
  w.line("G", w.u(p.G));
  w.line("gap", w.d(p.gap));
  w.line("e", w.u(p.e));
  w.line("rampancy", fmt::format("[{}, {}, {}]", p.rampancy.freq, p.rampancy.r_min, p.rampancy.r_max));
  w.line("population", w.s(to_string(p.population)));
  // Only TPGd has atomic actions to keep distinct; other runs keep the files they had before the key,
  // unless the key was set away from its profile default (so the file still parses back to c).
  const DistinctActions distinct_default =
      c.profile == Profile::kPytpg ? DistinctActions::kInitial : DistinctActions::kKept;
  if (c.action == ActionKind::kDiscrete || p.distinct_actions != distinct_default)
    w.line("distinct_actions", w.s(to_string(p.distinct_actions)));
  w.line("reevaluate_survivors", w.b(p.reevaluate_survivors));
  w.line("g_hh", w.u(p.g_hh));

  w.heading("Intermittent SBBr phases (thesis 4.2, Algorithms 8-9); G_sbb = 0: none");
  w.line("G_sbb", w.u(p.G_sbb));
  w.line("g_fail", w.u(p.g_fail));
  w.line("n_sbb", w.u(p.n_sbb));

  w.heading("Team mutation (thesis 2.5.2, 2.6.2)");
  w.line("team_min", w.u(p.team_min));
  w.line("team_max", w.u(p.team_max));
  w.line("team_maxInit", w.u(p.team_maxInit));
  w.line("lrnr_del", w.d(p.lrnr_del));
  w.line("lrnr_add", w.d(p.lrnr_add));
  w.line("lrnr_mut", w.d(p.lrnr_mut));
  w.line("prog_mut", w.d(p.prog_mut));
  w.line("act_mut", w.d(p.act_mut));
  w.line("act_atom", w.d(p.act_atom));
}

}  // namespace tpg::config_detail
