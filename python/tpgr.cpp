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
// engine's message: ValueError for bad arguments, RuntimeError / OSError for files. Arguments are
// taken as Python objects and converted here, so a wrong type is a TypeError naming the argument and
// what it accepts, never pybind11's own text (issue 31).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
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

constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kU32Max = std::numeric_limits<std::uint32_t>::max();
/// The largest seed, as `tpg train --seed` allows (tpg::kMaxSeed: config.toml stores an int64).
constexpr std::int64_t kMaxSeed = static_cast<std::int64_t>(tpg::kMaxSeed);

// ---- Arguments: Python objects checked and converted, with messages naming the argument ----

/// A value's class as Python writes it: "int", "numpy.float64", "mymodule.MyEnv".
std::string type_name(const py::handle& h) {
  const py::handle cls = py::type::handle_of(h);
  const std::string module = py::str(py::getattr(cls, "__module__", py::str("?")));
  const std::string name = py::str(py::getattr(cls, "__qualname__", py::str("?")));
  return module == "builtins" ? name : module + "." + name;
}

/// A value for a message: its repr, shortened.
std::string shown(const py::handle& h) {
  std::string r;
  try {
    r = py::repr(h);
  } catch (const py::error_already_set&) {
    return "<" + type_name(h) + " object>";
  }
  return r.size() > 60 ? r.substr(0, 57) + "..." : r;
}

/// A value's class name alone: "MyEnv".
std::string class_name(const py::handle& h) {
  return py::str(py::getattr(py::type::handle_of(h), "__name__", py::str("?")));
}

/// "1.5 (float)": a value of the wrong type.
std::string shown_typed(const py::handle& h) { return shown(h) + " (" + type_name(h) + ")"; }

bool is_numpy_integer(const py::handle& h) {
  static const py::handle integer =
      py::object(py::module_::import("numpy").attr("integer")).release();  // kept for the process
  return PyObject_IsInstance(h.ptr(), integer.ptr()) == 1;
}

/// An integer as Gymnasium's Discrete takes one: a Python int (bool included, it is one) or a numpy
/// integer scalar or 0-d array; floats, strings and numpy bools are not integers.
bool is_integer(const py::handle& h) {
  if (PyLong_Check(h.ptr()) || is_numpy_integer(h)) return true;
  if (!py::isinstance<py::array>(h)) return false;
  const py::array a = py::reinterpret_borrow<py::array>(h);
  return a.ndim() == 0 && (a.dtype().kind() == 'i' || a.dtype().kind() == 'u');
}

/// The value of an integer (is_integer), or nothing outside int64.
std::optional<std::int64_t> int64_of(const py::handle& h) {
  const py::object i = py::reinterpret_steal<py::object>(
      PyNumber_Index(py::isinstance<py::array>(h) ? h.attr("item")().ptr() : h.ptr()));
  if (!i) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow != 0) return std::nullopt;
  return static_cast<std::int64_t>(v);
}

/// An integer argument in [lo, hi]: TypeError for a value that is no integer (bools included: the
/// command line has none), ValueError outside. `expect` says what is allowed.
std::int64_t integer_arg(const py::handle& h, const std::string& what, std::int64_t lo, std::int64_t hi,
                         const std::string& expect = "") {
  const std::string allowed = expect.empty() ? fmt::format("an integer in [{}, {}]", lo, hi) : expect;
  if (PyBool_Check(h.ptr()) || !is_integer(h))
    throw py::type_error(fmt::format("{} = {}; expected {}", what, shown_typed(h), allowed));
  const std::optional<std::int64_t> v = int64_of(h);
  if (!v || *v < lo || *v > hi) throw py::value_error(fmt::format("{} = {}; expected {}", what, shown(h), allowed));
  return *v;
}

