// The Python module `tpgr` (pybind11; issue 16): tpg champions and the C++ environments from Python.
// PyTPG owns the import name `tpg`, hence `tpgr`.
//
//   agent = tpgr.load("champion.json")    # any tpg agent file (TPGd, TPGr, SBB, GP, memory, curriculum)
//   agent.reset(seed=0)                   # episode start: registers zeroed, a cold memory keyed by seed
//   action = agent.act(obs)               # numpy in, numpy out
//   env = tpgr.make("BipedalWalker-v3", physics="2.3")   # Gymnasium's API, C++ speed
//   obs, info = env.reset(seed=0); obs, r, terminated, truncated, info = env.step(action)
//
// Engine errors (bad files, bad parameters, wrong sizes) arrive as Python exceptions carrying the
// engine's message: ValueError for bad arguments, RuntimeError / OSError for files.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "tpg/envs/env.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"
#include "tpg/envs/periodic_inputs.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/output_mapping.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/export/c_export.hpp"
#include "tpg/graph/complexity.hpp"
#include "tpg/graph/dot.hpp"
#include "tpg/io/files.hpp"
#include "tpg/version.hpp"

namespace py = pybind11;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An action as numpy: Box -> float64 (dim,); Discrete -> int64 0-d; MultiButton -> int64 (buttons,) of 0/1.
py::object action_to_numpy(const tpg::ActionSpace& space, const tpg::Action& a) {
  switch (space.kind) {
    case tpg::SpaceKind::kBox: {
      py::array_t<double> out(static_cast<py::ssize_t>(a.continuous.size()));
      std::copy(a.continuous.begin(), a.continuous.end(), out.mutable_data());
      return out;
    }
    case tpg::SpaceKind::kDiscrete:
      return py::array_t<std::int64_t>(std::vector<py::ssize_t>{}, &a.discrete);
    case tpg::SpaceKind::kMultiButton: {
      py::array_t<std::int64_t> out(static_cast<py::ssize_t>(space.dim));
      for (std::size_t i = 0; i < space.dim; ++i) out.mutable_data()[i] = (a.buttons >> i) & 1u;
      return out;
    }
  }
  throw std::logic_error("unknown action space");
}

// numpy (or any sequence / number) -> an Action for `space`; `buffer` holds a Box action's values.
tpg::Action action_from_python(const tpg::ActionSpace& space, const py::handle& obj, std::vector<double>& buffer) {
  tpg::Action a;
  switch (space.kind) {
    case tpg::SpaceKind::kBox: {
      const Array v = Array::ensure(obj);
      if (!v || static_cast<std::size_t>(v.size()) != space.dim)
        throw py::value_error(fmt::format("action: expected {} numbers for {}", space.dim, space.describe()));
      buffer.assign(v.data(), v.data() + space.dim);
      for (std::size_t i = 0; i < space.dim; ++i) buffer[i] = std::clamp(buffer[i], space.low[i], space.high[i]);
      a.continuous = buffer;
      return a;
    }
    case tpg::SpaceKind::kDiscrete: {
      const std::int64_t k = py::cast<std::int64_t>(py::int_(py::reinterpret_borrow<py::object>(obj)));
      if (k < 0 || k >= space.n)
        throw py::value_error(fmt::format("action: {} is outside {}", k, space.describe()));
      a.discrete = k;
      return a;
    }
    case tpg::SpaceKind::kMultiButton: {
      const auto v = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(obj);
      if (!v || static_cast<std::size_t>(v.size()) != space.dim)
        throw py::value_error(fmt::format("action: expected {} button values (0 or 1) for {}", space.dim,
                                          space.describe()));
      for (std::size_t i = 0; i < space.dim; ++i)
        if (v.data()[i] != 0) a.buttons |= std::uint64_t{1} << i;
      return a;
    }
  }
  throw std::logic_error("unknown action space");
}

