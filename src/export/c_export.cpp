// An agent as standalone C99 (docs/export.md). Over 600 lines because it is one generator of one C
// file: the program bodies, the traversal, the output mapping, periodic inputs and the memory's PCG64
// are written in the order the C file needs them, and splitting them would scatter that order.
#include "tpg/export/c_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "tpg/core/memory.hpp"
#include "tpg/envs/registry.hpp"
#include "tpg/eval/summary.hpp"
#include "tpg/graph/policy.hpp"
#include "tpg/version.hpp"

// How the C mirrors the interpreter (include/tpg/core/interpreter.hpp, include/tpg/graph/policy.hpp):
// - a program is a C function over local doubles r0..r{n-1}: with registers = "episode" they are
//   loaded from the state and stored back (the registers persist through an episode), with
//   "decision" they start at 0. Each effective instruction is one statement, sanitized as the
//   interpreter does, except where the result is provably finite already (a register is always
//   finite, so neg, neg_if_*, cos / log of a register, read and write cannot create inf or NaN:
//   sanitize is the identity there, so dropping it changes no bit);
// - the traversal (Algorithm 7) is one function with a label per team: each team's bids are computed
//   in the team's learner order, the first highest bid wins (ties: the earliest), and the winner's
//   action jumps to the target team's label or to the output mapping. The interpreter's "skip a
//   learner whose team was visited in this decision" never fires: agent files are checked acyclic
//   (Graph::check_invariants), so a path cannot meet a team twice, and the C does not test it;
// - a learner held by several teams bids at most once per decision (its bid is cached by decision
//   number), as the interpreter's bid_stamp does: running it twice would advance its registers twice;
// - the indexed memory writes at once (the interpreter's deferred writes give the same cells and
//   stream, memory.hpp), with numpy's PCG64 in 64-bit halves (no __int128 in C99).

