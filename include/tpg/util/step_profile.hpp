#pragma once
// Opt-in time accounting for benchmarks (bench/bench_thesis_scale.cpp, issue 4 item 5, issue 15 item
// 3): how an evaluation's time splits into Box2D's own b2World::Step or ViZDoom's renderer, the rest
// of the environment step, and the agent's decisions (its indexed-memory writes apart). Off by default; off, every hook is one relaxed load of a global flag and a
// predictable branch (nothing against a ~35 us walker step or a ~0.3-3 us decision). On, each hook
// reads the steady clock (~20 ns) and sums into per-thread counters that run_episode flushes once per
// episode, so threads do not contend.

#include <atomic>
#include <chrono>
#include <cstdint>

namespace tpg::step_profile {

inline std::atomic<bool> enabled{false};

/// Sums over all threads since the last reset(), in nanoseconds of wall time inside each part.
struct Totals {
  std::atomic<std::uint64_t> physics_ns{0};  ///< inside b2World::Step (BipedalWalker)
  std::atomic<std::uint64_t> render_ns{0};   ///< inside the renderer and the packed observation (ViZDoom)
  std::atomic<std::uint64_t> memory_ns{0};   ///< inside indexed-memory writes (part of agent_ns)
  /// Pixels drawn on demand while deciding (ViZDoom's frames on demand, issue 34; part of agent_ns,
  /// not of render_ns, which is the renderer's time inside Env::reset and Env::step).
  std::atomic<std::uint64_t> fill_ns{0};
  std::atomic<std::uint64_t> env_ns{0};      ///< inside Env::reset and Env::step, physics included
  std::atomic<std::uint64_t> agent_ns{0};    ///< inside ExecutionContext::decide + output mapping
  std::atomic<std::uint64_t> steps{0};       ///< env steps, replayed prefixes included
  std::atomic<std::uint64_t> decisions{0};
  std::atomic<std::uint64_t> episodes{0};
};

inline Totals& totals() {
  static Totals t;
  return t;
}

inline void reset() {
  Totals& t = totals();
  t.physics_ns = t.render_ns = t.memory_ns = t.fill_ns = t.env_ns = t.agent_ns = t.steps = t.decisions = t.episodes = 0;
}

/// Physics time (every b2World::Step, the reset's settling step included) of this thread not yet flushed (environments
/// add to it, run_episode flushes it).
inline thread_local std::uint64_t pending_physics_ns = 0;
/// Likewise the renderer's time (ViZDoom) and the memory writes' time of this thread.
inline thread_local std::uint64_t pending_render_ns = 0;
inline thread_local std::uint64_t pending_memory_ns = 0;
inline thread_local std::uint64_t pending_fill_ns = 0;

inline bool on() { return enabled.load(std::memory_order_relaxed); }

inline std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

}  // namespace tpg::step_profile
