// Variation (initial population, team / learner / action mutation, rampancy), provenance, hitchhiker
// removal, and the evaluation path (output mapping, mid-episode hand-over, job schema).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "test_util.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/job_json.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/selection.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/evolve/variation.hpp"
#include "tpg/io/files.hpp"

namespace fs = std::filesystem;
using namespace tpg;

namespace {

RunConfig config(const std::string& extra) {
  return parse_config("env = \"CartPole-v1\"\naction = \"discrete\"\nN = 30\nprog_maxInit = 8\n" + extra, "test.toml");
}

std::size_t atomic_learners(const Graph& g, TeamId t) {
  std::size_t n = 0;
  for (LearnerId l : g.team(t).learners) n += g.learner(l).is_atomic();
  return n;
}

}  // namespace

TEST(Variation, InitialPopulationHasNRootsOfAllowedSizesWithTwoDistinctActions) {
  const RunConfig cfg = config("team_min = 2\nteam_maxInit = 4\n");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 11);
  ASSERT_EQ(g.roots().size(), 30u);
  std::set<std::size_t> sizes;
  for (TeamId t : g.roots()) {
    const auto& ls = g.team(t).learners;
    sizes.insert(ls.size());
    EXPECT_GE(ls.size(), 2u);
    EXPECT_LE(ls.size(), 4u);
    std::set<std::int64_t> actions;
    for (LearnerId l : ls) actions.insert(g.learner(l).atomic);
    EXPECT_GE(actions.size(), 2u);
  }
  EXPECT_EQ(sizes, (std::set<std::size_t>{2, 3, 4}));
  EXPECT_EQ(g.check_invariants(), "");
}

TEST(Variation, MutateTeamRespectsSizeBoundsPoolsAndAtomicLearners) {
  RunConfig cfg = config(
      "team_min = 2\nteam_max = 5\nteam_maxInit = 3\nlrnr_del = 0.9\nlrnr_add = 0.9\nlrnr_mut = 0.9\nact_atom = 0.2\n");
  cfg.action = ActionKind::kDiscrete;
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 5);
  for (std::uint32_t gen = 1; gen <= 30; ++gen) {
    for (TeamId r : g.roots()) g.team(r).fitness = static_cast<double>(g.team(r).meta.uid % 7);
    truncate_roots(g, 0.5);
    Pools pools{g.learner_ids(), g.team_ids()};
    const std::set<TeamId> pool_teams(pools.teams.begin(), pools.teams.end());
    const std::set<LearnerId> pool_learners(pools.learners.begin(), pools.learners.end());
    std::vector<TeamId> children;
    for (std::uint32_t c = 0; g.roots().size() < cfg.evo.N; ++c) {
      Rng rng = make_stream(9, Purpose::kMutation, gen, c);
      const auto roots = g.roots();
      const TeamId child = clone_team(g, roots[rng.index(roots.size())], gen);
      mutate_team(g, child, pools, v, rng, gen);
      children.push_back(child);
      const auto& ls = g.team(child).learners;
      ASSERT_GE(ls.size(), 2u);
      ASSERT_LE(ls.size(), 5u);
      ASSERT_GE(atomic_learners(g, child), 1u);
      for (LearnerId l : ls) {
        const Learner& L = g.learner(l);
        ASSERT_TRUE(pool_learners.count(l) || L.meta.created_gen == gen) << "learner neither from the pool nor new";
        if (L.action_type == ActionType::kTeam) {
          ASSERT_TRUE(pool_teams.count(L.team)) << "pointer outside the team pool";
          ASSERT_NE(L.team, child);
        }
      }
    }
    // Children never point at each other within a generation.
    for (TeamId c : children) {
      for (LearnerId l : g.team(c).learners) {
        if (g.learner(l).action_type == ActionType::kTeam) {
          ASSERT_EQ(std::count(children.begin(), children.end(), g.learner(l).team), 0);
        }
      }
    }
    ASSERT_EQ(g.check_invariants(), "");
  }
}

