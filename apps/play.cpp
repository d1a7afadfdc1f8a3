// `tpg play`: built-in policies and champions on an environment, with BipedalWalker and ViZDoom rendering.
#include "play.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <filesystem>
#include <memory>

#include "cli_common.hpp"
#include "tpg/envs/bipedal/bipedal_walker.hpp"
#include "tpg/envs/bipedal/heuristic.hpp"
#include "tpg/envs/periodic_inputs.hpp"
#include "tpg/envs/vizdoom/renderer.hpp"
#include "tpg/envs/vizdoom/scripted_policies.hpp"
#include "tpg/envs/vizdoom/vizdoom_env.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/output_mapping.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/io/files.hpp"
#include "tpg/envs/bipedal/bipedal_gait.hpp"
#include "tpg/render/bipedal_render.hpp"
#include "tpg/render/mujoco_render.hpp"
#include "tpg/render/vizdoom_render.hpp"
#include "tpg/rng/streams.hpp"

namespace tpg_app {
namespace {

// `tpg play ENV --policy CHAMPION`: a single-task champion must have been trained on ENV; a curriculum
// champion plays its first task on ENV (the others are `tpg eval`'s).
void narrow_to_env(tpg::AgentFile& f, const std::string& env_id, const std::string& policy) {
  if (!f.config.curriculum.on()) {
    if (f.config.env.id != env_id)
      throw std::invalid_argument(fmt::format("{} was trained on {}, not {}", policy, f.config.env.id, env_id));
    return;
  }
  std::string ids;
  for (const tpg::EnvSpec& t : f.config.curriculum.tasks) {
    if (t.id == env_id) {
      f.config.env = t;
      f.config.curriculum = {};
      return;
    }
    ids += (ids.empty() ? "" : ", ") + t.id;
  }
  throw std::invalid_argument(fmt::format("{} was trained on the tasks {}, not {}", policy, ids, env_id));
}

// Plays episodes of `env_id` with a built-in policy: `act(obs, action, step)` fills the action for
// the observation of the previous step (step 0: the reset observation).
template <class Policy>
int play_builtin(const tpg::EnvSpec& spec, std::uint32_t episodes, std::uint64_t seed, bool json,
                 Policy&& make_policy) {
  auto env = tpg::make_env(spec);
  const tpg::EnvInfo& info = env->info();
  std::vector<double> obs(info.observation.dim), act(info.action.dim);
  std::vector<double> returns;
  std::vector<std::uint32_t> lengths;
  // On a walker, the gait of each episode from its actions replayed (bipedal_gait.hpp).
  const bool gait = tpg::has_bipedal_gait(spec.id);
  std::vector<tpg::BipedalGait> gaits;
  std::vector<double> actions;
  for (std::uint32_t k = 0; k < episodes; ++k) {
    auto policy = make_policy(seed + k);
    env->reset(seed + k, obs);
    actions.clear();
    double ret = 0;
    std::uint32_t len = 0;
    for (;;) {
      const tpg::Action a = policy(info, obs, act, len);
      if (gait) actions.insert(actions.end(), a.continuous.begin(), a.continuous.end());
      const tpg::StepResult s = env->step(a, obs);
      ret += s.reward;
      ++len;
      if (s.terminated || s.truncated) break;
    }
    returns.push_back(ret);
    lengths.push_back(len);
    if (gait) gaits.push_back(tpg::bipedal_gait(spec, seed + k, actions));
  }
  print_summary(returns, lengths, json, gaits);
  return 0;
}

// The strip's caption: the return and the gait figures (bipedal_gait.hpp).
std::vector<std::string> strip_caption(double episode_return, const tpg::BipedalGait& g) {
  return {fmt::format("return {:.1f} in {} steps{}; {:.1f} m; hull {:.2f} above the terrain, |angle| {:.2f} rad",
                      episode_return, g.steps, g.fell ? ", fell" : "", g.distance, g.hull_height, g.hull_angle),
          fmt::format("shins within {:.0f} deg of horizontal {:.0f} % / {:.0f} % of steps, on the ground {:.0f} % / {:.0f} %",
                      tpg::kShinFlatDegrees, 100 * g.shin_flat[0], 100 * g.shin_flat[1], 100 * g.shin_ground[0],
                      100 * g.shin_ground[1])};
}

// play_builtin's loop on a BipedalWalker stepped directly, drawing every frame (after reset and after
// each step) into `dir` (one episode) or dir/episode_<seed>/ (several): frame PNGs, strip.png,
// episode.gif.
template <class Policy>
int play_rendered(const tpg::EnvSpec& spec, std::uint32_t episodes, std::uint64_t seed, bool json,
                  const std::string& dir, Policy&& make_policy) {
  const std::string& env_id = spec.id;
  const bool hardcore = env_id == tpg::BipedalWalkerHardcore::kId;
  if (!hardcore && env_id != tpg::BipedalWalker::kId)
    throw std::invalid_argument("--render draws BipedalWalker-v3 and BipedalWalkerHardcore-v3 only, not " + env_id);
  tpg::BipedalWalkerBase env(
      hardcore ? tpg::BipedalWalkerHardcore::kId : tpg::BipedalWalker::kId, hardcore,
      hardcore ? tpg::BipedalWalkerHardcore::kMaxEpisodeSteps : tpg::BipedalWalker::kMaxEpisodeSteps, spec.params);
  const tpg::EnvInfo& info = env.info();
  const std::uint32_t cap = info.max_episode_steps;
  std::vector<double> obs(info.observation.dim), act(info.action.dim);
  std::vector<double> returns;
  std::vector<std::uint32_t> lengths;
  std::vector<tpg::BipedalGait> gaits;
  for (std::uint32_t k = 0; k < episodes; ++k) {
    auto policy = make_policy(seed + k);
    env.reset(seed + k, obs);
    const std::string ep_dir =
        episodes == 1 ? dir : (std::filesystem::path(dir) / fmt::format("episode_{}", seed + k)).string();
    tpg::BipedalEpisodeRecorder rec(ep_dir, env);
    tpg::BipedalGaitMeter gait;
    tpg::BipedalScene scene = env.scene();
    rec.record(scene);
    gait.reset(env, scene.ground_contact);
    double ret = 0;
    std::uint32_t len = 0;
    while (len < cap) {
      const tpg::Action a = policy(info, obs, act, len);
      const tpg::StepResult s = env.step(a, obs);
      ret += s.reward;
      ++len;
      scene = env.scene();
      rec.record(scene);
      gait.step(env, scene.ground_contact);
      if (s.terminated || s.truncated) break;
    }
    rec.set_caption(strip_caption(ret, gait.result()));
    rec.finish();
    fmt::print(stderr, "rendered {} frames into {}\n", rec.frames(), ep_dir);
    returns.push_back(ret);
    lengths.push_back(len);
    gaits.push_back(gait.result());
  }
  print_summary(returns, lengths, json, gaits);
  return 0;
}

// The walker under any observation wrapper, for the renderer.
template <class E>
const tpg::BipedalWalkerBase& walker_of(const E& env) {
  if constexpr (requires { env.inner(); })
    return walker_of(env.inner());
  else
    return env;
}

// Draws a BipedalWalker episode (after reset and after every step) into `dir`, and measures its gait
// for the strip's caption.
class BipedalFrames {
 public:
  explicit BipedalFrames(std::string dir) : dir_(std::move(dir)) {}
  template <class E>
  void operator()(const E& env) {
    const tpg::BipedalWalkerBase& w = walker_of(env);
    const tpg::BipedalScene scene = w.scene();
    if (!rec_) {
      rec_ = std::make_unique<tpg::BipedalEpisodeRecorder>(dir_, w);
      gait_.reset(w, scene.ground_contact);
    } else {
      gait_.step(w, scene.ground_contact);
    }
    rec_->record(scene);
  }
  tpg::BipedalGait gait() const { return gait_.result(); }
  void finish(double episode_return) {
    rec_->set_caption(strip_caption(episode_return, gait_.result()));
    rec_->finish();
    fmt::print(stderr, "rendered {} frames into {}\n", rec_->frames(), dir_);
  }