/// A path argument: a str or an os.PathLike (pathlib.Path).
std::string path_arg(const py::handle& h, const std::string& what, const std::string& expect) {
  const py::object p = py::reinterpret_steal<py::object>(PyOS_FSPath(h.ptr()));
  if (!p || !PyUnicode_Check(p.ptr())) {
    PyErr_Clear();
    throw py::type_error(fmt::format("{} = {}; expected {}", what, shown_typed(h), expect));
  }
  return std::string(py::str(p));
}

/// A string argument (str only).
std::string string_arg(const py::handle& h, const std::string& what, const std::string& expect) {
  if (!PyUnicode_Check(h.ptr()))
    throw py::type_error(fmt::format("{} = {}; expected {}", what, shown_typed(h), expect));
  return std::string(py::str(h));
}

/// `h` as float64 numbers when it holds numbers (a bool, integer or float array, list or scalar); a
/// null array for None, strings and other objects, which numpy's forced cast would turn into NaN or parse.
Array numeric(const py::handle& h) {
  const Array none = Array::ensure(py::handle());  // a null array (Array() would be an empty one)
  if (h.is_none()) return none;
  const py::array raw = py::array::ensure(h);
  if (!raw) return none;
  const char kind = raw.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f') return none;
  return Array::ensure(raw);
}

/// A number a Python environment returned (float, int, numpy scalar); nothing for other types.
std::optional<double> number_of(const py::handle& h) {
  if (PyFloat_Check(h.ptr())) return PyFloat_AS_DOUBLE(h.ptr());
  if (PyUnicode_Check(h.ptr()) || PyBytes_Check(h.ptr()) || !PyNumber_Check(h.ptr())) return std::nullopt;
  const double v = PyFloat_AsDouble(h.ptr());
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    return std::nullopt;
  }
  return v;
}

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