// Gymnasium-like space objects (duck-typed: no gymnasium import).
py::object box_object(const std::vector<double>& low, const std::vector<double>& high) {
  py::array_t<double> lo(static_cast<py::ssize_t>(low.size())), hi(static_cast<py::ssize_t>(high.size()));
  std::copy(low.begin(), low.end(), lo.mutable_data());
  std::copy(high.begin(), high.end(), hi.mutable_data());
  return py::module_::import("types").attr("SimpleNamespace")(py::arg("kind") = "Box",
                                                              py::arg("shape") = py::make_tuple(low.size()),
                                                              py::arg("low") = lo, py::arg("high") = hi,
                                                              py::arg("dtype") = "float64");
}

py::object space_object(const tpg::ActionSpace& s) {
  py::module_ types = py::module_::import("types");
  switch (s.kind) {
    case tpg::SpaceKind::kBox:
      return box_object(s.low, s.high);
    case tpg::SpaceKind::kDiscrete:
      return types.attr("SimpleNamespace")(py::arg("kind") = "Discrete", py::arg("n") = s.n,
                                           py::arg("shape") = py::tuple(), py::arg("dtype") = "int64");
    case tpg::SpaceKind::kMultiButton:
      return types.attr("SimpleNamespace")(py::arg("kind") = "MultiBinary", py::arg("n") = s.dim,
                                           py::arg("shape") = py::make_tuple(s.dim), py::arg("dtype") = "int64");
  }
  throw std::logic_error("unknown action space");
}

py::object observation_space_object(const tpg::ObservationSpace& s) { return box_object(s.low, s.high); }

tpg::PeriodicInputs periodic_from_name(const std::string& name) {
  for (auto p : {tpg::PeriodicInputs::kNone, tpg::PeriodicInputs::kHarness, tpg::PeriodicInputs::kText})
    if (name == tpg::to_string(p)) return p;
  throw py::value_error(fmt::format("periodic_inputs = '{}': expected 'none', 'harness' or 'text'", name));
}

// ---- Python environments (duck-typed Gymnasium: reset(seed=) -> (obs, info), step(a) -> 5-tuple) ----

/// `python:<module>.<qualname>` of an environment object's class: the id a run records.
std::string python_env_id(const py::handle& env) {
  const py::handle cls = py::type::handle_of(env);
  return "python:" + std::string(py::str(cls.attr("__module__"))) + "." + std::string(py::str(cls.attr("__qualname__")));
}

std::vector<double> numbers(const py::handle& h, const std::string& what) {
  const Array a = Array::ensure(h);
  if (!a) throw py::value_error(what + ": expected numbers");
  return std::vector<double>(a.data(), a.data() + a.size());
}

/// The spaces of a Python environment, read from observation_space / action_space as Gymnasium
/// defines them: Box (shape, low, high), Discrete (n) and MultiBinary (n) action spaces.
tpg::EnvInfo python_env_info(const py::handle& env, const std::string& id, std::uint32_t max_steps) {
  tpg::EnvInfo info;
  info.id = id;
  const py::object os = env.attr("observation_space");
  info.observation.low = numbers(os.attr("low"), "observation_space.low");
  info.observation.high = numbers(os.attr("high"), "observation_space.high");
  info.observation.dim = info.observation.low.size();
  if (info.observation.dim == 0 || info.observation.high.size() != info.observation.dim)
    throw py::value_error("observation_space: expected a Box with low and high of the observation's size");
  const py::object as = env.attr("action_space");
  const std::string kind = py::str(py::type::handle_of(as).attr("__name__"));
  if (kind == "Discrete" || (py::hasattr(as, "n") && !py::hasattr(as, "low") && kind != "MultiBinary")) {
    info.action = tpg::ActionSpace::discrete(py::cast<std::int64_t>(as.attr("n")));
  } else if (kind == "MultiBinary" || (py::hasattr(as, "kind") && std::string(py::str(as.attr("kind"))) == "MultiBinary")) {
    info.action = tpg::ActionSpace::multi_button(py::cast<std::size_t>(as.attr("n")));
  } else if (py::hasattr(as, "low") && py::hasattr(as, "high")) {
    info.action = tpg::ActionSpace::box(numbers(as.attr("low"), "action_space.low"),
                                        numbers(as.attr("high"), "action_space.high"));
  } else {
    throw py::value_error("action_space: expected a Box (low, high), Discrete (n) or MultiBinary (n) space, got " + kind);
  }
  info.max_episode_steps = max_steps;
  return info;
}

