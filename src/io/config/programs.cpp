// The config's Programs section (thesis 2.4.1, Algorithm 2): the op set and its presets
// (tpg-semantics.md section 1), registers, program sizes, and Algorithm 2's probabilities and loop.
#include <algorithm>
#include <array>

#include "config_internal.hpp"
#include "tpg/core/instruction.hpp"

namespace tpg::config_detail {
namespace {

constexpr std::array<std::string_view, 4> kPresetNames{"pytpg", "thesis-text", "full", "memory"};

std::vector<std::string> pytpg_ops() { return {"add", "sub", "mul", "div", "neg_if_less", "cos"}; }
std::vector<std::string> thesis_text_ops() { return {"add", "sub", "mul", "div", "neg_if_greater", "cos"}; }

std::vector<std::string> all_op_names() {
  std::vector<std::string> names;
  for (std::uint8_t i = 0; i < kOpCount; ++i) names.emplace_back(op_name(static_cast<Op>(i)));
  return names;
}

bool is_known_preset(const std::string& name) {
  return std::find(kPresetNames.begin(), kPresetNames.end(), name) != kPresetNames.end();
}

void read_ops(const KeyReader& r, std::vector<std::string>& ops, Profile profile) {
  const std::string_view expect = r.entry("ops").expect;
  const toml::node* n = r.find("ops");
  if (!n) return;
  if (const auto* s = n->as_string()) {
    if (!is_known_preset(s->get()))
      r.fail(fmt::format("key 'ops' = {}: {}", render(*n), unknown_preset_message(s->get())));
    ops = op_preset(s->get(), profile);  // "full" and "memory" extend the profile's preset
  } else if (const auto* a = n->as_array()) {
    ops.clear();
    for (const toml::node& e : *a) {
      if (!e.is_string()) r.wrong_type("ops", *n, expect);
      ops.push_back(e.as_string()->get());
    }
    if (ops.empty()) r.out_of_range("ops", "[]", expect);
  } else {
    r.wrong_type("ops", *n, expect);
  }
  const std::vector<std::string> known = all_op_names();
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string& op = ops[i];
    if (!op_from_name(op)) {
      std::string msg = fmt::format("key 'ops' = {} has the unknown op {}; expected op names from {}", render(*n),
                                    quote(op), join_quoted(known));
      if (auto s = closest(op, known)) msg += fmt::format("; did you mean {}?", quote(*s));
      r.fail(msg);
    }
    if (std::find(ops.begin(), ops.begin() + static_cast<std::ptrdiff_t>(i), op) !=
        ops.begin() + static_cast<std::ptrdiff_t>(i))
      r.fail(fmt::format("key 'ops' = {} lists {} twice; expected each op at most once", render(*n), quote(op)));
  }
}

}  // namespace

std::vector<std::string> preset_names() { return {kPresetNames.begin(), kPresetNames.end()}; }

std::string unknown_preset_message(const std::string& name) {
  std::string msg = fmt::format("unknown op preset {}; expected one of {}", quote(name), join_quoted(preset_names()));
  if (auto s = closest(name, preset_names())) msg += fmt::format("; did you mean {}?", quote(*s));
  return msg;
}

bool uses_memory_ops(const std::vector<std::string>& ops) {
  return std::find(ops.begin(), ops.end(), "read") != ops.end() ||
         std::find(ops.begin(), ops.end(), "write") != ops.end();
}

void read_programs(const KeyReader& r, RunConfig& c) {
  read_ops(r, c.ops, c.profile);
  r.get_enum("registers", {RegisterMode::kEpisode, RegisterMode::kDecision}, c.registers);
  EvolutionParams& p = c.evo;
  r.get("prog_maxInit", p.prog_maxInit);
  r.get("prog_regs", p.prog_regs);
  r.get("actProg_maxInit", p.actProg_maxInit);
  r.get("actProg_regs", p.actProg_regs);
  r.get("prog_max", p.prog_max);
  r.get_enum("mutation_loop", {MutationLoop::kUntilChanged, MutationLoop::kOnce}, p.mutation_loop);
  r.get("inst_del", p.inst_del);
  r.get("inst_add", p.inst_add);
  r.get("inst_swp", p.inst_swp);
  r.get("inst_mut", p.inst_mut);
}

void check_programs(const KeyReader& r, const RunConfig& c) {
  const EvolutionParams& p = c.evo;
  if (p.prog_max != 0 && (p.prog_max < p.prog_maxInit || p.prog_max < p.actProg_maxInit))
    r.out_of_range("prog_max", r.shown("prog_max", p.prog_max),
                   fmt::format("0 (no cap) or an integer >= prog_maxInit ({}) and actProg_maxInit ({})", p.prog_maxInit,
                               p.actProg_maxInit));
  // Algorithm 2's loop repeats until the program changes: with these at zero it would never end.
  if (p.mutation_loop == MutationLoop::kUntilChanged && p.inst_add == 0 && p.inst_mut == 0)
    r.fail(
        "keys 'inst_add' = 0 and 'inst_mut' = 0 are both zero with mutation_loop = \"until_changed\"; expected "
        "at least one > 0 (only they always change a program, and the loop repeats until it changes)");
}

void write_programs(TomlWriter& w, const RunConfig& c) {
  const EvolutionParams& p = c.evo;
  w.heading("Programs (thesis 2.4.1, Algorithm 2)");
  std::string ops = "[";
  for (std::size_t i = 0; i < c.ops.size(); ++i) ops += (i ? ", " : "") + quote(c.ops[i]);
  w.line("ops", ops + "]");
  w.line("registers", w.s(to_string(c.registers)));
  w.line("prog_maxInit", w.u(p.prog_maxInit));
  w.line("prog_regs", w.u(p.prog_regs));
  w.line("actProg_maxInit", w.u(p.actProg_maxInit));
  w.line("actProg_regs", w.u(p.actProg_regs));
  w.line("prog_max", w.u(p.prog_max));
  w.line("mutation_loop", w.s(to_string(p.mutation_loop)));
  w.line("inst_del", w.d(p.inst_del));
  w.line("inst_add", w.d(p.inst_add));
  w.line("inst_swp", w.d(p.inst_swp));
  w.line("inst_mut", w.d(p.inst_mut));
}

}  // namespace tpg::config_detail

namespace tpg {

std::vector<std::string> op_preset(const std::string& name, Profile profile) {
  using namespace config_detail;
  std::vector<std::string> base = profile == Profile::kPytpg ? pytpg_ops() : thesis_text_ops();
  if (name == "pytpg") return pytpg_ops();
  if (name == "thesis-text") return thesis_text_ops();
  if (name == "full") {
    base.insert(base.end(), {"log", "exp"});
    return base;
  }
  if (name == "memory") {
    base.insert(base.end(), {"read", "write"});
    return base;
  }
  throw ConfigError(unknown_preset_message(name));
}

}  // namespace tpg
