// Gymnasium's MuJoCo v4 tasks (issue 37; tpg/envs/mujoco/mujoco_env.hpp, docs/mujoco.md): the
// documented invariants of each task (spaces, observation layout, reset noise, reward terms,
// termination, TimeLimit), determinism for a seed, and training that does not depend on threads.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <fstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_checks.hpp"
#include "test_util.hpp"
#include "tpg/envs/mujoco/mujoco_env.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/io/config.hpp"
#include "tpg/rng/numpy_random.hpp"

using namespace tpg;

// The locomotion tasks report progress (the no-progress rule and progress elites read it); the
// pendulums do not.
static_assert(ReportsProgress<HalfCheetah> && ReportsProgress<Hopper> && ReportsProgress<Walker2d> &&
              ReportsProgress<Swimmer> && ReportsProgress<Ant>);
static_assert(!ReportsProgress<InvertedPendulum> && !ReportsProgress<InvertedDoublePendulum>);
static_assert(std::string_view(Walker2d::kId) == "Walker2d-v4" && Ant::kMaxEpisodeSteps == 1000);
// Every id maps back to its task, and nothing else maps to one.
static_assert([] {
  for (const MujocoTask t : kMujocoTasks)
    if (mujoco_task_of(mujoco_task_id(t)) != t) return false;
  return !mujoco_task_of("Hopper-v5") && !mujoco_task_of("") && mujoco_task_of(HalfCheetah::kId) == MujocoTask::kHalfCheetah;
}());

namespace {

struct Expected {
  std::unique_ptr<Env> (*make)(const std::map<std::string, double>&);
  const char* id;
  int nq, nv, nu;
  std::size_t obs_dim;
  double ctrl_max;  // Box bounds are [-ctrl_max, ctrl_max] on every actuator
  double dt;        // timestep x frame skip
};

template <class E>
std::unique_ptr<Env> make(const std::map<std::string, double>& p) {
  return std::make_unique<EnvAdapter<E>>(p);
}

// Gymnasium's documentation of each v4 task: sizes, action bounds and dt.
const std::vector<Expected> kTasks{
    {&make<InvertedPendulum>, "InvertedPendulum-v4", 2, 2, 1, 4, 3.0, 0.04},
    {&make<InvertedDoublePendulum>, "InvertedDoublePendulum-v4", 3, 3, 1, 11, 1.0, 0.05},
    {&make<Swimmer>, "Swimmer-v4", 5, 5, 2, 8, 1.0, 0.04},
    {&make<Hopper>, "Hopper-v4", 6, 6, 3, 11, 1.0, 0.008},
    {&make<HalfCheetah>, "HalfCheetah-v4", 9, 9, 6, 17, 1.0, 0.05},
    {&make<Walker2d>, "Walker2d-v4", 9, 9, 6, 17, 1.0, 0.008},
    {&make<Ant>, "Ant-v4", 15, 14, 8, 27, 1.0, 0.05},
};

template <class E>
E& env_of(Env& e) {
  return static_cast<EnvAdapter<E>&>(e).get();
}

MujocoEnvBase& base_of(Env& e, const std::string& id) {
  if (id == "InvertedPendulum-v4") return env_of<InvertedPendulum>(e);
  if (id == "InvertedDoublePendulum-v4") return env_of<InvertedDoublePendulum>(e);
  if (id == "Swimmer-v4") return env_of<Swimmer>(e);
  if (id == "Hopper-v4") return env_of<Hopper>(e);
  if (id == "HalfCheetah-v4") return env_of<HalfCheetah>(e);
  if (id == "Walker2d-v4") return env_of<Walker2d>(e);
  return env_of<Ant>(e);
}

StepResult step_with(Env& env, const std::vector<double>& a, std::vector<double>& obs) {
  Action act;
  act.continuous = a;
  return env.step(act, obs);
}

// A deterministic pseudo-random action in the box (a fixed stream, not the env's).
std::vector<double> random_action(NumpyGenerator& g, std::size_t n, double hi) {
  std::vector<double> a(n);
  for (double& v : a) v = g.uniform(-hi, hi);
  return a;
}

}  // namespace