TEST(Variation, LearnerClonesKeepProvenanceAndRecordTheirParent) {
  RunConfig cfg = config("lrnr_mut = 1.0\n");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 3);
  const TeamId parent = g.roots().front();
  g.team(parent).meta.provenance = Provenance{1, 4};
  for (LearnerId l : g.team(parent).learners) g.learner(l).meta.provenance = Provenance{1, 4};
  const std::vector<LearnerId> before = g.team(parent).learners;
  const TeamId child = clone_team(g, parent, 2);
  Rng rng = make_stream(1, Purpose::kMutation, 2, 0);
  mutate_team(g, child, Pools{g.learner_ids(), g.team_ids()}, v, rng, 2);
  EXPECT_EQ(g.team(child).meta.provenance, (Provenance{1, 4}));
  EXPECT_EQ(g.team(child).meta.parent_uid, g.team(parent).meta.uid);
  for (LearnerId l : g.team(child).learners) {
    const Learner& L = g.learner(l);
    if (std::find(before.begin(), before.end(), l) != before.end()) continue;
    EXPECT_EQ(L.meta.provenance, (Provenance{1, 4}));
    EXPECT_EQ(L.meta.created_gen, 2u);
    EXPECT_NE(L.meta.parent_uid, 0u);
  }
  EXPECT_EQ(g.team(parent).learners, before);  // the parent is untouched
}

TEST(Variation, ConfigThatDoesNotFitTheEnvironmentIsRejected) {
  RunConfig cfg = config("");
  cfg.env = EnvSpec{"Pendulum-v1", {}};
  cfg.action = ActionKind::kDiscrete;
  EXPECT_THROW(make_variation_context(cfg, env_info(cfg.env)), ConfigError);
}

TEST(Trainer, RampancyGivesMoreVariationInRampantGenerations) {
  auto changed_children = [](const char* ramp) {
    RunConfig cfg = config(std::string("rampancy = ") + ramp + "\nG = 2\ne = 1\nframes = 5\nlrnr_mut = 0.3\n");
    cfg.checkpoint_every = 0;
    const fs::path dir = test::fresh_dir("evolution", std::string("ramp") + ramp[1]);
    Trainer t(cfg, dir, 1);
    t.run_generation();
    t.run_generation();  // generation 1 is rampant for freq = 1
    std::size_t learners_new = 0;
    for (LearnerId l : t.graph().learner_ids()) learners_new += t.graph().learner(l).meta.created_gen == 1;
    fs::remove_all(dir);
    return learners_new;
  };
  EXPECT_GT(changed_children("[1, 5, 5]"), 2 * changed_children("[0, 1, 1]"));
}

TEST(Hitchhikers, TracedEpisodesAreBitIdenticalAfterRemoval) {
  for (const char* regs : {"episode", "decision"}) {
    RunConfig cfg = parse_config(std::string("env = \"Pendulum-v1\"\naction = \"program\"\nN = 60\nG = 30\ne = "
                                             "1\nframes = 100\nact_atom = 0.5\nlrnr_del = 0.1\nlrnr_add = 0.9\n"
                                             "prog_maxInit = 8\nactProg_maxInit = 8\nteam_max = 8\nregisters = \"") +
                                     regs + "\"\n",
                                 "test.toml");
    cfg.checkpoint_every = 0;
    const fs::path dir = test::fresh_dir("evolution", std::string("hh_") + regs);
    Trainer t(cfg, dir, 1);
    for (int g = 0; g < 25; ++g) t.run_generation();
    // Removing a learner that was a team's only incoming pointer makes that team a root, so compare
    // the traces of the roots that existed before the removal.
    const std::vector<TeamId> roots = t.graph().roots();
    auto traces = [&] {
      std::vector<EvalResult> out;
      auto runner = make_runner(cfg.env);
      for (TeamId r : roots) {
        EvalJob job;
        job.env = cfg.env;
        job.seed = training_episode_seed(cfg.seed, t.generation(), 0);
        job.max_steps = cfg.frames;
        job.record_actions = true;
        out.push_back(runner->run(agent_policy(t.graph(), r, cfg), job));
      }
      return out;
    };
    const auto before = traces();
    const std::size_t learners_before = t.graph().num_learners();
    const std::uint32_t removed = t.remove_hitchhikers();
    EXPECT_GT(removed, 0u) << regs;
    EXPECT_EQ(t.graph().check_invariants(), "");
    for (TeamId r : roots) ASSERT_TRUE(t.graph().is_root(r));
    const auto after = traces();
    ASSERT_EQ(before.size(), after.size());
    for (std::size_t i = 0; i < before.size(); ++i) {
      EXPECT_EQ(before[i].actions, after[i].actions) << regs << " root " << i;
      EXPECT_EQ(before[i].episode_return, after[i].episode_return);
    }
    EXPECT_LE(t.graph().num_learners(), learners_before);
    fs::remove_all(dir);
  }
}

