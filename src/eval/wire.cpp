#include "tpg/eval/wire.hpp"

namespace tpg::wire {
namespace {

void put_code(Writer& w, const ExecInstruction* code, std::uint32_t n) {
  w.put<std::uint32_t>(n);
  for (std::uint32_t i = 0; i < n; ++i) {  // field by field: ExecInstruction has 2 padding bytes
    w.put(code[i].src);
    w.put(code[i].dest);
    w.put(code[i].code);
  }
}

std::uint32_t get_code(Reader& r, std::vector<ExecInstruction>& into) {
  const std::uint32_t n = r.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < n; ++i) {
    ExecInstruction e{};
    e.src = r.get<std::uint32_t>();
    e.dest = r.get<std::uint8_t>();
    e.code = r.get<std::uint8_t>();
    into.push_back(e);
  }
  return n;
}

}  // namespace

void put_policy(Writer& w, const Policy& p) {
  w.put<std::uint64_t>(p.teams.size());
  for (const Policy::TeamNode& t : p.teams) {
    w.put(t.first);
    w.put(t.count);
  }
  w.put_vector(p.team_learners);
  w.put<std::uint64_t>(p.learners.size());
  for (const Policy::LearnerNode& L : p.learners) {
    put_code(w, L.bid, L.bid_len);
    w.put(L.type);
    w.put(L.target);
    w.put(L.atomic);
    put_code(w, L.act, L.act_len);
    w.put(L.bid_regs);
    w.put(L.act_regs);
  }
  w.put_vector(p.team_ids);
  w.put_vector(p.learner_ids);
  w.put(p.bid_registers);
  w.put(p.act_registers);
  w.put(p.register_count);
  w.put<std::uint8_t>(p.gp ? 1 : 0);
  w.put(p.mode);
}

OwnedPolicy get_policy(Reader& r) {
  OwnedPolicy o;
  Policy& p = o.policy;
  const std::uint64_t teams = r.get<std::uint64_t>();
  for (std::uint64_t t = 0; t < teams; ++t) {
    Policy::TeamNode n{};
    n.first = r.get<std::uint32_t>();
    n.count = r.get<std::uint32_t>();
    p.teams.push_back(n);
  }
  p.team_learners = r.get_vector<std::uint32_t>();
  const std::uint64_t learners = r.get<std::uint64_t>();
  // Code offsets first, pointers after: the code buffer grows while it is read.
  std::vector<std::size_t> bid_at, act_at;
  for (std::uint64_t l = 0; l < learners; ++l) {
    Policy::LearnerNode n{};
    bid_at.push_back(o.code.size());
    n.bid_len = get_code(r, o.code);
    n.type = r.get<ActionType>();
    n.target = r.get<std::uint32_t>();
    n.atomic = r.get<std::int64_t>();
    act_at.push_back(o.code.size());
    n.act_len = get_code(r, o.code);
    n.bid_regs = r.get<std::uint32_t>();
    n.act_regs = r.get<std::uint32_t>();
    p.learners.push_back(n);
  }
  for (std::size_t l = 0; l < p.learners.size(); ++l) {
    p.learners[l].bid = p.learners[l].bid_len ? o.code.data() + bid_at[l] : nullptr;
    p.learners[l].act = p.learners[l].act_len ? o.code.data() + act_at[l] : nullptr;
  }
  p.team_ids = r.get_vector<TeamId>();
  p.learner_ids = r.get_vector<LearnerId>();
  p.bid_registers = r.get<std::uint32_t>();
  p.act_registers = r.get<std::uint32_t>();
  p.register_count = r.get<std::uint32_t>();
  p.gp = r.get<std::uint8_t>() != 0;
  p.mode = r.get<RegisterMode>();
  return o;
}

PolicyKey policy_key(std::span<const char> encoded) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a, 64 bits
  for (char c : encoded) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return {h, encoded.size()};
}