namespace tpg {
namespace {

std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

void replace_all(std::string& s, std::string_view from, std::string_view to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
}

/// A double as an exact C literal: hexadecimal floating point (C99), or HUGE_VAL.
std::string c_double(double v) {
  if (std::isinf(v)) return v > 0 ? "HUGE_VAL" : "(-HUGE_VAL)";
  if (v == 0.0) return std::signbit(v) ? "(-0.0)" : "0.0";
  return fmt::format("{:a}", v);
}

/// Everything the writer needs about the agent, derived once.
struct Facts {
  const AgentFile* file = nullptr;
  std::string n;   ///< symbol prefix
  std::string N;   ///< macro prefix (upper case)
  Policy policy;
  EnvInfo info;
  PeriodicInputs periodic = PeriodicInputs::kNone;  ///< the inputs NAME_act appends (kNone: none or the caller's)
  PeriodicInputs by_caller = PeriodicInputs::kNone;  ///< the inputs the caller appends (periodic_wrapper off)
  std::size_t base_dim = 0;   ///< the observation NAME_act is given
  std::size_t total_dim = 0;  ///< with the periodic inputs
  std::size_t action_dim = 0;
  std::uint32_t outputs = 0;  ///< registers an action program emits
  bool episode_regs = true;
  bool memory = false;
  MemoryLayout layout;
  std::vector<int> shared_slot;  ///< per local learner: its bid cache slot, or -1
  std::size_t shared = 0;
  bool any_program = false, any_atomic = false, any_choice = false;
};

Facts gather(const AgentFile& f, const CExportOptions& o) {
  if (!is_c_identifier(o.name))
    throw std::invalid_argument(fmt::format(
        "--name '{}' is not a C identifier (letters, digits and '_', not starting with a digit, at most 64)", o.name));
  if (is_external_env_id(f.config.env.id))
    throw std::invalid_argument(fmt::format(
        "{} was trained on {}, a Python environment: its spaces are known only to Python, so it cannot be exported",
        o.source.empty() ? "the agent" : o.source, f.config.env.id));
  Facts F;
  F.file = &f;
  F.n = o.name;
  F.N = upper(o.name);
  F.policy = agent_policy(f.graph, f.root, f.config);
  F.info = env_info(f.config.env);
  F.periodic = f.config.env.periodic_inputs;
  if (!o.periodic_wrapper) std::swap(F.periodic, F.by_caller);
  F.total_dim = F.info.observation.dim;
  F.base_dim = F.periodic == PeriodicInputs::kNone ? F.total_dim : F.total_dim - kPeriodicInputCount;
  F.action_dim = F.info.action.kind == SpaceKind::kDiscrete ? 1 : F.info.action.dim;
  F.outputs = static_cast<std::uint32_t>(F.action_dim);
  F.episode_regs = F.policy.mode == RegisterMode::kEpisode;
  const EvalMemory memory(f.config);
  if (memory.layout() != nullptr) {
    F.memory = true;
    F.layout = *memory.layout();
  }
  const Policy& p = F.policy;
  std::vector<std::uint32_t> holders(p.learners.size(), 0);
  for (std::uint32_t l : p.team_learners) ++holders[l];
  F.shared_slot.assign(p.learners.size(), -1);
  for (std::size_t l = 0; l < p.learners.size(); ++l)
    if (holders[l] > 1) F.shared_slot[l] = static_cast<int>(F.shared++);
  for (const Policy::LearnerNode& L : p.learners) {
    if (L.type == ActionType::kProgram) F.any_program = true;
    if (L.type == ActionType::kAtomic) F.any_atomic = true;
  }
  if (p.gp) F.any_program = true;
  for (const Policy::TeamNode& t : p.teams)
    if (t.count > 1) F.any_choice = true;
  if (F.any_atomic && F.info.action.kind == SpaceKind::kBox)
    throw std::invalid_argument(fmt::format("the agent has atomic actions but {} has a Box action space",
                                            f.config.env.id));
  if (F.any_program && F.outputs > p.act_registers)
    throw std::invalid_argument("action programs have fewer registers than the action has values");
  return F;
}

// ---------------------------------------------------------------------------------------------------
// The public block: sizes, the state, the entry points.

std::string public_block(const Facts& F) {
  const Policy& p = F.policy;
  const std::string& n = F.n;
  const std::string& N = F.N;
  std::string o;
  o += fmt::format("#ifndef {0}_TPG_EXPORT_H\n#define {0}_TPG_EXPORT_H\n\n", N);
  o += "#include <stddef.h>\n#include <stdint.h>\n\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  o += fmt::format("#define {}_OBS_DIM {} /* values {}_act reads from obs */\n", N, F.base_dim, n);
  o += fmt::format("#define {}_ACTION_DIM {} /* values {}_act writes to action */\n\n", N, F.action_dim, n);
  if (F.memory)
    o += fmt::format(
        "/* numpy's PCG64 (XSL-RR 128/64) with its buffered 32-bit draws; the 128-bit state in halves. */\n"
        "typedef struct {0}_pcg64 {{\n  uint64_t state_hi, state_lo, inc_hi, inc_lo;\n  uint32_t buffer;\n"
        "  int has_buffer;\n}} {0}_pcg64;\n\n",
        n);
  o += fmt::format("/* Execution state of one episode: {}_reset starts it, {}_act advances it. */\n", n, n);
  o += fmt::format("typedef struct {}_state {{\n", n);
  o += fmt::format("  uint64_t decisions; /* {}_act calls since {}_reset */\n", n, n);
  if (F.episode_regs && p.register_count > 0)
    o += fmt::format("  double reg[{}]; /* every program's registers, kept through the episode */\n",
                     p.register_count);
  if (F.periodic != PeriodicInputs::kNone)
    o += fmt::format("  double in[{}]; /* the observation with the six periodic inputs appended */\n", F.total_dim);
  if (F.shared > 0) {
    o += fmt::format("  uint64_t bid_stamp[{}]; /* learners held by several teams: decision of their last bid */\n",
                     F.shared);
    o += fmt::format("  double bid_value[{}]; /* ... and that bid */\n", F.shared);
  }
  if (F.memory) {
    o += fmt::format("  double mem[{}]; /* indexed memory: {} columns of {} cells, column by column */\n",
                     F.layout.cells(), F.layout.columns, F.layout.rows);
    o += fmt::format("  {}_pcg64 rng; /* the memory's write stream */\n", n);
  }
  o += fmt::format("}} {}_state;\n\n", n);
  o += fmt::format("void {0}_reset({0}_state *s, uint64_t seed);\n", n);
  o += fmt::format("int64_t {0}_act({0}_state *s, const double *obs, double *action);\n", n);
  o += fmt::format("size_t {}_state_size(void);\n\n", n);
  o += "#ifdef __cplusplus\n}\n#endif\n\n";
  o += fmt::format("#endif /* {}_TPG_EXPORT_H */\n", N);
  return o;
}

// ---------------------------------------------------------------------------------------------------
// The header comment.

std::string describe_space(const ActionSpace& a) {
  switch (a.kind) {
    case SpaceKind::kBox: {
      std::string b = fmt::format("Box({}): action[i] is the action program's register i clipped to [low, high]:",
                                  a.dim);
      for (std::size_t i = 0; i < a.dim; ++i) b += fmt::format(" [{:g}, {:g}]", a.low[i], a.high[i]);
      return b + "; returns 0";
    }
    case SpaceKind::kDiscrete:
      return fmt::format("Discrete({}): action[0] and the return value are the action (0..{})", a.n, a.n - 1);
    case SpaceKind::kMultiButton:
      return fmt::format(
          "{} buttons: action[i] is 1.0 when button i is pressed, else 0.0; the return value has bit i set for it",
          a.dim);
  }
  return "";
}

std::string header_comment(const Facts& F, const CExportOptions& o) {
  const AgentFile& f = *F.file;
  const Policy& p = F.policy;
  const std::string& n = F.n;
  std::uint64_t eff = 0, all = 0;
  for (std::size_t l = 0; l < p.learners.size(); ++l) {
    const Learner& L = f.graph.learner(p.learner_ids[l]);
    if (!p.gp) {
      eff += L.bid.effective.size();
      all += L.bid.instructions.size();
    }
    if (p.gp || L.action_type == ActionType::kProgram) {
      eff += L.action_program.effective.size();
      all += L.action_program.instructions.size();
    }
  }
  std::string env = f.config.env.id;
  for (const auto& [k, v] : f.config.env.params) env += fmt::format(" {}={}", k, env_param_text(k, v));
  std::string c;
  c += fmt::format("/*\n * {}: a TPG agent as standalone C99, exported by tpg {} (`tpg export --lang c`)\n", n,
                   code_version());
  if (!o.source.empty()) {
    std::string src = o.source;  // a path holding "*/" must not end the comment
    replace_all(src, "*/", "*\\/");
    c += fmt::format(" * from {}\n", src);
  }
  c += fmt::format(" *\n * agent    {} {}, generation {}, trained by tpg {}\n", to_string(f.config.algorithm),
                   to_string(f.config.action), f.generation, f.code_version);
  c += fmt::format(" * env      {}\n", env);
  if (f.config.curriculum.on()) {
    std::string t;
    for (const EnvSpec& e : f.config.curriculum.tasks) t += (t.empty() ? "" : ", ") + e.id;
    c += fmt::format(" * tasks    {} (they share the spaces below)\n", t);
  }
  if (p.gp)
    c += " * graph    one GP program\n";
  else
    c += fmt::format(" * graph    {} teams, {} learners ({} held by several teams)\n", p.teams.size(),
                     p.learners.size(), F.shared);
  c += fmt::format(" * code     {} effective instructions (of {} in the genome)\n", eff, all);
  c += fmt::format(" * registers {} per {} (\"{}\": {})\n",
                   p.gp ? p.act_registers : p.bid_registers, p.gp ? "program" : "bid program",
                   F.episode_regs ? "episode" : "decision",
                   F.episode_regs ? "kept from one decision to the next, zeroed by reset" : "zeroed before every run");
  c += " *\n * Compile with IEEE double arithmetic and without contracting a*b+c into fused multiply-adds,\n";
  c += fmt::format(" * e.g. `cc -std=c99 -O2 -ffp-contract=off -c {}.c`, and link with -lm. -ffast-math, or FMA\n", n);
  c += " * contraction on a machine that has it, changes results; so may a libm other than the one the\n";
  c += " * agent was trained with (cos, exp, log, sin).\n *\n";
  c += fmt::format(" * void {0}_reset({0}_state *s, uint64_t seed)\n", n);
  c += " *     Starts an episode as `tpg eval` does: zeroes every register";
  if (F.memory)
    c += ",\n *     clears the indexed memory and keys its write stream by `seed` (the episode's seed: then\n"
         " *     `tpg eval --seed` and this file decide alike)";
  else
    c += " (`seed` is unused: the agent\n *     has no memory)";
  c += ".\n";
  c += fmt::format(" * int64_t {0}_act({0}_state *s, const double *obs, double *action)\n", n);
  if (F.by_caller != PeriodicInputs::kNone)
    c += fmt::format(" *     One decision. obs: the environment's {} observation values followed by the six\n"
                     " *     periodic inputs ({} form, tpg-semantics.md section 9) of this step: the caller computes them",
                     F.base_dim - kPeriodicInputCount, to_string(F.by_caller));
  else
    c += fmt::format(" *     One decision. obs: the environment's {} observation values", F.base_dim);
  if (F.periodic != PeriodicInputs::kNone)
    c += fmt::format(
        ";\n *     the six periodic inputs ({} form, tpg-semantics.md section 9) are appended here, their clock\n"
        " *     counting the calls since reset (call it once per environment step)",
        to_string(F.periodic));
  c += ".\n";
  c += fmt::format(" *     {}.\n", describe_space(F.info.action));
  c += fmt::format(" * size_t {}_state_size(void)\n *     sizeof({}_state), for foreign-function callers.\n", n, n);
  c += " *\n * The state is plain data: copy it to fork an episode. Not thread-safe per state; any number of\n";
  c += " * states may run at once.\n */\n\n";
  return c;
}

// ---------------------------------------------------------------------------------------------------
// Helpers written into the file, with @n@ for the prefix.

// The interpreter's sanitize as a test and a call, not a select: each instruction has its own
// branch, predicted "finite" almost always, so the common case adds no latency to the register's
// dependency chain (the branch-free select of the interpreter, which shares one site for all
// instructions, adds about 4 cycles to every instruction; 30 % of a decision of the thesis-sized
// agent, docs/export.md).
constexpr const char* kSanitize = R"(/* The interpreter's sanitize for a value that is not finite: NaN -> 0, +-inf -> +-DBL_MAX. */
static double @n@_fix(double v) { return v != v ? 0.0 : (v > 0.0 ? DBL_MAX : -DBL_MAX); }

)";

constexpr const char* kDiscrete = R"(/* A Discrete action from an action program's register 0: floor, clamped to int64, modulo n. */
static int64_t @n@_discrete(double r, int64_t n) {
  double f;
  int64_t a;
  if (!isfinite(r)) return 0;
  f = floor(r);
  if (f >= 9.2233720368547758e18)
    a = INT64_MAX;
  else if (f <= -9.2233720368547758e18)
    a = INT64_MIN;
  else
    a = (int64_t)f;
  return ((a % n) + n) % n;
}

)";