TEST(OutputMapping, BoxActionsAreClippedToTheBounds) {
  OutputMapping m(ActionSpace::box({-1.0, 0.0}, {1.0, 2.0}));
  const double regs[] = {3.5, -0.25, 99.0};
  const Action a = m.map(Decision{0, regs, 0});
  ASSERT_EQ(a.continuous.size(), 2u);
  EXPECT_EQ(a.continuous[0], 1.0);
  EXPECT_EQ(a.continuous[1], 0.0);
}

TEST(OutputMapping, SingleDiscreteActionFromARegister) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(OutputMapping::discrete_from_register(std::nan(""), 3), 0);
  EXPECT_EQ(OutputMapping::discrete_from_register(inf, 3), 0);
  EXPECT_EQ(OutputMapping::discrete_from_register(2.9, 3), 2);
  EXPECT_EQ(OutputMapping::discrete_from_register(3.0, 3), 0);
  EXPECT_EQ(OutputMapping::discrete_from_register(-0.5, 3), 2);  // floor(-0.5) = -1, (-1 mod 3) = 2
  EXPECT_EQ(OutputMapping::discrete_from_register(-4.0, 3), 2);
  EXPECT_EQ(OutputMapping::discrete_from_register(1e300, 7), std::numeric_limits<std::int64_t>::max() % 7);
  EXPECT_EQ(OutputMapping::discrete_from_register(-1e300, 2), 0);  // int64 min is even
  OutputMapping m(ActionSpace::discrete(4));
  const double regs[] = {5.5};
  EXPECT_EQ(m.map(Decision{0, regs, 0}).discrete, 1);
  EXPECT_EQ(m.map(Decision{0, nullptr, 3}).discrete, 3);  // TPGd atomic
}

TEST(OutputMapping, MultiButtonPressesPositiveRegistersUnderTheTaskMask) {
  OutputMapping m(ActionSpace::multi_button(4), 0b1011);
  const double regs[] = {0.1, 2.0, 0.0, -1.0 + 3.0};
  EXPECT_EQ(m.map(Decision{0, regs, 0}).buttons, 0b1011u & 0b1011u);
  const double none[] = {0.0, -1.0, -0.0, -5.0};
  EXPECT_EQ(m.map(Decision{0, none, 0}).buttons, 0u);
  const double third[] = {0.0, 0.0, 1.0, 0.0};
  EXPECT_EQ(m.map(Decision{0, third, 0}).buttons, 0u);  // button 2 is masked out
  // TPGd: atomic 0 is the no-op, a >= 1 presses button a - 1 alone, under the same mask.
  EXPECT_EQ(ActionSpace::multi_button(4).n, 5);
  EXPECT_EQ(m.map(Decision{0, nullptr, 0}).buttons, 0u);
  EXPECT_EQ(m.map(Decision{0, nullptr, 1}).buttons, 0b0001u);
  EXPECT_EQ(m.map(Decision{0, nullptr, 4}).buttons, 0b1000u);
  EXPECT_EQ(m.map(Decision{0, nullptr, 3}).buttons, 0u);  // button 2 is masked out
}

TEST(Episode, HandOverReplaysThePrefixExactly) {
  // An agent with decision-mode registers continues identically after a hand-over to itself, so the
  // reward after the hand-over must equal its full-episode reward minus the prefix's reward.
  RunConfig cfg =
      parse_config("env = \"Pendulum-v1\"\naction = \"program\"\nN = 10\nregisters = \"decision\"\n", "t.toml");
  const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
  Graph g;
  initial_population(g, v, 4);
  const Policy p = agent_policy(g, g.roots().front(), cfg);
  auto runner = make_runner(cfg.env);
  EvalJob full;
  full.env = cfg.env;
  full.seed = 17;
  full.record_actions = true;
  const EvalResult whole = runner->run(p, full);
  ASSERT_EQ(whole.length, 200u);
  ASSERT_EQ(whole.actions.size(), 200u);
  const std::uint32_t k = 120;
  auto env = make_env(cfg.env);
  std::vector<double> obs(env->info().observation.dim);
  env->reset(17, obs);
  double prefix_reward = 0;
  for (std::uint32_t t = 0; t < k; ++t)
    prefix_reward += env->step(action_from_values(env->info().action, &whole.actions[t]), obs).reward;
  EvalJob handover = full;
  handover.prefix_actions.assign(whole.actions.begin(), whole.actions.begin() + k);
  handover.handover_step = k;
  const EvalResult rest = runner->run(p, handover);
  EXPECT_EQ(rest.length, 200u);  // the time limit counts from the episode's true start
  EXPECT_EQ(rest.actions, whole.actions);
  EXPECT_NEAR(rest.episode_return, whole.episode_return - prefix_reward, 1e-9);
  EXPECT_EQ(rest.decisions, 200u - k);
}

