// The ViZDoom scenarios as environments: spaces, parameters, frame skip, rewards and episode ends
// of make_action (vizdoom-scenarios.md 1.1), the packed observation (thesis 5.1), masks, determinism.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tpg/envs/registry.hpp"
#include "tpg/eval/episode.hpp"
#include "tpg/eval/output_mapping.hpp"
#include "tpg/io/config.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/evolve/variation.hpp"
#include "tpg/io/files.hpp"
#include "tpg/envs/vizdoom/art.hpp"
#include "tpg/envs/vizdoom/game.hpp"
#include "tpg/envs/vizdoom/renderer.hpp"
#include "tpg/envs/vizdoom/scripted_policies.hpp"
#include "tpg/envs/vizdoom/vizdoom_env.hpp"

namespace tpg {
namespace {

using vizdoom::Scenario;

struct Episode {
  double ret = 0.0;
  std::uint32_t steps = 0;
  StepResult last;
  std::vector<double> final_obs;
  std::uint64_t frames_hash = 1469598103934665603ull;  ///< FNV-1a over every observation of the episode
};

void hash_into(std::uint64_t& h, const std::vector<double>& obs) {
  for (double v : obs) h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
}

/// Plays with a fixed button mask (or a per-step function) until the episode ends.
template <class Buttons>
Episode play(VizdoomEnv& env, std::uint64_t seed, Buttons buttons) {
  Episode e;
  std::vector<double> obs(env.info().observation.dim);
  env.reset(seed, obs);
  hash_into(e.frames_hash, obs);
  while (e.steps < env.info().max_episode_steps) {
    Action a;
    a.buttons = buttons(env, e.steps);
    e.last = env.step(a, obs);
    e.ret += e.last.reward;
    hash_into(e.frames_hash, obs);
    ++e.steps;
    if (e.last.terminated || e.last.truncated) break;
  }
  e.final_obs = obs;
  return e;
}

auto idle = [](const VizdoomEnv&, std::uint32_t) -> std::uint64_t { return 0; };

TEST(VizdoomEnv, RegisteredWithTheSpacesOfSection0) {
  for (const vizdoom::ScenarioConfig& c : vizdoom::kScenarioConfigs) {
    ASSERT_TRUE(is_env_id(std::string(c.id))) << c.id;
    const EnvInfo info = env_info(EnvSpec{std::string(c.id), {}});
    EXPECT_EQ(info.observation.dim, 160u * 120u);
    EXPECT_EQ(info.observation.high[0], 16777215.0);
    EXPECT_EQ(info.action.kind, SpaceKind::kMultiButton);
    EXPECT_EQ(info.action.dim, 6u);
    // ceil(T / 4) decisions: Basic 300 tics -> 75, the others 2100 (cfg or cap) -> 525.
    EXPECT_EQ(info.max_episode_steps, c.scenario == Scenario::kBasic ? 75u : 525u) << c.id;
  }
}

TEST(VizdoomEnv, ParametersAreCheckedByName) {
  EXPECT_EQ(VizdoomBasic({{"width", 320}}).info().observation.dim, 320u * 240u);
  EXPECT_EQ(VizdoomTakeCover({{"timeout", 1000}, {"frame_skip", 1}}).info().max_episode_steps, 1000u);
  try {
    VizdoomBasic({{"frameskip", 4}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'frameskip'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("frame_skip"), std::string::npos) << e.what();
  }
  EXPECT_THROW(VizdoomBasic({{"frame_skip", 0}}), std::invalid_argument);
  EXPECT_THROW(VizdoomBasic({{"frame_skip", 2.5}}), std::invalid_argument);
  EXPECT_THROW(VizdoomBasic({{"width", 200}}), std::invalid_argument);
}

TEST(VizdoomEnv, BasicIdleIsMinus300OverExactly300Tics) {
  for (std::uint32_t k : {1u, 4u, 7u}) {
    VizdoomBasic env({{"frame_skip", k}});
    const Episode e = play(env, 3, idle);
    EXPECT_DOUBLE_EQ(e.ret, -300.0) << "frame skip " << k;
    EXPECT_EQ(e.steps, (300 + k - 1) / k);
    EXPECT_TRUE(e.last.truncated);
    EXPECT_FALSE(e.last.terminated);
    EXPECT_EQ(env.game().tics(), 300u);
  }
}

TEST(VizdoomEnv, FrameSkipSumsTheRewardsOfTheTicsHeld) {
  // Strafing and firing with frame skip 4 equals frame skip 1 with every action held 4 times.
  auto pattern = [](std::uint32_t tic) -> std::uint64_t {
    const std::uint32_t phase = (tic / 12) % 4;
    return phase == 0 ? vizdoom::button_bit(vizdoom::kMoveLeft)
           : phase == 1 ? vizdoom::button_bit(vizdoom::kAttack)
           : phase == 2 ? vizdoom::button_bit(vizdoom::kMoveRight) | vizdoom::button_bit(vizdoom::kAttack)
                        : 0;
  };
  for (std::uint64_t seed : {1u, 2u, 5u}) {
    VizdoomBasic skip4({{"frame_skip", 4}}), skip1({{"frame_skip", 1}});
    const Episode a = play(skip4, seed, [&](const VizdoomEnv&, std::uint32_t s) { return pattern(4 * s); });
    const Episode b = play(skip1, seed, [&](const VizdoomEnv&, std::uint32_t s) { return pattern(s - s % 4); });
    EXPECT_DOUBLE_EQ(a.ret, b.ret) << seed;
    EXPECT_EQ(skip4.game().tics(), skip1.game().tics()) << seed;
    EXPECT_EQ(a.last.terminated, b.last.terminated) << seed;
    // A kill ends the episode before the last tic of the step when it lands mid-step; the frames
    // then differ only if the step stopped at another tic, which the equal tic counts exclude.
    EXPECT_EQ(a.final_obs, b.final_obs) << seed;
  }
}

TEST(VizdoomEnv, DeathPenaltyIsChargedOnTheLastStep) {
  // Health Gathering idle: +1 per tic lived, -100 at death (vizdoom-scenarios.md 2.4).
  VizdoomHealthGathering env;
  const Episode e = play(env, 11, idle);
  EXPECT_TRUE(e.last.terminated);
  EXPECT_TRUE(env.game().player_dead());
  EXPECT_DOUBLE_EQ(e.ret, static_cast<double>(env.game().tics()) - 100.0);
  EXPECT_LT(e.last.reward, 0.0);
}

TEST(VizdoomEnv, ButtonsOutsideTheTaskAreIgnored) {
  // Basic has MOVE_LEFT, MOVE_RIGHT, ATTACK: turning and walking forward change nothing.
  VizdoomBasic a, b;
  const Episode idle_ep = play(a, 4, idle);
  const Episode masked = play(b, 4, [](const VizdoomEnv&, std::uint32_t) -> std::uint64_t {
    return vizdoom::button_bit(vizdoom::kTurnLeft) | vizdoom::button_bit(vizdoom::kMoveForward) | (1u << 9);
  });
  EXPECT_EQ(idle_ep.ret, masked.ret);
  EXPECT_EQ(idle_ep.final_obs, masked.final_obs);
}

TEST(VizdoomEnv, ObservationIsThePackedRgbFrame) {
  VizdoomDefendCenter env;
  std::vector<double> obs(env.info().observation.dim);
  env.reset(0, obs);
  std::vector<std::uint8_t> rgb(obs.size() * 3);
  env.renderer().rgb(rgb.data());
  for (std::size_t i = 0; i < obs.size(); i += 97)
    ASSERT_EQ(obs[i], static_cast<double>((rgb[3 * i] << 16) | (rgb[3 * i + 1] << 8) | rgb[3 * i + 2])) << i;
  std::size_t distinct = 0;
  for (std::size_t i = 1; i < obs.size(); ++i) distinct += obs[i] != obs[i - 1];
  EXPECT_GT(distinct, 500u);  // a picture, not a blank screen
}

TEST(VizdoomEnv, EpisodesArePureFunctionsOfSeedAndActions) {
  for (const vizdoom::ScenarioConfig& c : vizdoom::kScenarioConfigs) {
    VizdoomEnv x(c.scenario, {{"timeout", 400}}), y(c.scenario, {{"timeout", 400}}), z(c.scenario, {{"timeout", 400}});
    auto rnd = [](const VizdoomEnv& env, std::uint32_t s) -> std::uint64_t { return (s * 2654435761u >> 7) & env.config().buttons; };
    const Episode a = play(x, 21, rnd), b = play(y, 21, rnd), d = play(z, 22, rnd);
    EXPECT_EQ(a.ret, b.ret) << c.id;
    EXPECT_EQ(a.final_obs, b.final_obs) << c.id;
    EXPECT_EQ(a.frames_hash, b.frames_hash) << c.id;
    EXPECT_NE(a.frames_hash, d.frames_hash) << c.id << ": seeds 21 and 22 gave the same frames";
  }
}

TEST(VizdoomEnv, ScriptedPoliciesBeatIdle) {
  for (const vizdoom::ScenarioConfig& c : vizdoom::kScenarioConfigs) {
    double idle_sum = 0, scripted_sum = 0;
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      VizdoomEnv a(c.scenario, {}), b(c.scenario, {});
      const vizdoom::ScriptedPolicy policy(c.scenario);
      idle_sum += play(a, seed, idle).ret;
      scripted_sum += play(b, seed, [&](const VizdoomEnv& env, std::uint32_t) -> std::uint64_t {
                        return policy(env.game());
                      }).ret;
    }
    EXPECT_GT(scripted_sum, idle_sum) << c.id;
  }
}

}  // namespace
}  // namespace tpg