// numpy (or any sequence / number) -> an Action for `space`, checked as Gymnasium's spaces' contains()
// checks it; `buffer` holds a Box action's values.
tpg::Action action_from_python(const tpg::ActionSpace& space, const py::handle& obj, std::vector<double>& buffer) {
  tpg::Action a;
  switch (space.kind) {
    case tpg::SpaceKind::kBox: {
      const Array v = numeric(obj);
      if (!v)
        throw py::type_error(fmt::format("step: action = {}; expected {} numbers for {}", shown_typed(obj), space.dim,
                                         space.describe()));
      if (static_cast<std::size_t>(v.size()) != space.dim)
        throw py::value_error(
            fmt::format("step: action has {} numbers; expected {} for {}", v.size(), space.dim, space.describe()));
      buffer.assign(v.data(), v.data() + space.dim);
      for (std::size_t i = 0; i < space.dim; ++i) buffer[i] = std::clamp(buffer[i], space.low[i], space.high[i]);
      a.continuous = buffer;
      return a;
    }
    case tpg::SpaceKind::kDiscrete: {
      // Gymnasium's Discrete.contains: a Python int or a numpy integer scalar; 1.5, "1", a numpy
      // float or a one-element vector are refused, never rounded.
      if (!is_integer(obj))
        throw py::type_error(fmt::format("step: action = {}; expected an int or a numpy integer in [0, {}) for {}",
                                         shown_typed(obj), space.n, space.describe()));
      const std::optional<std::int64_t> k = int64_of(obj);
      if (!k || *k < 0 || *k >= space.n)
        throw py::value_error(fmt::format("step: action = {} is outside {}; expected an integer in [0, {})", shown(obj),
                                          space.describe(), space.n));
      a.discrete = *k;
      return a;
    }
    case tpg::SpaceKind::kMultiButton: {
      // Gymnasium's MultiBinary.contains: every value 0 or 1 (NaN, 2 or 0.5 are refused).
      const Array v = numeric(obj);
      const std::string expect = fmt::format("{} button values (0 or 1) for {}", space.dim, space.describe());
      if (!v) throw py::type_error(fmt::format("step: action = {}; expected {}", shown_typed(obj), expect));
      if (static_cast<std::size_t>(v.size()) != space.dim)
        throw py::value_error(fmt::format("step: action has {} values; expected {}", v.size(), expect));
      for (std::size_t i = 0; i < space.dim; ++i) {
        const double b = v.data()[i];
        if (b != 0.0 && b != 1.0)
          throw py::value_error(fmt::format("step: action[{}] = {}; expected 0 or 1 for {}", i, b, space.describe()));
        if (b == 1.0) a.buttons |= std::uint64_t{1} << i;
      }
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

const std::string kEnvExpected =
    "expected a Gymnasium-like environment (reset(seed=), step(action), observation_space, action_space), or a class "
    "or factory returning one";

/// `python:<module>.<qualname>` of an environment object's class: the id a run records.
std::string python_env_id(const py::handle& env) { return "python:" + type_name(env); }

/// The environment object an `env=` argument stands for: an object with reset and step is used as is;
/// a class or another callable (a factory) is called once for one. TypeError for anything else.
py::object environment_instance(const py::object& env) {
  const bool is_class = PyType_Check(env.ptr()) != 0;
  if (!is_class && py::hasattr(env, "reset") && py::hasattr(env, "step")) return env;
  if (!is_class && !PyCallable_Check(env.ptr()))
    throw py::type_error(fmt::format("env = {}; {}", shown_typed(env), kEnvExpected));
  py::object instance = env();
  if (!py::hasattr(instance, "reset") || !py::hasattr(instance, "step"))
    throw py::type_error(fmt::format("env: {} {} returned {}; {}", is_class ? "the class" : "the factory",
                                     std::string(py::str(py::getattr(env, "__name__", py::str(shown(env))))),
                                     shown_typed(instance), kEnvExpected));
  return instance;
}

/// An attribute every Python environment needs; TypeError naming it when missing.
py::object env_attr(const py::handle& env, const char* name) {
  if (!py::hasattr(env, name))
    throw py::type_error(fmt::format("env: a {} object has no {}; {}", class_name(env), name, kEnvExpected));
  return env.attr(name);
}

std::vector<double> numbers(const py::handle& h, const std::string& what) {
  const Array a = numeric(h);
  if (!a) throw py::type_error(fmt::format("{} = {}; expected numbers", what, shown_typed(h)));
  return std::vector<double>(a.data(), a.data() + a.size());
}

/// An observation space's bounds: equal length >= 1, no NaN, low <= high (infinite bounds are allowed).
void check_observation_bounds(const tpg::ObservationSpace& o, const std::string& what) {
  if (o.low.size() != o.high.size() || o.low.empty())
    throw py::value_error(
        fmt::format("{}: low has {} values and high {}; expected a Box with bounds of equal length >= 1", what,
                    o.low.size(), o.high.size()));
  for (std::size_t i = 0; i < o.dim; ++i) {
    if (std::isnan(o.low[i]))
      throw py::value_error(fmt::format("{}.low[{}] = nan; expected a number or +-inf", what, i));
    if (std::isnan(o.high[i]))
      throw py::value_error(fmt::format("{}.high[{}] = nan; expected a number or +-inf", what, i));
    if (o.low[i] > o.high[i])
      throw py::value_error(
          fmt::format("{}: low[{}] = {} > high[{}] = {}; expected low <= high", what, i, o.low[i], i, o.high[i]));
  }
}

/// The spaces of a Python environment, read from observation_space / action_space as Gymnasium
/// defines them: Box (shape, low, high), Discrete (n, start) and MultiBinary (n) action spaces, each
/// checked where it enters (tpg::check_action_space). `start` receives a Discrete space's first action.
tpg::EnvInfo python_env_info(const py::handle& env, const std::string& id, std::uint32_t max_steps,
                             std::int64_t& start) {
  tpg::EnvInfo info;
  info.id = id;
  const py::object os = env_attr(env, "observation_space");
  info.observation.low = numbers(env_attr(os, "low"), "env.observation_space.low");
  info.observation.high = numbers(env_attr(os, "high"), "env.observation_space.high");
  info.observation.dim = info.observation.low.size();
  check_observation_bounds(info.observation, "env.observation_space");
  const py::object as = env_attr(env, "action_space");
  const std::string kind = py::str(py::type::handle_of(as).attr("__name__"));
  const bool multi_binary =
      kind == "MultiBinary" || (py::hasattr(as, "kind") && std::string(py::str(as.attr("kind"))) == "MultiBinary");
  start = 0;
  if (kind == "Discrete" || (py::hasattr(as, "n") && !py::hasattr(as, "low") && !multi_binary)) {
    const std::int64_t n = integer_arg(as.attr("n"), "env.action_space.n", 1, kI64Max, "an integer >= 1");
    info.action = tpg::ActionSpace::discrete(n, "env.action_space");
    // Gymnasium's Discrete(n, start): the actions are start .. start + n - 1.
    start = integer_arg(py::getattr(as, "start", py::int_(0)), "env.action_space.start",
                        std::numeric_limits<std::int64_t>::min(), kI64Max - (n - 1),
                        fmt::format("an integer with start + n - 1 (n = {}) within 64 bits", n));
  } else if (multi_binary) {
    const std::string expect =
        fmt::format("an integer in [1, {}] (the buttons of a {}-bit mask)", tpg::kMaxButtons, tpg::kMaxButtons);
    info.action = tpg::ActionSpace::multi_button(
        integer_arg(env_attr(as, "n"), "env.action_space.n", 1, tpg::kMaxButtons, expect), "env.action_space");
  } else if (py::hasattr(as, "low") && py::hasattr(as, "high")) {
    info.action = tpg::ActionSpace::box(numbers(as.attr("low"), "env.action_space.low"),
                                        numbers(as.attr("high"), "env.action_space.high"), "env.action_space");
  } else {
    throw py::value_error(fmt::format(
        "env.action_space: expected a Box (low, high), Discrete (n) or MultiBinary (n) space, got {}", type_name(as)));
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

/// Refuses what a Python environment returns that training cannot use: rewards and observations that
/// are not finite numbers (a NaN reward made the champion's fitness "nan"), replies of the wrong shape.
class PythonEnv final : public tpg::Env {
 public:
  PythonEnv(SharedPyObject env, tpg::EnvInfo info, std::int64_t start)
      : env_(std::move(env)), info_(std::move(info)), start_(start) {}
  const tpg::EnvInfo& info() const override { return info_; }
  void reset(std::uint64_t seed, std::span<double> obs) override {
    py::gil_scoped_acquire gil;
    seed_ = seed;
    step_ = 0;
    const py::object r = env_->attr("reset")(py::arg("seed") = seed);
    if (py::isinstance<py::tuple>(r) && py::len(r) == 0)
      throw py::value_error(fmt::format("{}: env.reset returned (); expected (obs, info)", info_.id));
    copy_observation(py::isinstance<py::tuple>(r) ? r.cast<py::tuple>()[0] : r, obs, "env.reset");
  }
  tpg::StepResult step(const tpg::Action& a, std::span<double> obs) override {
    py::gil_scoped_acquire gil;
    ++step_;
    py::object action;
    switch (info_.action.kind) {
      case tpg::SpaceKind::kBox: {
        py::array_t<double> v(static_cast<py::ssize_t>(a.continuous.size()));
        std::copy(a.continuous.begin(), a.continuous.end(), v.mutable_data());
        action = v;
        break;
      }
      case tpg::SpaceKind::kDiscrete:
        action = py::int_(a.discrete + start_);  // start + n - 1 fits (python_env_info)
        break;
      case tpg::SpaceKind::kMultiButton: {
        py::array_t<std::int8_t> v(static_cast<py::ssize_t>(info_.action.dim));
        for (std::size_t i = 0; i < info_.action.dim; ++i) v.mutable_data()[i] = (a.buttons >> i) & 1u;
        action = v;
        break;
      }
    }
    const py::object r = env_->attr("step")(action);
    const std::string five = "(obs, reward, terminated, truncated, info)";
    if (!py::isinstance<py::tuple>(r))
      throw py::type_error(
          fmt::format("{}: env.step returned {}{}; expected a tuple {}", info_.id, shown_typed(r), where(), five));
    const py::tuple t = r.cast<py::tuple>();
    if (t.size() != 5)
      throw py::value_error(fmt::format("{}: env.step returned a tuple of {} values{}; expected 5: {}", info_.id,
                                        t.size(), where(), five));
    copy_observation(t[0], obs, "env.step");
    tpg::StepResult s;
    const std::optional<double> reward = number_of(t[1]);
    if (!reward)
      throw py::type_error(
          fmt::format("{}: env.step returned reward = {}{}; expected a number", info_.id, shown_typed(t[1]), where()));
    if (!std::isfinite(*reward))
      throw py::value_error(
          fmt::format("{}: env.step returned reward = {}{}; expected a finite number", info_.id, *reward, where()));
    s.reward = *reward;
    s.terminated = flag(t[2], "terminated");
    s.truncated = flag(t[3], "truncated");
    return s;
  }

 private:
  std::string where() const { return fmt::format(" at step {} of the episode with seed {}", step_, seed_); }
  bool flag(const py::handle& h, const char* name) const {
    const int v = PyObject_IsTrue(h.ptr());
    if (v < 0) {
      PyErr_Clear();
      throw py::type_error(
          fmt::format("{}: env.step returned {} = {}{}; expected a bool", info_.id, name, shown_typed(h), where()));
    }
    return v == 1;
  }
  void copy_observation(const py::handle& h, std::span<double> obs, const char* call) const {
    const std::string at = step_ == 0 ? fmt::format(" for seed {}", seed_) : where();
    const Array o = numeric(h);
    if (!o || static_cast<std::size_t>(o.size()) != obs.size())
      throw py::value_error(
          fmt::format("{}: {} returned an observation of {}{}; expected {} numbers, the size of "
                      "observation_space",
                      info_.id, call, o ? std::to_string(o.size()) + " numbers" : shown_typed(h), at, obs.size()));
    for (std::size_t i = 0; i < obs.size(); ++i)
      if (!std::isfinite(o.data()[i]))
        throw py::value_error(fmt::format("{}: {} returned observation[{}] = {}{}; expected finite numbers", info_.id,
                                          call, i, o.data()[i], at));
    std::copy(o.data(), o.data() + o.size(), obs.begin());
  }
  SharedPyObject env_;
  tpg::EnvInfo info_;
  std::int64_t start_ = 0;  // Gymnasium's Discrete start: the engine's action k is start + k
  std::uint64_t seed_ = 0;
  std::uint32_t step_ = 0;
};

/// Registers a Python environment under its id for the lifetime of this object.
class PythonEnvRegistration {
 public:
  PythonEnvRegistration(const py::object& env, std::uint32_t max_steps) : id_(python_env_id(env)) {
    std::int64_t start = 0;
    const tpg::EnvInfo info = python_env_info(env, id_, max_steps, start);
    const SharedPyObject shared = share(env);
    tpg::register_external_env(id_, [shared, info, start](const tpg::EnvSpec&) {
      return std::unique_ptr<tpg::Env>(std::make_unique<PythonEnv>(shared, info, start));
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

/// A Python environment's time limit: its spec.max_episode_steps, else its max_episode_steps, else
/// kPythonDefaultMaxSteps. The same for tpgr.train and tpgr.load, so that an agent file's recorded
/// limit is the environment's own; `frames` caps the episodes on top of it (episode_steps).
std::uint32_t python_max_steps(const py::object& instance) {
  const py::object spec = py::getattr(instance, "spec", py::none());
  if (!spec.is_none() && !py::getattr(spec, "max_episode_steps", py::none()).is_none())
    return static_cast<std::uint32_t>(
        integer_arg(spec.attr("max_episode_steps"), "env.spec.max_episode_steps", 1, kU32Max));
  if (!py::getattr(instance, "max_episode_steps", py::none()).is_none())
    return static_cast<std::uint32_t>(
        integer_arg(instance.attr("max_episode_steps"), "env.max_episode_steps", 1, kU32Max));
  return kPythonDefaultMaxSteps;
}

/// The env.id an agent file records, read without building the agent (nothing for a file that is not
/// one: parse_agent_file then says what is wrong). Only the top level and "env" are kept.
std::optional<std::string> recorded_env_id(const std::string& text) {
  using json = nlohmann::json;
  std::string top_key;
  const json doc = json::parse(
      text,
      [&top_key](int depth, json::parse_event_t event, json& parsed) {
        if (depth == 1 && event == json::parse_event_t::key)
          top_key = parsed.is_string() ? parsed.get<std::string>() : "";
        return depth <= 1 || (depth == 2 && top_key == "env");
      },
      false);
  if (!doc.is_object() || !doc.contains("env") || !doc["env"].is_object()) return std::nullopt;
  const json& env = doc["env"];
  if (!env.contains("id") || !env["id"].is_string()) return std::nullopt;
  return env["id"].get<std::string>();
}

/// `env=` of tpgr.load: the Python environment the agent file names, registered for the agent's
/// lifetime; refused when the file names another environment, or none was given for a python: id.
std::unique_ptr<PythonEnvRegistration> register_for_agent(const std::string& path, const std::string& text,
                                                          const py::object& env) {
  const std::optional<std::string> recorded = recorded_env_id(text);
  if (env.is_none()) {
    if (recorded && tpg::is_external_env_id(*recorded))
      throw py::value_error(fmt::format(
          "{}: the agent was trained on the Python environment {}; expected it as env=: tpgr.load(path, env=...)", path,
          *recorded));
    return nullptr;
  }
  const py::object instance = environment_instance(env);
  const std::string id = python_env_id(instance);
  if (recorded && !tpg::is_external_env_id(*recorded))
    throw py::value_error(fmt::format(
        "env: the agent plays {}, a built-in environment; env= is only for agents trained on a Python environment "
        "(python:... ids); leave it out",
        *recorded));
  if (recorded && *recorded != id)
    throw py::value_error(
        fmt::format("env: a {} object ({}), but the agent was trained on {}; expected that environment",
                    class_name(instance), id, *recorded));
  return std::make_unique<PythonEnvRegistration>(instance, python_max_steps(instance));
}

/// A tpg agent file as a policy: the same decisions as `tpg eval`.
class Agent {
 public:
  Agent(const std::string& path, const std::string& text, const py::object& env)
      : registration_(register_for_agent(path, text, env)),
        path_(path),
        file_(tpg::parse_agent_file(text, path)),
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
    const Array obs = numeric(obs_in);
    if (!obs || static_cast<std::size_t>(obs.size()) != info_.observation.dim) {
      const std::string text = fmt::format("act: expected an observation of {} numbers for {}{}, got {}",
                                           info_.observation.dim, file_.config.env.id,
                                           file_.config.env.periodic_inputs == tpg::PeriodicInputs::kNone
                                               ? ""
                                               : " with its periodic inputs (make the env with periodic_inputs=...)",
                                           obs ? std::to_string(obs.size()) : shown_typed(obs_in));
      if (!obs) throw py::type_error(text);
      throw py::value_error(text);
    }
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
  const tpg::RunConfig& config() const { return file_.config; }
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
  /// The environment an agent file records (Agent.make_env): id, parameters and periodic inputs.
  explicit Env(const tpg::EnvSpec& spec) : spec_(spec) {
    env_ = tpg::make_env(spec_);
    obs_.resize(env_->info().observation.dim);
  }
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

  py::tuple reset(const py::object& seed, const py::object& /*options*/) {
    // Gymnasium draws a fresh seed when none is given; here the next seed after the last one, so an
    // unseeded run is still reproducible. Seeds are those of `tpg play --seed`.
    seed_ = !seed.is_none() ? static_cast<std::uint64_t>(integer_arg(seed, "seed", 0, kMaxSeed))
                            : (started_ ? seed_ + 1 : 0);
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

/// The config argument of tpgr.train, read as `tpg train CONFIG` reads its file (load_config: the
/// size limit, a missing 'env', env_params checked) or, for TOML text, with the same checks. A str
/// is a path when it names something that exists, or when it is one line without '=' (or ending in
/// ".toml"); an os.PathLike is always a path. `python_env`: the env is given as env=, not by the config.
tpg::RunConfig config_arg(const py::handle& config, bool python_env, std::string& path) {
  const std::string expect = "expected a TOML file's path or TOML text";
  const bool path_like = !PyUnicode_Check(config.ptr());
  const std::string s = path_arg(config, "config", "a TOML file's path (str or os.PathLike) or TOML text");
  const std::string named = path_like ? fmt::format("'{}'", s) : shown(config);
  if (!path_like && s.find_first_not_of(" \t\r\n") == std::string::npos)
    throw py::value_error(fmt::format("config = {}: {}", named, expect));
  const bool one_line = s.find('\n') == std::string::npos;
  std::error_code ec;
  const std::filesystem::file_status st = one_line ? std::filesystem::status(s, ec) : std::filesystem::file_status{};
  const bool exists = std::filesystem::exists(st);
  const bool is_path = path_like || exists || (one_line && (s.find('=') == std::string::npos || s.ends_with(".toml")));
  if (is_path) {
    // As the command line's CONFIG (CLI::ExistingFile): a file, not a folder.
    if (std::filesystem::is_directory(st))
      throw std::runtime_error(fmt::format("config = {} is a directory; {}", named, expect));
    if (!exists) throw std::runtime_error(fmt::format("config = {}: no such file; {}", named, expect));
    path = s;
    return tpg::load_config(s);
  }
  return tpg::parse_run_config(s, "<config string>", python_env);
}

/// `tpg train` from Python, on the config's built-in environment: the same run folder, byte for byte.
/// `config` is a path to a TOML file or TOML text. `progress(stats)` is called after every
/// generation; an exception it raises (or Ctrl-C) stops the run after a checkpoint and is re-raised.
/// The generations run without the GIL, on `threads` threads (0 = all cores). The arguments are
/// checked as `tpg train` checks its own (apps/train.cpp): --threads, --seed, --generations.
std::string train(const py::object& config, const py::object& out_arg, const py::object& env,
                  const py::object& threads_arg, const py::object& progress, const py::object& seed,
                  const py::object& generations) {
  int threads = static_cast<int>(integer_arg(threads_arg, "threads", 0, 1024));
  const std::string out = path_arg(out_arg, "out", "a folder's path (str or os.PathLike)");
  if (out.empty()) throw py::value_error("out = '': expected a folder's path (str or os.PathLike)");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error(fmt::format("progress = {}; expected a callable or None", shown_typed(progress)));
  const std::int64_t seed_value = seed.is_none() ? -1 : integer_arg(seed, "seed", 0, kMaxSeed);  // -1: not given
  const std::int64_t generations_value =
      generations.is_none() ? 0 : integer_arg(generations, "generations", 1, kU32Max);  // 0: not given
  std::string config_path;                                                              // empty for TOML text
  tpg::RunConfig cfg = config_arg(config, !env.is_none(), config_path);
  // As `tpg train --out` (apps/train.cpp): the run's resolved config.toml must not replace the config read.
  if (!config_path.empty() && tpg::same_file((std::filesystem::path(out) / "config.toml").string(), config_path))
    throw py::value_error(
        fmt::format("out: '{}' holds the config file {}, which the run would replace with its "
                    "resolved config.toml; expected another folder",
                    out, config_path));
  if (seed_value >= 0) cfg.seed = static_cast<std::uint64_t>(seed_value);
  if (generations_value > 0) cfg.evo.G = static_cast<std::uint32_t>(generations_value);
  std::unique_ptr<PythonEnvRegistration> registration;
  if (!env.is_none()) {
    // Python environments are evaluated serially: one environment object, and Python code runs one
    // thread at a time under the GIL, so more evaluation threads would only wait for it.
    if (threads > 1)
      throw py::value_error(fmt::format("train: threads = {} with a Python environment: it is evaluated on one "
                                        "thread (one environment object, and the GIL runs one Python thread at a "
                                        "time); use threads=1",
                                        threads));
    threads = 1;
    if (cfg.curriculum.on())
      throw py::value_error("train: a Python environment cannot be one of a curriculum's [[tasks]]");
    // A class or factory is called once; the instance plays every episode.
    const py::object instance = environment_instance(env);
    registration = std::make_unique<PythonEnvRegistration>(instance, python_max_steps(instance));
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
      .def(
          "reset",
          [](Agent& a, const py::object& seed) {
            a.reset(static_cast<std::uint64_t>(integer_arg(seed, "seed", 0, kMaxSeed)));
          },
          py::arg("seed") = 0, "Episode start: registers zeroed, a cold memory whose writes use the stream of `seed`")
      .def("act", &Agent::act, py::arg("obs"), "One decision: numpy observation in, numpy action out")
      .def("complexity", &Agent::complexity, "Teams, learners and instructions of the reachable graph")
      .def("dot", &Agent::dot, "The graph as Graphviz text")
      .def("export_c", &Agent::export_c, py::arg("name") = "policy", py::arg("periodic_wrapper") = true,
           "The agent as standalone C99 source, as `tpg export --lang c` writes it (docs/export.md)")
      .def(
          "make_env",
          [](const Agent& a, const py::object& task) {
            const tpg::RunConfig& c = a.config();
            const std::size_t n = c.curriculum.on() ? c.curriculum.tasks.size() : 1;
            const auto t = static_cast<std::size_t>(integer_arg(task, "task", 0, static_cast<std::int64_t>(n) - 1));
            const tpg::EnvSpec& spec = c.curriculum.on() ? c.curriculum.tasks[t] : c.env;
            if (tpg::is_external_env_id(spec.id) && !tpg::is_env_id(spec.id))
              throw py::value_error("make_env: the agent was trained on the Python environment " + spec.id +
                                    "; make that environment yourself and play it with load(path, env=...)");
            return std::make_unique<Env>(spec);
          },
          py::arg("task") = 0,
          "The environment the agent was trained on, as its file records it (id, env_params, periodic inputs; "
          "task `task` of a curriculum), so `agent.act(obs)` gets the observations it expects")
      .def_property_readonly("env_id", &Agent::env_id)
      .def_property_readonly("tasks", &Agent::tasks)
      .def_property_readonly("algorithm", &Agent::algorithm)
      .def_property_readonly("action_kind", &Agent::action_kind)
      .def_property_readonly("action_space", &Agent::action_space)
      .def_property_readonly("observation_space", &Agent::observation_space);
  m.def(
      "load",
      [](const py::object& path_arg_, const py::object& env) {
        const std::string path = path_arg(path_arg_, "path", "a file's path (str or os.PathLike)");
        return std::make_unique<Agent>(path, tpg::read_file(path, tpg::kMaxJsonFileBytes), env);
      },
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
  m.def(
      "make",
      [](const py::object& id, const py::kwargs& params) {
        return std::make_unique<Env>(string_arg(id, "env_id", "a Gymnasium id string such as 'CartPole-v1'"), params);
      },
      py::arg("env_id"), "A C++ environment by Gymnasium id; keyword arguments are its env_params");
  m.def("train", &train, py::arg("config"), py::arg("out"), py::arg("env") = py::none(), py::arg("threads") = 0,
        py::arg("progress") = py::none(), py::arg("seed") = py::none(), py::arg("generations") = py::none(),
        "Trains from a TOML config (a path or TOML text) into the run folder `out`, as `tpg train`; returns the "
        "champion's path");
}