TEST(EvalJobSchema, JsonRoundTripIsExact) {
  EvalJob j;
  j.job_id = 42;
  j.agent.index = 7;
  j.env = EnvSpec{"Pendulum-v1", {{"g", 9.81}}};
  j.seed = (1ull << 40) + 3;
  j.max_steps = 1600;
  j.prefix_actions = {0.1, -1.0 / 3.0, 2.0};
  j.handover_step = 3;
  j.task = 2;
  j.action_mask = 0b101;
  j.memory_chain = 5;
  j.record_actions = true;
  EXPECT_EQ(eval_job_from_json(eval_job_json(j)), j);
  EXPECT_EQ(eval_job_json(j).find("progress"), std::string::npos);  // written only when on
  j.progress_steps = 100;
  j.progress_distance = 0.5;
  EXPECT_EQ(eval_job_from_json(eval_job_json(j)), j);
  EXPECT_EQ(eval_job_json(j).find("progress_reward"), std::string::npos);  // written only when set
  j.progress_reward = -100.0;
  EXPECT_EQ(eval_job_from_json(eval_job_json(j)), j);
  EvalResult r;
  r.job_id = 42;
  r.episode_return = -std::numeric_limits<double>::infinity();
  r.length = 9;
  r.terminated = true;
  r.decisions = 6;
  r.actions = {1.0 / 7.0};
  EXPECT_EQ(eval_result_from_json(eval_result_json(r)), r);
  EXPECT_EQ(eval_result_json(r).find("progress"), std::string::npos);  // written only when non-zero
  r.progress = 2.0 / 3.0;
  EXPECT_EQ(eval_result_from_json(eval_result_json(r)), r);
  EXPECT_EQ(eval_result_json(r).find("fell"), std::string::npos);  // written only when true
  r.fell = true;
  EXPECT_EQ(eval_result_from_json(eval_result_json(r)), r);
  EXPECT_THROW(eval_job_from_json("{\"job_id\": 1}"), FileError);
}

TEST(Summary, MeanMedianPopulationSd) {
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};
  const ReturnSummary s = summarize(v);
  EXPECT_EQ(s.mean, 2.5);
  EXPECT_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
}