namespace tpg {
namespace {

/// FNV-1a over a frame's palette indices.
std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

TEST(VizdoomEnv, GoldenFirstFramesInFallbackArt) {
  // The whole pipeline (map, spawns of seed 0, scene, renderer) pinned by the hash of the first
  // frame each scenario shows, drawn with the built-in flat colours so that the WAD does not matter.
  // A change of any rule that moves the start, or of the renderer, must update these on purpose.
  // Sim 2 differs from sim 1 (the committed study's simulator) in the status bar's rows (20, not 19),
  // Defend the Center's walls (the WAD's offsets) and Defend the Line's bullet count (79, not 80, on
  // the HUD); docs/vizdoom.md, "Versions". Health Gathering and Take Cover show no HUD.
  const std::uint64_t golden_sim1[] = {0xdac37e31ac0b8643ull, 0xafcb546a222e8a71ull, 0x65ce0ae0368653d7ull,
                                       0x03380cb7292f75feull, 0x72294fcd79800fadull};
  const std::uint64_t golden_sim2[] = {0xe16594042ab7beaaull, 0xf470b55021cd1f75ull, 0x782815dd728bcfaeull,
                                       0x03380cb7292f75feull, 0x72294fcd79800fadull};
  for (const std::uint32_t sim : {1u, 2u}) {
    for (const vizdoom::ScenarioConfig& c : vizdoom::kScenarioConfigs) {
      vizdoom::GameOptions opt;
      opt.sim = sim;
      vizdoom::DoomGame game(c.scenario, opt);
      game.new_episode(0);
      vizdoom::DoomScene scene;
      game.scene(scene);
      vizdoom::DoomRenderer r(vizdoom::fallback_art(), 160, 120, vizdoom::status_bar_rows(160, sim));
      r.render(scene);
      const std::uint64_t h = fnv1a(r.indexed(), 160 * 120);
      EXPECT_EQ(h, (sim == 1 ? golden_sim1 : golden_sim2)[static_cast<int>(c.scenario)])
          << c.id << " sim " << sim << ": 0x" << std::hex << h;
    }
  }
}

}  // namespace
}  // namespace tpg