/// A Python environment object behind tpg::Env. Each call takes the GIL: the engine calls it from
/// its evaluation thread while Python waits in tpgr.train without the GIL.
using SharedPyObject = std::shared_ptr<py::object>;

/// Holds a Python object where C++ copies it without the GIL: copies touch no Python reference
/// count, and the last owner takes the GIL to release it.
SharedPyObject share(const py::object& o) {
  return SharedPyObject(new py::object(o), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
}

class PythonEnv final : public tpg::Env {
 public:
  PythonEnv(SharedPyObject env, tpg::EnvInfo info) : env_(std::move(env)), info_(std::move(info)) {}
  const tpg::EnvInfo& info() const override { return info_; }
  void reset(std::uint64_t seed, std::span<double> obs) override {
    py::gil_scoped_acquire gil;
    const py::object r = env_->attr("reset")(py::arg("seed") = seed);
    copy_observation(py::isinstance<py::tuple>(r) ? r.cast<py::tuple>()[0] : r, obs);
  }
  tpg::StepResult step(const tpg::Action& a, std::span<double> obs) override {
    py::gil_scoped_acquire gil;
    py::object action;
    switch (info_.action.kind) {
      case tpg::SpaceKind::kBox: {
        py::array_t<double> v(static_cast<py::ssize_t>(a.continuous.size()));
        std::copy(a.continuous.begin(), a.continuous.end(), v.mutable_data());
        action = v;
        break;
      }
      case tpg::SpaceKind::kDiscrete:
        action = py::int_(a.discrete);
        break;
      case tpg::SpaceKind::kMultiButton: {
        py::array_t<std::int8_t> v(static_cast<py::ssize_t>(info_.action.dim));
        for (std::size_t i = 0; i < info_.action.dim; ++i) v.mutable_data()[i] = (a.buttons >> i) & 1u;
        action = v;
        break;
      }
    }
    const py::tuple r = env_->attr("step")(action).cast<py::tuple>();
    if (r.size() != 5) throw py::value_error("env.step: expected (obs, reward, terminated, truncated, info)");
    copy_observation(r[0], obs);
    tpg::StepResult s;
    s.reward = py::cast<double>(r[1]);
    s.terminated = py::cast<bool>(r[2]);
    s.truncated = py::cast<bool>(r[3]);
    return s;
  }

 private:
  void copy_observation(const py::handle& h, std::span<double> obs) const {
    const Array o = Array::ensure(h);
    if (!o || static_cast<std::size_t>(o.size()) != obs.size())
      throw py::value_error(fmt::format("{}: the observation has {} numbers, the observation_space {}", info_.id,
                                        o ? o.size() : 0, obs.size()));
    std::copy(o.data(), o.data() + o.size(), obs.begin());
  }
  SharedPyObject env_;
  tpg::EnvInfo info_;
};

/// Registers a Python environment under its id for the lifetime of this object.
class PythonEnvRegistration {
 public:
  PythonEnvRegistration(const py::object& env, std::uint32_t max_steps) : id_(python_env_id(env)) {
    const tpg::EnvInfo info = python_env_info(env, id_, max_steps);
    const SharedPyObject shared = share(env);
    tpg::register_external_env(id_, [shared, info](const tpg::EnvSpec&) {
      return std::unique_ptr<tpg::Env>(std::make_unique<PythonEnv>(shared, info));
    });
  }
  ~PythonEnvRegistration() { tpg::unregister_external_env(id_); }
  const std::string& id() const { return id_; }

 private:
  std::string id_;
};

// Without a frame cap the engine still needs an episode length; a Python env's own TimeLimit usually
// ends episodes first (it reports truncated).
constexpr std::uint32_t kPythonDefaultMaxSteps = 100000;

/// A tpg agent file as a policy: the same decisions as `tpg eval`.
std::unique_ptr<PythonEnvRegistration> register_if_given(const py::object& env) {
  if (env.is_none()) return nullptr;
  return std::make_unique<PythonEnvRegistration>(env, kPythonDefaultMaxSteps);
}

class Agent {
 public:
  Agent(const std::string& path, const py::object& env)
      : registration_(register_if_given(env)),
        path_(path),
        file_(tpg::read_agent_file(path)),
        policy_(tpg::agent_policy(file_.graph, file_.root, file_.config)),
        memory_(file_.config),
        info_(tpg::env_info(file_.config.env)),
        mapping_(info_.action) {
    reset(0);
  }

  /// Episode start, as `tpg eval` begins each episode: registers zeroed (persistent registers too) and,
  /// for a memory agent, a cold memory whose writes draw from the stream keyed by `seed`.
  void reset(std::uint64_t seed) {
    ctx_.bind(policy_);
    ctx_.reset_registers();
    ctx_.set_memory(memory_.cold(seed, cells_, view_));
  }

  py::object act(const py::handle& obs_in) {
    const Array obs = Array::ensure(obs_in);
    if (!obs || static_cast<std::size_t>(obs.size()) != info_.observation.dim)
      throw py::value_error(fmt::format("act: expected an observation of {} numbers for {}{}, got {}",
                                        info_.observation.dim, file_.config.env.id,
                                        file_.config.env.periodic_inputs == tpg::PeriodicInputs::kNone
                                            ? ""
                                            : " with its periodic inputs (make the env with periodic_inputs=...)",
                                        obs ? std::to_string(obs.size()) : "something not numeric"));
    tpg::NullTracer t;
    const tpg::Decision d = ctx_.decide(policy_, obs.data(), t);
    return action_to_numpy(info_.action, mapping_.map(d));
  }

  py::dict complexity() const {
    const tpg::RecordingTracer none;
    const tpg::Complexity c = tpg::complexity(file_.graph, policy_, none);
    py::dict d;
    d["teams"] = c.teams;
    d["learners"] = c.learners;
    d["instructions"] = c.inst_reach_all;
    d["effective_instructions"] = c.inst_reach_eff;
    d["bid_instructions"] = c.bid_inst_all;
    d["action_instructions"] = c.act_inst_all;
    return d;
  }

  std::string dot() const { return tpg::policy_dot(file_.graph, policy_, tpg::RecordingTracer{}); }
  std::string export_c(const std::string& name, bool periodic_wrapper) const {
    tpg::CExportOptions o;
    o.name = name;
    o.periodic_wrapper = periodic_wrapper;
    o.source = path_;
    return tpg::export_c(file_, o);  // pybind11 raises std::invalid_argument as ValueError
  }
  std::string env_id() const { return file_.config.env.id; }
  std::vector<std::string> tasks() const {
    std::vector<std::string> t;
    for (const tpg::EnvSpec& e : file_.config.curriculum.tasks) t.push_back(e.id);
    return t;
  }
  std::string algorithm() const { return tpg::to_string(file_.config.algorithm); }
  std::string action_kind() const { return tpg::to_string(file_.config.action); }
  py::object action_space() const { return space_object(info_.action); }
  py::object observation_space() const { return observation_space_object(info_.observation); }

 private:
  std::unique_ptr<PythonEnvRegistration> registration_;  // an agent trained on a Python env: its spaces
  std::string path_;
  tpg::AgentFile file_;
  tpg::Policy policy_;
  tpg::EvalMemory memory_;
  tpg::EnvInfo info_;
  tpg::OutputMapping mapping_;
  tpg::ExecutionContext ctx_;
  std::vector<double> cells_;
  tpg::MemoryView view_;
};

/// A C++ environment with Gymnasium's API.
class Env {
 public:
  Env(const std::string& id, const py::kwargs& params) {
    spec_.id = id;
    for (const auto& [k, v] : params) {
      const std::string key = py::str(k);
      if (key == "periodic_inputs") {
        spec_.periodic_inputs = periodic_from_name(py::str(v));
        continue;
      }
      try {
        tpg::set_env_param(spec_, key + "=" + std::string(py::str(v)));
      } catch (const std::exception& e) {
        throw py::value_error(e.what());
      }
    }
    env_ = tpg::make_env(spec_);
    obs_.resize(env_->info().observation.dim);
  }

  py::tuple reset(std::optional<std::uint64_t> seed, const py::object& /*options*/) {
    // Gymnasium draws a fresh seed when none is given; here the next seed after the last one, so an
    // unseeded run is still reproducible.
    seed_ = seed ? *seed : (started_ ? seed_ + 1 : 0);
    started_ = true;
    env_->reset(seed_, obs_);
    steps_ = 0;
    return py::make_tuple(observation(), py::dict());
  }

  py::tuple step(const py::handle& action) {
    if (!started_) throw py::value_error("step: call reset() first");
    const tpg::Action a = action_from_python(env_->info().action, action, buffer_);
    const tpg::StepResult r = env_->step(a, obs_);
    ++steps_;
    const bool truncated = r.truncated || (!r.terminated && steps_ >= env_->info().max_episode_steps);
    return py::make_tuple(observation(), r.reward, r.terminated, truncated, py::dict());
  }

  py::object action_space() const { return space_object(env_->info().action); }
  py::object observation_space() const { return observation_space_object(env_->info().observation); }
  std::uint32_t max_episode_steps() const { return env_->info().max_episode_steps; }
  std::string id() const { return spec_.id; }

 private:
  py::array_t<double> observation() const {
    py::array_t<double> o(static_cast<py::ssize_t>(obs_.size()));
    std::copy(obs_.begin(), obs_.end(), o.mutable_data());
    return o;
  }

  tpg::EnvSpec spec_;
  std::unique_ptr<tpg::Env> env_;
  std::vector<double> obs_, buffer_;
  std::uint64_t seed_ = 0;
  std::uint32_t steps_ = 0;
  bool started_ = false;
};

py::dict stats_dict(const tpg::GenerationStats& s) {
  py::dict d;
  d["generation"] = s.generation;
  d["wall_s"] = s.wall_s;
  d["evaluated"] = s.evaluated;
  d["fit_min"] = s.fit_min;
  d["fit_mean"] = s.fit_mean;
  d["fit_max"] = s.fit_max;
  d["best_ever"] = s.best_ever;
  d["champ_mean"] = s.champ_mean;
  d["champ_sd"] = s.champ_sd;
  d["roots"] = s.roots;
  d["teams"] = s.teams;
  d["learners"] = s.learners;
  d["task"] = s.task;
  d["task_best"] = s.task_best;
  d["task_mean"] = s.task_mean;
  d["sbb_row"] = s.sbb_row;
  return d;
}

/// `tpg train` from Python, on the config's built-in environment: the same run folder, byte for byte.
/// `config` is a path to a TOML file or TOML text. `progress(stats)` is called after every
/// generation; an exception it raises (or Ctrl-C) stops the run after a checkpoint and is re-raised.
/// The generations run without the GIL, on `threads` threads (0 = all cores).
std::string train(const std::string& config, const std::string& out, const py::object& env, int threads,
                  const py::object& progress, std::optional<std::uint64_t> seed,
                  std::optional<std::uint32_t> generations) {
  if (threads < 0 || threads > 1024) throw py::value_error(fmt::format("train: threads = {}: expected 0..1024", threads));
  const bool is_file = config.find('\n') == std::string::npos && std::filesystem::is_regular_file(config);
  tpg::RunConfig cfg = is_file ? tpg::load_config(config) : tpg::parse_config(config, "<config string>");
  if (seed) cfg.seed = *seed;
  if (generations) cfg.evo.G = *generations;
  std::unique_ptr<PythonEnvRegistration> registration;
  if (!env.is_none()) {
    // A class or factory is called once; the instance plays every episode.
    const bool is_class = py::isinstance(env, py::module_::import("builtins").attr("type"));
    py::object instance = !is_class && py::hasattr(env, "step") ? env : env();
    // Python environments are evaluated serially: one environment object, and Python code runs one
    // thread at a time under the GIL, so more evaluation threads would only wait for it.
    if (threads > 1)
      throw py::value_error(fmt::format("train: threads = {} with a Python environment: it is evaluated on one "
                                        "thread (one environment object, and the GIL runs one Python thread at a "
                                        "time); use threads=1",
                                        threads));
    threads = 1;
    if (cfg.curriculum.on()) throw py::value_error("train: a Python environment cannot be one of a curriculum's [[tasks]]");
    std::uint32_t max_steps = cfg.frames ? cfg.frames : kPythonDefaultMaxSteps;
    const py::object spec = py::getattr(instance, "spec", py::none());
    if (!spec.is_none() && !py::getattr(spec, "max_episode_steps", py::none()).is_none())
      max_steps = py::cast<std::uint32_t>(spec.attr("max_episode_steps"));
    else if (py::hasattr(instance, "max_episode_steps"))
      max_steps = py::cast<std::uint32_t>(instance.attr("max_episode_steps"));
    registration = std::make_unique<PythonEnvRegistration>(instance, max_steps);
    cfg.env = tpg::EnvSpec{registration->id(), {}, tpg::PeriodicInputs::kNone};
  }
  std::unique_ptr<tpg::Trainer> trainer;
  std::atomic<bool> stop{false};
  std::exception_ptr error_cpp;
  {
    py::gil_scoped_release nogil;
    trainer = std::make_unique<tpg::Trainer>(cfg, out, threads);
    trainer->run(&stop, [&](const tpg::GenerationStats& s) {
      py::gil_scoped_acquire gil;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (!progress.is_none()) progress(stats_dict(s));
      } catch (py::error_already_set& e) {
        error_cpp = std::current_exception();
        stop = true;
      }
    });
  }
  if (error_cpp) std::rethrow_exception(error_cpp);
  return (trainer->out_dir() / "champion.json").string();
}

}  // namespace

