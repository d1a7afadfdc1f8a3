// How much an exact early stop could save (issue 19 part 1, first bullet), from the returns of real
// generations. A new root survives only if its fitness (the mean of its e episode returns) beats the
// worst fitness among the roots that survived the last generation (ties lose: the older root wins),
// which is known before the new roots play. BipedalWalker's reward is the change of
// 130 x / SCALE - 5 |hull angle| less torque costs (-100 on a fall), so an episode not yet played can
// earn at most B0 = 130 (x_end + 2 - x_0) / SCALE + 5 |angle_0| (x_end: the finish line; 2: Box2D's
// largest move in one step, b2_maxTranslation; the reset angle is 0). A root can be stopped before
// its k-th episode once (sum of its first k - 1 returns + (e - k + 1) B0) / e <= worst survivor.
// This counts only such whole-episode stops (a stop inside an episode needs per-step returns).
//
//   build/bench/early_stop_bound CONFIG GENERATIONS THREADS OUT.json
//
// Trains CONFIG for GENERATIONS generations (an ordinary run in a temporary folder), and for every
// generation after the first writes: the threshold, the new roots, how many the bound stops, the
// steps played and the steps it saves; it checks that no stopped root survived.

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "tpg/eval/backend.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kScale = 30.0, kTerrainStep = 14.0 / kScale;
constexpr double kInitX = kTerrainStep * 20 / 2, kFinish = (200 - 10) * kTerrainStep;
constexpr double kB0 = 130.0 * (kFinish + 2.0 - kInitX) / kScale;

struct Batch {
  double threshold = -std::numeric_limits<double>::infinity();  ///< worst survivor (-inf: none)
  std::map<tpg::TeamId, std::vector<std::pair<double, std::uint32_t>>> episodes;  ///< root -> (return, length)
};

// The thread backend, noting every evaluation batch of a generation's new roots.
class Recorder final : public tpg::EvaluationBackend {
 public:
  Recorder(int threads, const tpg::Trainer*& trainer) : inner_(tpg::make_tbb_backend(threads)), trainer_(trainer) {}
  void evaluate(std::span<const tpg::Policy> policies, std::span<const tpg::EvalJob> jobs,
                std::span<tpg::EvalResult> out, const tpg::MemoryBank& memory) override {
    inner_->evaluate(policies, jobs, out, memory);
    if (jobs.empty() || jobs[0].record_trace || jobs[0].handover_step > 0) return;
    Batch b;
    const tpg::Graph& g = trainer_->graph();
    double worst = std::numeric_limits<double>::infinity();
    bool any = false;
    for (tpg::TeamId r : g.roots()) {
      const tpg::Team& t = g.team(r);
      if (!t.fitness) continue;
      worst = std::min(worst, *t.fitness);
      any = true;
    }
    if (any) b.threshold = worst;
    for (std::size_t i = 0; i < jobs.size(); ++i)  // jobs in job order: an agent's episodes in order
      b.episodes[policies[jobs[i].agent.index].team_ids[0]].emplace_back(out[i].episode_return, out[i].length);
    batches.push_back(std::move(b));
  }
  int threads() const override { return inner_->threads(); }
  std::vector<Batch> batches;

 private:
  std::unique_ptr<tpg::EvaluationBackend> inner_;
  const tpg::Trainer*& trainer_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    fmt::print(stderr, "usage: early_stop_bound CONFIG GENERATIONS THREADS OUT.json\n");
    return 2;
  }
  tpg::RunConfig cfg = tpg::load_config(argv[1]);
  cfg.evo.G = static_cast<std::uint32_t>(std::stoul(argv[2]));
  cfg.checkpoint_every = 0;
  const fs::path dir = fs::temp_directory_path() / ("tpg_early_stop_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const tpg::Trainer* view = nullptr;
  tpg::Trainer trainer(cfg, dir, std::stoi(argv[3]));
  view = &trainer;
  auto recorder = std::make_unique<Recorder>(std::stoi(argv[3]), view);
  Recorder* rec = recorder.get();
  trainer.set_backend(std::move(recorder));
  nlohmann::json rows = nlohmann::json::array();
  std::uint64_t all_steps = 0, all_saved = 0;
  for (std::uint32_t gen = 0; gen < cfg.evo.G; ++gen) {
    rec->batches.clear();
    trainer.run_generation();
    for (const Batch& b : rec->batches) {
      if (!std::isfinite(b.threshold)) continue;  // generation 0: no survivors yet
      std::uint64_t steps = 0, saved = 0, stopped = 0, wrong = 0;
      for (const auto& [root, eps] : b.episodes) {
        const double e = static_cast<double>(eps.size());
        double done = 0;
        bool stop = false;
        for (std::size_t k = 0; k < eps.size(); ++k) {
          steps += eps[k].second;
          if (!stop && (done + (e - static_cast<double>(k)) * kB0) / e <= b.threshold) {
            stop = true;
            ++stopped;
            // A root the bound stops must not have survived: it is the bound's proof of exactness.
            if (trainer.graph().team_alive(root) && trainer.graph().is_root(root)) ++wrong;
          }
          if (stop) saved += eps[k].second;
          done += eps[k].first;
        }
      }
      all_steps += steps;
      all_saved += saved;
      rows.push_back({{"generation", gen}, {"threshold", b.threshold}, {"new_roots", b.episodes.size()},
                      {"stopped", stopped}, {"stopped_but_survived", wrong}, {"steps", steps}, {"saved", saved}});
      fmt::print("gen {:>3}: worst survivor {:9.3f}; {} new roots, {} stoppable ({} survived: must be 0); steps "
                 "{} saved {} ({:.2f} %)\n",
                 gen, b.threshold, b.episodes.size(), stopped, wrong, steps, saved,
                 steps ? 100.0 * static_cast<double>(saved) / static_cast<double>(steps) : 0.0);
    }
  }
  nlohmann::json j = {{"config", argv[1]}, {"generations", cfg.evo.G}, {"B0", kB0}, {"rows", rows},
                      {"steps", all_steps}, {"saved", all_saved}};
  std::ofstream(argv[4]) << j.dump(1) << "\n";
  fmt::print("B0 = {:.3f}; all generations after the first: {} steps, {} saved ({:.2f} %)\n", kB0, all_steps,
             all_saved, all_steps ? 100.0 * static_cast<double>(all_saved) / static_cast<double>(all_steps) : 0.0);
  fs::remove_all(dir);
  return 0;
}