TEST(Hitchhikers, SharedLearnerWithPersistentRegistersIsKeptWhereItNeverWon) {
  // Root T1 = [Z, P, L], T2 = [L, B]. With persistent registers L's bid counts how often its bid
  // program ran; Z bids 2 per run and so always beats L at T1, where L never wins; P (pointer to T2)
  // wins at T1 whenever theta_dot > 0; at T2, L (count >= 3) beats B (e). Removing L from T1 would
  // make L run only when T2 is visited, lowering its count and changing the winners at T2, so the
  // rule must keep it; the traced episode must be bit-identical after removal.
  RunConfig cfg = config("G = 1\ne = 1\nregisters = \"episode\"\n");
  cfg.checkpoint_every = 0;
  const fs::path dir = test::fresh_dir("evolution", "hh_shared");
  Trainer t(cfg, dir, 1);
  Graph& g = t.graph();
  for (TeamId r : g.roots()) g.remove_team(r);
  ASSERT_EQ(g.num_teams(), 0u);
  const ProgramShape shape = t.variation().bid_shape;
  auto ins = [](std::uint32_t src, std::uint8_t dest, Op op, Mode mode) { return Instruction{src, dest, op, mode, 0}; };
  const Instruction one = ins(7, 1, Op::kCos, Mode::kRegister);     // r1 = cos(r7) = 1 (r7 is never written)
  const Instruction count = ins(1, 0, Op::kAdd, Mode::kRegister);   // r0 += r1
  const Instruction r0_one = ins(7, 0, Op::kCos, Mode::kRegister);  // r0 = 1
  const Instruction exp0 = ins(0, 0, Op::kExp, Mode::kRegister);    // r0 = exp(r0)
  auto learner = [&](std::vector<Instruction> bid, std::int64_t action) {
    Learner L;
    L.bid.instructions = std::move(bid);
    compile(L.bid, shape);
    L.atomic = action;
    L.meta.uid = g.next_uid();
    return L;
  };
  const LearnerId L = g.add_learner(learner({one, count}, 1));
  const LearnerId B = g.add_learner(learner({r0_one, exp0}, 0));
  const LearnerId Z = g.add_learner(learner({one, count, count}, 0));
  Team t2;
  t2.learners = {L, B};
  t2.meta.uid = g.next_uid();
  const TeamId T2 = g.add_team(t2);
  Learner p = learner({r0_one, exp0, exp0, exp0, ins(3, 0, Op::kMul, Mode::kInput)}, 0);
  p.action_type = ActionType::kTeam;
  p.team = T2;
  const LearnerId P = g.add_learner(p);
  Team t1;
  t1.learners = {Z, P, L};
  t1.meta.uid = g.next_uid();
  const TeamId T1 = g.add_team(t1);
  ASSERT_EQ(g.check_invariants(), "");
  ASSERT_EQ(g.roots(), std::vector<TeamId>{T1});

  auto trace = [&] {
    EvalJob job;
    job.env = cfg.env;
    job.seed = training_episode_seed(cfg.seed, t.generation(), 0);
    job.record_actions = true;
    const Policy pol = agent_policy(g, T1, cfg);
    RecordingTracer tr;
    make_runner(cfg.env)->run_traced(pol, job, tr);
    std::vector<std::pair<TeamId, LearnerId>> wins;
    for (const auto& w : tr.wins) wins.push_back({pol.team_ids[w.team], pol.learner_ids[w.learner]});
    return std::make_pair(make_runner(cfg.env)->run(pol, job).actions, wins);
  };
  const auto before = trace();
  // The scenario must be the intended one: L wins at T2 and never at T1; T1 has decisions without T2.
  bool l_wins_t2 = false, l_wins_t1 = false;
  for (const auto& [team, l] : before.second) {
    l_wins_t2 |= team == T2 && l == L;
    l_wins_t1 |= team == T1 && l == L;
  }
  ASSERT_TRUE(l_wins_t2);
  ASSERT_FALSE(l_wins_t1);
  t.remove_hitchhikers();
  const auto& t1_learners = g.team(T1).learners;
  EXPECT_NE(std::find(t1_learners.begin(), t1_learners.end(), L), t1_learners.end()) << "shared learner removed";
  EXPECT_EQ(trace(), before);
  fs::remove_all(dir);
}

// --- Issue 10: the rules of team and action mutation, tested as rules.

namespace {

RunConfig pendulum_tpgr(const std::string& extra) {
  return parse_config("env = \"Pendulum-v1\"\naction = \"program\"\nN = 10\nprog_maxInit = 6\nactProg_maxInit = 6\n"
                      "mutation_loop = \"until_changed\"\n" +
                          extra,
                      "test.toml");
}

// A one-learner root team [atomic or program learner] to point at.
TeamId target_team(Graph& g, const VariationContext& v, Rng& rng) {
  Team T;
  T.learners.push_back(g.add_learner(random_learner(v, rng, 0, GenomeMeta{g.next_uid(), 0, 0, {}})));
  T.meta = GenomeMeta{g.next_uid(), 0, 0, {}};
  return g.add_team(T);
}

LearnerId pointer_learner(Graph& g, const VariationContext& v, Rng& rng, TeamId target) {
  Learner L = random_learner(v, rng, 0, GenomeMeta{g.next_uid(), 0, 0, {}});
  L.action_program = Program{};
  L.action_type = ActionType::kTeam;
  L.team = target;
  return g.add_learner(std::move(L));
}

}  // namespace