TEST(MujocoTasks, SpacesAndLayoutsAreGymnasiums) {
  for (const Expected& t : kTasks) {
    SCOPED_TRACE(t.id);
    const auto env = make_env(EnvSpec{t.id, {}});
    const EnvInfo& info = env->info();
    EXPECT_EQ(info.id, t.id);
    EXPECT_EQ(info.observation.dim, t.obs_dim);
    EXPECT_EQ(info.max_episode_steps, 1000u);
    ASSERT_EQ(info.action.kind, SpaceKind::kBox);
    ASSERT_EQ(info.action.dim, static_cast<std::size_t>(t.nu));
    for (std::size_t i = 0; i < info.action.dim; ++i) {
      EXPECT_EQ(info.action.low[i], -t.ctrl_max);
      EXPECT_EQ(info.action.high[i], t.ctrl_max);
    }
    for (std::size_t i = 0; i < info.observation.dim; ++i) {
      EXPECT_EQ(info.observation.low[i], -HUGE_VAL);
      EXPECT_EQ(info.observation.high[i], HUGE_VAL);
    }
    MujocoEnvBase& m = base_of(*env, t.id);
    EXPECT_EQ(m.model()->nq, t.nq);
    EXPECT_EQ(m.model()->nv, t.nv);
    EXPECT_EQ(m.model()->nu, t.nu);
    EXPECT_DOUBLE_EQ(m.dt(), t.dt);
    // Progress (the no-progress end) is the locomotion tasks'; every task reports its failures.
    EXPECT_EQ(env_reports_progress(t.id), std::string(t.id).find("Pendulum") == std::string::npos);
    EXPECT_TRUE(env_reports_falls(t.id));
  }
}

// The first observation is Gymnasium's: qpos0 plus the reset noise exactly as reset_model draws it
// (tests/data/mujoco_reset_reference.json, computed with numpy alone).
TEST(MujocoTasks, ResetObservationIsGymnasiumsNoiseOnQpos0) {
  std::ifstream in(std::string(TPG_TEST_DATA_DIR) + "/mujoco_reset_reference.json");
  ASSERT_TRUE(in);
  const nlohmann::json ref = nlohmann::json::parse(in);
  std::size_t checked = 0;
  for (const auto& [id, rows] : ref.at("tasks").items()) {
    const auto env = make_env(EnvSpec{id, {}});
    std::vector<double> obs(env->info().observation.dim);
    for (const auto& row : rows) {
      env->reset(row.at("seed").get<std::uint64_t>(), obs);
      EXPECT_EQ(obs, row.at("obs").get<std::vector<double>>()) << id << " seed " << row.at("seed");
      ++checked;
    }
  }
  EXPECT_EQ(checked, 30u);
}

TEST(MujocoTasks, EpisodesAreDeterministicForASeedOnAnyThread) {
  for (const Expected& t : kTasks) {
    SCOPED_TRACE(t.id);
    auto play = [&](std::uint64_t seed) {
      const auto env = make_env(EnvSpec{t.id, {}});
      std::vector<double> obs(t.obs_dim), trace;
      env->reset(seed, obs);
      NumpyGenerator g(99);
      for (int k = 0; k < 200; ++k) {
        const StepResult r = step_with(*env, random_action(g, static_cast<std::size_t>(t.nu), t.ctrl_max), obs);
        trace.insert(trace.end(), obs.begin(), obs.end());
        trace.push_back(r.reward);
        if (r.terminated) break;
      }
      return trace;
    };
    const std::vector<double> a = play(5);
    std::vector<double> b;
    std::thread([&] { b = play(5); }).join();
    EXPECT_EQ(a, b);
    EXPECT_NE(a, play(6));
  }
}