namespace tpg {
namespace {

TEST(VizdoomEnv, TpgdAndTpgrAgentsPlayTheScenarios) {
  // TPGd (one button per decision or none, section 0) and TPGr (button i when action register
  // i > 0) agents of a fresh population play Basic; TPGd's recorded actions are single buttons.
  for (const char* action : {"discrete", "program"}) {
    const RunConfig cfg = parse_config(std::string("env = \"VizdoomBasic-v0\"\naction = \"") + action +
                                           "\"\nN = 6\nframes = 75\n",
                                       "t.toml");
    const EnvInfo info = env_info(cfg.env);
    const VariationContext v = make_variation_context(cfg, info);
    const bool tpgd = std::string(action) == "discrete";
    if (tpgd) {
      EXPECT_EQ(v.num_atomic, 7);
    }
    Graph g;
    initial_population(g, v, 3);
    auto runner = make_runner(cfg.env);
    std::uint64_t pressed = 0;
    for (TeamId root : g.roots()) {
      EvalJob job;
      job.env = cfg.env;
      job.seed = 5;
      job.max_steps = cfg.frames;
      job.record_actions = true;
      const EvalResult r = runner->run(agent_policy(g, root, cfg), job);
      EXPECT_GE(r.episode_return, -410.0);
      EXPECT_LE(r.episode_return, 95.0);
      ASSERT_EQ(r.actions.size(), r.length);
      for (double a : r.actions) {
        const auto b = static_cast<std::uint64_t>(a);
        pressed |= b;
        if (tpgd) {
          EXPECT_LE(__builtin_popcountll(b), 1) << b;
        }
      }
    }
    EXPECT_NE(pressed, 0u) << action << ": no agent pressed any button";
  }
}

}  // namespace
}  // namespace tpg

