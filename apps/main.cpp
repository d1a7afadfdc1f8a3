// The `tpg` command: train, eval, play, inspect, analyze (apps/analyze.cpp), generalize (apps/generalize.cpp).
#include <fmt/format.h>
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <atomic>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "tpg/envs/bipedal/heuristic.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/graph/complexity.hpp"
#include "tpg/io/files.hpp"
#include "tpg/render/bipedal_render.hpp"
#include "tpg/render/vizdoom_render.hpp"
#include "tpg/envs/vizdoom/renderer.hpp"
#include "tpg/envs/vizdoom/scripted_policies.hpp"
#include "tpg/envs/vizdoom/vizdoom_env.hpp"
#include "tpg/version.hpp"
#include "tpg/graph/dot.hpp"

#include "analyze.hpp"
#include "generalize.hpp"
#include "bipedal_fidelity.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  if (g_stop.exchange(true)) std::_Exit(130);  // a second signal exits at once
}

// A decimal integer in [lo, hi], checked before CLI11 converts it: CLI11 reads "-1" into an unsigned
// option as 2^64 - 1, and a seed above 2^63 - 1 would be written into config.toml, which TOML (int64)
// cannot read back.
CLI::Validator integer_in(std::uint64_t lo, std::uint64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        std::uint64_t v = 0;
        const auto [p, err] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || err != std::errc{} || p != s.data() + s.size() || v < lo || v > hi)
          return fmt::format("'{}' is not an integer in [{}, {}]", s, lo, hi);
        return "";
      },
      fmt::format("INT in [{}, {}]", lo, hi));
}

constexpr std::uint64_t kMaxSeed = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
constexpr std::uint64_t kU32Max = std::numeric_limits<std::uint32_t>::max();

std::string hms(double s) {
  const long t = static_cast<long>(s + 0.5);
  return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}

// An environment as a user reads it: "Pendulum-v1 (g=2)".
std::string env_text(const tpg::EnvSpec& e) {
  std::string params;
  for (const auto& [k, v] : e.params) params += fmt::format("{}{}={}", params.empty() ? "" : ", ", k, tpg::env_param_text(k, v));
  return params.empty() ? e.id : fmt::format("{} ({})", e.id, params);
}