 private:
  std::string dir_;
  std::unique_ptr<tpg::BipedalEpisodeRecorder> rec_;
  tpg::BipedalGaitMeter gait_;
};

// A champion's episodes, played by run_episode itself (so the rendered episode is the one `tpg eval`
// scores, prefix conventions and frame cap included) with a step hook drawing every frame:
// `make_frames(episode_seed)` gives the hook of one episode (operator()(const E&), finish()).
template <class E, class MakeFrames>
int render_champion(E env, const tpg::AgentFile& f, std::uint32_t episodes, std::uint64_t seed, bool json,
                    MakeFrames&& make_frames, bool quiet = false) {
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  tpg::ExecutionContext ctx;
  std::vector<double> obs(env.info().observation.dim);
  std::vector<double> returns;
  std::vector<std::uint32_t> lengths;
  std::vector<tpg::BipedalGait> gaits;
  for (std::uint32_t k = 0; k < episodes; ++k) {
    tpg::EvalJob job;
    job.env = f.config.env;
    job.seed = seed + k;
    job.max_steps = f.config.frames;
    auto frames = make_frames(seed + k);
    tpg::NullTracer tracer;
    const tpg::EvalResult r = tpg::run_episode(env, p, ctx, obs, job, tracer, std::ref(frames));
    frames.finish(r.episode_return);
    returns.push_back(r.episode_return);
    lengths.push_back(r.length);
    if constexpr (requires { frames.gait(); }) gaits.push_back(frames.gait());
  }
  if (!quiet) print_summary(returns, lengths, json, gaits);
  return 0;
}

/// The folder of one episode: `dir` itself for a single episode, dir/episode_<seed>/ for several.
std::string episode_dir(const std::string& dir, std::uint32_t episodes, std::uint64_t episode_seed) {
  return episodes == 1 || dir.empty() ? dir
                                      : (std::filesystem::path(dir) / fmt::format("episode_{}", episode_seed)).string();
}

template <class Walker>
int render_champion_on(const tpg::AgentFile& f, std::uint32_t episodes, std::uint64_t seed, bool json,
                       const std::string& dir, bool quiet = false) {
  const tpg::EnvSpec& spec = f.config.env;
  auto frames = [&](std::uint64_t episode_seed) { return BipedalFrames(episode_dir(dir, episodes, episode_seed)); };
  if (spec.periodic_inputs != tpg::PeriodicInputs::kNone)
    return render_champion(tpg::WithPeriodicInputs<Walker>(spec.periodic_inputs, spec.params), f, episodes, seed, json,
                           frames, quiet);
  return render_champion(Walker(spec.params), f, episodes, seed, json, frames, quiet);
}

// Draws a MuJoCo episode (after reset and after every step) into `dir`: episode.gif and strip.png.
class MujocoFrames {
 public:
  explicit MujocoFrames(std::string dir) : dir_(std::move(dir)) {}
  void operator()(const tpg::MujocoEnvBase& env) {
    if (!rec_) rec_ = std::make_unique<tpg::MujocoEpisodeRecorder>(dir_, env);
    rec_->record(env);
    x_ = env.x_position();
  }
  void finish(double episode_return) {
    if (!rec_) return;
    rec_->set_caption({fmt::format("return {:.1f}", episode_return), fmt::format("{} steps, x {:.2f} m",
                                                                                 rec_->frames() - 1, x_)});
    const std::uint32_t n = rec_->finish();
    fmt::print(stderr, "rendered {} frames into {} (episode.gif, strip.png)\n", n, dir_);
  }

