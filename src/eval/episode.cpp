#include "tpg/eval/episode.hpp"

#include <stdexcept>

#include "tpg/envs/all_envs.hpp"

namespace tpg {
namespace {

template <Environment E>
class RunnerImpl final : public EpisodeRunner {
 public:
  template <class... Args>
  explicit RunnerImpl(const EnvSpec& spec, Args&&... args)
      : spec_(spec), env_(std::forward<Args>(args)...), obs_(env_.info().observation.dim) {}
  const EnvInfo& info() const override { return env_.info(); }
  const EnvSpec& spec() const override { return spec_; }
  EvalResult run(const Policy& policy, const EvalJob& job, MemoryView* memory) override {
    NullTracer t;
    return with_memory(memory, [&] { return run_episode(env_, policy, ctx_, obs_, job, t); });
  }
  EvalResult run_traced(const Policy& policy, const EvalJob& job, RecordingTracer& tracer,
                        MemoryView* memory) override {
    return with_memory(memory, [&] { return run_episode(env_, policy, ctx_, obs_, job, tracer); });
  }

  ~RunnerImpl() override = default;

 private:
  // The episode's memory writes are deferred into the runner's record (tpg/core/memory.hpp) and
  // applied when it ends, so the caller's cells are exactly what writes done at once would leave.
  template <class F>
  EvalResult with_memory(MemoryView* memory, F&& play) {
    ctx_.set_memory(memory);
    if (memory == nullptr) return play();
    pending_.clear();
    memory->pending = &pending_;
    struct Detach {
      MemoryView* m;
      ~Detach() { m->pending = nullptr; }
    } detach{memory};
    EvalResult r = play();
    memory_flush(*memory);
    return r;
  }

  EnvSpec spec_;
  E env_;
  std::vector<double> obs_;
  ExecutionContext ctx_;
  PendingWrites pending_;
};

// An environment behind the polymorphic interface (external environments: tpg/envs/registry.hpp),
// for the runner template; one virtual call per step, which a Python environment's cost dwarfs.
struct DynamicEnv {
  explicit DynamicEnv(std::unique_ptr<Env> e) : env(std::move(e)) {}
  const EnvInfo& info() const { return env->info(); }
  void reset(std::uint64_t seed, std::span<double> obs) { env->reset(seed, obs); }
  StepResult step(const Action& a, std::span<double> obs) { return env->step(a, obs); }
  std::unique_ptr<Env> env;
};

}  // namespace

std::unique_ptr<EpisodeRunner> make_runner(const EnvSpec& spec) {
  if (is_external_env_id(spec.id)) return std::make_unique<RunnerImpl<DynamicEnv>>(spec, make_env(spec));
#define TPG_RUNNER_CASE(T)                                                                                 \
  if (spec.id == T::kId) {                                                                                 \
    if (spec.periodic_inputs != PeriodicInputs::kNone)                                                     \
      return std::make_unique<RunnerImpl<WithPeriodicInputs<T>>>(spec, spec.periodic_inputs, spec.params); \
    return std::make_unique<RunnerImpl<T>>(spec, spec.params);                                             \
  }
  TPG_FOR_EACH_ENV(TPG_RUNNER_CASE)
#undef TPG_RUNNER_CASE
  make_env(spec);  // throws the registry's message (known ids, did-you-mean)
  throw std::invalid_argument("unknown environment '" + spec.id + "'");
}

}  // namespace tpg