// Rampancy's rule (thesis 4.4, spec section 3): rounds in [r_min, r_max] exactly in the generations
// g > 0 with g mod freq == 0, one round (and no draw from the stream) otherwise.
TEST(Rampancy, FiresOnMultiplesOfFreqAfterZeroWithinTheBounds) {
  const Rampancy r{5, 2, 4};
  std::set<std::uint32_t> seen;
  for (std::uint32_t g = 0; g <= 40; ++g) {
    for (std::uint64_t i = 0; i < 50; ++i) {
      Rng rng = make_stream(3, Purpose::kMutation, g, i);
      Rng untouched = make_stream(3, Purpose::kMutation, g, i);
      const std::uint32_t n = mutation_rounds(r, g, rng);
      if (g > 0 && g % 5 == 0) {
        ASSERT_GE(n, 2u);
        ASSERT_LE(n, 4u);
        seen.insert(n);
      } else {
        ASSERT_EQ(n, 1u) << "g " << g;
        ASSERT_EQ(rng.integers(0, 1000000), untouched.integers(0, 1000000)) << "a draw was spent at g " << g;
      }
    }
  }
  EXPECT_EQ(seen, (std::set<std::uint32_t>{2, 3, 4}));
  Rng rng = make_stream(3, Purpose::kMutation, 5, 0);
  EXPECT_EQ(mutation_rounds(Rampancy{0, 5, 5}, 5, rng), 1u);  // freq 0: off
  EXPECT_EQ(mutation_rounds(Rampancy{1, 3, 3}, 7, rng), 3u);
}

// Each population counts its own generations for rampancy (as PyTPG's separate TPG and SBB trainers
// did): in a TPGr+SBBr run the TPG population is rampant in its own TPG generations 3, 6, ... and an
// SBBr phase in its phase generations 3, 6, .... A rampant generation is recognised by mutation
// chains: a learner created in the generation whose parent is gone (an intermediate clone replaced
// by the next round); in a one-round generation every clone's parent is a pool learner, still alive.
TEST(Rampancy, EachPopulationCountsItsOwnGenerations) {
  std::string text = R"(
algorithm = "tpg"
action = "program"
env = "Pendulum-v1"
frames = 20
seed = 4
N = 12
G = 36
e = 1
rampancy = [3, 12, 12]
prog_maxInit = 8
actProg_maxInit = 8
checkpoint_every = 0
G_sbb = 5
g_fail = 2
n_sbb = 4
)";
  const RunConfig cfg = parse_config(text, "t.toml");
  const fs::path dir = test::fresh_dir("evolution", "ramp_pop");
  Trainer t(cfg, dir, 1);
  auto chained = [](const Graph& g, std::uint32_t gen) {
    std::set<std::uint64_t> alive;
    for (LearnerId l : g.learner_ids()) alive.insert(g.learner(l).meta.uid);
    for (LearnerId l : g.learner_ids()) {
      const GenomeMeta& m = g.learner(l).meta;
      if (m.created_gen == gen && m.parent_uid != 0 && !alive.count(m.parent_uid)) return true;
    }
    return false;
  };
  std::uint32_t tpg_index = 0, checked_tpg = 0, checked_sbb = 0, rampant_sbb = 0;
  while (t.generation() < cfg.evo.G) {
    const std::uint32_t gen = t.generation();
    const GenerationStats st = t.run_generation();
    if (!st.sbb_row) {
      const bool expect = tpg_index > 0 && tpg_index % 3 == 0;
      EXPECT_EQ(chained(t.graph(), gen), expect) << "TPG generation " << tpg_index << " (row " << gen << ")";
      ++tpg_index;
      ++checked_tpg;
    } else if (t.sbb_phase().active) {  // the phase continues: its population was refilled
      const bool expect = st.phase_generation > 0 && st.phase_generation % 3 == 0;
      EXPECT_EQ(chained(t.sbb_phase().population, gen), expect)
          << "phase generation " << st.phase_generation << " (row " << gen << ")";
      ++checked_sbb;
      rampant_sbb += expect;
    }
  }
  EXPECT_GE(checked_tpg, 10u);
  EXPECT_GE(rampant_sbb, 1u);
  EXPECT_GE(checked_sbb, 4u);
  fs::remove_all(dir);
}

