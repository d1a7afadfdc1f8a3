// Intermittent SBBr sub-populations (TPGr+SBBr; thesis 4.2, Algorithms 8 and 9; tpg-semantics.md
// section 5): triggering, counter reset and early stop checked row by row against an independent
// re-statement of the two algorithms; injection, replacement and absorption of the SBBr champions with
// their provenance; the state at a hand-over equals the champion's; determinism across threads and
// across a resume in the middle of a phase.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/envs/periodic_inputs.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

// A cheap TPGr+SBBr run: Pendulum-v1 (Box(1) actions) capped at 40 frames.
const char* kTpgrSbb = R"(
algorithm = "tpg"
action = "program"
env = "Pendulum-v1"
frames = 40
seed = 11
N = 12
G = 40
e = 2
rampancy = [3, 1, 2]
prog_maxInit = 12
actProg_maxInit = 12
checkpoint_every = 0
g_hh = 4
G_sbb = 5
g_fail = 2
n_sbb = 4
)";

using Row = std::map<std::string, std::string>;

std::vector<Row> read_log(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);  // schema comment
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) names.push_back(c);
  }
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c;
    Row r;
    for (std::size_t i = 0; std::getline(ss, c, ','); ++i) r[names.at(i)] = c;
    rows.push_back(r);
  }
  return rows;
}

using tpg::test::log_without_timing;

double num(const Row& r, const std::string& k) { return std::stod(r.at(k)); }

}  // namespace