int cmd_train(const std::string& config_path, const std::string& resume_dir, std::string out, int threads,
              std::optional<std::uint64_t> seed, std::optional<std::uint32_t> generations) {
  std::unique_ptr<tpg::Trainer> trainer;
  if (!resume_dir.empty()) {
    trainer = tpg::Trainer::resume(resume_dir, threads);
    // Extending a resumed run changes only the stopping point, never the results so far.
    if (generations && *generations < trainer->generation())
      throw std::invalid_argument(fmt::format("--generations {} is below the checkpoint's generation {} in {}; expected "
                                              "at least {}",
                                              *generations, trainer->generation(), resume_dir, trainer->generation()));
    if (generations) trainer->set_total_generations(*generations);
  } else {
    tpg::RunConfig cfg = tpg::load_config(config_path);
    if (seed) cfg.seed = *seed;
    if (generations) cfg.evo.G = *generations;
    if (out.empty())
      out = "runs/" + std::filesystem::path(config_path).stem().string() + "-s" + std::to_string(cfg.seed);
    trainer = std::make_unique<tpg::Trainer>(cfg, out, threads);
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool tty = ::isatty(fileno(stderr));
  const auto start = std::chrono::steady_clock::now();
  const std::uint32_t first = trainer->generation(), total = trainer->config().evo.G;
  const tpg::CurriculumConfig& cur = trainer->config().curriculum;
  std::string on = trainer->config().env.id;
  if (cur.on()) {
    on = fmt::format("a curriculum of {} tasks (tau {}, R {}):", cur.tasks.size(), cur.tau, cur.R);
    for (std::size_t i = 0; i < cur.tasks.size(); ++i) on += fmt::format(" [{}] {}", i, env_text(cur.tasks[i]));
  }
  fmt::print(stderr, "tpg {}: training {} ({} {}) on {} into {}, generations {}..{}\n", tpg::code_version(),
             tpg::to_string(trainer->config().algorithm), tpg::to_string(trainer->config().action),
             tpg::to_string(trainer->config().profile), on, trainer->out_dir().string(), first, total);
  trainer->run(&g_stop, [&](const tpg::GenerationStats& s) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double done = s.generation + 1 - first;
    const double eta = el / done * (total - s.generation - 1);
    // SBBr rows (TPGr+SBBr) show the phase and its sub-population's best instead of the TPG mean.
    const std::string what =
        s.sbb_row ? fmt::format("SBBr phase {} gen {:>3}  phase best {:>9.3f}", s.phase, s.phase_generation, s.sbb_best)
        : cur.on()
            // A curriculum: fitness is eq. 4.3's; the game scores are those of the task in play.
            ? fmt::format("mean {:>7.3f}  task {} score best {:>9.3f} mean {:>9.3f}", s.fit_mean, s.task, s.task_best,
                          s.task_mean)
            : fmt::format("mean {:>10.3f}  champ {:>9.3f}", s.fit_mean, s.champ_mean);
    const std::string line =
        fmt::format("gen {:>5}/{}  best {:>10.3f}  {}  roots {:>4}  teams {:>5}  {:.2f}s/gen  ETA {}", s.generation + 1,
                    total, s.best_ever, what, s.roots, s.teams, s.wall_s, hms(eta));
    if (tty) {
      const int width = 30;
      const int filled = static_cast<int>(width * (s.generation + 1) / static_cast<double>(total));
      fmt::print(stderr, "\r[{}{}] {}", std::string(filled, '#'), std::string(width - filled, '.'), line);
    } else {
      fmt::print(stderr, "{}\n", line);
    }
  });
  if (tty) fmt::print(stderr, "\n");
  if (g_stop)
    fmt::print(stderr, "stopped by signal; checkpoint written, resume with: tpg train --resume {}\n",
               trainer->out_dir().string());
  const std::filesystem::path champion = trainer->out_dir() / "champion.json";
  // During the first SBBr phase of TPGr+SBBr no TPG generation has run yet, so there is no champion.
  if (std::filesystem::exists(champion))
    fmt::print(stderr, "champion: {}\n", champion.string());
  else
    fmt::print(stderr, "no champion yet (no TPG generation has run; the SBBr phase's population is in {})\n",
               (trainer->out_dir() / "checkpoint.json").string());
  return g_stop ? 130 : 0;
}

void print_summary(const std::vector<double>& returns, const std::vector<std::uint32_t>& lengths, bool json) {
  const tpg::ReturnSummary s = tpg::summarize(returns);
  if (json) {
    nlohmann::json j = {{"returns", returns}, {"lengths", lengths}, {"mean", s.mean}, {"std", s.std},
                        {"median", s.median}, {"min", s.min},       {"max", s.max}};
    std::cout << j.dump() << "\n";
    return;
  }
  fmt::print("episodes {}\nmean     {:.4f}\nmedian   {:.4f}\nsd       {:.4f}\nmin      {:.4f}\nmax      {:.4f}\n",
             returns.size(), s.mean, s.median, s.std, s.min, s.max);
}

// The returns and lengths of `episodes` episodes of the agent on `env`, seeds seed..seed+episodes-1.
void play_episodes(const tpg::AgentFile& f, const tpg::EnvSpec& env, std::uint32_t episodes, std::uint64_t seed,
                   tpg::EvalMemory& memory, std::vector<double>& returns, std::vector<std::uint32_t>& lengths) {
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  auto runner = tpg::make_runner(env);
  std::vector<double> cells;
  for (std::uint32_t k = 0; k < episodes; ++k) {
    tpg::EvalJob job;
    job.env = env;
    job.seed = seed + k;
    job.max_steps = f.config.frames;
    tpg::MemoryView view;
    const tpg::EvalResult r = runner->run(p, job, memory.cold(job.seed, cells, view));
    returns.push_back(r.episode_return);
    lengths.push_back(r.length);
  }
}

