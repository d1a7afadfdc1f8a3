// tpg as a library: train a small TPGr run on Pendulum-v1, then play its champion on held-out seeds.
//   hello OUT_DIR
#include <cstdio>
#include <filesystem>

#include "tpg/eval/episode.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/io/config.hpp"
#include "tpg/io/files.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: hello OUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  const tpg::RunConfig config =
      tpg::parse_config("env = \"Pendulum-v1\"\naction = \"program\"\nN = 20\nG = 5\nseed = 1\n", "hello");
  tpg::Trainer trainer(config, out, 2);
  trainer.run();
  const tpg::AgentFile champion = tpg::read_agent_file(out / "champion.json");
  const tpg::Policy policy = tpg::agent_policy(champion.graph, champion.root, champion.config);
  auto runner = tpg::make_runner(champion.config.env);
  double sum = 0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    tpg::EvalJob job;
    job.env = champion.config.env;
    job.seed = seed;
    sum += runner->run(policy, job).episode_return;
  }
  std::printf("champion of %u generations: mean return %.3f over seeds 0..2\n", trainer.generation(), sum / 3);
  return 0;
}