TEST(SbbPhases, ConfigKeysAreValidated) {
  const RunConfig c = parse_config(kTpgrSbb, "t.toml");
  EXPECT_EQ(c.evo.G_sbb, 5u);
  EXPECT_EQ(c.evo.g_fail, 2u);
  EXPECT_EQ(c.evo.n_sbb, 4u);
  EXPECT_EQ(parse_config(to_toml(c), "round.toml"), c);
  auto error_of = [](const std::string& text) {
    try {
      parse_config(text, "x.toml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      error_of("algorithm = \"sbb\"\nG_sbb = 10").find("key 'G_sbb' = 10 is not allowed with algorithm = \"sbb\""),
      std::string::npos);
  EXPECT_NE(error_of("N = 10\nG_sbb = 5\nn_sbb = 11").find("key 'n_sbb' = 11 is out of range"), std::string::npos);
  EXPECT_NE(error_of("n_sbb = 0").find("key 'n_sbb' = 0 is out of range"), std::string::npos);
  EXPECT_NE(error_of("g_fail = -1").find("key 'g_fail'"), std::string::npos);
}

// Every log row against Algorithms 8 and 9 re-stated here from the logged fitness values: a phase at
// generation 0 and whenever the TPG stall exceeds g_fail; a phase runs at most G_sbb generations and
// stops after more than g_fail generations without improvement; the TPG stall restarts after it.
TEST(SbbPhases, TriggeringCounterResetAndEarlyStopFollowAlgorithms8And9) {
  const RunConfig cfg = parse_config(kTpgrSbb, "t.toml");
  const fs::path dir = test::fresh_dir("sbb", "trigger");
  {
    Trainer t(cfg, dir, 2);
    t.run();
  }
  const std::vector<Row> rows = read_log(dir / "log.csv");
  ASSERT_EQ(rows.size(), cfg.evo.G);
  const double inf = std::numeric_limits<double>::infinity();
  bool active = false;
  std::uint32_t phase = 0, pg = 0, sbb_stall = 0, tpg_stall = 0;
  double tpg_best = -inf, sbb_best = -inf;
  std::uint32_t early_stops = 0, full_phases = 0, phases_after_stall = 0;
  for (const Row& r : rows) {
    const std::string where = "generation " + r.at("generation");
    if (!active && (phase == 0 || tpg_stall > cfg.evo.g_fail)) {
      active = true;
      ++phase;
      pg = 0;
      sbb_best = -inf;
      sbb_stall = 0;
      if (phase > 1) ++phases_after_stall;
    }
    ASSERT_EQ(r.at("population"), active ? "sbbr" : "tpg") << where;
    ASSERT_EQ(num(r, "phase"), phase) << where;
    const double f = num(r, "fit_max");
    const bool evaluated = num(r, "evaluated") > 0;
    if (active) {
      ASSERT_EQ(num(r, "phase_generation"), pg) << where;
      if (evaluated && f > sbb_best) {
        sbb_best = f;
        sbb_stall = 0;
      } else {
        ++sbb_stall;
      }
      ASSERT_EQ(num(r, "sbb_best"), sbb_best) << where;
      ++pg;
      if (pg >= cfg.evo.G_sbb || sbb_stall > cfg.evo.g_fail) {
        (pg >= cfg.evo.G_sbb ? full_phases : early_stops) += 1;
        active = false;
        tpg_stall = 0;
      }
    } else {
      if (evaluated && f > tpg_best) {
        tpg_best = f;
        tpg_stall = 0;
      } else {
        ++tpg_stall;
      }
      ASSERT_EQ(num(r, "best_ever"), tpg_best) << where;
    }
    ASSERT_EQ(num(r, "stall"), tpg_stall) << where;
  }
  // The run exercises every branch: several phases, one started by a stall, one stopped early, one
  // that ran all G_sbb generations.
  EXPECT_GE(phase, 2u);
  EXPECT_GE(phases_after_stall, 1u);
  EXPECT_GE(early_stops, 1u);
  EXPECT_GE(full_phases, 1u);
  fs::remove_all(dir);
}

// At a phase's end its n_sbb best teams join the TPG team pool as external targets (copies with
// uids and provenance, no fitness, not roots); at the next phase's end the offers nobody points at
// are replaced and the ones TPG points at become ordinary TPG material; SBBr-origin teams and
// learners absorbed into TPG teams are counted in the log (Figure 6.5).
TEST(SbbPhases, InjectionReplacementAndAbsorptionKeepProvenance) {
  const RunConfig cfg = parse_config(kTpgrSbb, "t.toml");
  const fs::path dir = test::fresh_dir("sbb", "inject");
  Trainer t(cfg, dir, 1);
  std::uint32_t ended = 0;
  Graph before;  // the SBBr population before the generation that ended the phase
  std::map<std::uint32_t, std::set<std::uint64_t>> offered;  // phase -> uids offered
  bool absorbed = false;
  while (t.generation() < cfg.evo.G) {
    const bool was_active = t.sbb_phase().active;
    if (was_active) before = t.sbb_phase().population;
    const std::uint32_t phase = t.sbb_phase().phase;
    const GenerationStats st = t.run_generation();
    ASSERT_EQ(t.graph().check_invariants(), "");
    std::uint32_t externals = 0;
    for (TeamId id : t.graph().team_ids()) {
      const Team& T = t.graph().team(id);
      if (!T.external) continue;
      ++externals;
      EXPECT_FALSE(t.graph().is_root(id));
      EXPECT_EQ(T.meta.provenance.origin, 1);
      // Offers are replaced when the next phase ends: while phase k runs, phase k-1's are on offer.
      const std::uint32_t on_offer = t.sbb_phase().active ? t.sbb_phase().phase - 1 : t.sbb_phase().phase;
      EXPECT_EQ(T.meta.provenance.phase, on_offer) << "an offer of an older phase was not replaced";
      for (LearnerId l : T.learners) EXPECT_EQ(t.graph().learner(l).meta.provenance.origin, 1);
    }
    EXPECT_EQ(st.external_teams, externals);
    if (was_active && !t.sbb_phase().active) {
      ++ended;
      // The offers are copies of teams of the phase's population, with the same uids.
      std::map<std::uint64_t, TeamId> by_uid;
      for (TeamId id : before.team_ids()) by_uid[before.team(id).meta.uid] = id;
      std::uint32_t fresh = 0;
      for (TeamId id : t.graph().team_ids()) {
        const Team& T = t.graph().team(id);
        if (!T.external) continue;
        ++fresh;
        EXPECT_FALSE(T.fitness.has_value());
        ASSERT_TRUE(by_uid.count(T.meta.uid)) << "offer uid " << T.meta.uid << " is not from the phase";
        const Team& S = before.team(by_uid[T.meta.uid]);
        ASSERT_EQ(S.learners.size(), T.learners.size());
        for (std::size_t k = 0; k < S.learners.size(); ++k) {
          const Learner& a = before.learner(S.learners[k]);
          const Learner& b = t.graph().learner(T.learners[k]);
          EXPECT_EQ(a.bid.instructions, b.bid.instructions);
          EXPECT_EQ(a.action_program.instructions, b.action_program.instructions);
          EXPECT_EQ(a.meta, b.meta);
        }
        offered[phase].insert(T.meta.uid);
      }
      EXPECT_EQ(fresh, cfg.evo.n_sbb);
      // Offers of the previous phase are gone unless TPG points at them.
      if (phase > 1) {
        for (TeamId id : t.graph().team_ids()) {
          const Team& T = t.graph().team(id);
          if (T.meta.provenance.origin == 1 && T.meta.provenance.phase < phase && !T.external &&
              offered[T.meta.provenance.phase].count(T.meta.uid)) {
            EXPECT_TRUE(T.in_refs > 0 || t.graph().is_root(id));
          }
        }
      }
    }
    if (st.sbb_teams > 0) absorbed = true;
    // Uids stay unique over the run (the phase shares the run's counter).
    std::set<std::uint64_t> uids;
    for (TeamId id : t.graph().team_ids()) EXPECT_TRUE(uids.insert(t.graph().team(id).meta.uid).second);
    for (LearnerId id : t.graph().learner_ids()) EXPECT_TRUE(uids.insert(t.graph().learner(id).meta.uid).second);
  }
  EXPECT_GE(ended, 2u);
  EXPECT_TRUE(absorbed) << "no TPG learner ever pointed at an SBBr team";
  fs::remove_all(dir);
}

// The state at the hand-over is the champion's own state at that step, exactly: an SBBr agent's job
// replays the champion's recorded actions from reset, so every body of the walker, the observation
// (periodic inputs included) and the step count agree bit for bit.
TEST(SbbPhases, StateAtHandOverEqualsTheReplayedChampionsState) {
  const RunConfig cfg = parse_config(
      "env = \"BipedalWalker-v3\"\nperiodic_inputs = \"harness\"\naction = \"program\"\nN = 6\nprog_maxInit = 24\n"
      "actProg_maxInit = 24\n",
      "t.toml");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 9);
  const std::vector<TeamId> roots = g.roots();
  const Policy champion = agent_policy(g, roots[0], cfg);
  const Policy sbb_agent = agent_policy(g, roots[1], cfg);
  using Env = WithPeriodicInputs<BipedalWalker>;
  struct Snapshot {
    std::vector<BipedalBodyState> bodies;
    std::uint64_t steps = 0;
    bool operator==(const Snapshot& o) const {
      if (steps != o.steps || bodies.size() != o.bodies.size()) return false;
      for (std::size_t i = 0; i < bodies.size(); ++i) {
        const BipedalBodyState &a = bodies[i], &b = o.bodies[i];
        if (a.x != b.x || a.y != b.y || a.angle != b.angle || a.vx != b.vx || a.vy != b.vy || a.omega != b.omega ||
            a.awake != b.awake)
          return false;
      }
      return true;
    }
  };
  auto snapshot = [](const Env& e) {
    Snapshot s;
    for (std::size_t i = 0; i < 5; ++i) s.bodies.push_back(e.inner().body_state(i));
    s.steps = e.steps();
    return s;
  };
  Env env(PeriodicInputs::kHarness, {});
  ExecutionContext ctx;
  std::vector<double> obs(30);
  for (std::uint64_t seed : {5u, 6u}) {
    EvalJob job;
    job.env = cfg.env;
    job.seed = seed;
    job.record_actions = true;
    std::vector<Snapshot> champ_states;
    NullTracer t;
    const EvalResult whole =
        run_episode(env, champion, ctx, obs, job, t, [&](const Env& e) { champ_states.push_back(snapshot(e)); });
    ASSERT_GE(whole.length, 8u);
    const std::uint32_t h = whole.length / 2;
    EvalJob handed = job;
    handed.handover_step = h;
    handed.prefix_actions.assign(whole.actions.begin(), whole.actions.begin() + 4 * h);
    std::vector<Snapshot> states;
    std::vector<double> obs_at_handover;
    run_episode(env, sbb_agent, ctx, obs, handed, t, [&](const Env& e) {
      states.push_back(snapshot(e));
      if (states.size() == h + 1) obs_at_handover = obs;
    });
    ASSERT_GT(states.size(), h);
    EXPECT_TRUE(states[h] == champ_states[h]) << "seed " << seed;
    EXPECT_EQ(states[h].steps, h);
    // The observation the SBBr agent decides on first is the champion's observation at step h.
    std::vector<double> champ_obs(30);
    env.reset(seed, champ_obs);
    for (std::uint32_t k = 0; k < h; ++k) {
      Action a;
      a.continuous = std::span<const double>(whole.actions.data() + 4 * k, 4);
      env.step(a, champ_obs);
    }
    EXPECT_EQ(obs_at_handover, champ_obs);
  }
}