constexpr const char* kRandom = R"(/* 64 x 64 -> 128-bit product. */
static void @n@_mul128(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo) {
  const uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
  const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
  *lo = (mid << 32) | (p00 & 0xffffffffu);
  *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

/* One LCG step: state = state * M + inc (mod 2^128), M = PCG64's multiplier. */
static void @n@_pcg_step(@n@_pcg64 *g) {
  const uint64_t m_hi = UINT64_C(0x2360ed051fc65da4), m_lo = UINT64_C(0x4385df649fccf645);
  uint64_t hi, lo;
  @n@_mul128(g->state_lo, m_lo, &hi, &lo);
  hi += g->state_hi * m_lo + g->state_lo * m_hi;
  lo += g->inc_lo;
  hi += g->inc_hi + (lo < g->inc_lo);
  g->state_hi = hi;
  g->state_lo = lo;
}

static uint64_t @n@_next64(@n@_pcg64 *g) {
  uint64_t x;
  unsigned rot;
  @n@_pcg_step(g);
  x = g->state_hi ^ g->state_lo;
  rot = (unsigned)(g->state_hi >> 58);
  return (x >> rot) | (x << ((64u - rot) & 63u));
}

static uint32_t @n@_hashmix(uint32_t v, uint32_t *h) {
  v ^= *h;
  *h *= 0x931e8875u;
  v *= *h;
  return v ^ (v >> 16);
}

static uint32_t @n@_mix(uint32_t x, uint32_t y) {
  uint32_t r = 0xca01f9ddu * x - 0x4973f715u * y;
  return r ^ (r >> 16);
}

/* numpy's Generator(PCG64(SeedSequence([seed_lo, seed_hi, purpose, 0, 0, 0, 0]))): tpg's keyed
   stream (seed, purpose, generation 0, index 0) (tpg-semantics.md section 8). */
static void @n@_stream(uint64_t seed, uint32_t purpose, @n@_pcg64 *g) {
  const uint32_t entropy[7] = {(uint32_t)seed, (uint32_t)(seed >> 32), purpose, 0, 0, 0, 0};
  uint32_t pool[4], h = 0x43b0d7e5u, w[8], k = 0x8b51f9ddu;
  uint64_t s[4], lo;
  int i, j;
  for (i = 0; i < 4; ++i) pool[i] = @n@_hashmix(entropy[i], &h);
  for (i = 0; i < 4; ++i)
    for (j = 0; j < 4; ++j)
      if (i != j) pool[j] = @n@_mix(pool[j], @n@_hashmix(pool[i], &h));
  for (i = 4; i < 7; ++i)
    for (j = 0; j < 4; ++j) pool[j] = @n@_mix(pool[j], @n@_hashmix(entropy[i], &h));
  for (i = 0; i < 8; ++i) {
    uint32_t v = pool[i % 4] ^ k;
    k *= 0x58f38dedu;
    v *= k;
    w[i] = v ^ (v >> 16);
  }
  for (i = 0; i < 4; ++i) s[i] = (uint64_t)w[2 * i] | ((uint64_t)w[2 * i + 1] << 32);
  g->inc_hi = (s[2] << 1) | (s[3] >> 63);
  g->inc_lo = (s[3] << 1) | 1u;
  g->state_hi = g->state_lo = 0;
  @n@_pcg_step(g);
  lo = g->state_lo + s[1];
  g->state_hi += s[0] + (lo < s[1]);
  g->state_lo = lo;
  @n@_pcg_step(g);
  g->has_buffer = 0;
  g->buffer = 0;
}

)";

