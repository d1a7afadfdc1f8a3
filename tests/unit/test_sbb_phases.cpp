// Intermittent SBBr sub-populations (TPGr+SBBr; thesis 4.2, Algorithms 8 and 9; tpg-semantics.md
// section 5): triggering, counter reset and early stop checked row by row against an independent
// re-statement of the two algorithms; injection, replacement and absorption of the SBBr champions with
// their provenance; the state at a hand-over equals the champion's; determinism across threads and
// across a resume in the middle of a phase.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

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

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tpg_test_sbb_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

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
  const fs::path dir = fresh_dir("trigger");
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
  const fs::path dir = fresh_dir("inject");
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
  const fs::path a = fresh_dir("thr1"), b = fresh_dir("thr2"), c = fresh_dir("resume");
  {
    Trainer t(cfg, a, 1);
    t.run();
  }
  {
    Trainer t(cfg, b, 2);
    t.run();
  }
  EXPECT_EQ(read_file(a / "champion.json"), read_file(b / "champion.json"));
  EXPECT_EQ(read_file(a / "checkpoint.json"), read_file(b / "checkpoint.json"));
  EXPECT_EQ(log_without_timing(a / "log.csv"), log_without_timing(b / "log.csv"));
  for (int k = 1; k <= 5; ++k)
    EXPECT_EQ(read_file(a / "top" / ("agent_" + std::to_string(k) + ".json")),
              read_file(b / "top" / ("agent_" + std::to_string(k) + ".json")));
  // Stop inside a phase (a later one, whose SBBr agents start mid-episode), resume, finish.
  const std::vector<Row> rows = read_log(a / "log.csv");
  std::uint32_t stop = 0;
  for (const Row& r : rows)
    if (r.at("population") == "sbbr" && num(r, "phase") >= 2 && num(r, "phase_generation") >= 1) {
      stop = static_cast<std::uint32_t>(num(r, "generation"));
      break;
    }
  ASSERT_GT(stop, 0u) << "no second phase lasting two generations in this run";
  {
    RunConfig part = cfg;
    part.evo.G = stop;
    Trainer t(part, c, 2);
    t.run();
  }
  {
    auto t = Trainer::resume(c, 1);
    EXPECT_TRUE(t->sbb_phase().active);
    EXPECT_NE(t->sbb_phase().champion, kNoId);
    t->set_total_generations(cfg.evo.G);
    t->run();
  }
  EXPECT_EQ(read_file(a / "champion.json"), read_file(c / "champion.json"));
  EXPECT_EQ(read_file(a / "checkpoint.json"), read_file(c / "checkpoint.json"));
  EXPECT_EQ(log_without_timing(a / "log.csv"), log_without_timing(c / "log.csv"));
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove_all(c);
}