TEST(SbbPhases, SameFilesWithOneAndTwoThreadsAndAcrossAResumeInsideAPhase) {
  RunConfig cfg = parse_config(kTpgrSbb, "t.toml");
  cfg.evo.G = 24;
  test::RunIdentity opt;
  opt.top = 5;
  // Stop inside a phase (a later one, whose SBBr agents start mid-episode), resume, finish.
  opt.stop_from = [](const fs::path& a) {
    std::uint32_t stop = 0;
    for (const Row& r : read_log(a / "log.csv"))
      if (r.at("population") == "sbbr" && num(r, "phase") >= 2 && num(r, "phase_generation") >= 1) {
        stop = static_cast<std::uint32_t>(num(r, "generation"));
        break;
      }
    EXPECT_GT(stop, 0u) << "no second phase lasting two generations in this run";
    return stop;
  };
  opt.on_resume = [](Trainer& t) {
    EXPECT_TRUE(t.sbb_phase().active);
    EXPECT_NE(t.sbb_phase().champion, kNoId);
  };
  test::expect_thread_and_resume_identical(cfg, "sbb", {}, opt);
}

namespace {

// A backend that records every batch it runs (the agents' root ids, the jobs, the results) and
// delegates the work to the oneTBB backend, so the run is unchanged.
class RecordingBackend : public EvaluationBackend {
 public:
  struct Batch {
    std::vector<TeamId> roots;  ///< policies[i].team_ids[0]
    std::vector<EvalJob> jobs;
    std::vector<EvalResult> results;
  };
  std::vector<Batch> batches;