int play_agent(const tpg::AgentFile& f, std::uint32_t episodes, std::uint64_t seed, bool json,
               const std::string& memory_file = "") {
  // A memory agent plays every episode from a cold memory (tpg::EvalMemory).
  tpg::EvalMemory memory(f.config);
  if (!memory_file.empty()) {
    if (!memory.layout())
      throw tpg::FileError(memory_file + ": --memory given, but the agent has no indexed memory (memory_scope = \"off\")");
    // Chain 0 of the snapshot: every episode starts from it.
    memory.set_start(tpg::read_memory_snapshot(memory_file, memory.layout()->columns, memory.layout()->rows).at(0));
    if (!json) fmt::print("memory: every episode starts from chain 0 of {}\n", memory_file);
  }
  if (!f.config.curriculum.on()) {
    std::vector<double> returns;
    std::vector<std::uint32_t> lengths;
    play_episodes(f, f.config.env, episodes, seed, memory, returns, lengths);
    print_summary(returns, lengths, json);
    return 0;
  }
  // A multi-task agent (thesis 4.3) plays every task of its curriculum on the same seeds.
  nlohmann::json all = nlohmann::json::array();
  const auto& tasks = f.config.curriculum.tasks;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    std::vector<double> returns;
    std::vector<std::uint32_t> lengths;
    play_episodes(f, tasks[i], episodes, seed, memory, returns, lengths);
    if (json) {
      const tpg::ReturnSummary s = tpg::summarize(returns);
      all.push_back({{"task", i}, {"env", tasks[i].id}, {"returns", returns}, {"lengths", lengths}, {"mean", s.mean},
                     {"std", s.std}, {"median", s.median}, {"min", s.min}, {"max", s.max}});
    } else {
      fmt::print("{}task {}: {}\n", i ? "\n" : "", i, env_text(tasks[i]));
      print_summary(returns, lengths, false);
    }
  }
  if (json) std::cout << nlohmann::json{{"tasks", all}}.dump() << "\n";
  return 0;
}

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
  for (std::uint32_t k = 0; k < episodes; ++k) {
    auto policy = make_policy(seed + k);
    env->reset(seed + k, obs);
    double ret = 0;
    std::uint32_t len = 0;
    for (;;) {
      const tpg::Action a = policy(info, obs, act, len);
      const tpg::StepResult s = env->step(a, obs);
      ret += s.reward;
      ++len;
      if (s.terminated || s.truncated) break;
    }
    returns.push_back(ret);
    lengths.push_back(len);
  }
  print_summary(returns, lengths, json);
  return 0;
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
  for (std::uint32_t k = 0; k < episodes; ++k) {
    auto policy = make_policy(seed + k);
    env.reset(seed + k, obs);
    const std::string ep_dir =
        episodes == 1 ? dir : (std::filesystem::path(dir) / fmt::format("episode_{}", seed + k)).string();
    tpg::BipedalEpisodeRecorder rec(ep_dir, env);
    rec.record(env.scene());
    double ret = 0;
    std::uint32_t len = 0;
    while (len < cap) {
      const tpg::Action a = policy(info, obs, act, len);
      const tpg::StepResult s = env.step(a, obs);
      ret += s.reward;
      ++len;
      rec.record(env.scene());
      if (s.terminated || s.truncated) break;
    }
    rec.finish();
    fmt::print(stderr, "rendered {} frames into {}\n", rec.frames(), ep_dir);
    returns.push_back(ret);
    lengths.push_back(len);
  }
  print_summary(returns, lengths, json);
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

// Draws a BipedalWalker episode (after reset and after every step) into `dir`.
class BipedalFrames {
 public:
  explicit BipedalFrames(std::string dir) : dir_(std::move(dir)) {}
  template <class E>
  void operator()(const E& env) {
    if (!rec_) rec_ = std::make_unique<tpg::BipedalEpisodeRecorder>(dir_, walker_of(env));
    rec_->record(walker_of(env).scene());
  }
  void finish() {
    rec_->finish();
    fmt::print(stderr, "rendered {} frames into {}\n", rec_->frames(), dir_);
  }

