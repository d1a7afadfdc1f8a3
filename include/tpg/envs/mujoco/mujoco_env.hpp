#pragma once
// Gymnasium's MuJoCo v4 tasks (issue 37) on Debian's libmujoco 2.2.2: InvertedPendulum-v4,
// InvertedDoublePendulum-v4, Swimmer-v4, Hopper-v4, HalfCheetah-v4, Walker2d-v4 and Ant-v4, with
// Gymnasium's observations, reward terms and default weights, termination (healthy ranges), reset
// noise drawn from numpy's Generator as Gymnasium's reset(seed=) draws it, frame skip, and TimeLimit
// 1000 (docs/mujoco.md). The models are the MJCF files of models/mujoco/, written for this project
// from the geometry of Gymnasium's assets and compiled into the library.
//
// One mjModel per task is loaded once per process and shared read-only; each environment owns its
// mjData, so environments on different threads never share state.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "tpg/envs/env.hpp"

struct mjModel_;
struct mjData_;

namespace tpg {

enum class MujocoTask : std::uint8_t {
  kInvertedPendulum,
  kInvertedDoublePendulum,
  kSwimmer,
  kHopper,
  kHalfCheetah,
  kWalker2d,
  kAnt,
};

/// A task's gym.make keyword arguments that tpg accepts as env parameters (`[env_params]`), with
/// Gymnasium's v4 defaults for the task; the names are Gymnasium's (a range is two parameters,
/// healthy_z_range -> healthy_z_min / healthy_z_max). Not every task takes every one: the
/// constructor names the ones a task accepts when given another.
struct MujocoTaskParams {
  double forward_reward_weight = 1.0;
  double ctrl_cost_weight = 0.0;
  double healthy_reward = 0.0;
  bool terminate_when_unhealthy = true;
  double reset_noise_scale = 0.0;
  double healthy_z_min = 0.0, healthy_z_max = 0.0;
  double healthy_angle_min = 0.0, healthy_angle_max = 0.0;
  double healthy_state_min = 0.0, healthy_state_max = 0.0;
};

/// What the seven tasks share; use it through the registered types below.
class MujocoEnvBase {
 public:
  MujocoEnvBase(MujocoTask task, const char* id, const std::map<std::string, double>& params);
  ~MujocoEnvBase();
  MujocoEnvBase(MujocoEnvBase&&) noexcept;
  MujocoEnvBase& operator=(MujocoEnvBase&&) noexcept;

  const EnvInfo& info() const { return info_; }
  /// Gymnasium's reset(seed=seed): mj_resetData, the task's reset noise from numpy's
  /// Generator(PCG64(seed)) (uniform on qpos, then on qvel uniform or a standard normal times the
  /// noise scale: reset_noise_scale for HalfCheetah and Ant, 0.1 for InvertedDoublePendulum),
  /// set_state (qpos, qvel, mj_forward), the observation.
  void reset(std::uint64_t seed, std::span<double> obs);
  /// Gymnasium's step(action): ctrl = action, frame_skip mj_steps, mj_rnePostConstraint, the
  /// task's reward, termination and observation. The action is used as given (tpg's output mapping
  /// has clipped it to the ctrl range; MuJoCo clamps ctrl too); the control cost sums its squares as
  /// numpy does for a float64 array. An action of another length than the actuators' throws
  /// std::invalid_argument, as Gymnasium's do_simulation raises ValueError.
  StepResult step(const Action& action, std::span<double> obs);

  /// Whether the last step ended the episode because the state left the task's healthy ranges
  /// (Hopper, Walker2d, Ant) or the pole fell (the pendulums): the agent's own failure.
  bool fallen() const { return unhealthy_; }

  /// Gymnasium's info["x_position"]: qpos[0], or Ant's torso x (renders, tools).
  double x_position() const { return forward_x(); }
  MujocoTask task() const { return task_; }
  const MujocoTaskParams& params() const { return params_; }
  /// Seconds per env step: the model's timestep times the frame skip (Gymnasium's dt).
  double dt() const;
  int frame_skip() const { return frame_skip_; }
  /// The simulation, for tests, renders and benchmarks (read it; stepping it by hand desynchronises
  /// the episode's bookkeeping).
  const mjModel_* model() const { return model_; }
  const mjData_* data() const { return data_.get(); }
  mjData_* mutable_data() { return data_.get(); }
  /// Steps the world frame_skip times with this control, without reward or observation: the bare
  /// physics an env step costs (benchmarks).
  void physics_step_only(std::span<const double> ctrl);