 private:
  std::string dir_;
  std::unique_ptr<tpg::MujocoEpisodeRecorder> rec_;
  double x_ = 0.0;
};

bool is_mujoco(const std::string& env_id) { return tpg::mujoco_task_of(env_id).has_value(); }

// A champion trained on a MuJoCo task, rendered as render_champion does for the walker.
int render_mujoco_champion(const tpg::AgentFile& f, std::uint32_t episodes, std::uint64_t seed, bool json,
                           const std::string& dir, bool quiet = false) {
  if (f.config.env.periodic_inputs != tpg::PeriodicInputs::kNone)
    throw std::invalid_argument("--render of a MuJoCo champion with periodic inputs is not supported");
  const std::optional<tpg::MujocoTask> t = tpg::mujoco_task_of(f.config.env.id);
  if (!t) throw std::invalid_argument("not a MuJoCo task: " + f.config.env.id);
  // Rendered through the tasks' common base, whose episodes are the task's own (progress() aside,
  // which rendering does not read).
  return render_champion(tpg::MujocoEnvBase(*t, tpg::mujoco_task_id(*t), f.config.env.params), f, episodes, seed, json,
                         [&](std::uint64_t episode_seed) {
                           return MujocoFrames(episode_dir(dir, episodes, episode_seed));
                         }, quiet);
}

bool is_vizdoom(const std::string& env_id) { return env_id.rfind("Vizdoom", 0) == 0 && tpg::is_env_id(env_id); }

tpg::vizdoom::Scenario vizdoom_scenario(const std::string& env_id) {
  for (const tpg::vizdoom::ScenarioConfig& c : tpg::vizdoom::kScenarioConfigs)
    if (c.id == env_id) return c.scenario;
  throw std::invalid_argument("not a ViZDoom scenario: " + env_id);
}

// Draws a ViZDoom episode frame by frame (after reset and after every step) when `dir` is set.
class VizdoomFrames {
 public:
  VizdoomFrames(const std::string& dir, std::uint32_t episodes, std::uint64_t episode_seed, std::uint32_t frame_skip)
      : dir_(episode_dir(dir, episodes, episode_seed)), frame_skip_(frame_skip) {}
  void operator()(const tpg::VizdoomEnv& env) {
    if (dir_.empty()) return;
    const tpg::vizdoom::DoomRenderer& r = env.renderer();
    if (!rec_) {
      tpg::VizdoomRenderOptions opt;
      opt.fps = 35.0 / frame_skip_;
      opt.scale = r.width() >= 320 ? 1 : 2;
      rec_ = std::make_unique<tpg::VizdoomEpisodeRecorder>(dir_, r.width(), r.height(), opt);
      rgb_.resize(static_cast<std::size_t>(r.width()) * r.height() * 3);
    }
    r.rgb(rgb_.data());
    rec_->record(rgb_.data());
  }
  void finish(double /*episode_return*/ = 0.0) {
    if (!rec_) return;
    rec_->finish();
    fmt::print(stderr, "rendered {} frames into {}\n", rec_->frames(), dir_);
  }