// Team mutation's delete and add loops fire with p, then p^2, p^3, ... (spec section 3), not with a
// constant p: with p = 0.5, P(at least 1) = 0.5, P(at least 2) = 0.5 * 0.25, P(at least 3) = 0.5^6.
TEST(Variation, DeleteAndAddProbabilitiesShrinkAsPowers) {
  for (const bool del : {true, false}) {
    RunConfig cfg = pendulum_tpgr(del ? "lrnr_del = 0.5\nlrnr_add = 0.0\nlrnr_mut = 0.0\nteam_max = 0\n"
                                      : "lrnr_del = 0.0\nlrnr_add = 0.5\nlrnr_mut = 0.0\nteam_max = 0\n");
    cfg.evo.team_maxInit = 12;
    cfg.evo.N = 30;  // a big learner pool for the adds
    const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
    Graph g;
    initial_population(g, v, 2);
    TeamId parent = g.roots().front();  // the largest team: room for three deletions
    for (TeamId r : g.roots())
      if (g.team(r).learners.size() > g.team(parent).learners.size()) parent = r;
    ASSERT_GE(g.team(parent).learners.size(), 6u);
    const Pools pools{g.learner_ids(), g.team_ids()};
    const int trials = 20000;
    int at_least[4] = {0, 0, 0, 0};
    for (int i = 0; i < trials; ++i) {
      Rng rng = make_stream(6, Purpose::kMutation, 1, static_cast<std::uint64_t>(i));
      const TeamId c = clone_team(g, parent, 1);
      const MutationStats ms = mutate_team(g, c, pools, v, rng, 1);
      const std::uint32_t n = del ? ms.deleted : ms.added;
      for (std::uint32_t k = 1; k <= 3; ++k) at_least[k] += n >= k;
      g.remove_team(c);
    }
    const double p1 = 0.5, p2 = 0.5 * 0.25, p3 = 0.5 * 0.25 * 0.125;
    for (auto [k, p] : {std::pair{1, p1}, std::pair{2, p2}, std::pair{3, p3}}) {
      const double f = static_cast<double>(at_least[k]) / trials;
      const double sd = std::sqrt(p * (1 - p) / trials);
      EXPECT_NEAR(f, p, 4 * sd) << (del ? "delete" : "add") << ": P(at least " << k << ")";
    }
  }
}

// TPGr action mutation (thesis 3.2, spec section 3): an action that stays atomic has its action
// program mutated with probability 0.5; a pointer that becomes atomic gets a fresh random program;
// the team's last atomic learner stays a program however act_atom is set.
TEST(Variation, TpgrActionMutationRules) {
  // (1) act_atom = 1, every learner mutated, only its action: the program changes half the time.
  {
    const RunConfig cfg = pendulum_tpgr("lrnr_del = 0.0\nlrnr_add = 0.0\nlrnr_mut = 1.0\nprog_mut = 0.0\n"
                                        "act_mut = 1.0\nact_atom = 1.0\n");
    const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
    Graph g;
    initial_population(g, v, 8);
    const TeamId parent = g.roots().front();
    const Pools pools{g.learner_ids(), g.team_ids()};
    int changed = 0, total = 0;
    for (int i = 0; i < 4000; ++i) {
      Rng rng = make_stream(2, Purpose::kMutation, 1, static_cast<std::uint64_t>(i));
      const TeamId c = clone_team(g, parent, 1);
      mutate_team(g, c, pools, v, rng, 1);
      for (std::size_t k = 0; k < g.team(c).learners.size(); ++k) {
        const Learner& A = g.learner(g.team(parent).learners[k]);
        const Learner& B = g.learner(g.team(c).learners[k]);
        ASSERT_EQ(B.action_type, ActionType::kProgram);
        ASSERT_EQ(A.bid.instructions, B.bid.instructions);
        changed += A.action_program.instructions != B.action_program.instructions;
        ++total;
      }
      g.remove_team(c);
    }
    EXPECT_NEAR(static_cast<double>(changed) / total, 0.5, 4 * std::sqrt(0.25 / total));
  }
  // (2) A pointer that becomes atomic gets a fresh program and releases its target.
  {
    const RunConfig cfg = pendulum_tpgr("lrnr_del = 0.0\nlrnr_add = 0.0\nlrnr_mut = 1.0\nprog_mut = 0.0\n"
                                        "act_mut = 1.0\nact_atom = 1.0\n");
    const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
    std::set<std::size_t> lengths;
    for (int i = 0; i < 200; ++i) {
      Graph g;
      Rng rng = make_stream(5, Purpose::kMutation, 2, static_cast<std::uint64_t>(i));
      const TeamId x = target_team(g, v, rng);
      Team T;
      T.learners = {g.add_learner(random_learner(v, rng, 0, GenomeMeta{g.next_uid(), 0, 0, {}})),
                    pointer_learner(g, v, rng, x)};
      T.meta = GenomeMeta{g.next_uid(), 0, 0, {}};
      const TeamId parent = g.add_team(T);
      ASSERT_FALSE(g.is_root(x));
      const TeamId c = clone_team(g, parent, 1);
      g.remove_team(parent);  // the clone holds the pointer alone now
      mutate_team(g, c, Pools{g.learner_ids(), g.team_ids()}, v, rng, 1);
      const Learner& L = g.learner(g.team(c).learners[1]);
      ASSERT_EQ(L.action_type, ActionType::kProgram);
      ASSERT_EQ(L.team, kNoId);
      ASSERT_GE(L.action_program.instructions.size(), 1u);
      ASSERT_LE(L.action_program.instructions.size(), cfg.evo.actProg_maxInit);
      lengths.insert(L.action_program.instructions.size());
      EXPECT_TRUE(g.is_root(x)) << "the old target still counts the pointer";
      ASSERT_EQ(g.check_invariants(), "");
    }
    EXPECT_GE(lengths.size(), 4u) << "the fresh programs are not random";
  }
  // (3) act_atom = 0: every mutated action becomes a pointer, except the last atomic learner's.
  {
    const RunConfig cfg = pendulum_tpgr("lrnr_del = 0.0\nlrnr_add = 0.0\nlrnr_mut = 1.0\nprog_mut = 0.0\n"
                                        "act_mut = 1.0\nact_atom = 0.0\n");
    const VariationContext v = make_variation_context(cfg, env_info(cfg.env));
    Graph g;
    Rng setup = make_stream(7, Purpose::kMutation, 0, 0);
    const TeamId x = target_team(g, v, setup), y = target_team(g, v, setup);
    Team T;
    T.learners = {pointer_learner(g, v, setup, x),
                  g.add_learner(random_learner(v, setup, 0, GenomeMeta{g.next_uid(), 0, 0, {}})),
                  pointer_learner(g, v, setup, y)};
    T.meta = GenomeMeta{g.next_uid(), 0, 0, {}};
    const TeamId parent = g.add_team(T);
    const Pools pools{g.learner_ids(), g.team_ids()};
    for (int i = 0; i < 500; ++i) {
      Rng rng = make_stream(7, Purpose::kMutation, 1, static_cast<std::uint64_t>(i));
      const TeamId c = clone_team(g, parent, 1);
      mutate_team(g, c, pools, v, rng, 1);
      const auto& ls = g.team(c).learners;
      ASSERT_EQ(g.learner(ls[1]).action_type, ActionType::kProgram) << "the last atomic learner lost its program";
      ASSERT_EQ(g.learner(ls[0]).action_type, ActionType::kTeam);
      ASSERT_EQ(g.learner(ls[2]).action_type, ActionType::kTeam);
      ASSERT_EQ(g.check_invariants(), "");
      g.remove_team(c);
    }
  }
}

