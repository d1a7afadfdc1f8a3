// Evaluation jobs and results as JSON (tpg/eval/job_json.hpp), read with the file readers' Field.
#include "tpg/eval/job_json.hpp"

#include "../io/json_field.hpp"
#include "tpg/envs/periodic_inputs.hpp"

namespace tpg {

using json_io::Field;
using json_io::json;
using json_io::number;
using json_io::parse_json_text;

std::string eval_job_json(const EvalJob& j) {
  json prefix = json::array();
  for (double v : j.prefix_actions) prefix.push_back(number(v));
  json doc = {{"job_id", j.job_id},
                    {"agent", j.agent.index},
                    {"env",
                     {{"id", j.env.id},
                      {"params", j.env.params},
                      {"periodic_inputs", std::string(to_string(j.env.periodic_inputs))}}},
                    {"seed", j.seed},
                    {"max_steps", j.max_steps},
                    {"prefix_actions", prefix},
                    {"handover_step", j.handover_step},
                    {"task", j.task},
                    {"action_mask", j.action_mask},
                    {"memory_chain", j.memory_chain},
                    {"memory_key", j.memory_key},
                    {"record_actions", j.record_actions}};
  // Written only when on, so the jobs of runs without it keep their text.
  if (j.progress_steps) {
    doc["progress_steps"] = j.progress_steps;
    doc["progress_distance"] = number(j.progress_distance);
    if (j.progress_reward != 0) doc["progress_reward"] = number(j.progress_reward);
  }
  return doc.dump();
}

EvalJob eval_job_from_json(const std::string& text) {
  static const std::string kSource = "evaluation job";
  const json d = parse_json_text(text, kSource);
  const Field f{d, kSource, ""};
  EvalJob j;
  j.job_id = f.at("job_id").u64();
  j.agent.index = f.at("agent").u32();
  const Field env = f.at("env");
  j.env.id = env.at("id").string();
  const Field params = env.at("params");
  if (!params.v.is_object()) params.wrong_type("an object of numbers");
  for (const auto& [k, v] : params.v.items()) j.env.params[k] = Field{v, kSource, params.child(k)}.number();
  const Field periodic = env.at("periodic_inputs");
  if (!parse_periodic_inputs(periodic.string(), j.env.periodic_inputs))
    periodic.out_of_range("\"none\", \"harness\" or \"text\"");
  j.seed = f.at("seed").u64();
  j.max_steps = f.at("max_steps").u32();
  const Field prefix = f.at("prefix_actions");
  const std::size_t n = prefix.array("an array of numbers");
  for (std::size_t i = 0; i < n; ++i) j.prefix_actions.push_back(prefix[i].number());
  j.handover_step = f.at("handover_step").u32();
  j.task = f.at("task").u32();
  j.action_mask = f.at("action_mask").u64();
  j.memory_chain = static_cast<std::int32_t>(
      f.at("memory_chain").i64(std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()));
  j.memory_key = f.has("memory_key") ? f.at("memory_key").u64() : 0;
  j.record_actions = f.at("record_actions").boolean();
  if (f.has("progress_steps")) {
    j.progress_steps = f.at("progress_steps").u32();
    j.progress_distance = f.at("progress_distance").number();
    if (f.has("progress_reward")) j.progress_reward = f.at("progress_reward").number();
  }
  return j;
}

std::string eval_result_json(const EvalResult& r) {
  json actions = json::array();
  for (double v : r.actions) actions.push_back(number(v));
  json doc = {{"job_id", r.job_id},         {"return", number(r.episode_return)}, {"length", r.length},
              {"terminated", r.terminated}, {"truncated", r.truncated},           {"decisions", r.decisions},
              {"actions", actions}};
  // Only environments that report progress have it, so other results stay as they were.
  if (r.progress != 0) doc["progress"] = number(r.progress);
  if (r.fell) doc["fell"] = true;
  return doc.dump();
}

EvalResult eval_result_from_json(const std::string& text) {
  static const std::string kSource = "evaluation result";
  const json d = parse_json_text(text, kSource);
  const Field f{d, kSource, ""};
  EvalResult r;
  r.job_id = f.at("job_id").u64();
  r.episode_return = f.at("return").number();
  r.length = f.at("length").u32();
  r.terminated = f.at("terminated").boolean();
  r.truncated = f.at("truncated").boolean();
  r.decisions = f.at("decisions").u64();
  if (f.has("progress")) r.progress = f.at("progress").number();
  if (f.has("fell")) r.fell = f.at("fell").boolean();
  const Field actions = f.at("actions");
  const std::size_t n = actions.array("an array of numbers");
  for (std::size_t i = 0; i < n; ++i) r.actions.push_back(actions[i].number());
  return r;
}

}  // namespace tpg