  void evaluate(std::span<const Policy> policies, std::span<const EvalJob> jobs, std::span<EvalResult> out,
                const MemoryBank& memory) override {
    inner_->evaluate(policies, jobs, out, memory);
    Batch b;
    for (const Policy& p : policies) b.roots.push_back(p.team_ids.at(0));
    b.jobs.assign(jobs.begin(), jobs.end());
    b.results.assign(out.begin(), out.end());
    batches.push_back(std::move(b));
  }
  int threads() const override { return inner_->threads(); }

 private:
  std::unique_ptr<EvaluationBackend> inner_ = make_tbb_backend(1);
};

// The best root by the spec's rule (section 4), re-stated: highest fitness, ties to the lower uid;
// roots without a fitness never.
TeamId best_root(const Graph& g) {
  TeamId best = kNoId;
  for (TeamId r : g.roots()) {
    const Team& T = g.team(r);
    if (!T.fitness) continue;
    if (best == kNoId || *T.fitness > *g.team(best).fitness ||
        (*T.fitness == *g.team(best).fitness && T.meta.uid < g.team(best).meta.uid))
      best = r;
  }
  return best;
}

}  // namespace

// Section 5, checked on the jobs the trainer hands to its backend: a phase's champion is the best TPG
// root at the phase's start and is replayed (recording its actions) on each of the generation's seeds;
// each SBBr job then carries the first h of those actions with h drawn in [floor(L/2), floor(3L/4)]
// for the champion's episode length L on that seed; the first phase (no champion) starts at step 0.
TEST(SbbPhases, HandOverJobsCarryTheChampionsPrefixFromInsideItsEpisode) {
  const RunConfig cfg = parse_config(kTpgrSbb, "t.toml");
  const fs::path dir = test::fresh_dir("sbb", "handover_jobs");
  Trainer t(cfg, dir, 1);
  auto owned = std::make_unique<RecordingBackend>();
  RecordingBackend* rec = owned.get();
  t.set_backend(std::move(owned));
  const std::size_t nv = 1;  // Pendulum: Box(1)
  std::uint32_t checked_handovers = 0, phases_with_champion = 0;
  std::set<std::uint32_t> relative;  // distinct h - floor(L/2) seen, so the draw is not constant
  TeamId expected_champion = kNoId;
  while (t.generation() < cfg.evo.G) {
    const bool was_active = t.sbb_phase().active;
    const std::uint32_t phase_before = t.sbb_phase().phase;
    const TeamId best_at_start = best_root(t.graph());
    rec->batches.clear();
    const GenerationStats st = t.run_generation();
    if (!st.sbb_row) continue;
    if (!was_active) {
      ASSERT_EQ(t.sbb_phase().phase, phase_before + 1);
      expected_champion = best_at_start;  // kNoId before any TPG generation
      if (t.sbb_phase().active) {
        ASSERT_EQ(t.sbb_phase().champion, expected_champion);
      }
      phases_with_champion += expected_champion != kNoId;
    }
    if (expected_champion == kNoId) {
      // First phase: one batch, every job from reset.
      ASSERT_EQ(rec->batches.size(), 1u);
      for (const EvalJob& j : rec->batches[0].jobs) {
        EXPECT_EQ(j.handover_step, 0u);
        EXPECT_TRUE(j.prefix_actions.empty());
      }
      continue;
    }
    // Batch 0: the champion replayed from reset on the e seeds, recording its actions.
    ASSERT_EQ(rec->batches.size(), 2u) << "generation " << st.generation;
    const auto& replay = rec->batches[0];
    ASSERT_EQ(replay.roots, (std::vector<TeamId>{expected_champion}));
    ASSERT_EQ(replay.jobs.size(), cfg.evo.e);
    std::map<std::uint64_t, const EvalResult*> by_seed;
    for (std::size_t k = 0; k < replay.jobs.size(); ++k) {
      EXPECT_TRUE(replay.jobs[k].record_actions);
      EXPECT_EQ(replay.jobs[k].handover_step, 0u);
      by_seed[replay.jobs[k].seed] = &replay.results[k];
    }
    // Batch 1: the SBBr agents, each job inside the champion's episode on its seed.
    for (const EvalJob& j : rec->batches[1].jobs) {
      ASSERT_TRUE(by_seed.count(j.seed));
      const EvalResult& champ = *by_seed[j.seed];
      const std::uint32_t L = champ.length;
      EXPECT_GE(j.handover_step, L / 2) << "L " << L;
      EXPECT_LE(j.handover_step, 3 * L / 4) << "L " << L;
      ASSERT_EQ(j.prefix_actions.size(), j.handover_step * nv);
      EXPECT_TRUE(std::equal(j.prefix_actions.begin(), j.prefix_actions.end(), champ.actions.begin()));
      relative.insert(j.handover_step - L / 2);
      ++checked_handovers;
    }
  }
  EXPECT_GE(phases_with_champion, 1u);
  EXPECT_GT(checked_handovers, 0u);
  EXPECT_GE(relative.size(), 3u) << "the hand-over step never varied";
  fs::remove_all(dir);
}

