// The config's Run section: profile, algorithm and action (which set other keys' defaults), frames,
// seed, checkpoint_every, and the output key top_k.
#include "config_internal.hpp"

namespace tpg::config_detail {
namespace {

// Keys whose defaults differ between the profiles (tpg-semantics.md sections 1, 3, 4 and 9).
void apply_profile(RunConfig& c) {
  EvolutionParams& p = c.evo;
  const bool pytpg = c.profile == Profile::kPytpg;
  c.ops = op_preset(to_string(c.profile), c.profile);
  p.mutation_loop = pytpg ? MutationLoop::kOnce : MutationLoop::kUntilChanged;
  p.population = pytpg ? PopulationMode::kRoots : PopulationMode::kTeams;
  p.distinct_actions = pytpg ? DistinctActions::kInitial : DistinctActions::kKept;
  c.memory.write = pytpg ? MemoryWrite::kCell : MemoryWrite::kColumn;
  p.lrnr_add = pytpg ? 0.3 : 0.2;
  p.prog_maxInit = pytpg ? 128 : 64;
  // Table 6.1 gives GP 512 in both profiles; the 128 / 64 of TPGr and SBBr is a profile matter.
  p.actProg_maxInit = c.algorithm == Algorithm::kGp ? 512 : (pytpg ? 128 : 64);
  // SBB is TPG without team pointers (thesis 2.5, tpg-semantics.md section 2).
  if (c.algorithm == Algorithm::kSbb) p.act_atom = 1.0;
}

}  // namespace

void read_run(const KeyReader& r, RunConfig& c) {
  // The profile and the algorithm pick the defaults of other keys, so they come first.
  r.get_enum("profile", {Profile::kPytpg, Profile::kThesisText}, c.profile);
  r.get_enum("algorithm", {Algorithm::kGp, Algorithm::kSbb, Algorithm::kTpg}, c.algorithm);
  apply_profile(c);
  r.get_enum("action", {ActionKind::kDiscrete, ActionKind::kProgram}, c.action);
  if (c.algorithm == Algorithm::kGp && c.action != ActionKind::kProgram)
    r.fail(fmt::format("key 'action' = {} is not allowed with algorithm = \"gp\"; expected \"program\" (a GP "
                       "agent is one action program, tpg-semantics.md section 2)",
                       quote(to_string(c.action))));
  r.get("frames", c.frames);
  // TOML integers are int64, so the seed's upper bound comes with the format.
  r.get("seed", c.seed);
  r.get("checkpoint_every", c.checkpoint_every);
}

void read_run_output(const KeyReader& r, RunConfig& c) { r.get("top_k", c.top_k); }

void write_run(TomlWriter& w, const RunConfig& c) {
  w.out += "# Run\n";
  w.line("profile", w.s(to_string(c.profile)));
  w.line("algorithm", w.s(to_string(c.algorithm)));
  w.line("action", w.s(to_string(c.action)));
  if (!c.curriculum.on()) w.line("env", quote(c.env.id));
  w.line("periodic_inputs", quote(to_string(c.env.periodic_inputs)));
  w.line("frames", w.u(c.frames));
  w.line("seed", w.u(c.seed));
  w.line("checkpoint_every", w.u(c.checkpoint_every));
}

void write_run_output(TomlWriter& w, const RunConfig& c) {
  if (c.top_k != RunConfig::kDefaultTopK) w.line("top_k", w.u(c.top_k));
}

}  // namespace tpg::config_detail
