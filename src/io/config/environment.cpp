// The config's environments: env, [env_params] and periodic_inputs, or the multi-task curriculum
// (thesis 4.3, eqs 4.1-4.3): [[tasks]] with tau, R and curriculum_missing.
#include <cmath>

#include "config_internal.hpp"
#include "tpg/envs/periodic_inputs.hpp"

namespace tpg::config_detail {
namespace {

void read_env_id(const KeyReader& r, const toml::node& n, const std::string& key, EnvSpec& env) {
  const std::string_view expect = r.entry("env").expect;
  if (!n.is_string()) r.wrong_type(key, n, expect);
  const std::string& id = n.as_string()->get();
  if (is_external_env_id(id) && !is_env_id(id))
    r.fail(fmt::format("key '{}' = {} is a Python environment, which only Python can supply: evaluate or resume this "
                       "run from Python (tpgr; docs/python.md)",
                       key, quote(id)));
  if (!is_env_id(id)) {
    const std::vector<std::string> ids = env_ids();
    std::string msg =
        fmt::format("key '{}' = {} is not a known environment; expected one of {}", key, quote(id), join_quoted(ids));
    if (auto s = closest(id, ids)) msg += fmt::format("; did you mean {}?", quote(*s));
    r.fail(msg);
  }
  env.id = id;
}

// Names are the environment's business (make_env checks them); here only the values' types.
void read_env_params(const KeyReader& r, const toml::node& n, const std::string& where, EnvSpec& env) {
  const auto* t = n.as_table();
  if (!t) r.wrong_type(where, n, r.entry("env_params").expect);
  for (auto&& [k, v] : *t) {
    const std::string key = where + "." + std::string(k.str());
    if (is_named_env_param(k.str())) {
      // A parameter whose values are names (BipedalWalker's physics = "2.3" or "2.4.1").
      const std::string expect = "one of " + named_env_param_choices(k.str());
      const auto* s = v.as_string();
      if (!s) r.wrong_type(key, v, expect);
      const auto code = named_env_param_code(k.str(), s->get());
      if (!code) r.out_of_range(key, render(v), expect);
      env.params[std::string(k.str())] = *code;
      continue;
    }
    const std::string_view expect = "a finite number";
    double x = 0;
    if (const auto* f = v.as_floating_point())
      x = f->get();
    else if (const auto* i = v.as_integer())
      x = static_cast<double>(i->get());
    else
      r.wrong_type(key, v, expect);
    if (!std::isfinite(x)) r.out_of_range(key, render(v), expect);
    env.params[std::string(k.str())] = x;
  }
}

// `tasks` is an array of tables {env = "...", env_params = {...}}; it replaces the top-level env /
// env_params, and c.env becomes the first task (whose spaces every task must share, checked by
// check_env_params where the environments are built).
void read_curriculum(const KeyReader& r, RunConfig& c) {
  CurriculumConfig& k = c.curriculum;
  const toml::node* n = r.find("tasks");
  const std::string_view expect = r.entry("tasks").expect;
  if (n) {
    const auto* a = n->as_array();
    if (!a || a->empty()) r.wrong_type("tasks", *n, expect);
    if (a->size() > CurriculumConfig::kMaxTasks)
      r.out_of_range("tasks", fmt::format("an array of {} tasks", a->size()),
                     fmt::format("at most {} tasks", CurriculumConfig::kMaxTasks));
    if (r.has("env"))
      r.fail("keys 'env' and 'tasks' are both set; expected one of them (a curriculum names its environments in "
             "'tasks')");
    if (r.has("env_params"))
      r.fail("keys 'env_params' and 'tasks' are both set; expected each task's parameters in its own env_params");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string key = fmt::format("tasks[{}]", i);
      const auto* t = (*a)[i].as_table();
      if (!t) r.wrong_type(key, (*a)[i], expect);
      for (auto&& [tk, tv] : *t)
        if (tk.str() != "env" && tk.str() != "env_params")
          r.fail(fmt::format("unknown key '{}.{}'; a task has the keys 'env' and 'env_params'", key, tk.str()));
      EnvSpec spec;
      const toml::node* id = t->get("env");
      if (!id) r.fail(fmt::format("key '{}.env' is missing; expected a Gymnasium id string", key));
      read_env_id(r, *id, key + ".env", spec);
      if (const toml::node* params = t->get("env_params")) read_env_params(r, *params, key + ".env_params", spec);
      spec.periodic_inputs = c.env.periodic_inputs;
      k.tasks.push_back(std::move(spec));
    }
    c.env = k.tasks.front();
  }
  for (std::string_view key : {"tau", "R", "curriculum_missing", "curriculum_norm"})
    if (!k.on() && r.has(key))
      r.fail(fmt::format("key '{}' is set, but the config has no 'tasks'; expected it only in a curriculum run "
                         "(thesis 4.3)",
                         key));
  r.get("tau", k.tau);
  r.get("R", k.R);
  r.get_enum("curriculum_missing", {CurriculumMissing::kMean, CurriculumMissing::kZero}, k.missing);
  r.get_enum("curriculum_norm", {CurriculumNorm::kRatio, CurriculumNorm::kMinMax}, k.norm);
}

// `train_env_params` is an array of parameter tables laid over env_params in training episode slot
// k mod V (RunConfig::train_env_params); each is read as env_params is, and check_env_params builds
// the environment of every variant.
void read_train_variants(const KeyReader& r, RunConfig& c) {
  const toml::node* n = r.find("train_env_params");
  if (!n) return;
  const std::string_view expect = r.entry("train_env_params").expect;
  const auto* a = n->as_array();
  if (!a || a->empty()) r.wrong_type("train_env_params", *n, expect);
  if (a->size() > RunConfig::kMaxTrainVariants)
    r.out_of_range("train_env_params", fmt::format("an array of {} tables", a->size()),
                   fmt::format("at most {} tables", RunConfig::kMaxTrainVariants));
  if (c.curriculum.on())
    r.fail("keys 'train_env_params' and 'tasks' are both set; expected the training variants only in a single-task "
           "run (a curriculum's tasks are its environments)");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string key = fmt::format("train_env_params[{}]", i);
    if (!(*a)[i].is_table()) r.wrong_type(key, (*a)[i], "a table of environment parameters");
    EnvSpec variant;
    read_env_params(r, (*a)[i], key, variant);
    c.train_env_params.push_back(std::move(variant.params));
  }
}

}  // namespace

