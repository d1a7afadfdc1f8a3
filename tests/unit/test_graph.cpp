// The team and learner arenas, their invariants, and Algorithm 7 execution through Policy and
// ExecutionContext (tpg-semantics.md section 2).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tpg/core/instruction.hpp"
#include "tpg/core/program.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/graph/genome.hpp"
#include "tpg/graph/graph.hpp"
#include "tpg/graph/policy.hpp"
#include "tpg/graph/tracer.hpp"
#include "tpg/io/files.hpp"

namespace {

using tpg::ActionType;
using tpg::Graph;
using tpg::Instruction;
using tpg::Learner;
using tpg::LearnerId;
using tpg::Mode;
using tpg::Op;
using tpg::RecordingTracer;
using tpg::RegisterMode;
using tpg::Team;
using tpg::TeamId;

constexpr std::uint32_t kInputs = 4;
constexpr std::uint32_t kBidRegs = 3;
constexpr std::uint32_t kActRegs = 2;

Instruction ins(Op op, std::uint8_t dest, std::uint32_t src, Mode mode) {
  Instruction i;
  i.op = op;
  i.dest = dest;
  i.src = src;
  i.mode = mode;
  return i;
}

tpg::Program compiled(std::vector<Instruction> code, std::uint32_t registers, std::uint32_t outputs,
                      RegisterMode mode) {
  tpg::Program p;
  p.instructions = std::move(code);
  tpg::ProgramShape shape;
  shape.num_inputs = kInputs;
  shape.num_registers = registers;
  shape.num_outputs = outputs;
  shape.registers = mode;
  tpg::compile(p, shape);
  return p;
}

// The bid program "r0 += input[k]": its bid is input[k] per decision (decision mode) or the running
// sum of input[k] over the episode (episode mode).
tpg::Program bid_input(std::uint32_t k, RegisterMode mode) {
  return compiled({ins(Op::kAdd, 0, k, Mode::kInput)}, kBidRegs, 1, mode);
}

Learner atomic(std::uint32_t bid_input_k, std::int64_t action, RegisterMode mode = RegisterMode::kDecision) {
  Learner l;
  l.bid = bid_input(bid_input_k, mode);
  l.action_type = ActionType::kAtomic;
  l.atomic = action;
  return l;
}

Learner pointer(std::uint32_t bid_input_k, TeamId target, RegisterMode mode = RegisterMode::kDecision) {
  Learner l;
  l.bid = bid_input(bid_input_k, mode);
  l.action_type = ActionType::kTeam;
  l.team = target;
  return l;
}

// An action-program learner whose action register 0 is "r0 += input[act_k]".
Learner program(std::uint32_t bid_input_k, std::uint32_t act_k, RegisterMode mode) {
  Learner l;
  l.bid = bid_input(bid_input_k, mode);
  l.action_type = ActionType::kProgram;
  l.action_program = compiled({ins(Op::kAdd, 0, act_k, Mode::kInput)}, kActRegs, 1, mode);
  return l;
}

Team team_of(std::vector<LearnerId> learners) {
  Team t;
  t.learners = std::move(learners);
  return t;
}

std::vector<TeamId> sorted(std::vector<TeamId> v) {
  std::sort(v.begin(), v.end());
  return v;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// --- arenas

TEST(GraphArena, IdsAreDenseAndCountsTrackAdditions) {
  Graph g;
  EXPECT_EQ(g.add_learner(atomic(0, 0)), 0u);
  EXPECT_EQ(g.add_learner(atomic(0, 1)), 1u);
  EXPECT_EQ(g.add_learner(atomic(0, 2)), 2u);
  EXPECT_EQ(g.add_team(team_of({0, 1})), 0u);
  EXPECT_EQ(g.add_team(team_of({2})), 1u);
  EXPECT_EQ(g.num_learners(), 3u);
  EXPECT_EQ(g.num_teams(), 2u);
  EXPECT_EQ(g.learner(0).ref_count, 1u);
  EXPECT_EQ(g.team_ids(), (std::vector<TeamId>{0, 1}));
  EXPECT_EQ(g.learner_ids(), (std::vector<LearnerId>{0, 1, 2}));
  EXPECT_EQ(g.roots(), (std::vector<TeamId>{0, 1}));
  EXPECT_EQ(g.check_invariants(), "");
}

TEST(GraphArena, FreedIdsAreReusedLowestFirst) {
  Graph g;
  for (int k = 0; k < 5; ++k) g.add_learner(atomic(0, k));
  g.add_team(team_of({0, 1}));  // team 0
  g.add_team(team_of({2}));     // team 1
  g.add_team(team_of({3, 4}));  // team 2
  g.remove_team(2);             // frees learners 3 and 4
  g.remove_team(0);             // frees learners 0 and 1
  EXPECT_EQ(g.num_teams(), 1u);
  EXPECT_EQ(g.num_learners(), 1u);
  EXPECT_EQ(g.learner_ids(), (std::vector<LearnerId>{2}));
  EXPECT_EQ(g.team_ids(), (std::vector<TeamId>{1}));
  EXPECT_FALSE(g.team_alive(0));
  EXPECT_FALSE(g.learner_alive(3));

  EXPECT_EQ(g.add_learner(atomic(0, 10)), 0u);
  EXPECT_EQ(g.add_learner(atomic(0, 11)), 1u);
  EXPECT_EQ(g.add_learner(atomic(0, 13)), 3u);
  EXPECT_EQ(g.add_learner(atomic(0, 14)), 4u);
  EXPECT_EQ(g.add_learner(atomic(0, 15)), 5u);
  EXPECT_EQ(g.learner(3).atomic, 13);
  EXPECT_EQ(g.learner(3).ref_count, 0u);
  EXPECT_EQ(g.add_team(team_of({0, 1})), 0u);
  EXPECT_EQ(g.add_team(team_of({3, 4, 5})), 2u);
  EXPECT_EQ(g.add_team(team_of({4})), 3u);
  EXPECT_EQ(g.learner(4).ref_count, 2u);
  EXPECT_EQ(g.num_teams(), 4u);
  EXPECT_EQ(g.num_learners(), 6u);
  EXPECT_EQ(g.check_invariants(), "");
}

TEST(GraphArena, SharedLearnerLivesUntilItsLastTeamIsRemoved) {
  Graph g;
  const LearnerId s = g.add_learner(atomic(0, 1));
  const TeamId a = g.add_team(team_of({s}));
  const TeamId b = g.add_team(team_of({s}));
  EXPECT_EQ(g.learner(s).ref_count, 2u);
  g.remove_team(a);
  EXPECT_TRUE(g.learner_alive(s));
  EXPECT_EQ(g.learner(s).ref_count, 1u);
  EXPECT_EQ(g.check_invariants(), "");
  g.remove_team(b);
  EXPECT_FALSE(g.learner_alive(s));
  EXPECT_EQ(g.num_learners(), 0u);
  EXPECT_EQ(g.num_teams(), 0u);
}

TEST(GraphArena, RemoveTeamMakesOrphanedSubTeamsRoots) {
  Graph g;
  const TeamId sub = g.add_team(team_of({g.add_learner(atomic(0, 1))}));
  const LearnerId p = g.add_learner(pointer(0, sub));
  const TeamId root = g.add_team(team_of({p, g.add_learner(atomic(1, 2))}));
  EXPECT_EQ(g.team(sub).in_refs, 1u);
  EXPECT_EQ(g.roots(), (std::vector<TeamId>{root}));
  g.remove_team(root);
  EXPECT_FALSE(g.learner_alive(p));
  EXPECT_EQ(g.team(sub).in_refs, 0u);
  EXPECT_EQ(g.roots(), (std::vector<TeamId>{sub}));
  EXPECT_EQ(g.check_invariants(), "");
}

TEST(GraphArena, SubTeamWithAnotherParentStaysANonRoot) {
  Graph g;
  const TeamId sub = g.add_team(team_of({g.add_learner(atomic(0, 1))}));
  const TeamId r1 = g.add_team(team_of({g.add_learner(pointer(0, sub)), g.add_learner(atomic(1, 2))}));
  const TeamId r2 = g.add_team(team_of({g.add_learner(pointer(0, sub)), g.add_learner(atomic(1, 2))}));
  EXPECT_EQ(g.team(sub).in_refs, 2u);
  g.remove_team(r1);
  EXPECT_EQ(g.roots(), (std::vector<TeamId>{r2}));
  g.remove_team(r2);
  EXPECT_EQ(g.roots(), (std::vector<TeamId>{sub}));
}

TEST(GraphArena, SharedPointerLearnerKeepsItsTargetANonRootUntilReleased) {
  Graph g;
  const TeamId sub = g.add_team(team_of({g.add_learner(atomic(0, 1))}));
  const LearnerId p = g.add_learner(pointer(0, sub));
  const LearnerId x = g.add_learner(atomic(1, 2));
  const TeamId r1 = g.add_team(team_of({p, x}));
  const TeamId r2 = g.add_team(team_of({p, x}));
  EXPECT_EQ(g.team(sub).in_refs, 1u);  // one learner points at it, whatever the number of its teams
  g.remove_team(r1);
  EXPECT_TRUE(g.learner_alive(p));
  EXPECT_FALSE(g.is_root(sub));
  g.remove_team(r2);
  EXPECT_TRUE(g.is_root(sub));
  EXPECT_EQ(g.check_invariants(), "");
}

TEST(GraphArena, TeamEditsKeepCountsConsistent) {
  Graph g;
  const TeamId sub = g.add_team(team_of({g.add_learner(atomic(0, 1))}));
  const LearnerId a = g.add_learner(atomic(0, 2));
  const LearnerId b = g.add_learner(atomic(1, 3));
  const TeamId t = g.add_team(team_of({a}));
  g.team_push_learner(t, b);
  EXPECT_EQ(g.team(t).learners, (std::vector<LearnerId>{a, b}));
  EXPECT_EQ(g.check_invariants(), "");

  g.set_learner_team(b, sub);
  EXPECT_EQ(g.team(sub).in_refs, 1u);
  EXPECT_EQ(g.learner(b).action_type, ActionType::kTeam);
  EXPECT_EQ(g.check_invariants(), "");
  g.clear_learner_team(b);
  EXPECT_EQ(g.team(sub).in_refs, 0u);
  g.learner(b).action_type = ActionType::kAtomic;
  EXPECT_EQ(g.check_invariants(), "");

  const LearnerId c = g.add_learner(pointer(2, sub));
  g.team_replace_learner_at(t, 1, c);  // b had one reference: it is deleted
  EXPECT_FALSE(g.learner_alive(b));
  EXPECT_EQ(g.team(t).learners, (std::vector<LearnerId>{a, c}));
  EXPECT_EQ(g.team(sub).in_refs, 1u);
  EXPECT_EQ(g.check_invariants(), "");

  g.team_remove_learner_at(t, 1);  // c is deleted and releases its pointer
  EXPECT_FALSE(g.learner_alive(c));
  EXPECT_EQ(g.team(sub).in_refs, 0u);
  EXPECT_EQ(g.team(t).learners, (std::vector<LearnerId>{a}));
  EXPECT_EQ(g.num_learners(), 2u);
  EXPECT_EQ(g.check_invariants(), "");
}

TEST(GraphArena, ExternalTeamsAreNotRoots) {
  Graph g;
  Team t = team_of({g.add_learner(atomic(0, 1))});
  t.external = true;
  const TeamId id = g.add_team(std::move(t));
  EXPECT_FALSE(g.is_root(id));
  EXPECT_TRUE(g.roots().empty());
}

TEST(GraphArena, PlacedIdsLeaveFreeSlotsThatAreReusedFirst) {
  Graph g;
  g.place_learner(3, atomic(0, 1));
  g.place_team(2, team_of({3}));
  g.rebuild_counts();
  EXPECT_EQ(g.learner(3).ref_count, 1u);
  EXPECT_EQ(g.num_learners(), 1u);
  EXPECT_EQ(g.num_teams(), 1u);
  EXPECT_EQ(g.check_invariants(), "");
  EXPECT_EQ(g.add_learner(atomic(0, 2)), 0u);
  EXPECT_EQ(g.add_team(team_of({0})), 0u);
  EXPECT_EQ(g.add_team(team_of({0})), 1u);
  EXPECT_EQ(g.add_team(team_of({0})), 3u);
  EXPECT_THROW(g.place_team(2, team_of({3})), std::invalid_argument);
  EXPECT_THROW(g.place_learner(0, atomic(0, 1)), std::invalid_argument);
}

// --- invariants: one hand-built graph per violation class

// Team 0 = [learner 1 -> team 1, learner 0 (atomic)], team 1 = [learner 2 (atomic)]: valid.
Graph valid_graph() {
  Graph g;
  g.place_learner(0, atomic(0, 0));
  g.place_learner(1, pointer(1, 1));
  g.place_learner(2, atomic(2, 2));
  g.place_team(0, team_of({1, 0}));
  g.place_team(1, team_of({2}));
  g.rebuild_counts();
  return g;
}

TEST(GraphInvariants, ValidGraphPasses) {
  const Graph g = valid_graph();
  EXPECT_EQ(g.check_invariants(), "");
  EXPECT_EQ(g.team(1).in_refs, 1u);
  EXPECT_EQ(g.roots(), (std::vector<TeamId>{0}));
}

TEST(GraphInvariants, CatchesEmptyTeam) {
  Graph g = valid_graph();
  g.place_team(2, Team{});
  g.rebuild_counts();
  EXPECT_TRUE(contains(g.check_invariants(), "team 2 has no learners")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesDeletedLearnerInATeam) {
  Graph g = valid_graph();
  g.place_learner(4, atomic(0, 4));  // slot 3 stays free
  g.team(1).learners.push_back(4);
  g.team(1).learners.push_back(3);
  g.rebuild_counts();
  EXPECT_TRUE(contains(g.check_invariants(), "team 1 holds deleted learner 3")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesLearnerHeldTwiceByOneTeam) {
  Graph g = valid_graph();
  g.team(1).learners.push_back(2);
  g.rebuild_counts();
  EXPECT_TRUE(contains(g.check_invariants(), "team 1 holds learner 2 twice")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesSelfPointer) {
  Graph g = valid_graph();
  g.place_learner(3, pointer(0, 1));
  g.team(1).learners.push_back(3);
  g.rebuild_counts();
  EXPECT_TRUE(contains(g.check_invariants(), "team 1 has a learner pointing at itself")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesTeamWithoutAtomicLearner) {
  Graph g = valid_graph();
  g.place_learner(3, pointer(0, 1));
  g.place_team(2, team_of({3}));
  g.rebuild_counts();
  EXPECT_TRUE(contains(g.check_invariants(), "team 2 has no atomic learner")) << g.check_invariants();
}

TEST(GraphInvariants, ActionProgramLearnerCountsAsAtomic) {
  Graph g = valid_graph();
  g.place_learner(3, program(0, 0, RegisterMode::kDecision));
  g.place_team(2, team_of({3}));
  g.rebuild_counts();
  EXPECT_EQ(g.check_invariants(), "");
}

// One root team of `n` atomic learners (ids 1 ... n; the team is n + 1), compiled for kInputs inputs.
Graph big_team(std::uint32_t n) {
  Graph g;
  Team t;
  for (LearnerId l = 1; l <= n; ++l) {
    g.place_learner(l, atomic(l % kInputs, l % 2));
    t.learners.push_back(l);
  }
  g.place_team(n + 1, std::move(t));
  g.rebuild_counts();
  return g;
}

// Issue 31: a team of 300,000 learners hung every reader (the duplicate check compared each learner
// with all before it). Timing is bench/bench_loader.cpp's; this checks that such a team is valid and
// that a learner listed twice in it is still found, with the message it had.
TEST(GraphInvariants, ManyLearnersInOneTeamAndADuplicateAmongThem) {
  constexpr std::uint32_t kLearners = 50000;
  Graph g = big_team(kLearners);
  EXPECT_EQ(g.check_invariants(), "");
  EXPECT_EQ(g.team(kLearners + 1).learners.size(), kLearners);
  auto& ls = g.team(kLearners + 1).learners;
  ls.insert(ls.begin() + kLearners / 2, 7);  // learner 7 again, in the middle
  ls.push_back(3);                           // and learner 3 at the end: the first repeat is named
  g.rebuild_counts();
  EXPECT_EQ(g.check_invariants(), "team 50001 holds learner 7 twice");
}

TEST(GraphInvariants, AgentFileWithManyLearnersInOneTeamLoads) {
  constexpr std::uint32_t kLearners = 50000;
  tpg::AgentFile f = tpg::read_agent_file(std::filesystem::path(TPG_TEST_DATA_DIR) / "malformed/base_agent.json");
  const tpg::EnvInfo env = tpg::env_info(f.config.env);
  ASSERT_EQ(env.observation.dim, kInputs);
  f.graph = big_team(kLearners);
  f.root = kLearners + 1;
  const tpg::AgentFile back = tpg::parse_agent_file(tpg::agent_file_json(f, env), "big.json");
  EXPECT_EQ(back.graph.num_learners(), kLearners);
  EXPECT_EQ(back.graph.team(kLearners + 1).learners, f.graph.team(kLearners + 1).learners);
  EXPECT_EQ(back.graph.roots(), (std::vector<TeamId>{kLearners + 1}));

  f.graph.team(kLearners + 1).learners.push_back(kLearners);  // the last learner twice
  f.graph.rebuild_counts();
  try {
    tpg::parse_agent_file(tpg::agent_file_json(f, env), "big.json");
    ADD_FAILURE() << "a team holding a learner twice was accepted";
  } catch (const tpg::FileError& e) {
    EXPECT_EQ(std::string(e.what()), "big.json: inconsistent graph: team 50001 holds learner 50000 twice");
  }
}

// Agent files write their teams and learners straight as text (src/io/files/graph_json.cpp) in the
// layout nlohmann's dump(1) gives a document: the text must be exactly its own document's dump, with
// every kind of field present: non-finite numbers (written as strings), an empty record, progress,
// curriculum scores, a negative atomic action, team pointers, action programs and an empty bid.
TEST(GraphInvariants, AgentFileTextIsItsOwnDocumentsDump) {
  tpg::AgentFile f = tpg::read_agent_file(std::filesystem::path(TPG_TEST_DATA_DIR) / "malformed/base_agent.json");
  const tpg::EnvInfo env = tpg::env_info(f.config.env);
  Graph& g = f.graph;
  const std::vector<TeamId> teams = g.team_ids();
  ASSERT_GE(teams.size(), 1u);
  Team& t = g.team(teams.front());
  t.fitness = std::numeric_limits<double>::quiet_NaN();
  t.episodes = {{0, 7, -std::numeric_limits<double>::infinity(), 12}, {1, 18446744073709551615ull, 0.1, 0}};
  t.progress = 2.5;
  t.task_scores = {{3, 0, 1e300, 2}, {4, 1, -0.0, 0}};
  t.external = true;
  for (const LearnerId l : g.learner_ids()) {
    Learner& L = g.learner(l);
    if (L.action_type == ActionType::kAtomic) L.atomic = -3;
  }
  const std::string text = tpg::agent_file_json(f, env);
  EXPECT_EQ(text, nlohmann::json::parse(text).dump(1) + "\n");
  for (const char* want : {"\"nan\"", "\"-inf\"", "18446744073709551615", "1e+300", "-0.0", "\"atomic\": -3",
                           "\"external\": true", "\"progress\": 2.5", "\"task_scores\": ["})
    EXPECT_NE(text.find(want), std::string::npos) << want;
  // And with no teams' records at all, and a graph without learners' bids.
  t.episodes.clear();
  t.task_scores.clear();
  t.fitness.reset();
  t.progress.reset();
  for (const LearnerId l : g.learner_ids()) g.learner(l).bid.instructions.clear();
  const std::string bare = tpg::agent_file_json(f, env);
  EXPECT_EQ(bare, nlohmann::json::parse(bare).dump(1) + "\n");
  EXPECT_NE(bare.find("\"bid\": []"), std::string::npos);
  EXPECT_NE(bare.find("\"episodes\": []"), std::string::npos);
  EXPECT_NE(bare.find("\"fitness\": null"), std::string::npos);
}

TEST(GraphInvariants, CatchesLearnerInNoTeam) {
  Graph g = valid_graph();
  g.place_learner(3, atomic(0, 3));
  g.rebuild_counts();
  EXPECT_TRUE(contains(g.check_invariants(), "learner 3 is in no team")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesWrongRefCount) {
  Graph g = valid_graph();
  g.learner(0).ref_count = 2;
  EXPECT_TRUE(contains(g.check_invariants(), "learner 0 ref_count 2 but 1 teams hold it")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesPointerToDeletedTeam) {
  Graph g = valid_graph();
  g.place_team(3, team_of({0}));  // slot 2 stays free
  g.learner(1).team = 2;
  g.rebuild_counts();
  EXPECT_TRUE(contains(g.check_invariants(), "learner 1 points at deleted team 2")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesEmptyBidProgram) {
  Graph g = valid_graph();
  g.learner(2).bid = tpg::Program{};
  EXPECT_TRUE(contains(g.check_invariants(), "learner 2 has an empty bid program")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesEmptyActionProgram) {
  Graph g = valid_graph();
  g.learner(2).action_type = ActionType::kProgram;
  EXPECT_TRUE(contains(g.check_invariants(), "learner 2 has an empty action program")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesWrongInRefs) {
  Graph g = valid_graph();
  g.team(1).in_refs = 0;
  EXPECT_TRUE(contains(g.check_invariants(), "team 1 in_refs 0 but 1 learners point at it")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesTwoTeamCycle) {
  Graph g = valid_graph();
  g.place_learner(3, pointer(0, 0));
  g.team(1).learners.push_back(3);
  g.rebuild_counts();
  EXPECT_TRUE(contains(g.check_invariants(), "cycle")) << g.check_invariants();
}

TEST(GraphInvariants, CatchesLongerCycle) {
  Graph g = valid_graph();
  g.place_learner(3, pointer(0, 2));
  g.place_learner(4, pointer(0, 0));
  g.place_learner(5, atomic(0, 5));
  g.team(1).learners.push_back(3);   // 1 -> 2
  g.place_team(2, team_of({5, 4}));  // 2 -> 0, and 0 -> 1
  g.rebuild_counts();
  EXPECT_TRUE(contains(g.check_invariants(), "cycle")) << g.check_invariants();
}

TEST(GraphInvariants, DiamondIsNotACycle) {
  Graph g = valid_graph();
  // team 2 -> team 1 as well as team 0 -> team 1; team 0 -> team 2.
  g.place_learner(3, pointer(0, 1));
  g.place_learner(4, atomic(0, 4));
  g.place_team(2, team_of({3, 4}));
  g.place_learner(5, pointer(0, 2));
  g.team(0).learners.push_back(5);
  g.rebuild_counts();
  EXPECT_EQ(g.check_invariants(), "");
  EXPECT_EQ(g.team(1).in_refs, 2u);
}

TEST(GraphInvariants, RemovingAPointedAtTeamIsCaught) {
  Graph g = valid_graph();
  g.remove_team(1);
  EXPECT_TRUE(contains(g.check_invariants(), "learner 1 points at deleted team 1")) << g.check_invariants();
}

// --- reachable

TEST(Reachable, VisitsEveryTeamAndLearnerUnderTheRootOnce) {
  // root -> a, root -> b, a -> b, a -> c; u is unreachable; s is shared by a and b.
  Graph g;
  const LearnerId s = g.add_learner(atomic(0, 0));
  const TeamId c = g.add_team(team_of({g.add_learner(atomic(0, 1))}));
  const TeamId b = g.add_team(team_of({s, g.add_learner(atomic(0, 2))}));
  const TeamId a = g.add_team(team_of({g.add_learner(pointer(0, b)), g.add_learner(pointer(0, c)), s}));
  const TeamId root =
      g.add_team(team_of({g.add_learner(pointer(0, a)), g.add_learner(pointer(0, b)), g.add_learner(atomic(0, 3))}));
  const TeamId u = g.add_team(team_of({g.add_learner(atomic(0, 4))}));
  ASSERT_EQ(g.check_invariants(), "");

  std::vector<TeamId> teams;
  std::vector<LearnerId> learners;
  reachable(g, root, teams, learners);
  ASSERT_FALSE(teams.empty());
  EXPECT_EQ(teams[0], root);
  EXPECT_EQ(sorted(teams), sorted({a, b, c, root}));
  EXPECT_EQ(std::find(teams.begin(), teams.end(), u), teams.end());
  std::vector<LearnerId> expected;
  for (TeamId t : {a, b, c, root})
    for (LearnerId l : g.team(t).learners) expected.push_back(l);
  std::sort(expected.begin(), expected.end());
  expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
  std::vector<LearnerId> got = learners;
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, expected);  // each once: s appears a single time
  // The root's learners come first, in team order.
  ASSERT_GE(learners.size(), 3u);
  EXPECT_TRUE(std::equal(g.team(root).learners.begin(), g.team(root).learners.end(), learners.begin()));

  reachable(g, c, teams, learners);
  EXPECT_EQ(teams, (std::vector<TeamId>{c}));
  EXPECT_EQ(learners, g.team(c).learners);
}

TEST(Reachable, TerminatesOnACycle) {
  Graph g;
  g.place_learner(0, atomic(0, 0));
  g.place_learner(1, pointer(0, 1));
  g.place_learner(2, atomic(0, 2));
  g.place_learner(3, pointer(0, 0));
  g.place_team(0, team_of({1, 0}));
  g.place_team(1, team_of({2, 3}));
  g.rebuild_counts();
  std::vector<TeamId> teams;
  std::vector<LearnerId> learners;
  reachable(g, 0, teams, learners);
  EXPECT_EQ(teams, (std::vector<TeamId>{0, 1}));
  EXPECT_EQ(learners, (std::vector<LearnerId>{1, 0, 2, 3}));
}

// --- Policy and ExecutionContext::decide (Algorithm 7)

// Local index of graph learner `l` in policy `p`.
std::uint32_t local(const tpg::Policy& p, LearnerId l) {
  const auto it = std::find(p.learner_ids.begin(), p.learner_ids.end(), l);
  EXPECT_NE(it, p.learner_ids.end());
  return static_cast<std::uint32_t>(it - p.learner_ids.begin());
}

struct Agent {
  tpg::Policy policy;
  tpg::ExecutionContext ctx;
  RecordingTracer tracer;

  Agent(const Graph& g, TeamId root, RegisterMode mode) : policy(tpg::make_policy(g, root, kBidRegs, kActRegs, mode)) {
    ctx.bind(policy);
  }
  tpg::Decision decide(const std::vector<double>& obs) { return ctx.decide(policy, obs.data(), tracer); }
  std::int64_t action(const std::vector<double>& obs) { return decide(obs).atomic; }
  // The bids of the last decision.
  std::vector<RecordingTracer::Bid> last_bids() const {
    return {tracer.bids.begin() + tracer.bids_begin.back(), tracer.bids.end()};
  }
};

TEST(Policy, HighestBidWins) {
  Graph g;
  const TeamId t =
      g.add_team(team_of({g.add_learner(atomic(0, 10)), g.add_learner(atomic(1, 11)), g.add_learner(atomic(2, 12))}));
  Agent r(g, t, RegisterMode::kDecision);
  EXPECT_EQ(r.action({1, 3, 2, 0}), 11);
  EXPECT_EQ(r.action({1, -3, 2, 0}), 12);
  EXPECT_EQ(r.action({-1, -3, -2, 0}), 10);
}

TEST(Policy, TiesGoToTheEarliestLearnerInTeamOrder) {
  Graph g;
  const LearnerId l0 = g.add_learner(atomic(0, 10));
  const LearnerId l1 = g.add_learner(atomic(1, 11));
  const LearnerId l2 = g.add_learner(atomic(2, 12));
  const TeamId forward = g.add_team(team_of({l0, l1, l2}));
  const TeamId backward = g.add_team(team_of({l2, l1, l0}));
  Agent f(g, forward, RegisterMode::kDecision);
  Agent b(g, backward, RegisterMode::kDecision);
  EXPECT_EQ(f.action({5, 5, 5, 0}), 10);
  EXPECT_EQ(b.action({5, 5, 5, 0}), 12);
  EXPECT_EQ(f.action({1, 5, 5, 0}), 11);
  EXPECT_EQ(b.action({1, 5, 5, 0}), 12);
  EXPECT_EQ(b.action({5, 5, 1, 0}), 11);
  // All bids -inf, sanitised to -max: still a tie, still the first learner.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(f.action({-inf, -inf, -inf, 0}), 10);
  EXPECT_EQ(b.action({-inf, -inf, -inf, 0}), 12);
}

// Team A = [a_ptr -> B, a_atomic], team B = [b_atomic, b_ptr -> A]: a cycle A -> B -> A.
struct Cycle {
  Graph g;
  LearnerId a_ptr, a_atomic, b_atomic, b_ptr;
  TeamId a, b;
  Cycle() {
    b_atomic = g.add_learner(atomic(0, 1));
    b = g.add_team(team_of({b_atomic}));
    a_ptr = g.add_learner(pointer(2, b));
    a_atomic = g.add_learner(atomic(1, 2));
    a = g.add_team(team_of({a_ptr, a_atomic}));
    b_ptr = g.add_learner(pointer(3, a));
    g.team_push_learner(b, b_ptr);
  }
};

TEST(Policy, CycleABATerminatesOnAnAtomicAction) {
  Cycle c;
  ASSERT_TRUE(contains(c.g.check_invariants(), "cycle"));
  Agent r(c.g, c.a, RegisterMode::kDecision);
  // b_ptr bids highest of all, but points at the visited A: B's atomic learner wins instead.
  const tpg::Decision d = r.decide({1, 0, 5, 10});
  EXPECT_EQ(d.atomic, 1);
  EXPECT_EQ(d.learner, local(r.policy, c.b_atomic));
  EXPECT_EQ(r.tracer.visits, (std::vector<std::uint32_t>{0, 1}));
}

// A team whose every learner points at a visited team breaks the one-atomic-learner rule (files
// that do so are rejected on load); decide() must refuse it with a message naming the team, never
// read learners[kNoId].
TEST(Policy, TeamWithNoPossibleBidderIsAClearError) {
  Graph g;
  // Places A = [-> B, atomic] and B = [-> A]: B has no atomic learner.
  g.place_learner(0, pointer(0, 1));
  g.place_learner(1, atomic(1, 3));
  g.place_learner(2, pointer(2, 0));
  g.place_team(0, team_of({0, 1}));
  g.place_team(1, team_of({2}));
  g.rebuild_counts();
  ASSERT_TRUE(contains(g.check_invariants(), "team 1 has no atomic learner")) << g.check_invariants();
  Agent r(g, 0, RegisterMode::kDecision);
  // The pointer to B bids highest and wins; in B the only learner points at the visited A.
  try {
    r.decide({5, 0, 0, 0});
    ADD_FAILURE() << "decide() accepted a team without a possible bidder";
  } catch (const std::logic_error& e) {
    EXPECT_TRUE(contains(e.what(), "team 1 has no learner that can bid")) << e.what();
  }
}

TEST(Policy, LearnerPointingAtAVisitedTeamDoesNotBid) {
  Cycle c;
  Agent r(c.g, c.a, RegisterMode::kDecision);
  r.decide({1, 0, 5, 10});
  const auto bids = r.last_bids();
  ASSERT_EQ(bids.size(), 3u);
  EXPECT_EQ(bids[0], (RecordingTracer::Bid{local(r.policy, c.a_ptr), 5.0}));
  EXPECT_EQ(bids[1], (RecordingTracer::Bid{local(r.policy, c.a_atomic), 0.0}));
  EXPECT_EQ(bids[2], (RecordingTracer::Bid{local(r.policy, c.b_atomic), 1.0}));
  // Rooted at B instead, b_ptr may bid (A is not visited yet) and wins; then a_ptr points at the
  // visited B, so A's atomic learner decides.
  Agent s(c.g, c.b, RegisterMode::kDecision);
  EXPECT_EQ(s.action({1, 0, 5, 10}), 2);
  const auto bids_b = s.last_bids();
  ASSERT_EQ(bids_b.size(), 3u);
  EXPECT_EQ(bids_b[1], (RecordingTracer::Bid{local(s.policy, c.b_ptr), 10.0}));
  EXPECT_EQ(bids_b[2], (RecordingTracer::Bid{local(s.policy, c.a_atomic), 0.0}));
}

// Team A = [s, a -> B], team B = [s, b]: s is shared by both visited teams.
struct Shared {
  Graph g;
  LearnerId s, a, b;
  TeamId ta, tb;
  explicit Shared(RegisterMode mode) {
    s = g.add_learner(atomic(0, 1, mode));
    b = g.add_learner(atomic(1, 2, mode));
    tb = g.add_team(team_of({s, b}));
    a = g.add_learner(pointer(2, tb, mode));
    ta = g.add_team(team_of({s, a}));
  }
};

TEST(Policy, SharedLearnerBidsOncePerDecisionInEpisodeMode) {
  Shared sh(RegisterMode::kEpisode);
  Agent r(sh.g, sh.ta, RegisterMode::kEpisode);
  // s bids 1 at A; if it ran again at B its accumulating bid would be 2 > b's 1.5 and it would win.
  EXPECT_EQ(r.action({1, 1.5, 5, 0}), 2);
  const auto bids = r.last_bids();
  const std::uint32_t ls = local(r.policy, sh.s);
  EXPECT_EQ(std::count_if(bids.begin(), bids.end(), [&](const auto& x) { return x.learner == ls; }), 1);
  ASSERT_EQ(bids.size(), 3u);
  EXPECT_EQ(bids[0], (RecordingTracer::Bid{ls, 1.0}));
  // Next decision: s's registers carried over once (1 + 1 = 2), b's too (1.5 + 1.5 = 3).
  EXPECT_EQ(r.action({1, 1.5, 5, 0}), 2);
  EXPECT_EQ(r.last_bids()[0], (RecordingTracer::Bid{ls, 2.0}));
}

TEST(Policy, SharedLearnerBidsOncePerDecisionInDecisionMode) {
  Shared sh(RegisterMode::kDecision);
  Agent r(sh.g, sh.ta, RegisterMode::kDecision);
  EXPECT_EQ(r.action({3, 1.5, 5, 0}), 1);  // s's cached bid 3 beats b's 1.5 at B
  const auto bids = r.last_bids();
  const std::uint32_t ls = local(r.policy, sh.s);
  EXPECT_EQ(std::count_if(bids.begin(), bids.end(), [&](const auto& x) { return x.learner == ls; }), 1);
  EXPECT_EQ(bids.size(), 3u);
  // The cache is per decision: the next decision runs s again, with new inputs.
  EXPECT_EQ(r.action({1, 1.5, 5, 0}), 2);
  EXPECT_EQ(r.last_bids()[0], (RecordingTracer::Bid{ls, 1.0}));
}

TEST(Policy, RegistersPersistAcrossDecisionsInEpisodeMode) {
  Graph g;
  const TeamId t = g.add_team(team_of(
      {g.add_learner(atomic(0, 0, RegisterMode::kEpisode)), g.add_learner(atomic(1, 1, RegisterMode::kEpisode))}));
  Agent r(g, t, RegisterMode::kEpisode);
  EXPECT_EQ(r.action({1, 2.5, 0, 0}), 1);  // 1 vs 2.5
  EXPECT_EQ(r.action({1, 0, 0, 0}), 1);    // 2 vs 2.5
  EXPECT_EQ(r.action({1, 0, 0, 0}), 0);    // 3 vs 2.5
  EXPECT_EQ(r.last_bids(), (std::vector<RecordingTracer::Bid>{{0, 3.0}, {1, 2.5}}));
  EXPECT_EQ(r.ctx.decision_count(), 3u);
}

TEST(Policy, RegistersAreZeroedBeforeEveryDecisionInDecisionMode) {
  Graph g;
  const TeamId t = g.add_team(team_of({g.add_learner(atomic(0, 0)), g.add_learner(atomic(1, 1))}));
  Agent r(g, t, RegisterMode::kDecision);
  EXPECT_EQ(r.action({1, 2.5, 0, 0}), 1);
  EXPECT_EQ(r.action({1, 0, 0, 0}), 0);
  EXPECT_EQ(r.action({1, 0, 0, 0}), 0);
  EXPECT_EQ(r.last_bids(), (std::vector<RecordingTracer::Bid>{{0, 1.0}, {1, 0.0}}));
}

TEST(Policy, ResetRegistersZeroesEveryLearnerNotOnlyTheRoots) {
  const RegisterMode ep = RegisterMode::kEpisode;
  Graph g;
  const LearnerId b1 = g.add_learner(atomic(1, 1, ep));
  const LearnerId b2 = g.add_learner(atomic(2, 2, ep));
  const TeamId tb = g.add_team(team_of({b1, b2}));
  const LearnerId a = g.add_learner(pointer(0, tb, ep));
  const LearnerId a_atomic = g.add_learner(atomic(3, 3, ep));
  const TeamId ta = g.add_team(team_of({a, a_atomic}));
  Agent r(g, ta, ep);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.action({10, 1, 0, 0}), 1);  // b1 accumulates to 3
  r.ctx.reset_registers();
  // Fresh registers everywhere: b1 bids 0, b2 bids 0.5. Had b1 kept its 3, it would win.
  EXPECT_EQ(r.action({10, 0, 0.5, 0}), 2);
  EXPECT_EQ(r.last_bids(), (std::vector<RecordingTracer::Bid>{{local(r.policy, a), 10.0},
                                                              {local(r.policy, a_atomic), 0.0},
                                                              {local(r.policy, b1), 0.0},
                                                              {local(r.policy, b2), 0.5}}));
}

TEST(Policy, WinningActionProgramRunsOnceAndKeepsItsRegistersInEpisodeMode) {
  const RegisterMode ep = RegisterMode::kEpisode;
  Graph g;
  const LearnerId p0 = g.add_learner(program(0, 1, ep));
  const LearnerId p1 = g.add_learner(program(2, 3, ep));
  const TeamId t = g.add_team(team_of({p0, p1}));
  Agent r(g, t, RegisterMode::kEpisode);
  // Decisions 1 and 2: p0 wins (bids 1 and 2 vs 0); its action register 0 accumulates input 1.
  tpg::Decision d = r.decide({1, 2, 0, 7});
  EXPECT_EQ(d.learner, local(r.policy, p0));
  ASSERT_NE(d.action_registers, nullptr);
  EXPECT_EQ(d.action_registers[0], 2.0);
  d = r.decide({1, 2, 0, 7});
  EXPECT_EQ(d.action_registers[0], 4.0);
  // Decision 3: p1's bid 5 beats p0's 2; p1's action program has never run: 0 + 7.
  d = r.decide({0, 2, 5, 7});
  EXPECT_EQ(d.learner, local(r.policy, p1));
  EXPECT_EQ(d.action_registers[0], 7.0);
  EXPECT_EQ(r.tracer.programs,
            (std::vector<std::uint32_t>{local(r.policy, p0), local(r.policy, p0), local(r.policy, p1)}));
  // After a reset the action registers start from 0 too.
  r.ctx.reset_registers();
  d = r.decide({1, 2, 0, 7});
  EXPECT_EQ(d.learner, local(r.policy, p0));
  EXPECT_EQ(d.action_registers[0], 2.0);
}

TEST(Policy, ActionProgramRegistersAreZeroedInDecisionMode) {
  const RegisterMode dm = RegisterMode::kDecision;
  Graph g;
  const TeamId t = g.add_team(team_of({g.add_learner(program(0, 1, dm))}));
  Agent r(g, t, dm);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.decide({1, 2, 0, 7}).action_registers[0], 2.0);
}

TEST(Policy, RegisterFilesOfLearnersAreSeparate) {
  const RegisterMode ep = RegisterMode::kEpisode;
  Graph g;
  const TeamId t = g.add_team(
      team_of({g.add_learner(atomic(0, 0, ep)), g.add_learner(program(0, 0, ep)), g.add_learner(atomic(0, 1, ep))}));
  const tpg::Policy p = tpg::make_policy(g, t, kBidRegs, kActRegs, ep);
  EXPECT_EQ(p.register_count, 3 * kBidRegs + kActRegs);
  // Same bid program in all three: with shared registers the bids would be 1, 2, 3.
  Agent r(g, t, ep);
  r.decide({1, 0, 0, 0});
  EXPECT_EQ(r.last_bids(), (std::vector<RecordingTracer::Bid>{{0, 1.0}, {1, 1.0}, {2, 1.0}}));
}

TEST(Policy, GpPolicyRunsItsProgram) {
  for (const RegisterMode mode : {RegisterMode::kEpisode, RegisterMode::kDecision}) {
    // r0 += in0; r1 = cos(in1)
    const tpg::Program prog =
        compiled({ins(Op::kAdd, 0, 0, Mode::kInput), ins(Op::kCos, 1, 1, Mode::kInput)}, 3, 2, mode);
    const tpg::Policy p = tpg::make_gp_policy(prog, 3, mode);
    EXPECT_TRUE(p.gp);
    tpg::ExecutionContext ctx;
    ctx.bind(p);
    RecordingTracer tr;
    const std::vector<double> obs{1.5, 0.0, 0, 0};
    for (int k = 1; k <= 3; ++k) {
      const tpg::Decision d = ctx.decide(p, obs.data(), tr);
      EXPECT_EQ(d.learner, 0u);
      ASSERT_NE(d.action_registers, nullptr);
      EXPECT_EQ(d.action_registers[0], mode == RegisterMode::kEpisode ? 1.5 * k : 1.5);
      EXPECT_EQ(d.action_registers[1], 1.0);
    }
    EXPECT_EQ(tr.programs, (std::vector<std::uint32_t>{0, 0, 0}));
    EXPECT_TRUE(tr.visits.empty());
    EXPECT_TRUE(tr.bids.empty());
    EXPECT_EQ(tr.decisions(), 3u);
    ctx.reset_registers();
    EXPECT_EQ(ctx.decide(p, obs.data(), tr).action_registers[0], 1.5);
  }
}

TEST(Policy, RecordingTracerRecordsVisitsBidsWinsPerDecision) {
  // A = [a1 -> B, a2 (atomic 7)], B = [b1 (atomic 3), b2 (atomic 4)].
  Graph g;
  const LearnerId b1 = g.add_learner(atomic(2, 3));
  const LearnerId b2 = g.add_learner(atomic(3, 4));
  const TeamId tb = g.add_team(team_of({b1, b2}));
  const LearnerId a1 = g.add_learner(pointer(0, tb));
  const LearnerId a2 = g.add_learner(atomic(1, 7));
  const TeamId ta = g.add_team(team_of({a1, a2}));
  Agent r(g, ta, RegisterMode::kDecision);
  EXPECT_EQ(r.policy.team_ids, (std::vector<TeamId>{ta, tb}));
  EXPECT_EQ(r.policy.learner_ids, (std::vector<LearnerId>{a1, a2, b1, b2}));

  const tpg::Decision d1 = r.decide({2, 1, 0.5, 0.75});
  EXPECT_EQ(d1.atomic, 4);
  EXPECT_EQ(d1.learner, 3u);
  EXPECT_EQ(d1.action_registers, nullptr);
  const tpg::Decision d2 = r.decide({0, 1, 0, 0});
  EXPECT_EQ(d2.atomic, 7);
  EXPECT_EQ(d2.learner, 1u);

  const RecordingTracer& t = r.tracer;
  EXPECT_EQ(t.decisions(), 2u);
  EXPECT_EQ(t.visits, (std::vector<std::uint32_t>{0, 1, 0}));
  EXPECT_EQ(t.visits_begin, (std::vector<std::uint32_t>{0, 2}));
  EXPECT_EQ(t.bids, (std::vector<RecordingTracer::Bid>{{0, 2.0}, {1, 1.0}, {2, 0.5}, {3, 0.75}, {0, 0.0}, {1, 1.0}}));
  EXPECT_EQ(t.bids_begin, (std::vector<std::uint32_t>{0, 4}));
  EXPECT_EQ(t.wins, (std::vector<RecordingTracer::Win>{{0, 0}, {1, 3}, {0, 1}}));
  EXPECT_EQ(t.wins_begin, (std::vector<std::uint32_t>{0, 2}));
  EXPECT_TRUE(t.programs.empty());
  EXPECT_EQ(t.programs_begin, (std::vector<std::uint32_t>{0, 0}));
}

TEST(Policy, ContextsSharingOnePolicyAreIndependentAndTracingChangesNothing) {
  const RegisterMode ep = RegisterMode::kEpisode;
  Graph g;
  const TeamId tb = g.add_team(team_of({g.add_learner(atomic(1, 1, ep)), g.add_learner(atomic(2, 2, ep))}));
  const TeamId ta = g.add_team(team_of({g.add_learner(pointer(0, tb, ep)), g.add_learner(atomic(3, 3, ep))}));
  const tpg::Policy p = tpg::make_policy(g, ta, kBidRegs, kActRegs, ep);
  const std::vector<std::vector<double>> obs{{1, 1, 0, 0}, {0, 0, 3, 2}, {-5, 0, 0, 1}, {1, -2, 0, 0}};

  tpg::ExecutionContext alone;
  alone.bind(p);
  tpg::NullTracer null;
  std::vector<std::int64_t> expected;
  for (int rep = 0; rep < 2; ++rep)
    for (const auto& o : obs) expected.push_back(alone.decide(p, o.data(), null).atomic);

  tpg::ExecutionContext c1, c2;
  c1.bind(p);
  c2.bind(p);
  RecordingTracer t1, t2;
  std::vector<std::int64_t> got1, got2;
  for (int rep = 0; rep < 2; ++rep)
    for (const auto& o : obs) {
      got1.push_back(c1.decide(p, o.data(), t1).atomic);
      got2.push_back(c2.decide(p, o.data(), t2).atomic);
    }
  EXPECT_EQ(got1, expected);
  EXPECT_EQ(got2, expected);
  EXPECT_EQ(t1, t2);
  // The sequence is not constant, so a stateless policy would not pass by accident.
  EXPECT_NE(std::count(expected.begin(), expected.end(), expected[0]), static_cast<std::ptrdiff_t>(expected.size()));
}

}  // namespace