std::string with_name(const char* text, const std::string& n) {
  std::string s = text;
  replace_all(s, "@n@", n);
  return s;
}

constexpr const char* kNext32 = R"(/* numpy's buffered 32-bit draw: one 64-bit output serves two, low half first. */
static uint32_t @n@_next32(@n@_pcg64 *g) {
  uint64_t next;
  if (g->has_buffer) {
    g->has_buffer = 0;
    return g->buffer;
  }
  next = @n@_next64(g);
  g->has_buffer = 1;
  g->buffer = (uint32_t)(next >> 32);
  return (uint32_t)next;
}

)";

/// The write stream's generator (reset keys it) and, when the agent's code writes, the write.
std::string memory_helpers(const Facts& F, bool writes) {
  const MemoryLayout& L = F.layout;
  std::string o = with_name(kRandom, F.n);
  if (!writes) return o;
  o += with_name(kNext32, F.n);
  o += fmt::format("/* Per column: a write reaches it when a 32-bit draw is below this (eq. 5.1, {} profile). */\n",
                   to_string(F.file->config.memory.profile));
  o += fmt::format("static const uint64_t {}_threshold[{}] = {{", F.n, L.columns);
  for (std::uint32_t k = 0; k < L.columns; ++k)
    o += fmt::format("{}{}UINT64_C({})", k ? "," : "", k % 6 == 0 ? "\n  " : " ", L.threshold[k]);
  o += "};\n\n";
  o += fmt::format("/* WRITE (tpg-semantics.md section 7, {} rule): registers r[0..n) into the columns{} the draws\n"
                   "   select. */\n",
                   to_string(L.write), L.write == MemoryWrite::kCell ? " (cell by cell)" : "");
  o += fmt::format("static void {0}_write({0}_state *s, const double *r, int n) {{\n", F.n);
  o += "  int k, j;\n";
  o += fmt::format("  for (k = 0; k < {}; ++k) {{\n", L.columns);
  o += fmt::format("    double *col = s->mem + k * {};\n", L.rows);
  if (L.write == MemoryWrite::kColumn) {
    o += fmt::format("    if ({}_next32(&s->rng) < {}_threshold[k])\n", F.n, F.n);
    o += "      for (j = 0; j < n; ++j) col[j] = r[j];\n";
  } else {
    o += "    for (j = 0; j < n; ++j)\n";
    o += fmt::format("      if ({}_next32(&s->rng) < {}_threshold[k]) col[j] = r[j];\n", F.n, F.n);
  }
  o += "  }\n}\n\n";
  return o;
}

