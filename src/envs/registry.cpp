// Environment registry: every type listed in TPG_FOR_EACH_ENV (tpg/envs/all_envs.hpp), by its kId.

#include "tpg/envs/registry.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>
#include <mutex>
#include <stdexcept>

#include "tpg/envs/all_envs.hpp"

namespace tpg {
namespace {

struct NamedValue {
  std::string_view key, name;
  double code;
};
constexpr std::array<NamedValue, 7> kNamedValues{{{"physics", "2.3", kBipedalPhysics23},
                                                  {"physics", "2.4.1", kBipedalPhysics241},
                                                  {"physics", "2.3.10", kBipedalPhysics2310},
                                                  {"sim", "1", 1},
                                                  {"sim", "2", 2},
                                                  {"atomic_actions", "buttons", 0},
                                                  {"atomic_actions", "combinations", 1}}};

struct Entry {
  const char* id;
  std::unique_ptr<Env> (*make)(const EnvSpec& spec);
};

template <Environment E>
std::unique_ptr<Env> make_adapter(const EnvSpec& spec) {
  if (spec.periodic_inputs != PeriodicInputs::kNone)
    return std::make_unique<EnvAdapter<WithPeriodicInputs<E>>>(spec.periodic_inputs, spec.params);
  return std::make_unique<EnvAdapter<E>>(spec.params);
}

#define TPG_REGISTRY_ENTRY(Type) Entry{Type::kId, &make_adapter<Type>},
constexpr std::array kEntries{TPG_FOR_EACH_ENV(TPG_REGISTRY_ENTRY)};
#undef TPG_REGISTRY_ENTRY

/// Case-insensitive Levenshtein distance (ids are short, so the quadratic table is fine).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same =
          std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::mutex& external_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, ExternalEnvFactory>& external_envs() {
  static std::map<std::string, ExternalEnvFactory> m;
  return m;
}

const Entry& find_entry(const std::string& id) {
  for (const Entry& e : kEntries)
    if (id == e.id) return e;

  std::string message = "unknown environment '" + id + "'; known: ";
  const std::vector<std::string> ids = env_ids();
  for (std::size_t i = 0; i < ids.size(); ++i) message += (i ? ", " : "") + ids[i];
  // Did-you-mean: the closest id, when it is within a third of its length (at least 3 edits), e.g.
  // "CartPole-v0", "cartpole", "Pendulum".
  const std::string* best = nullptr;
  std::size_t best_distance = 0;
  for (const std::string& known : ids) {
    const std::size_t d = edit_distance(id, known);
    if (best == nullptr || d < best_distance) {
      best = &known;
      best_distance = d;
    }
  }
  if (best != nullptr && best_distance <= std::max<std::size_t>(3, best->size() / 3))
    message += "; did you mean '" + *best + "'?";
  throw std::invalid_argument(message);
}

}  // namespace

std::vector<std::string> env_ids() {
  std::vector<std::string> ids;
  ids.reserve(kEntries.size());
  for (const Entry& e : kEntries) ids.emplace_back(e.id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

void register_external_env(const std::string& id, ExternalEnvFactory make) {
  if (!is_external_env_id(id)) throw std::invalid_argument("external environment ids start with 'python:', not '" + id + "'");
  const std::lock_guard lock(external_mutex());
  external_envs()[id] = std::move(make);
}

void unregister_external_env(const std::string& id) {
  const std::lock_guard lock(external_mutex());
  external_envs().erase(id);
}

bool is_env_id(const std::string& id) {
  if (is_external_env_id(id)) {
    const std::lock_guard lock(external_mutex());
    return external_envs().count(id) != 0;
  }
  return std::any_of(kEntries.begin(), kEntries.end(), [&](const Entry& e) { return id == e.id; });
}

bool env_reports_progress(const std::string& id) {
#define TPG_PROGRESS_CASE(T) \
  if (id == T::kId) return ReportsProgress<T>;
  TPG_FOR_EACH_ENV(TPG_PROGRESS_CASE)
#undef TPG_PROGRESS_CASE
  return false;
}

bool env_reports_falls(const std::string& id) {
#define TPG_FALLS_CASE(T) \
  if (id == T::kId) return ReportsFalls<T>;
  TPG_FOR_EACH_ENV(TPG_FALLS_CASE)
#undef TPG_FALLS_CASE
  return false;
}

std::unique_ptr<Env> make_env(const EnvSpec& spec) {
  if (is_external_env_id(spec.id)) {
    ExternalEnvFactory make;
    {
      const std::lock_guard lock(external_mutex());
      const auto it = external_envs().find(spec.id);
      if (it != external_envs().end()) make = it->second;
    }
    if (!make)
      throw std::invalid_argument("environment '" + spec.id +
                                  "' is a Python environment, which only Python can supply: evaluate this agent "
                                  "from Python (tpgr.load(path, env=...); docs/python.md)");
    return make(spec);
  }
  return find_entry(spec.id).make(spec);
}

EnvInfo env_info(const EnvSpec& spec) { return make_env(spec)->info(); }

std::optional<double> named_env_param_code(std::string_view key, std::string_view name) {
  for (const NamedValue& v : kNamedValues)
    if (v.key == key && v.name == name) return v.code;
  return std::nullopt;
}

std::optional<std::string> named_env_param_name(std::string_view key, double code) {
  for (const NamedValue& v : kNamedValues)
    if (v.key == key && v.code == code) return std::string(v.name);
  return std::nullopt;
}

bool is_named_env_param(std::string_view key) {
  for (const NamedValue& v : kNamedValues)
    if (v.key == key) return true;
  return false;
}

std::string named_env_param_choices(std::string_view key) {
  std::string out;
  for (const NamedValue& v : kNamedValues)
    if (v.key == key) out += (out.empty() ? "\"" : ", \"") + std::string(v.name) + "\"";
  return out;
}

void fill_env_param_defaults(EnvSpec& spec, bool legacy) {
  if (spec.id == BipedalWalker::kId || spec.id == BipedalWalkerHardcore::kId)
    spec.params.try_emplace("physics", legacy ? kBipedalPhysics241 : kBipedalPhysics2310);
  if (spec.id.rfind("Vizdoom", 0) == 0) spec.params.try_emplace("sim", legacy ? 1.0 : vizdoom::kSimLatest);
}

std::string env_param_text(const std::string& key, double value) {
  if (const auto name = named_env_param_name(key, value)) return *name;
  std::ostringstream ss;
  ss.precision(17);
  ss << value;
  return ss.str();
}

std::string set_env_param(EnvSpec& spec, const std::string& key_value) {
  const std::size_t eq = key_value.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--env-param '" + key_value + "': expected KEY=VALUE, e.g. physics=2.3");
  const std::string key = key_value.substr(0, eq), text = key_value.substr(eq + 1);
  double value = 0.0;
  if (is_named_env_param(key)) {
    const auto code = named_env_param_code(key, text);
    if (!code)
      throw std::invalid_argument("--env-param " + key + "='" + text + "': expected one of " +
                                  named_env_param_choices(key));
    value = *code;
  } else {
    std::size_t used = 0;
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size())
      throw std::invalid_argument("--env-param " + key + "='" + text + "': expected a number");
  }
  const auto it = spec.params.find(key);
  const std::string before = it == spec.params.end() ? "" : env_param_text(key, it->second);
  spec.params[key] = value;
  return before;
}

}  // namespace tpg