// TPGd's "at least two learners with different actions" (thesis 2.5.2; a pointer counts as an
// action): the thesis-text profile keeps it through deletion, action mutation and hitchhiker
// removal; the pytpg profile (PyTPG) only at initialisation, so there it is lost.
TEST(Variation, DistinctActionsAreKeptUnderTheThesisTextProfile) {
  for (const char* profile : {"thesis-text", "pytpg"}) {
    RunConfig cfg = parse_config(std::string("profile = \"") + profile +
                                     "\"\nenv = \"CartPole-v1\"\naction = \"discrete\"\nN = 30\nG = 60\ne = 1\n"
                                     "frames = 30\nprog_maxInit = 6\nteam_maxInit = 4\nteam_max = 6\nlrnr_del = 0.9\n"
                                     "lrnr_mut = 0.9\nact_mut = 1.0\nact_atom = 0.9\ng_hh = 3\ncheckpoint_every = 0\n",
                                 "test.toml");
    const bool kept = std::string(profile) == "thesis-text";
    EXPECT_EQ(cfg.evo.distinct_actions, kept ? DistinctActions::kKept : DistinctActions::kInitial);
    const fs::path dir = test::fresh_dir("evolution", std::string("distinct_") + profile);
    Trainer t(cfg, dir, 1);
    std::uint32_t below = 0;
    while (t.generation() < cfg.evo.G) {
      t.run_generation();
      const Graph& g = t.graph();
      ASSERT_EQ(g.check_invariants(), "");
      for (TeamId id : g.team_ids()) below += distinct_actions(g, id) < 2;
    }
    if (kept)
      EXPECT_EQ(below, 0u) << "a team fell below two distinct actions";
    else
      EXPECT_GT(below, 0u) << "pytpg never lost the rule: this test would not notice a change";
    fs::remove_all(dir);
  }
}