std::string periodic_helper(const Facts& F) {
  std::string o = fmt::format("/* The six periodic inputs of decision i ({} form; tpg/envs/periodic_inputs.hpp). */\n",
                              to_string(F.periodic));
  o += fmt::format("static void {}_periodic(uint64_t i, double *p) {{\n", F.n);
  o += "  const double x = (double)i;\n";
  const std::string pi = c_double(3.141592653589793);
  if (F.periodic == PeriodicInputs::kHarness) {
    o += fmt::format("  const double a = 0.2 * {0} * x, b = 0.1 * {0} * x, c = 0.05 * {0} * x;\n", pi);
    o += "  p[0] = 2.0 * sin(a);\n  p[1] = 2.0 * cos(a);\n  p[2] = 2.0 * sin(b);\n  p[3] = 2.0 * cos(b);\n";
    o += "  p[4] = 2.0 * sin(c);\n  p[5] = 2.0 * cos(c);\n";
  } else {
    o += "  const double s = sin(x), c = cos(x);\n";
    o += "  p[0] = s;\n  p[1] = c;\n  p[2] = s / 2.0;\n  p[3] = c / 2.0;\n  p[4] = s / 3.0;\n  p[5] = c / 3.0;\n";
  }
  o += "}\n\n";
  return o;
}

// ---------------------------------------------------------------------------------------------------
// Programs.

/// One effective instruction as a C statement ("" when it does nothing).
std::string statement(const Facts& F, const ExecInstruction& ins) {
  const Op op = static_cast<Op>(ins.code / 2);
  const bool input = ins.code % 2 == 1;
  const std::string x = fmt::format("r{}", ins.dest);
  const std::string y = input ? fmt::format("in[{}]", ins.src) : fmt::format("r{}", ins.src);
  std::string e;
  bool finite = false;  // the result is finite whenever the registers are: no sanitize needed
  switch (op) {
    case Op::kAdd:
      e = x + " + " + y;
      break;
    case Op::kSub:
      e = x + " - " + y;
      break;
    case Op::kMul:
      e = x + " * " + y;
      break;
    case Op::kDiv:  // x unchanged when y == 0 (rare: a branch, not a select, as for sanitize)
      return fmt::format("  if ({1} != 0.0) {{\n    {0} = {0} / {1};\n    if (!(fabs({0}) <= DBL_MAX)) {0} = {2}_fix({0});\n  }}\n",
                         x, y, F.n);
    case Op::kNegIfGreater:
      e = fmt::format("{0} > {1} ? -{0} : {0}", x, y);
      finite = true;
      break;
    case Op::kNegIfLess:
      e = fmt::format("{0} < {1} ? -{0} : {0}", x, y);
      finite = true;
      break;
    case Op::kNeg:
      e = "-" + x;
      finite = true;
      break;
    case Op::kCos:
      e = fmt::format("cos({})", y);
      finite = !input;
      break;
    case Op::kLog:
      e = fmt::format("{1} > 0.0 ? log({1}) : {0}", x, y);
      finite = !input;
      break;
    case Op::kExp:
      e = fmt::format("exp({})", y);
      break;
    case Op::kRead:
      if (!F.memory) return "";
      return fmt::format("  {} = s->mem[{}]; /* read */\n", x, ins.src);
    case Op::kWrite: {
      if (!F.memory) return "";
      const std::uint32_t n = std::min(ins.src, F.layout.rows);
      std::string regs;
      for (std::uint32_t k = 0; k < n; ++k) regs += fmt::format("{}r{}", k ? ", " : "", k);
      return fmt::format("  {{\n    const double w[{}] = {{{}}};\n    {}_write(s, w, {});\n  }}\n", n, regs, F.n, n);
    }
  }
  if (e.empty()) return "";
  if (finite) return fmt::format("  {} = {};\n", x, e);
  return fmt::format("  {0} = {1};\n  if (!(fabs({0}) <= DBL_MAX)) {0} = {2}_fix({0});\n", x, e, F.n);
}