 private:
  std::string dir_;
  std::unique_ptr<tpg::BipedalEpisodeRecorder> rec_;
};

// A champion's episodes, played by run_episode itself (so the rendered episode is the one `tpg eval`
// scores, prefix conventions and frame cap included) with a step hook drawing every frame:
// `make_frames(episode_seed)` gives the hook of one episode (operator()(const E&), finish()).
template <class E, class MakeFrames>
int render_champion(E env, const tpg::AgentFile& f, std::uint32_t episodes, std::uint64_t seed, bool json,
                    MakeFrames&& make_frames) {
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  tpg::ExecutionContext ctx;
  std::vector<double> obs(env.info().observation.dim);
  std::vector<double> returns;
  std::vector<std::uint32_t> lengths;
  for (std::uint32_t k = 0; k < episodes; ++k) {
    tpg::EvalJob job;
    job.env = f.config.env;
    job.seed = seed + k;
    job.max_steps = f.config.frames;
    auto frames = make_frames(seed + k);
    tpg::NullTracer tracer;
    const tpg::EvalResult r = tpg::run_episode(env, p, ctx, obs, job, tracer, std::ref(frames));
    frames.finish();
    returns.push_back(r.episode_return);
    lengths.push_back(r.length);
  }
  print_summary(returns, lengths, json);
  return 0;
}

/// The folder of one episode: `dir` itself for a single episode, dir/episode_<seed>/ for several.
std::string episode_dir(const std::string& dir, std::uint32_t episodes, std::uint64_t episode_seed) {
  return episodes == 1 || dir.empty() ? dir
                                      : (std::filesystem::path(dir) / fmt::format("episode_{}", episode_seed)).string();
}