// Algorithm 9's GetFittest: the teams offered at a phase's end are the n_sbb best of the phase's
// final population by fitness (ties to the older), re-computed here from the recorded results of
// the last generation and the fitness the survivors kept.
TEST(SbbPhases, InjectedTeamsAreThePhasesBestByFitness) {
  const RunConfig cfg = parse_config(kTpgrSbb, "t.toml");
  const fs::path dir = test::fresh_dir("sbb", "inject_best");
  Trainer t(cfg, dir, 1);
  auto owned = std::make_unique<RecordingBackend>();
  RecordingBackend* rec = owned.get();
  t.set_backend(std::move(owned));
  std::uint32_t ended = 0;
  while (t.generation() < cfg.evo.G) {
    const bool was_active = t.sbb_phase().active;
    Graph before;
    if (was_active) before = t.sbb_phase().population;
    rec->batches.clear();
    t.run_generation();
    if (!was_active || t.sbb_phase().active) continue;
    ++ended;
    // Fitness of every root of the final population: the evaluated ones from the last batch (the
    // mean over the e episodes, jobs ordered agent-major), the survivors' from before.
    const auto& agents = rec->batches.back();
    std::map<TeamId, double> fitness;
    for (TeamId r : before.roots())
      if (before.team(r).fitness) fitness[r] = *before.team(r).fitness;
    for (std::size_t a = 0; a < agents.roots.size(); ++a) {
      double f = 0;
      for (std::uint32_t k = 0; k < cfg.evo.e; ++k) f += agents.results[a * cfg.evo.e + k].episode_return;
      fitness[agents.roots[a]] = f / cfg.evo.e;
    }
    std::vector<TeamId> ranked;
    for (const auto& [r, f] : fitness) ranked.push_back(r);
    std::sort(ranked.begin(), ranked.end(), [&](TeamId a, TeamId b) {
      if (fitness[a] != fitness[b]) return fitness[a] > fitness[b];
      return before.team(a).meta.uid < before.team(b).meta.uid;
    });
    std::set<std::uint64_t> want, got;
    for (std::size_t i = 0; i < cfg.evo.n_sbb && i < ranked.size(); ++i) want.insert(before.team(ranked[i]).meta.uid);
    for (TeamId id : t.graph().team_ids())
      if (t.graph().team(id).external) got.insert(t.graph().team(id).meta.uid);
    EXPECT_EQ(got, want) << "phase " << t.sbb_phase().phase;
  }
  EXPECT_GE(ended, 2u);
  fs::remove_all(dir);
}