/// A program as a static function. Bids return register 0; action programs write `outputs` values.
std::string program_function(const Facts& F, const std::string& fname, const ExecInstruction* code, std::uint32_t len,
                             std::uint32_t nregs, std::uint32_t offset, bool bid, const std::string& comment) {
  std::vector<bool> read(nregs, false), written(nregs, false);
  for (std::uint32_t i = 0; i < len; ++i) {
    const ExecInstruction& ins = code[i];
    const Op op = static_cast<Op>(ins.code / 2);
    if (op == Op::kWrite) {
      if (F.memory)
        for (std::uint32_t k = 0; k < std::min(ins.src, F.layout.rows); ++k) read[k] = true;
      continue;
    }
    if (op == Op::kRead) {
      if (F.memory) written[ins.dest] = true;
      continue;
    }
    const OperandReads r = operand_reads(op);
    if (r.x) read[ins.dest] = true;
    if (r.y && ins.code % 2 == 0) read[ins.src] = true;
    written[ins.dest] = true;
  }
  const std::uint32_t outs = bid ? 1 : F.outputs;
  for (std::uint32_t k = 0; k < outs; ++k) read[k] = true;
  std::string o = fmt::format("/* {} */\n", comment);
  if (bid)
    o += fmt::format("static double {}(const double *restrict in{}) {{\n", fname,
                     F.episode_regs || F.memory ? fmt::format(", {}_state *s", F.n) : "");
  else
    o += fmt::format("static void {}(const double *restrict in{}, double *out) {{\n", fname,
                     F.episode_regs || F.memory ? fmt::format(", {}_state *s", F.n) : "");
  for (std::uint32_t k = 0; k < nregs; ++k) {
    if (!read[k] && !written[k]) continue;
    o += F.episode_regs ? fmt::format("  double r{} = s->reg[{}];\n", k, offset + k)
                        : fmt::format("  double r{} = 0.0;\n", k);
  }
  bool uses_in = false;
  std::string body;
  for (std::uint32_t i = 0; i < len; ++i) {
    const std::string st = statement(F, code[i]);
    // An input-mode instruction uses `in` only if its op reads the source (neg does not).
    const Op op = static_cast<Op>(code[i].code / 2);
    if (code[i].code % 2 == 1 && op != Op::kRead && op != Op::kWrite && operand_reads(op).y) uses_in = true;
    body += st;
  }
  if (!uses_in) o += "  (void)in;\n";
  if (F.episode_regs || F.memory) {
    bool uses_s = false;
    for (std::uint32_t k = 0; k < nregs; ++k) uses_s = uses_s || (F.episode_regs && (read[k] || written[k]));
    for (std::uint32_t i = 0; i < len && F.memory; ++i) {
      const Op op = static_cast<Op>(code[i].code / 2);
      uses_s = uses_s || op == Op::kRead || op == Op::kWrite;
    }
    if (!uses_s) o += "  (void)s;\n";
  }
  o += body;
  if (F.episode_regs)
    for (std::uint32_t k = 0; k < nregs; ++k)
      if (written[k]) o += fmt::format("  s->reg[{}] = r{};\n", offset + k, k);
  for (std::uint32_t k = 0; k < nregs; ++k)
    if (written[k] && !read[k] && !F.episode_regs) o += fmt::format("  (void)r{};\n", k);
  if (bid) {
    o += "  return r0;\n";
  } else {
    for (std::uint32_t k = 0; k < outs; ++k) o += fmt::format("  out[{}] = r{};\n", k, k);
  }
  o += "}\n\n";
  return o;
}

std::string call_args(const Facts& F) { return F.episode_regs || F.memory ? "in, s" : "in"; }