template <class Walker>
int render_champion_on(const tpg::AgentFile& f, std::uint32_t episodes, std::uint64_t seed, bool json,
                       const std::string& dir) {
  const tpg::EnvSpec& spec = f.config.env;
  auto frames = [&](std::uint64_t episode_seed) { return BipedalFrames(episode_dir(dir, episodes, episode_seed)); };
  if (spec.periodic_inputs != tpg::PeriodicInputs::kNone)
    return render_champion(tpg::WithPeriodicInputs<Walker>(spec.periodic_inputs, spec.params), f, episodes, seed, json,
                           frames);
  return render_champion(Walker(spec.params), f, episodes, seed, json, frames);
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
  void finish() {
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

// A ViZDoom scenario with a built-in policy: idle (no button), random (each of the task's buttons
// pressed with probability 1/2 per step, from the stream (seed, kEnvAction)), scripted
// (tpg/envs/vizdoom/scripted_policies.hpp). The summary adds the kill count and the final health.
int play_vizdoom(const tpg::EnvSpec& spec, const std::string& policy, std::uint32_t episodes, std::uint64_t seed,
                 bool json, const std::string& dir) {
  const std::string& env_id = spec.id;
  if (policy != "idle" && policy != "random" && policy != "scripted")
    throw std::invalid_argument("--policy for " + env_id + " is idle, random, scripted or a CHAMPION file, not '" +
                                policy + "'");
  tpg::VizdoomEnv env(vizdoom_scenario(env_id), spec.params);
  const tpg::vizdoom::ScriptedPolicy scripted(env.scenario(), env.frame_skip());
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
      else if (policy == "scripted")
        a.buttons = scripted(env.game());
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
                            const std::string& dir) {
  if (f.config.env.periodic_inputs != tpg::PeriodicInputs::kNone)
    throw std::invalid_argument("--render of a ViZDoom champion with periodic inputs is not supported");
  tpg::VizdoomEnv env(vizdoom_scenario(f.config.env.id), f.config.env.params);
  const std::uint32_t frame_skip = env.frame_skip();
  return render_champion(std::move(env), f, episodes, seed, json, [&](std::uint64_t episode_seed) {
    return VizdoomFrames(dir, episodes, episode_seed, frame_skip);
  });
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

// --env-param KEY=VALUE on `tpg eval` / `tpg play`: overrides a recorded (or default) environment
// parameter, and says so on stderr.
void apply_env_params(tpg::EnvSpec& spec, const std::vector<std::string>& env_params, const std::string& what) {
  for (const std::string& kv : env_params) {
    const std::string before = tpg::set_env_param(spec, kv);
    const std::string key = kv.substr(0, kv.find('='));
    fmt::print(stderr, "tpg: {}: env parameter {} = {} (--env-param; {})\n", what, key,
               tpg::env_param_text(key, spec.params.at(key)),
               before.empty() ? "not set before" : "was " + before);
  }
}

int cmd_inspect(const std::string& path, const std::string& dot, std::uint64_t seed) {
  const tpg::AgentFile f = tpg::read_agent_file(path);
  const tpg::Policy p = tpg::agent_policy(f.graph, f.root, f.config);
  tpg::RecordingTracer tr;
  tpg::EvalJob job;
  job.env = f.config.env;
  job.seed = seed;
  job.max_steps = f.config.frames;
  const tpg::EvalResult r = tpg::make_runner(f.config.env)->run_traced(p, job, tr);
  const tpg::Complexity c = tpg::complexity(f.graph, p, tr);
  fmt::print("agent       {} ({} {}), env {}, generation {}, code {}\n", path, tpg::to_string(f.config.algorithm),
             tpg::to_string(f.config.action), f.config.env.id, f.generation, f.code_version);
  const tpg::Team& root = f.graph.team(f.root);
  if (root.fitness) fmt::print("training    fitness {:.4f} over {} episodes\n", *root.fitness, root.episodes.size());
  fmt::print("traced      seed {}: return {:.4f}, {} steps, {} decisions\n", seed, r.episode_return, r.length,
             tr.decisions());
  fmt::print("teams       {}\nlearners    reachable {}, bidding {}, winning {}\n", c.teams, c.learners,
             c.learners_bidding, c.learners_winning);
  fmt::print("instructions          all   effective\n  reachable    {:>9} {:>11}\n  executed     {:>9} {:>11}\n",
             c.inst_reach_all, c.inst_reach_eff, c.inst_exec_all, c.inst_exec_eff);
  fmt::print("  bid / action (reachable, all): {} / {}\n", c.bid_inst_all, c.act_inst_all);
  if (!dot.empty()) {
    const std::string s = tpg::policy_dot(f.graph, p, tr);
    tpg::write_file_atomic(dot, s);
    fmt::print("dot         {}\n", dot);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tpg: Tangled Program Graphs with real-valued action programs (TPGd, TPGr, SBBr, GP)"};
  app.set_version_flag("--version", tpg::code_version());
  app.require_subcommand(1);

  auto* train = app.add_subcommand("train", "Evolve agents from a TOML config, or resume a run");
  std::string config_path, resume_dir, out;
  int threads = 0;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint32_t> generations;
  train->add_option("config", config_path, "TOML run configuration")->check(CLI::ExistingFile);
  train->add_option("--resume", resume_dir, "Resume the run in this folder from its checkpoint")
      ->check(CLI::ExistingDirectory);
  train->add_option("--out", out, "Output folder (default runs/<config>-s<seed>)");
  train->add_option("--threads", threads, "Evaluation threads (0 = all cores); results do not depend on it")
      ->check(integer_in(0, 1024));
  train->add_option("--seed", seed, "Override the config's seed")->check(integer_in(0, kMaxSeed));
  train->add_option("--generations", generations, "Override G (with --resume: run until this generation)")
      ->check(integer_in(1, kU32Max));
  train->callback([&] {
    if (config_path.empty() == resume_dir.empty())
      throw CLI::ValidationError("train", "give either CONFIG or --resume DIR");
  });

  auto* eval = app.add_subcommand("eval", "Play a champion file on seeds S..S+N-1");
  std::string champion, memory_file;
  std::uint32_t episodes = 100;
  std::uint64_t eval_seed = 0;
  bool json = false;
  eval->add_option("champion", champion, "champion.json (self-describing)")->required()->check(CLI::ExistingFile);
  eval->add_option("--episodes", episodes, "Number of episodes")->check(integer_in(1, kU32Max));
  eval->add_option("--seed", eval_seed, "First Gymnasium seed")->check(integer_in(0, kMaxSeed));
  eval->add_flag("--json", json, "One JSON object: returns, lengths, mean, std, median, min, max");
  eval->add_option("--memory", memory_file,
                   "A memory agent: start every episode from chain 0 of this memory.json (default: a cold memory)")
      ->check(CLI::ExistingFile);
  std::vector<std::string> env_params;
  eval->add_option("--env-param", env_params,
                   "KEY=VALUE overriding a recorded env parameter, e.g. physics=2.3 (BipedalWalker); repeatable");

  auto* play = app.add_subcommand("play", "Play an environment with a built-in policy or a champion");
  std::string env_id, policy = "random";
  std::uint32_t play_episodes = 10;
  std::uint64_t play_seed = 0;
  bool play_json = false;
  play->add_option("env", env_id, "Gymnasium id, e.g. CartPole-v1")->required();
  play->add_option("--policy", policy,
                   "random | heuristic (BipedalWalker) | idle, scripted (Vizdoom*) | CHAMPION file");
  play->add_option("--episodes", play_episodes, "Number of episodes")->check(integer_in(1, kU32Max));
  play->add_option("--seed", play_seed, "First Gymnasium seed")->check(integer_in(0, kMaxSeed));
  play->add_flag("--json", play_json, "JSON output");
  play->add_option("--env-param", env_params,
                   "KEY=VALUE: an env parameter (a champion's recorded one is overridden), e.g. physics=2.4.1");
  std::string render_dir;
  play->add_option("--render", render_dir,
                   "BipedalWalker and Vizdoom*: write frame PNGs, strip.png or sheet.png, and episode.gif into DIR "
                   "(DIR/episode_<seed>/ for several episodes)");

  auto* inspect = app.add_subcommand("inspect", "Complexity of a champion and a Graphviz drawing");
  std::string inspect_path, dot;
  std::uint64_t inspect_seed = 0;
  inspect->add_option("champion", inspect_path, "champion.json")->required()->check(CLI::ExistingFile);
  inspect->add_option("--dot", dot, "Write a Graphviz DOT file");
  inspect->add_option("--seed", inspect_seed, "Seed of the traced episode")->check(integer_in(0, kMaxSeed));

  tpg_app::AnalyzeArgs analyze_args;
  auto* analyze = tpg_app::add_analyze_subcommand(app, analyze_args);
  tpg_app::GeneralizeArgs generalize_args;
  auto* generalize = tpg_app::add_generalize_subcommand(app, generalize_args);
  tpg_app::BipedalFidelityArgs fidelity_args;
  const auto [bipedal_replay, bipedal_champions] = tpg_app::add_bipedal_fidelity_subcommands(app, fidelity_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*train) return cmd_train(config_path, resume_dir, out, threads, seed, generations);
    if (*eval) {
      tpg::AgentFile f = tpg::read_agent_file(champion);
      if (f.config.curriculum.on()) {
        for (tpg::EnvSpec& t : f.config.curriculum.tasks) apply_env_params(t, env_params, champion + " (" + t.id + ")");
        f.config.env = f.config.curriculum.tasks.front();
      } else {
        apply_env_params(f.config.env, env_params, champion);
      }
      return play_agent(f, episodes, eval_seed, json, memory_file);
    }
    if (*play) {
      const bool render = !render_dir.empty();
      if (!tpg::is_env_id(env_id)) tpg::make_env(tpg::EnvSpec{env_id, {}});  // throws: known ids, did-you-mean
      tpg::EnvSpec builtin_spec{env_id, {}};
      const bool vizdoom_builtin = is_vizdoom(env_id) && (policy == "idle" || policy == "scripted");
      if (policy == "random" || policy == "heuristic" || vizdoom_builtin)
        apply_env_params(builtin_spec, env_params, env_id);
      if (is_vizdoom(env_id)) {
        if (policy == "idle" || policy == "random" || policy == "scripted")
          return play_vizdoom(builtin_spec, policy, play_episodes, play_seed, play_json, render_dir);
        if (!std::filesystem::exists(policy))
          throw std::invalid_argument("--policy for " + env_id +
                                      " is idle, random, scripted or a CHAMPION file; there is no file '" + policy +
                                      "'");
        tpg::AgentFile f = tpg::read_agent_file(policy);
        narrow_to_env(f, env_id, policy);
        apply_env_params(f.config.env, env_params, policy);
        return render ? render_vizdoom_champion(f, play_episodes, play_seed, play_json, render_dir)
                      : play_agent(f, play_episodes, play_seed, play_json);
      }
      if (render && env_id != tpg::BipedalWalker::kId && env_id != tpg::BipedalWalkerHardcore::kId)
        throw std::invalid_argument("--render draws BipedalWalker-v3, BipedalWalkerHardcore-v3 and Vizdoom*, not " +
                                    env_id);
      if (policy == "random")
        return render ? play_rendered(builtin_spec, play_episodes, play_seed, play_json, render_dir, random_policy)
                      : play_builtin(builtin_spec, play_episodes, play_seed, play_json, random_policy);
      if (policy == "heuristic") {
        if (env_id.rfind("BipedalWalker", 0) != 0)
          throw std::invalid_argument("--policy heuristic is BipedalWalker's bundled controller; " + env_id +
                                      " has none");
        return render ? play_rendered(builtin_spec, play_episodes, play_seed, play_json, render_dir, heuristic_policy)
                      : play_builtin(builtin_spec, play_episodes, play_seed, play_json, heuristic_policy);
      }
      if (!std::filesystem::exists(policy)) {
        const bool walker = env_id.rfind("BipedalWalker", 0) == 0;
        throw std::invalid_argument(fmt::format("--policy for {} is {} or a CHAMPION file; there is no file '{}'", env_id,
                                                walker ? "random, heuristic" : "random", policy));
      }
      tpg::AgentFile f = tpg::read_agent_file(policy);
      narrow_to_env(f, env_id, policy);
      apply_env_params(f.config.env, env_params, policy);
      if (render)
        return env_id == tpg::BipedalWalker::kId
                   ? render_champion_on<tpg::BipedalWalker>(f, play_episodes, play_seed, play_json, render_dir)
                   : render_champion_on<tpg::BipedalWalkerHardcore>(f, play_episodes, play_seed, play_json, render_dir);
      return play_agent(f, play_episodes, play_seed, play_json);
    }
    if (*inspect) return cmd_inspect(inspect_path, dot, inspect_seed);
    if (*analyze) return tpg_app::cmd_analyze(analyze_args);
    if (*generalize) return tpg_app::cmd_generalize(generalize_args);
    if (*bipedal_replay) return tpg_app::cmd_bipedal_replay(fidelity_args);
    if (*bipedal_champions) return tpg_app::cmd_bipedal_champions(fidelity_args);
  } catch (const std::filesystem::filesystem_error& e) {
    // "filesystem error: cannot create directories: Not a directory [afile]" -> "afile: cannot ...".
    std::string what = e.what();
    if (what.rfind("filesystem error: ", 0) == 0) what = what.substr(18);
    if (const auto bracket = what.find(" ["); bracket != std::string::npos) what = what.substr(0, bracket);
    fmt::print(stderr, "tpg: error: {}: {}\n", e.path1().string(), what);
    return 2;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "tpg: error: out of memory (every size read from a file or config is bounded, docs/files.md "
                       "\"Limits\"; this one was still too large for this machine)\n");
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "tpg: error: {}\n", e.what());
    return 2;
  }
  return 0;
}