// Inside a phase a child shares its unmutated learners with its parent, and both are often among the
// n_sbb best. Injection copies each phase learner once, so sharing survives: no uid twice, one TPG
// learner held by both offers. Checked over many seeds of the test config (before the fix, 12 of 20
// seeds duplicated a learner) and on a population built to share one.
TEST(SbbPhases, SharedPhaseLearnersAreInjectedOnce) {
  {
    Graph pop;
    auto learner = [&] {
      Learner L;
      L.bid.instructions = {Instruction{}};
      L.action_type = ActionType::kProgram;
      L.action_program.instructions = {Instruction{}};
      L.meta = GenomeMeta{pop.next_uid(), 0, 0, Provenance{1, 1}};
      return pop.add_learner(L);
    };
    const LearnerId shared = learner(), a = learner(), b = learner(), c = learner();
    auto team = [&](std::vector<LearnerId> ls, double f) {
      Team T;
      T.learners = std::move(ls);
      T.meta = GenomeMeta{pop.next_uid(), 0, 0, Provenance{1, 1}};
      T.fitness = f;
      return pop.add_team(T);
    };
    const TeamId parent = team({shared, a}, 5.0);
    const TeamId child = team({b, shared}, 7.0);
    team({c, learner()}, -1.0);  // third best: not offered with n = 2
    ASSERT_EQ(pop.check_invariants(), "");
    Graph g;
    g.set_uid_counter(pop.uid_counter());
    const std::vector<TeamId> offers = inject_phase_champions(g, pop, 2);
    ASSERT_EQ(offers.size(), 2u);
    EXPECT_EQ(g.team(offers[0]).meta.uid, pop.team(child).meta.uid);  // best first
    EXPECT_EQ(g.team(offers[1]).meta.uid, pop.team(parent).meta.uid);
    EXPECT_EQ(g.num_learners(), 3u);  // shared, a, b: the shared learner once
    const LearnerId s0 = g.team(offers[0]).learners[1], s1 = g.team(offers[1]).learners[0];
    EXPECT_EQ(s0, s1);
    EXPECT_EQ(g.learner(s0).meta.uid, pop.learner(shared).meta.uid);
    EXPECT_EQ(g.learner(s0).ref_count, 2u);
    for (TeamId o : offers) {
      EXPECT_TRUE(g.team(o).external);
      EXPECT_FALSE(g.team(o).fitness.has_value());
    }
    EXPECT_EQ(g.check_invariants(), "");
  }
  std::uint32_t shared_runs = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    RunConfig cfg = parse_config(kTpgrSbb, "t.toml");
    cfg.seed = seed;
    const fs::path dir = test::fresh_dir("sbb", "shared_" + std::to_string(seed));
    Trainer t(cfg, dir, 1);
    // Until the first phase has ended.
    while (t.generation() < cfg.evo.G && (t.sbb_phase().phase == 0 || t.sbb_phase().active)) t.run_generation();
    ASSERT_FALSE(t.sbb_phase().active);
    std::set<std::uint64_t> uids;
    for (TeamId id : t.graph().team_ids())
      ASSERT_TRUE(uids.insert(t.graph().team(id).meta.uid).second) << "seed " << seed;
    for (LearnerId id : t.graph().learner_ids()) {
      ASSERT_TRUE(uids.insert(t.graph().learner(id).meta.uid).second) << "seed " << seed << ": learner uid twice";
      if (t.graph().learner(id).meta.provenance.origin == 1 && t.graph().learner(id).ref_count > 1) ++shared_runs;
    }
    ASSERT_EQ(t.graph().check_invariants(), "") << "seed " << seed;
    fs::remove_all(dir);
  }
  EXPECT_GT(shared_runs, 0u) << "no seed shared a learner between two offers: the check proves nothing";
}