// Rewards from the model's own state, term by term as each <task>_v4.py computes them.
TEST(MujocoTasks, RewardTermsAreGymnasiums) {
  for (const Expected& t : kTasks) {
    SCOPED_TRACE(t.id);
    const auto env = make_env(EnvSpec{t.id, {}});
    MujocoEnvBase& m = base_of(*env, t.id);
    std::vector<double> obs(t.obs_dim);
    env->reset(0, obs);
    NumpyGenerator g(7);
    for (int k = 0; k < 50; ++k) {
      const std::vector<double> a = random_action(g, static_cast<std::size_t>(t.nu), t.ctrl_max);
      const mjData* d = m.data();
      const double x0 = t.nq == 15 ? d->xpos[3 * 1] : d->qpos[0];
      const StepResult r = step_with(*env, a, obs);
      const double x1 = t.nq == 15 ? d->xpos[3 * 1] : d->qpos[0];
      double sq = 0.0;
      for (const double v : a) sq += v * v;
      const double v = (x1 - x0) / t.dt;
      const std::string id = t.id;
      if (id == "InvertedPendulum-v4") {
        EXPECT_EQ(r.reward, 1.0);
      } else if (id == "InvertedDoublePendulum-v4") {
        const double x = d->site_xpos[0], y = d->site_xpos[2];
        const double expect = 10.0 - (0.01 * x * x + (y - 2) * (y - 2)) -
                              (1e-3 * d->qvel[1] * d->qvel[1] + 5e-3 * d->qvel[2] * d->qvel[2]);
        EXPECT_NEAR(r.reward, expect, 1e-12);
        EXPECT_EQ(r.terminated, y <= 1.0);
      } else if (id == "Swimmer-v4") {
        EXPECT_NEAR(r.reward, v - 1e-4 * sq, 1e-12);
      } else if (id == "HalfCheetah-v4") {
        EXPECT_NEAR(r.reward, v - 0.1 * sq, 1e-12);
      } else if (id == "Ant-v4") {
        EXPECT_NEAR(r.reward, v + 1.0 - 0.5 * sq, 1e-12);
      } else {
        EXPECT_NEAR(r.reward, v + 1.0 - 1e-3 * sq, 1e-12);
      }
      EXPECT_FALSE(r.truncated);
      if (r.terminated) break;
    }
  }
}

// Termination is the first step whose state leaves the healthy ranges (or the pole's), read here
// from the model's state; Swimmer and HalfCheetah never terminate.
TEST(MujocoTasks, TerminationFollowsTheHealthyRanges) {
  for (const Expected& t : kTasks) {
    SCOPED_TRACE(t.id);
    const std::string id = t.id;
    const auto env = make_env(EnvSpec{t.id, {}});
    MujocoEnvBase& m = base_of(*env, t.id);
    std::vector<double> obs(t.obs_dim);
    env->reset(1, obs);
    // Full torque on every actuator throws the robots over and the poles down.
    const std::vector<double> a(static_cast<std::size_t>(t.nu), t.ctrl_max);
    int ended = -1;
    for (int k = 0; k < 1000 && ended < 0; ++k) {
      const StepResult r = step_with(*env, a, obs);
      const mjData* d = m.data();
      bool unhealthy = false;
      if (id == "InvertedPendulum-v4") unhealthy = std::fabs(d->qpos[1]) > 0.2;
      if (id == "InvertedDoublePendulum-v4") unhealthy = d->site_xpos[2] <= 1.0;
      if (id == "Hopper-v4") {
        unhealthy = !(d->qpos[1] > 0.7 && std::fabs(d->qpos[2]) < 0.2);
        for (int i = 2; i < 12; ++i) unhealthy = unhealthy || !(std::fabs(i < 6 ? d->qpos[i] : d->qvel[i - 6]) < 100);
      }
      if (id == "Walker2d-v4") unhealthy = !(d->qpos[1] > 0.8 && d->qpos[1] < 2.0 && std::fabs(d->qpos[2]) < 1.0);
      if (id == "Ant-v4") unhealthy = !(d->qpos[2] >= 0.2 && d->qpos[2] <= 1.0);
      EXPECT_EQ(r.terminated, unhealthy) << "step " << k;
      EXPECT_EQ(m.fallen(), unhealthy);
      if (r.terminated) ended = k;
    }
    if (id == "Swimmer-v4" || id == "HalfCheetah-v4") {
      EXPECT_LT(ended, 0);
    }
    if (id != "Swimmer-v4" && id != "HalfCheetah-v4" && id != "Ant-v4") {
      EXPECT_GE(ended, 0) << "full torque ends it";
    }
  }
  // Ant's healthy_z_range as a parameter: a ceiling below its start ends the first step.
  Ant ant({{"healthy_z_max", 0.5}});
  std::vector<double> obs(27);
  ant.reset(0, obs);
  Action act;
  const std::vector<double> zero(8, 0.0);
  act.continuous = zero;
  EXPECT_TRUE(ant.step(act, obs).terminated);
  EXPECT_TRUE(ant.fallen());
  // terminate_when_unhealthy = 0: the episode goes on and the healthy reward is paid only when healthy.
  Ant going_on({{"healthy_z_max", 0.5}, {"terminate_when_unhealthy", 0.0}});
  going_on.reset(0, obs);
  const double x0 = going_on.data()->xpos[3];
  const StepResult r = going_on.step(act, obs);
  EXPECT_FALSE(r.terminated);
  EXPECT_FALSE(going_on.fallen());
  EXPECT_EQ(r.reward, (going_on.data()->xpos[3] - x0) / 0.05);  // forward reward only
}

