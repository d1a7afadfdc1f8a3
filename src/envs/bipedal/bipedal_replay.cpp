#include "tpg/envs/bipedal/bipedal_replay.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tpg/envs/bipedal/bipedal_walker.hpp"

namespace tpg {
namespace {

std::uint32_t hex_u32(const std::string& s, std::size_t at, const std::string& where) {
  std::uint32_t v = 0;
  for (std::size_t k = at; k < at + 8; ++k) {
    const char c = s[k];
    const int d = c >= '0' && c <= '9' ? c - '0' : (c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1);
    if (d < 0) throw std::runtime_error(where + ": not a hex digit in '" + s + "'");
    v = v << 4 | static_cast<std::uint32_t>(d);
  }
  return v;
}

float hex_f32(const std::string& s, std::size_t at, const std::string& where) {
  return std::bit_cast<float>(hex_u32(s, at, where));
}

// The recorded quantity `name` read from the port after a step.
double port_value(const BipedalWalkerBase& env, const std::string& name) {
  const BipedalBodyState hull = env.body_state(0);
  if (name == "hull_x") return hull.x;
  if (name == "hull_y") return hull.y;
  if (name == "hull_angle") return hull.angle;
  static const char* const kJoints[] = {"hip0", "knee0", "hip1", "knee1"};
  for (std::size_t j = 0; j < 4; ++j) {
    if (name == std::string(kJoints[j]) + "_angle") return env.joint_state(j)[0];
    if (name == std::string(kJoints[j]) + "_speed") return env.joint_state(j)[1];
  }
  throw std::invalid_argument("unknown recorded quantity " + name);
}

bool is_pose(const std::string& name) { return name.find("_speed") == std::string::npos; }

}  // namespace

BipedalTraces read_bipedal_traces(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + file);
  BipedalTraces t;
  try {
    const nlohmann::json d = nlohmann::json::parse(in);
    t.internal_names = d.at("internals").get<std::vector<std::string>>();
    if (t.internal_names.size() < 2 || t.internal_names[0] != "hull_x" || t.internal_names[1] != "hull_y")
      throw std::runtime_error(file + ": 'internals' must start with hull_x, hull_y");
    const std::size_t n = t.internal_names.size();
    const std::size_t width = 8 * (4 + n) + 1;
    for (const nlohmann::json& e : d.at("episodes")) {
      BipedalTraceEpisode ep;
      ep.run = e.at("run").get<std::string>();
      ep.seed = e.at("seed").get<std::uint64_t>();
      ep.length = e.at("length").get<std::uint32_t>();
      ep.episode_return = e.at("return").get<double>();
      ep.terminated = e.at("terminated").get<bool>();
      const std::string where = fmt::format("{} ({} seed {})", file, ep.run, ep.seed);
      for (const nlohmann::json& js : e.at("steps")) {
        const std::string s = js.get<std::string>();
        if (s.size() != width)
          throw std::runtime_error(where + fmt::format(": a step has {} characters, not {}", s.size(), width));
        std::array<float, 4> c{};
        for (std::size_t k = 0; k < 4; ++k) c[k] = hex_f32(s, 8 * k, where);
        ep.commands.push_back(c);
        for (std::size_t k = 0; k < n; ++k) ep.internals.push_back(hex_f32(s, 8 * (4 + k), where));
        ep.contacts.push_back(static_cast<std::uint8_t>(std::stoi(s.substr(width - 1), nullptr, 16)));
      }
      t.episodes.push_back(std::move(ep));
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file + ": malformed replay data: " + e.what());
  }
  return t;
}

BipedalReplayDrift replay_open_loop(const BipedalTraces& traces, const BipedalTraceEpisode& episode,
                                    const std::map<std::string, double>& env_params, std::uint32_t max_steps,
                                    const BipedalReplayHook& hook) {
  BipedalWalker env(env_params);
  std::vector<double> obs(BipedalWalkerBase::kObsDim);
  env.reset(episode.seed, obs);
  const std::size_t n = traces.internal_names.size();
  BipedalReplayDrift d;
  d.steps = static_cast<std::uint32_t>(std::min<std::size_t>(episode.steps(), max_steps));
  for (std::uint32_t t = 0; t < d.steps; ++t) {
    std::array<double, 4> a{};
    for (std::size_t k = 0; k < 4; ++k) a[k] = static_cast<double>(episode.commands[t][k]) / 80.0;
    Action act;
    act.continuous = a;
    env.step(act, obs);
    const std::uint32_t step = t + 1;
    const std::span<const float> rec(episode.internals.data() + t * n, n);
    if (hook) hook(step, env, rec);
    const double drift = std::hypot(port_value(env, "hull_x") - rec[0], port_value(env, "hull_y") - rec[1]);
    if (!d.first_1cm && drift > 0.01) d.first_1cm = step;
    if (!d.first_10cm && drift > 0.1) d.first_10cm = step;
    const std::uint8_t contacts = static_cast<std::uint8_t>((obs[8] != 0 ? 1 : 0) | (obs[13] != 0 ? 2 : 0));
    if (!d.first_contact_mismatch && contacts != episode.contacts[t]) d.first_contact_mismatch = step;
    if (!d.first_divergence) {
      double worst = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (!is_pose(traces.internal_names[k])) continue;
        const double diff = port_value(env, traces.internal_names[k]) - rec[k];
        if (std::fabs(diff) > 1e-3 && std::fabs(diff) > std::fabs(worst)) {
          worst = diff;
          d.quantity = traces.internal_names[k];
        }
      }
      if (worst != 0.0) {
        d.first_divergence = step;
        d.difference = worst;
        for (std::size_t j = 0; j < 4; ++j) {
          d.port_joint_angles[j] = env.joint_state(j)[0];
          static const char* const kNames[] = {"hip0_angle", "knee0_angle", "hip1_angle", "knee1_angle"};
          for (std::size_t k = 0; k < n; ++k)
            if (traces.internal_names[k] == kNames[j]) d.original_joint_angles[j] = rec[k];
        }
      }
    }
  }
  return d;
}

}  // namespace tpg