PYBIND11_MODULE(tpgr, m) {
  m.doc() = "tpg: Tangled Program Graphs with real-valued action programs (import name tpgr)";
  m.attr("__version__") = tpg::code_version();
  // Bad arguments the engine refuses are ValueErrors; file problems keep their message.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::class_<Agent>(m, "Agent", "A tpg agent file (champion.json, top/agent_K.json) as a policy")
      .def("reset", &Agent::reset, py::arg("seed") = 0,
           "Episode start: registers zeroed, a cold memory whose writes use the stream of `seed`")
      .def("act", &Agent::act, py::arg("obs"), "One decision: numpy observation in, numpy action out")
      .def("complexity", &Agent::complexity, "Teams, learners and instructions of the reachable graph")
      .def("dot", &Agent::dot, "The graph as Graphviz text")
      .def("export_c", &Agent::export_c, py::arg("name") = "policy", py::arg("periodic_wrapper") = true,
           "The agent as standalone C99 source, as `tpg export --lang c` writes it (docs/export.md)")
      .def_property_readonly("env_id", &Agent::env_id)
      .def_property_readonly("tasks", &Agent::tasks)
      .def_property_readonly("algorithm", &Agent::algorithm)
      .def_property_readonly("action_kind", &Agent::action_kind)
      .def_property_readonly("action_space", &Agent::action_space)
      .def_property_readonly("observation_space", &Agent::observation_space);
  m.def("load", [](const std::string& path, const py::object& env) { return std::make_unique<Agent>(path, env); },
        py::arg("path"), py::arg("env") = py::none(),
        "Reads a tpg agent file; `env`: the Python environment an agent was trained on (python:... ids)");
  py::class_<Env>(m, "Env", "A tpg C++ environment with Gymnasium's reset / step API")
      .def("reset", &Env::reset, py::kw_only(), py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &Env::step, py::arg("action"))
      .def("close", [](Env&) {})
      .def_property_readonly("action_space", &Env::action_space)
      .def_property_readonly("observation_space", &Env::observation_space)
      .def_property_readonly("max_episode_steps", &Env::max_episode_steps)
      .def_property_readonly("id", &Env::id);
  m.def("make", [](const std::string& id, const py::kwargs& params) { return std::make_unique<Env>(id, params); },
        py::arg("env_id"), "A C++ environment by Gymnasium id; keyword arguments are its env_params");
  m.def("train", &train, py::arg("config"), py::arg("out"), py::arg("env") = py::none(), py::arg("threads") = 0,
        py::arg("progress") = py::none(), py::arg("seed") = py::none(), py::arg("generations") = py::none(),
        "Trains from a TOML config (a path or TOML text) into the run folder `out`, as `tpg train`; returns the "
        "champion's path");
}