std::string programs(const Facts& F) {
  const Policy& p = F.policy;
  const AgentFile& f = *F.file;
  std::string o;
  for (std::size_t l = 0; l < p.learners.size(); ++l) {
    const Policy::LearnerNode& L = p.learners[l];
    const LearnerId id = p.learner_ids[l];
    if (!p.gp) {
      o += program_function(F, fmt::format("{}_bid_{}", F.n, l), L.bid, L.bid_len, p.bid_registers, L.bid_regs, true,
                            fmt::format("learner {} (id {}): bid program, {} effective of {} instructions", l, id,
                                        L.bid_len, f.graph.learner(id).bid.instructions.size()));
      if (F.shared_slot[l] >= 0) {
        const int k = F.shared_slot[l];
        o += fmt::format("/* learner {} is held by several teams: it bids at most once per decision */\n", l);
        o += fmt::format("static double {0}_cbid_{1}(const double *restrict in, {0}_state *s) {{\n", F.n, l);
        o += fmt::format("  if (s->bid_stamp[{0}] != s->decisions) {{\n    s->bid_value[{0}] = {1}_bid_{2}({3});\n"
                         "    s->bid_stamp[{0}] = s->decisions;\n  }}\n  return s->bid_value[{0}];\n}}\n\n",
                         k, F.n, l, call_args(F));
      }
    }
    if (L.type == ActionType::kProgram)
      o += program_function(F, fmt::format("{}_prog_{}", F.n, l), L.act, L.act_len, p.act_registers, L.act_regs, false,
                            fmt::format("learner {} (id {}): action program, {} effective of {} instructions", l, id,
                                        L.act_len, f.graph.learner(id).action_program.instructions.size()));
  }
  return o;
}

// ---------------------------------------------------------------------------------------------------
// The decision: graph traversal and output mapping.

std::string bid_call(const Facts& F, std::size_t l) {
  if (F.shared_slot[l] >= 0) return fmt::format("{}_cbid_{}(in, s)", F.n, l);
  return fmt::format("{}_bid_{}({})", F.n, l, call_args(F));
}

std::string act_function(const Facts& F) {
  const Policy& p = F.policy;
  const ActionSpace& A = F.info.action;
  const std::string& n = F.n;
  std::string o;
  o += fmt::format("int64_t {0}_act({0}_state *s, const double *obs, double *action) {{\n", n);
  o += F.periodic != PeriodicInputs::kNone ? "  const double *in = s->in;\n" : "  const double *in = obs;\n";
  if (F.any_program) o += fmt::format("  double out[{}];\n", F.outputs);
  if (F.any_choice) o += "  double best, b;\n  uint32_t w;\n";
  if (F.any_atomic) o += "  int64_t atomic;\n";
  o += "  ++s->decisions;\n";
  if (F.periodic != PeriodicInputs::kNone) {
    o += fmt::format("  memcpy(s->in, obs, {} * sizeof(double));\n", F.base_dim);
    o += fmt::format("  {0}_periodic(s->decisions - 1, s->in + {1});\n", n, F.base_dim);
  }
  if (p.gp) {
    o += fmt::format("  {}_prog_0({}, out);\n  goto program;\n", n, call_args(F));
  } else {
    std::vector<bool> listed(p.learners.size(), false);  // in the current team's `distinct`
    for (std::size_t t = 0; t < p.teams.size(); ++t) {
      const Policy::TeamNode& T = p.teams[t];
      std::string ls;
      for (std::uint32_t k = 0; k < T.count; ++k) ls += fmt::format("{}{}", k ? ", " : "", p.team_learners[T.first + k]);
      // Nothing jumps back to the root (the graph is acyclic): its block needs no label.
      o += fmt::format("{}/* team {} (id {}): learners {} */\n", t ? fmt::format("t{}: ", t) : "  ", t, p.team_ids[t], ls);
      auto action_of = [&](std::uint32_t l) {
        const Policy::LearnerNode& L = p.learners[l];
        switch (L.type) {
          case ActionType::kTeam:
            return fmt::format("goto t{};", L.target);
          case ActionType::kAtomic:
            return fmt::format("atomic = {};\n    goto atomic;", L.atomic);
          case ActionType::kProgram:
            return fmt::format("{}_prog_{}({}, out);\n    goto program;", n, l, call_args(F));
        }
        return std::string();
      };
      const std::uint32_t first = p.team_learners[T.first];
      if (T.count == 1) {
        o += fmt::format("  (void){};\n  {}\n", bid_call(F, first), action_of(first));
        continue;
      }
      o += fmt::format("  w = {};\n  best = {};\n", first, bid_call(F, first));
      for (std::uint32_t k = 1; k < T.count; ++k) {
        const std::uint32_t l = p.team_learners[T.first + k];
        o += fmt::format("  b = {};\n  if (b > best) {{\n    best = b;\n    w = {};\n  }}\n", bid_call(F, l), l);
      }
      // One case per distinct learner (one listed twice bids once, its first listing wins); the last
      // is the default, so the switch always jumps.
      std::vector<std::uint32_t> distinct;
      for (std::uint32_t k = 0; k < T.count; ++k) {
        const std::uint32_t l = p.team_learners[T.first + k];
        if (!listed[l]) {
          listed[l] = true;
          distinct.push_back(l);
        }
      }
      for (std::uint32_t l : distinct) listed[l] = false;
      o += "  switch (w) {\n";
      for (std::size_t k = 0; k < distinct.size(); ++k)
        o += fmt::format("  {}:\n    {}\n",
                         k + 1 == distinct.size() ? std::string("default") : fmt::format("case {}", distinct[k]),
                         action_of(distinct[k]));
      o += "  }\n";
    }
  }
  if (F.any_program) {
    o += "program:\n";
    switch (A.kind) {
      case SpaceKind::kBox:
        for (std::size_t i = 0; i < A.dim; ++i)
          o += fmt::format("  action[{0}] = out[{0}] < {1} ? {1} : ({2} < out[{0}] ? {2} : out[{0}]);\n", i,
                           c_double(A.low[i]), c_double(A.high[i]));
        o += "  return 0;\n";
        break;
      case SpaceKind::kDiscrete:
        o += fmt::format("  {{\n    const int64_t a = {}_discrete(out[0], {});\n    action[0] = (double)a;\n    return a;\n  }}\n",
                         n, A.n);
        break;
      case SpaceKind::kMultiButton: {
        o += "  {\n    int64_t m = 0;\n";
        for (std::size_t i = 0; i < A.dim; ++i)
          o += fmt::format("    if (out[{0}] > 0.0) m |= (int64_t)(UINT64_C(1) << {0});\n", i);
        for (std::size_t i = 0; i < A.dim; ++i) o += fmt::format("    action[{0}] = (double)((m >> {0}) & 1);\n", i);
        o += "    return m;\n  }\n";
        break;
      }
    }
  }
  if (F.any_atomic) {
    o += "atomic:\n";
    if (A.kind == SpaceKind::kDiscrete) {
      o += "  action[0] = (double)atomic;\n  return atomic;\n";
    } else {
      // TPGd on buttons (vizdoom-scenarios.md section 0): atomic 0 is the no-op, a >= 1 presses
      // button a - 1 alone; over every combination (n = 2^dim) atomic a presses the buttons of its bits.
      if (A.n != static_cast<std::int64_t>(A.dim) + 1)
        o += "  {\n    const int64_t m = atomic;\n";
      else
        o += "  {\n    const int64_t m = atomic > 0 ? (int64_t)(UINT64_C(1) << (atomic - 1)) : 0;\n";
      for (std::size_t i = 0; i < A.dim; ++i) o += fmt::format("    action[{0}] = (double)((m >> {0}) & 1);\n", i);
      o += "    return m;\n  }\n";
    }
  }
  o += "}\n\n";
  return o;
}