TEST(MujocoTasks, TimeLimitTruncatesAtStep1000) {
  const auto env = make_env(EnvSpec{"Swimmer-v4", {}});
  std::vector<double> obs(8);
  env->reset(3, obs);
  const std::vector<double> a{0.5, -0.5};
  for (int k = 1; k <= 1000; ++k) {
    const StepResult r = step_with(*env, a, obs);
    ASSERT_FALSE(r.terminated);
    ASSERT_EQ(r.truncated, k == 1000) << "step " << k;
  }
  env->reset(3, obs);
  EXPECT_FALSE(step_with(*env, a, obs).truncated);
}

TEST(MujocoTasks, BadParametersAreNamed) {
  auto message = [](const std::string& id, const std::map<std::string, double>& p) -> std::string {
    try {
      make_env(EnvSpec{id, p});
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("Hopper-v4", {{"ctrl_cost", 1.0}}).find("Hopper-v4: unknown parameter 'ctrl_cost'; accepted"),
            std::string::npos);
  EXPECT_NE(message("InvertedPendulum-v4", {{"reset_noise_scale", 1.0}}).find("accepted parameters: none"),
            std::string::npos);
  EXPECT_NE(message("Ant-v4", {{"terminate_when_unhealthy", 2.0}}).find("'terminate_when_unhealthy' is 0 or 1"),
            std::string::npos);
  EXPECT_NE(message("HalfCheetah-v4", {{"reset_noise_scale", -1.0}}).find("'reset_noise_scale' is >= 0"),
            std::string::npos);
  EXPECT_NE(message("Hopper-v4", {{"ctrl_cost_weight", HUGE_VAL}}).find("'ctrl_cost_weight' is a finite number"),
            std::string::npos);
  EXPECT_NE(message("Walker2d-v4", {{"healthy_z_min", std::nan("")}}).find("'healthy_z_min' is a number or +-inf"),
            std::string::npos);
  // An infinite bound switches a check off, as in Gymnasium: Hopper's state range (-inf, inf).
  EXPECT_EQ(message("Hopper-v4", {{"healthy_state_min", -HUGE_VAL}, {"healthy_state_max", HUGE_VAL}}), "");
  // An action of the wrong length is refused (Gymnasium's do_simulation raises ValueError).
  {
    const auto env = make_env(EnvSpec{"HalfCheetah-v4", {}});
    std::vector<double> o(17);
    env->reset(0, o);
    EXPECT_THROW(step_with(*env, std::vector<double>(5, 0.0), o), std::invalid_argument);
    EXPECT_THROW(step_with(*env, std::vector<double>(7, 0.0), o), std::invalid_argument);
  }
  // A zero reset noise starts every episode at qpos0 (Hopper stands at rootz 1.25).
  Hopper h({{"reset_noise_scale", 0.0}});
  std::vector<double> obs(11);
  h.reset(17, obs);
  EXPECT_EQ(obs[0], 1.25);
  for (std::size_t i = 1; i < obs.size(); ++i) EXPECT_EQ(obs[i], 0.0);
}

TEST(MujocoTasks, TrainingIsThreadIndependentAndResumesByteIdentically) {
  RunConfig cfg = parse_config(R"(
algorithm = "tpg"
action = "program"
env = "Hopper-v4"
frames = 100
seed = 4
N = 12
G = 4
e = 2
prog_maxInit = 16
actProg_maxInit = 16
checkpoint_every = 2
)",
                               "hopper.toml");
  test::expect_thread_and_resume_identical(cfg, "mujoco_train");
}