void put_job(Writer& w, const EvalJob& j) {
  w.put(j.job_id);
  w.put(j.agent.index);
  w.put_string(j.env.id);
  w.put<std::uint64_t>(j.env.params.size());
  for (const auto& [k, v] : j.env.params) {
    w.put_string(k);
    w.put(v);
  }
  w.put(j.env.periodic_inputs);
  w.put(j.seed);
  w.put(j.max_steps);
  w.put_vector(j.prefix_actions);
  w.put(j.handover_step);
  w.put(j.task);
  w.put(j.action_mask);
  w.put(j.memory_chain);
  w.put(j.memory_key);
  w.put(j.progress_steps);
  w.put(j.progress_distance);
  w.put(j.progress_reward);
  w.put<std::uint8_t>(j.record_actions ? 1 : 0);
  w.put<std::uint8_t>(j.record_trace ? 1 : 0);
}

EvalJob get_job(Reader& r) {
  EvalJob j;
  j.job_id = r.get<std::uint64_t>();
  j.agent.index = r.get<std::uint32_t>();
  j.env.id = r.get_string();
  const std::uint64_t params = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < params; ++k) {
    std::string key = r.get_string();
    j.env.params[key] = r.get<double>();
  }
  j.env.periodic_inputs = r.get<PeriodicInputs>();
  j.seed = r.get<std::uint64_t>();
  j.max_steps = r.get<std::uint32_t>();
  j.prefix_actions = r.get_vector<double>();
  j.handover_step = r.get<std::uint32_t>();
  j.task = r.get<std::uint32_t>();
  j.action_mask = r.get<std::uint64_t>();
  j.memory_chain = r.get<std::int32_t>();
  j.memory_key = r.get<std::uint64_t>();
  j.progress_steps = r.get<std::uint32_t>();
  j.progress_distance = r.get<double>();
  j.progress_reward = r.get<double>();
  j.record_actions = r.get<std::uint8_t>() != 0;
  j.record_trace = r.get<std::uint8_t>() != 0;
  return j;
}

void put_result(Writer& w, const EvalResult& res) {
  w.put(res.job_id);
  w.put(res.episode_return);
  w.put(res.length);
  w.put<std::uint8_t>(res.terminated ? 1 : 0);
  w.put<std::uint8_t>(res.truncated ? 1 : 0);
  w.put(res.decisions);
  w.put(res.progress);
  w.put<std::uint8_t>(res.fell ? 1 : 0);
  w.put_vector(res.actions);
  w.put_vector(res.visited);
  w.put<std::uint64_t>(res.won.size());
  for (const auto& [t, l] : res.won) {
    w.put(t);
    w.put(l);
  }
}

EvalResult get_result(Reader& r) {
  EvalResult res;
  res.job_id = r.get<std::uint64_t>();
  res.episode_return = r.get<double>();
  res.length = r.get<std::uint32_t>();
  res.terminated = r.get<std::uint8_t>() != 0;
  res.truncated = r.get<std::uint8_t>() != 0;
  res.decisions = r.get<std::uint64_t>();
  res.progress = r.get<double>();
  res.fell = r.get<std::uint8_t>() != 0;
  res.actions = r.get_vector<double>();
  res.visited = r.get_vector<std::uint32_t>();
  const std::uint64_t n = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) {
    const std::uint32_t t = r.get<std::uint32_t>();
    res.won.emplace_back(t, r.get<std::uint32_t>());
  }
  return res;
}

void put_layout(Writer& w, const MemoryLayout& m) {
  w.put(m.columns);
  w.put(m.rows);
  w.put(m.write);
  w.put_vector(m.probability);
  w.put_vector(m.threshold);
}

MemoryLayout get_layout(Reader& r) {
  MemoryLayout m;
  m.columns = r.get<std::uint32_t>();
  m.rows = r.get<std::uint32_t>();
  m.write = r.get<MemoryWrite>();
  m.probability = r.get_vector<double>();
  m.threshold = r.get_vector<std::uint64_t>();
  return m;
}

}  // namespace tpg::wire
