// The binary messages of the MPI backend (tpg/eval/wire.hpp): round trips, keys, bad input.

#include <gtest/gtest.h>

#include "tpg/eval/summary.hpp"
#include "tpg/eval/wire.hpp"
#include "tpg/io/files.hpp"

using namespace tpg;

namespace {

AgentFile champion() { return read_agent_file(std::string(TPG_TEST_DATA_DIR) + "/export/bipedal_tpgr_seed1.json"); }

std::vector<char> encode(const Policy& p) {
  wire::Writer w;
  wire::put_policy(w, p);
  return w.bytes();
}

}  // namespace

// A decoded policy is the same agent: its own encoding is byte-identical, and it decides exactly as
// the original on the same inputs.
TEST(Wire, PolicyRoundTripDecidesAlike) {
  const AgentFile f = champion();
  const Policy p = agent_policy(f.graph, f.root, f.config);
  const std::vector<char> b = encode(p);
  wire::Reader r(b);
  const wire::OwnedPolicy o = wire::get_policy(r);
  EXPECT_TRUE(r.done());
  EXPECT_EQ(encode(o.policy), b);
  EXPECT_EQ(wire::policy_key(encode(o.policy)), wire::policy_key(b));
  ExecutionContext a, c;
  a.bind(p);
  c.bind(o.policy);
  NullTracer t;
  std::vector<double> obs(30);
  for (int k = 0; k < 500; ++k) {
    for (std::size_t i = 0; i < obs.size(); ++i) obs[i] = std::sin(0.37 * k + 1.3 * static_cast<double>(i));
    const Decision x = a.decide(p, obs.data(), t), y = c.decide(o.policy, obs.data(), t);
    ASSERT_EQ(x.learner, y.learner);
    for (int i = 0; i < 4; ++i) ASSERT_EQ(x.action_registers[i], y.action_registers[i]);
  }
}

// Equal agents give equal keys whatever their graph ids; a changed instruction gives another key.
TEST(Wire, KeysFollowTheCode) {
  const AgentFile f = champion();
  const Policy p = agent_policy(f.graph, f.root, f.config);
  const wire::PolicyKey k = wire::policy_key(encode(p));
  EXPECT_EQ(wire::policy_key(encode(agent_policy(f.graph, f.root, f.config))), k);
  AgentFile g = f;
  Learner& L = g.graph.learner(p.learner_ids[0]);
  ASSERT_FALSE(L.bid.effective.empty());
  L.bid.effective[0].dest = static_cast<std::uint8_t>((L.bid.effective[0].dest + 1) % 8);
  EXPECT_NE(wire::policy_key(encode(agent_policy(g.graph, g.root, g.config))), k);
}

TEST(Wire, JobsResultsAndLayoutsRoundTrip) {
  EvalJob j;
  j.job_id = 77;
  j.agent.index = 3;
  j.env.id = "BipedalWalker-v3";
  j.env.params = {{"physics", 1.0}, {"hardcore", 0.0}};
  j.env.periodic_inputs = PeriodicInputs::kHarness;
  j.seed = 1ull << 40;
  j.max_steps = 1600;
  j.prefix_actions = {0.5, -1.0, 0.25, 1e-300};
  j.handover_step = 1;
  j.task = 2;
  j.action_mask = 0x15;
  j.memory_chain = 1;
  j.memory_key = 0xfeedbeefcafe;
  j.progress_steps = 60;
  j.progress_distance = 0.25;
  j.progress_reward = -100.0;
  j.record_actions = true;
  EvalResult res;
  res.job_id = 77;
  res.episode_return = -12.5;
  res.length = 901;
  res.truncated = true;
  res.decisions = 900;
  res.progress = -1.0 / 3.0;
  res.fell = true;
  res.actions = {1, 2, 3};
  const MemoryLayout m = make_memory_layout(10, 8, MemoryWrite::kCell, MemoryProfile::kCauchy, 0.25, 0.01);
  wire::Writer w;
  wire::put_job(w, j);
  wire::put_result(w, res);
  wire::put_layout(w, m);
  wire::Reader r(w.bytes());
  EXPECT_EQ(wire::get_job(r), j);
  EXPECT_EQ(wire::get_result(r), res);
  const MemoryLayout back = wire::get_layout(r);
  EXPECT_TRUE(r.done());
  EXPECT_EQ(back.columns, m.columns);
  EXPECT_EQ(back.rows, m.rows);
  EXPECT_EQ(back.write, m.write);
  EXPECT_EQ(back.probability, m.probability);
  EXPECT_EQ(back.threshold, m.threshold);
}

// A cut message is an error, never a read past the end.
TEST(Wire, TruncatedMessagesThrow) {
  const AgentFile f = champion();
  const std::vector<char> b = encode(agent_policy(f.graph, f.root, f.config));
  for (std::size_t n : {std::size_t{0}, std::size_t{3}, b.size() / 2, b.size() - 1}) {
    wire::Reader r(std::span<const char>(b.data(), n));
    EXPECT_THROW(wire::get_policy(r), std::runtime_error) << n;
  }
}