 private:
  std::string dir_;
  std::uint32_t frame_skip_;
  std::unique_ptr<tpg::VizdoomEpisodeRecorder> rec_;
  std::vector<std::uint8_t> rgb_;
};

// `hold:B1+B2...`: the mask of the named buttons (vizdoom::kButtonNames), held at every decision, as
// the real-ViZDoom reference's held-button policies (docs/fidelity.md); 0 for any other policy.
std::uint32_t held_buttons(const std::string& policy) {
  if (policy.rfind("hold:", 0) != 0) return 0;
  std::uint32_t mask = 0;
  std::size_t p = 5;
  while (p <= policy.size()) {
    const std::size_t q = std::min(policy.find('+', p), policy.size());
    const std::string name = policy.substr(p, q - p);
    std::size_t i = 0;
    while (i < tpg::vizdoom::kButtonCount && tpg::vizdoom::kButtonNames[i] != name) ++i;
    if (i == tpg::vizdoom::kButtonCount) {
      std::string names;
      for (std::string_view n : tpg::vizdoom::kButtonNames) names += (names.empty() ? "" : ", ") + std::string(n);
      throw std::invalid_argument("--policy " + policy + ": '" + name + "' is not a button; expected " + names);
    }
    mask |= 1u << i;
    p = q + 1;
  }
  return mask;
}

// A ViZDoom scenario with a built-in policy: idle (no button), random (each of the task's buttons
// pressed with probability 1/2 per step, from the stream (seed, kEnvAction)), random-atomic (TPGd's
// random baseline: one of the environment's atomic actions, uniformly, mapped as TPGd's are; with
// atomic_actions = "combinations" random's distribution, with "buttons" no-op or one button), scripted
// (tpg/envs/vizdoom/scripted_policies.hpp). The summary adds the kill count and the final health.
int play_vizdoom(const tpg::EnvSpec& spec, const std::string& policy, std::uint32_t episodes, std::uint64_t seed,
                 bool json, const std::string& dir) {
  const std::string& env_id = spec.id;
  const std::uint32_t hold = held_buttons(policy);
  if (policy != "idle" && policy != "random" && policy != "random-atomic" && policy != "scripted" &&
      policy.rfind("hold:", 0) != 0)
    throw std::invalid_argument("--policy for " + env_id +
                                " is idle, random, random-atomic, scripted, hold:BUTTON[+BUTTON...] or a CHAMPION "
                                "file, not '" +
                                policy + "'");
  tpg::VizdoomEnv env(vizdoom_scenario(env_id), spec.params);
  const tpg::vizdoom::ScriptedPolicy scripted(env.scenario(), env.frame_skip());
  tpg::OutputMapping atomic(env.info().action, env.config().buttons);
  std::vector<double> obs(env.info().observation.dim);
  std::vector<double> returns;
  std::vector<std::uint32_t> lengths;
  for (std::uint32_t k = 0; k < episodes; ++k) {
    tpg::Rng rng = tpg::make_stream(seed + k, tpg::Purpose::kEnvAction, 0, 0);
    VizdoomFrames frames(dir, episodes, seed + k, env.frame_skip());
    env.reset(seed + k, obs);
    frames(env);
    double ret = 0;
    std::uint32_t len = 0;
    while (len < env.info().max_episode_steps) {
      tpg::Action a;
      if (policy == "random")
        a.buttons = rng.next_uint64() & env.config().buttons;
      else if (policy == "random-atomic")
        a.buttons = atomic
                        .map(tpg::Decision{0, nullptr,
                                           static_cast<std::int64_t>(rng.index(static_cast<std::size_t>(env.info().action.n)))})
                        .buttons;
      else if (policy == "scripted")
        a.buttons = scripted(env.game());
      else
        a.buttons = hold;  // idle: none
      const tpg::StepResult s = env.step(a, obs);
      frames(env);
      ret += s.reward;
      ++len;
      if (s.terminated || s.truncated) break;
    }
    frames.finish();
    returns.push_back(ret);
    lengths.push_back(len);
  }
  print_summary(returns, lengths, json);
  return 0;
}

// A champion trained on a ViZDoom scenario, rendered as render_champion does for the walker.
int render_vizdoom_champion(const tpg::AgentFile& f, std::uint32_t episodes, std::uint64_t seed, bool json,
                            const std::string& dir, bool quiet = false) {
  if (f.config.env.periodic_inputs != tpg::PeriodicInputs::kNone)
    throw std::invalid_argument("--render of a ViZDoom champion with periodic inputs is not supported");
  tpg::VizdoomEnv env(vizdoom_scenario(f.config.env.id), f.config.env.params);
  const std::uint32_t frame_skip = env.frame_skip();
  return render_champion(std::move(env), f, episodes, seed, json, [&](std::uint64_t episode_seed) {
    return VizdoomFrames(dir, episodes, episode_seed, frame_skip);
  }, quiet);
}

// Uniform random actions from the stream (seed, kEnvAction) of each episode's seed.
auto random_policy(std::uint64_t episode_seed) {
  return [rng = tpg::make_stream(episode_seed, tpg::Purpose::kEnvAction, 0, 0)](
             const tpg::EnvInfo& info, const std::vector<double>&, std::vector<double>& act, std::uint32_t) mutable {
    tpg::Action a;
    switch (info.action.kind) {
      case tpg::SpaceKind::kBox:
        for (std::size_t i = 0; i < info.action.dim; ++i) act[i] = rng.uniform(info.action.low[i], info.action.high[i]);
        a.continuous = act;
        break;
      case tpg::SpaceKind::kDiscrete:
        a.discrete = rng.integers(0, info.action.n);
        break;
      case tpg::SpaceKind::kMultiButton:
        a.buttons = rng.next_uint64() & ((1ull << info.action.dim) - 1);
        break;
    }
    return a;
  };
}

// Gymnasium's bundled BipedalWalker heuristic, driven as its demo loop does: zero action on the
// first step, then the heuristic of the previous step's observation (bipedal-walker.md section 9).
auto heuristic_policy(std::uint64_t) {
  return [h = tpg::BipedalHeuristic{}](const tpg::EnvInfo&, const std::vector<double>& obs, std::vector<double>& act,
                                       std::uint32_t step) mutable {
    if (step == 0) {
      std::fill(act.begin(), act.end(), 0.0);
    } else {
      const std::array<double, 4> a = h(obs);
      std::copy(a.begin(), a.end(), act.begin());
    }
    tpg::Action out;
    out.continuous = act;
    return out;
  };
}

}  // namespace

CLI::App* add_play_subcommand(CLI::App& app, PlayArgs& a) {
  auto* play = app.add_subcommand("play", "Play an environment with a built-in policy or a champion");
  play->add_option("env", a.env_id, "Gymnasium id, e.g. CartPole-v1")->required();
  play->add_option("--policy", a.policy,
                   "random | heuristic (BipedalWalker) | idle, random-atomic, scripted, hold:BUTTON[+BUTTON...] (Vizdoom*) | "
                   "CHAMPION file");
  play->add_option("--episodes", a.episodes, "Number of episodes")->check(integer_in(1, kU32Max))->capture_default_str();
  play->add_option("--seed", a.seed, "First Gymnasium seed")->check(integer_in(0, kMaxSeed))->capture_default_str();
  play->add_flag("--json", a.json, "JSON output");
  play->add_option("--env-param", a.env_params,
                   "KEY=VALUE: an env parameter (a champion's recorded one is overridden), e.g. physics=2.4.1");
  play->add_option("--render", a.render_dir,
                   "BipedalWalker and Vizdoom*: write frame PNGs, strip.png or sheet.png, and episode.gif into DIR; "
                   "the MuJoCo tasks (a CHAMPION's episodes): strip.png and episode.gif "
                   "(DIR/episode_<seed>/ for several episodes)")
      ->check(output_path());
  return play;
}

bool render_agent_episode(const tpg::AgentFile& f, std::uint64_t seed, const std::string& dir) {
  const std::string& id = f.config.env.id;
  if (is_vizdoom(id)) {
    if (f.config.env.periodic_inputs != tpg::PeriodicInputs::kNone) return false;
    render_vizdoom_champion(f, 1, seed, false, dir, true);
    return true;
  }
  if (is_mujoco(id)) {
    if (f.config.env.periodic_inputs != tpg::PeriodicInputs::kNone) return false;
    render_mujoco_champion(f, 1, seed, false, dir, true);
    return true;
  }
  if (id == tpg::BipedalWalker::kId) return render_champion_on<tpg::BipedalWalker>(f, 1, seed, false, dir, true), true;
  if (id == tpg::BipedalWalkerHardcore::kId)
    return render_champion_on<tpg::BipedalWalkerHardcore>(f, 1, seed, false, dir, true), true;
  return false;
}

int cmd_play(const PlayArgs& args) {
  const std::string& env_id = args.env_id;
  const std::string& policy = args.policy;
  const std::string& render_dir = args.render_dir;
  const std::uint32_t episodes = args.episodes;
  const std::uint64_t seed = args.seed;
  const bool json = args.json;
  const bool render = !render_dir.empty();
  if (render && same_file(render_dir, policy))
    throw std::invalid_argument(
        fmt::format("--render: '{}' is the --policy file ({}); expected a folder for the "
                    "frames",
                    render_dir, policy));
  if (!tpg::is_env_id(env_id)) tpg::make_env(tpg::EnvSpec{env_id, {}});  // throws: known ids, did-you-mean
  tpg::EnvSpec builtin_spec{env_id, {}};
  const bool vizdoom_builtin =
      is_vizdoom(env_id) &&
      (policy == "idle" || policy == "random-atomic" || policy == "scripted" || policy.rfind("hold:", 0) == 0);
  if (policy == "random" || policy == "heuristic" || vizdoom_builtin)
    apply_env_params(builtin_spec, args.env_params, env_id);
  if (is_vizdoom(env_id)) {
    if (policy == "idle" || policy == "random" || policy == "random-atomic" || policy == "scripted" ||
        policy.rfind("hold:", 0) == 0)
      return play_vizdoom(builtin_spec, policy, episodes, seed, json, render_dir);
    if (!std::filesystem::exists(policy))
      throw std::invalid_argument("--policy for " + env_id +
                                  " is idle, random, scripted or a CHAMPION file; there is no file '" + policy + "'");
    tpg::AgentFile f = tpg::read_agent_file(policy);
    narrow_to_env(f, env_id, policy);
    apply_env_params(f.config.env, args.env_params, policy);
    return render ? render_vizdoom_champion(f, episodes, seed, json, render_dir) : play_agent(f, episodes, seed, json);
  }
  if (render && is_mujoco(env_id) && (policy == "random" || policy == "heuristic"))
    throw std::invalid_argument("--render of " + env_id + " draws a CHAMPION file's episodes, not --policy " + policy);
  if (render && env_id != tpg::BipedalWalker::kId && env_id != tpg::BipedalWalkerHardcore::kId && !is_mujoco(env_id))
    throw std::invalid_argument("--render draws BipedalWalker-v3, BipedalWalkerHardcore-v3, Vizdoom* and the MuJoCo "
                                "tasks, not " + env_id);
  if (policy == "random")
    return render ? play_rendered(builtin_spec, episodes, seed, json, render_dir, random_policy)
                  : play_builtin(builtin_spec, episodes, seed, json, random_policy);
  if (policy == "heuristic") {
    if (env_id.rfind("BipedalWalker", 0) != 0)
      throw std::invalid_argument("--policy heuristic is BipedalWalker's bundled controller; " + env_id + " has none");
    return render ? play_rendered(builtin_spec, episodes, seed, json, render_dir, heuristic_policy)
                  : play_builtin(builtin_spec, episodes, seed, json, heuristic_policy);
  }
  if (!std::filesystem::exists(policy)) {
    const bool walker = env_id.rfind("BipedalWalker", 0) == 0;
    throw std::invalid_argument(fmt::format("--policy for {} is {} or a CHAMPION file; there is no file '{}'", env_id,
                                            walker ? "random, heuristic" : "random", policy));
  }
  tpg::AgentFile f = tpg::read_agent_file(policy);
  narrow_to_env(f, env_id, policy);
  apply_env_params(f.config.env, args.env_params, policy);
  if (render && is_mujoco(env_id)) return render_mujoco_champion(f, episodes, seed, json, render_dir);
  if (render)
    return env_id == tpg::BipedalWalker::kId
               ? render_champion_on<tpg::BipedalWalker>(f, episodes, seed, json, render_dir)
               : render_champion_on<tpg::BipedalWalkerHardcore>(f, episodes, seed, json, render_dir);
  return play_agent(f, episodes, seed, json);
}

}  // namespace tpg_app