void read_environment(const KeyReader& r, RunConfig& c) {
  if (const toml::node* n = r.find("env")) read_env_id(r, *n, "env", c.env);
  if (const toml::node* n = r.find("env_params")) read_env_params(r, *n, "env_params", c.env);
  r.get_enum("periodic_inputs", {PeriodicInputs::kNone, PeriodicInputs::kHarness, PeriodicInputs::kText},
             c.env.periodic_inputs);
  read_curriculum(r, c);
  read_train_variants(r, c);
}

void write_curriculum(TomlWriter& w, const RunConfig& c) {
  if (!c.curriculum.on()) return;
  w.heading("Multi-task curriculum (thesis 4.3, eqs 4.1-4.3): a task every tau generations, fitness over the last R");
  w.line("tau", w.u(c.curriculum.tau));
  w.line("R", w.u(c.curriculum.R));
  w.line("curriculum_missing", w.s(to_string(c.curriculum.missing)));
  // Written only when not the default, so that the resolved configs of runs made before the key
  // existed are written back as they were.
  if (c.curriculum.norm != CurriculumNorm::kRatio) w.line("curriculum_norm", w.s(to_string(c.curriculum.norm)));
}

void write_environment_tables(TomlWriter& w, const RunConfig& c) {
  auto params_of = [&](const std::map<std::string, double>& ps) {
    for (const auto& [k, v] : ps) w.line(toml_key(k), is_named_env_param(k) ? quote(env_param_text(k, v)) : w.d(v));
  };
  auto params = [&](const EnvSpec& e) { params_of(e.params); };
  // Written only when set (after every other table: an array of tables also captures what follows).
  auto variants = [&] {
    if (c.train_env_params.empty()) return;
    w.heading("Training variants (opt-in): training episode k plays under [env_params] overlaid by table k mod V");
    for (const auto& v : c.train_env_params) {
      w.out += "[[train_env_params]]\n";
      params_of(v);
    }
  };
  // A table header captures every key after it, so the tables go last.
  if (!c.curriculum.on()) {
    w.heading("Environment parameters (checked by the environment)");
    w.out += "[env_params]\n";
    params(c.env);
    variants();
    return;
  }
  w.heading("The curriculum's tasks (one observation size and action space)");
  for (const EnvSpec& t : c.curriculum.tasks) {
    w.out += "[[tasks]]\n";
    w.line("env", quote(t.id));
    w.out += "[tasks.env_params]\n";
    params(t);
  }
}

}  // namespace tpg::config_detail