std::string reset_function(const Facts& F) {
  const std::string& n = F.n;
  std::string o = fmt::format("void {0}_reset({0}_state *s, uint64_t seed) {{\n", n);
  o += "  memset(s, 0, sizeof *s);\n";
  if (F.memory) {
    // tpg eval's cold memory (EvalMemory): key = stream(seed, memory key).next_uint64(), writes from
    // stream(key, memory write).
    o += fmt::format("  {{\n    {}_pcg64 k;\n", n);
    o += fmt::format("    {}_stream(seed, {}u, &k);\n", n, static_cast<std::uint32_t>(Purpose::kMemoryKey));
    o += fmt::format("    {0}_stream({0}_next64(&k), {1}u, &s->rng);\n  }}\n", n,
                     static_cast<std::uint32_t>(Purpose::kMemoryWrite));
  } else {
    o += "  (void)seed;\n";
  }
  o += "}\n\n";
  o += fmt::format("size_t {0}_state_size(void) {{ return sizeof({0}_state); }}\n", n);
  return o;
}

}  // namespace

bool is_c_identifier(std::string_view s) {
  if (s.empty() || s.size() > 64) return false;
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!alpha(s[0])) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) { return alpha(c) || (c >= '0' && c <= '9'); });
}

std::string export_c_header(const AgentFile& file, const CExportOptions& options) {
  const Facts F = gather(file, options);
  return header_comment(F, options) + public_block(F);
}

std::string export_c(const AgentFile& file, const CExportOptions& options) {
  const Facts F = gather(file, options);
  std::string o = header_comment(F, options);
  o += public_block(F);
  o += "\n#include <float.h>\n#include <math.h>\n#include <string.h>\n\n";
  const std::string code = programs(F);
  if (code.find(F.n + "_fix(") != std::string::npos) o += with_name(kSanitize, F.n);
  if (F.any_program && F.info.action.kind == SpaceKind::kDiscrete) o += with_name(kDiscrete, F.n);
  if (F.memory) o += memory_helpers(F, code.find(F.n + "_write(") != std::string::npos);
  if (F.periodic != PeriodicInputs::kNone) o += periodic_helper(F);
  o += code;
  o += act_function(F);
  o += reset_function(F);
  return o;
}

}  // namespace tpg