 protected:
  /// How far forward the robot has come: qpos[0] (Swimmer, Hopper, HalfCheetah, Walker2d) or the
  /// torso's x (Ant), the x whose change the forward reward pays for. Made public by the locomotion
  /// tasks (training's no-progress end, issue 19).
  double forward_x() const;

 private:
  struct DataDeleter {
    void operator()(mjData_* d) const;
  };
  void observe(std::span<double> obs) const;
  bool healthy() const;

  MujocoTask task_;
  EnvInfo info_;
  MujocoTaskParams params_;
  int frame_skip_ = 1;
  const mjModel_* model_ = nullptr;
  std::unique_ptr<mjData_, DataDeleter> data_;
  int torso_body_ = -1;  // Ant: the body whose x the forward reward follows
  bool unhealthy_ = false;
  std::uint32_t elapsed_ = 0;
};

/// The task for a Gymnasium id, the model file for a task (tests, tools).
const char* mujoco_model_file(MujocoTask task);

/// Gymnasium's id of a task.
constexpr const char* mujoco_task_id(MujocoTask task) {
  switch (task) {
    case MujocoTask::kInvertedPendulum: return "InvertedPendulum-v4";
    case MujocoTask::kInvertedDoublePendulum: return "InvertedDoublePendulum-v4";
    case MujocoTask::kSwimmer: return "Swimmer-v4";
    case MujocoTask::kHopper: return "Hopper-v4";
    case MujocoTask::kHalfCheetah: return "HalfCheetah-v4";
    case MujocoTask::kWalker2d: return "Walker2d-v4";
    case MujocoTask::kAnt: return "Ant-v4";
  }
  return "";
}

/// Every task, in the enum's order (tools and tests that go over all of them).
inline constexpr std::array<MujocoTask, 7> kMujocoTasks = {
    MujocoTask::kInvertedPendulum, MujocoTask::kInvertedDoublePendulum, MujocoTask::kSwimmer, MujocoTask::kHopper,
    MujocoTask::kHalfCheetah,      MujocoTask::kWalker2d,               MujocoTask::kAnt};

/// The task whose Gymnasium id is `id`, if any.
constexpr std::optional<MujocoTask> mujoco_task_of(std::string_view id) {
  for (const MujocoTask t : kMujocoTasks)
    if (id == mujoco_task_id(t)) return t;
  return std::nullopt;
}

/// The locomotion tasks move forward along x; the pendulums do not.
constexpr bool mujoco_task_moves(MujocoTask task) {
  return task != MujocoTask::kInvertedPendulum && task != MujocoTask::kInvertedDoublePendulum;
}

/// One task as an environment type (the registry and the episode runner take types): its id, the
/// TimeLimit, and for the locomotion tasks progress() (x, for the no-progress rule and progress
/// elites).
template <MujocoTask T>
class MujocoTaskEnv : public MujocoEnvBase {
 public:
  static constexpr const char* kId = mujoco_task_id(T);
  static constexpr std::uint32_t kMaxEpisodeSteps = 1000;
  explicit MujocoTaskEnv(const std::map<std::string, double>& params = {}) : MujocoEnvBase(T, kId, params) {}
  double progress() const
    requires(mujoco_task_moves(T))
  {
    return forward_x();
  }
};

using InvertedPendulum = MujocoTaskEnv<MujocoTask::kInvertedPendulum>;
using InvertedDoublePendulum = MujocoTaskEnv<MujocoTask::kInvertedDoublePendulum>;
using Swimmer = MujocoTaskEnv<MujocoTask::kSwimmer>;
using Hopper = MujocoTaskEnv<MujocoTask::kHopper>;
using HalfCheetah = MujocoTaskEnv<MujocoTask::kHalfCheetah>;
using Walker2d = MujocoTaskEnv<MujocoTask::kWalker2d>;
using Ant = MujocoTaskEnv<MujocoTask::kAnt>;

}  // namespace tpg