namespace tpg {
namespace {

// Issue 34, item 1: ViZDoom's screen buffer never carries the red damage or gold pickup flash (it
// copies the frame with the unflashed palette). Under sim 2 an observation taken while Health
// Gathering's acid has just hurt the player is the frame drawn with palette 0; under sim 1 (the
// committed study's simulator) it is the flashed frame, as the game's scene says.
TEST(VizdoomEnv, ObservationsCarryNoScreenFlashUnderSim2) {
  for (const double sim : {1.0, 2.0}) {
    VizdoomHealthGathering env({{"sim", sim}});
    std::vector<double> obs(env.info().observation.dim);
    env.reset(3, obs);
    int flashed = 0;
    for (int t = 0; t < 40 && flashed == 0; ++t) {
      Action idle;
      const StepResult r = env.step(idle, obs);
      if (r.terminated || r.truncated) break;
      vizdoom::DoomScene scene;
      env.game().scene(scene);
      if (scene.palette == 0) continue;
      ++flashed;
      vizdoom::DoomRenderer r0(vizdoom::default_art(), 160, 120), rf(vizdoom::default_art(), 160, 120);
      std::vector<double> plain(obs.size()), flash(obs.size());
      rf.render(scene);
      rf.packed(flash);
      scene.palette = 0;
      r0.render(scene);
      r0.packed(plain);
      EXPECT_NE(plain, flash) << "the flash changes the frame";
      EXPECT_EQ(obs, sim == 2.0 ? plain : flash) << "sim " << sim;
    }
    EXPECT_EQ(flashed, 1) << "the acid floor hurts within 40 decisions";
  }
}

}  // namespace
}  // namespace tpg

namespace tpg {
namespace {

// TPGd's atomic actions over every combination of the union's buttons (issue 35 item 1;
// env_params atomic_actions = "combinations"): 64 actions, atomic a presses a's buttons, masked by
// each task like TPGr's; the default stays no-op or one button (7).
TEST(VizdoomEnv, CombinationAtomicActionsAreMaskedOnEveryTask) {
  for (const vizdoom::ScenarioConfig& c : vizdoom::kScenarioConfigs) {
    const VizdoomEnv one(c.scenario, {}), all(c.scenario, {{"atomic_actions", 1.0}});
    EXPECT_EQ(one.info().action.n, 7);
    EXPECT_EQ(all.info().action.n, 64);
    OutputMapping m1(one.info().action, c.buttons), m64(all.info().action, c.buttons);
    for (std::int64_t a = 0; a < 64; ++a) {
      const Decision d{0, nullptr, a};
      EXPECT_EQ(m64.map(d).buttons, static_cast<std::uint64_t>(a) & c.buttons) << c.id << " action " << a;
      if (a < 7) {
        EXPECT_EQ(m1.map(d).buttons, (a == 0 ? 0u : 1u << (a - 1)) & c.buttons) << c.id << " action " << a;
      }
    }
    // Two buttons at once act: Defend the Center turns and fires in the same decision.
    if (c.scenario == vizdoom::Scenario::kDefendCenter) {
      const std::uint64_t both = vizdoom::button_bit(vizdoom::kTurnLeft) | vizdoom::button_bit(vizdoom::kAttack);
      EXPECT_EQ(m64.map(Decision{0, nullptr, static_cast<std::int64_t>(both)}).buttons, both);
    }
  }
  // The config names the choice; TPGd's variation draws from the 64 actions; a wrong name is refused.
  const RunConfig cfg = parse_config(
      "env = \"VizdoomDefendCenter-v0\"\naction = \"discrete\"\nenv_params = { atomic_actions = \"combinations\" }\n",
      "c.toml");
  EXPECT_EQ(make_variation_context(cfg, env_info(cfg.env)).num_atomic, 64);
  EXPECT_EQ(parse_config(to_toml(cfg), "again.toml"), cfg);
  EXPECT_NE(to_toml(cfg).find("atomic_actions = \"combinations\""), std::string::npos) << to_toml(cfg);
  try {
    parse_config("env = \"VizdoomBasic-v0\"\nenv_params = { atomic_actions = \"pairs\" }\n", "c.toml");
    ADD_FAILURE() << "accepted atomic_actions = \"pairs\"";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("\"buttons\", \"combinations\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tpg
