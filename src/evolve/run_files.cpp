// The files of a run folder (docs/files.md): log.csv (one row per generation, appended with an fsync),
// champion.json and top/agent_{1..k}.json (the ranking of the last TPG generation, for the
// post-training selection of thesis 6.4.2), checkpoint.json (with memory.json in population scope), and
// resuming a run from them. Not the thesis's; every file is written atomically (style.md).
#include <fmt/format.h>
#include <algorithm>
#include <charconv>
#include <optional>
#include <sstream>
#include <string_view>

#include "tpg/evolve/selection.hpp"
#include "tpg/evolve/trainer.hpp"
#include "tpg/version.hpp"
#include "trainer_internal.hpp"

namespace tpg {

using trainer_detail::checkpoint_path;

std::string log_header(bool curriculum, bool steps) {
  return std::string(
             "generation,wall_s,cpu_s,evaluated,fit_min,fit_mean,fit_max,best_ever,champ_mean,champ_sd,"
             "champ_teams,champ_learners,champ_learners_bidding,champ_learners_winning,champ_inst_reach_all,"
             "champ_inst_reach_eff,champ_inst_exec_all,champ_inst_exec_eff,roots,teams,learners,"
             "hitchhikers_removed,deleted,children,population,phase,phase_generation,stall,sbb_best,sbb_teams,"
             "sbb_learners,external_teams") +
         (curriculum ? ",task,window,task_best,task_mean" : "") + (steps ? ",env_steps" : "");
}

namespace {
// The schema a run's log.csv has: 4 with env_steps, 3 with a curriculum, else 2 (docs/files.md), and
// the comment line that states it.
int log_schema(bool curriculum, bool steps) {
  return steps ? kStepsLogSchemaVersion : curriculum ? kCurriculumLogSchemaVersion : kLogSchemaVersion;
}
constexpr std::string_view kSchemaLine = "# tpg log.csv schema ";
}  // namespace

std::string log_preamble(bool curriculum, bool steps) {
  return fmt::format("{}{}\n{}\n", kSchemaLine, log_schema(curriculum, steps), log_header(curriculum, steps));
}

std::string log_before(const std::filesystem::path& path, std::uint32_t generation, bool curriculum, bool steps) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return log_preamble(curriculum, steps);
  const std::string text = read_file(path);
  std::string kept;
  std::size_t columns = 0;  // of the header line, once read
  // The resumed run appends its own rows: a log of another schema (an older run, another kind of
  // run, a hand-edited header) would end up with rows that do not fit its header.
  const int schema = log_schema(curriculum, steps);
  const std::string expected = log_header(curriculum, steps);
  std::optional<std::uint32_t> next;
  std::size_t begin = 0;
  for (std::size_t line_no = 1; begin < text.size(); ++line_no) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // a partial last line: an append the interruption cut short
    const std::string_view line(text.data() + begin, end - begin);
    begin = end + 1;
    auto fail = [&](const std::string& what) {
      throw FileError(
          fmt::format("{}: line {}: {}; expected a tpg log.csv (docs/files.md)", path.string(), line_no, what));
    };
    if (line.rfind(kSchemaLine, 0) == 0 && line.substr(kSchemaLine.size()) != std::to_string(schema))
      throw FileError(fmt::format("{}: line {}: schema {}; expected schema {}, the log of this run (docs/files.md)",
                                  path.string(), line_no, line.substr(kSchemaLine.size()), schema));
    if (line.empty() || line[0] == '#') {
      kept += std::string(line) + "\n";
      continue;
    }
    const std::size_t commas = static_cast<std::size_t>(std::count(line.begin(), line.end(), ','));
    if (line.rfind("generation,", 0) == 0) {
      if (line != expected) {
        // The first column that differs, by position.
        auto split = [](std::string_view csv) {
          std::vector<std::string_view> names;
          for (std::size_t from = 0;;) {
            const std::size_t comma = csv.find(',', from);
            names.push_back(csv.substr(from, comma == std::string_view::npos ? csv.npos : comma - from));
            if (comma == std::string_view::npos) return names;
            from = comma + 1;
          }
        };
        const std::vector<std::string_view> found = split(line), wanted = split(expected);
        std::size_t i = 0;
        while (i < found.size() && i < wanted.size() && found[i] == wanted[i]) ++i;
        throw FileError(fmt::format(
            "{}: line {}: header column {} is {} where the log of this run (schema {}, {} columns) has {}; expected "
            "that schema's header (docs/files.md)",
            path.string(), line_no, i + 1,
            i < found.size() ? fmt::format("'{}'", found[i])
                             : fmt::format("missing (the header has {} columns)", found.size()),
            schema, wanted.size(), i < wanted.size() ? fmt::format("'{}'", wanted[i]) : std::string("none")));
      }
      columns = commas + 1;
      kept += std::string(line) + "\n";
      continue;
    }
    if (columns == 0) fail("a row before the header line");
    const std::string_view field = line.substr(0, line.find(','));
    std::uint32_t gen = 0;
    const auto [p, err] = std::from_chars(field.data(), field.data() + field.size(), gen);
    if (err != std::errc{} || p != field.data() + field.size() || field.empty())
      fail(fmt::format("generation '{}' is not an integer in [0, 4294967295]", field));
    if (commas + 1 != columns) fail(fmt::format("{} columns where the header has {}", commas + 1, columns));
    if (next && gen != *next)
      fail(fmt::format("the row of generation {} follows the row of generation {}", gen, *next - 1));
    if (gen >= generation) break;  // written after the checkpoint: the resumed run writes it again
    next = gen + 1;
    kept += std::string(line) + "\n";
  }
  return columns == 0 ? log_preamble(curriculum, steps) : kept;
}

namespace {

// The first line in which the two configs' TOML differ: what a refusal shows of two runs' configs.
std::pair<std::string, std::string> first_difference(const RunConfig& a, const RunConfig& b) {
  std::istringstream ta(to_toml(a)), tb(to_toml(b));
  std::string la, lb;
  while (std::getline(ta, la) && std::getline(tb, lb) && la == lb) {
  }
  return {la, lb};
}

}  // namespace

// A resumed run (Trainer::resume): the checkpoint's state, its top/ ranking, log.csv cut at its generation.
Trainer::Trainer(CheckpointData data, std::filesystem::path out_dir, int threads)
    : config_(std::move(data.config)),
      out_dir_(std::move(out_dir)),
      graph_(std::move(data.graph)),
      generation_(data.generation),
      best_ever_(data.best_ever),
      stall_(data.stall),
      hitchhikers_removed_(data.hitchhikers_removed),
      env_steps_(data.env_steps),
      restarts_(data.restarts),
      restart_from_(data.restart_from),
      tpg_generations_(data.tpg_generations),
      sbb_(std::move(data.sbb)),
      memory_chains_(std::move(data.memory_chains)) {
  init_common(threads);
  load_top_agents();  // first: a refused top/ leaves log.csv as it was
  const auto log_path = out_dir_ / "log.csv";
  write_file_atomic(log_path, log_before(log_path, generation_, config_.curriculum.on(), logs_steps(config_)));
}

std::unique_ptr<Trainer> Trainer::resume(const std::filesystem::path& out_dir, int threads) {
  CheckpointData data = read_checkpoint(checkpoint_path(out_dir));
  // A checkpoint resumes only the run it came from: its config must be the folder's config.toml
  // (G aside, which --generations extends), or a population would continue under another env or
  // other parameters.
  const auto config_path = out_dir / "config.toml";
  std::error_code ec;
  if (std::filesystem::exists(config_path, ec)) {
    RunConfig folder = load_config(config_path, ConfigOrigin::kRecorded);  // written by `tpg train`
    folder.evo.G = data.config.evo.G;
    if (!(folder == data.config)) {
      const auto [la, lb] = first_difference(data.config, folder);
      throw FileError(
          fmt::format("{}: config_toml disagrees with {}: `{}` in the checkpoint, `{}` in config.toml; a "
                      "checkpoint resumes only the run it came from",
                      checkpoint_path(out_dir).string(), config_path.string(), la, lb));
    }
  }
  return std::unique_ptr<Trainer>(new Trainer(std::move(data), out_dir, threads));
}

void Trainer::append_log(const GenerationStats& s) const {
  std::string row =
      fmt::format("{},{:.3f},{:.3f},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},", s.generation,
                  s.wall_s, s.cpu_s, s.evaluated, s.fit_min, s.fit_mean, s.fit_max, s.best_ever, s.champ_mean,
                  s.champ_sd, s.champ.teams, s.champ.learners, s.champ.learners_bidding, s.champ.learners_winning,
                  s.champ.inst_reach_all, s.champ.inst_reach_eff, s.champ.inst_exec_all, s.champ.inst_exec_eff, s.roots,
                  s.teams, s.learners, s.hitchhikers_removed, s.deleted, s.children) +
      fmt::format("{},{},{},{},{},{},{},{}", s.sbb_row ? "sbbr" : "tpg", s.phase, s.phase_generation, s.stall,
                  s.sbb_best, s.sbb_teams, s.sbb_learners, s.external_teams);
  // Curriculum runs (log schema 3): the task in play and its game scores.
  if (config_.curriculum.on()) row += fmt::format(",{},{},{},{}", s.task, s.window, s.task_best, s.task_mean);
  // Runs with a step-saving option (log schema 4): the steps the generation played.
  if (logs_steps(config_)) row += fmt::format(",{}", s.env_steps);
  // One write and an fsync per row: an interrupted run leaves at most one partial last line, which
  // resuming drops (log_before).
  append_file_synced(out_dir_ / "log.csv", row + "\n");
}

CheckpointData Trainer::checkpoint_data() const {
  CheckpointData c;
  c.config = config_;
  c.graph = graph_;
  c.generation = generation_;
  c.best_ever = best_ever_;
  c.stall = stall_;
  c.hitchhikers_removed = hitchhikers_removed_;
  c.env_steps = env_steps_;
  c.restarts = restarts_;
  c.restart_from = restart_from_;
  c.tpg_generations = tpg_generations_;
  c.sbb = sbb_;
  c.memory_chains = memory_chains_;
  c.code_version = code_version();
  return c;
}

void Trainer::save_checkpoint() const {
  // The population's memory beside the champions, for `tpg eval --memory` (a warm start).
  if (config_.memory.scope == MemoryScope::kPopulation)
    write_file_atomic(out_dir_ / "memory.json",
                      memory_snapshot_json(memory_layout_.columns, memory_layout_.rows, memory_chains_));
  // top/ first: a checkpoint.json on disk always comes with the top agents of its ranking.
  write_top_agents();
  write_file_atomic(checkpoint_path(out_dir_), checkpoint_json(checkpoint_data()));
}

// champion.json and top/agent_1.json are one agent by construction: both are serialised from the same
// stored ranking (write_champion), taken when the generation's roots have just been evaluated and
// before truncation. A ranking taken after refill would miss a champion that a child now points at
// (it is no longer a root) and break fitness ties differently.
std::string Trainer::top_agent_json(std::size_t i) const {
  AgentFile f = top_[i];
  f.config = config_;  // the run's config now (G may have been extended on resume)
  return agent_file_json(f, env_);
}

void Trainer::write_top_agents() const {
  if (top_.empty()) return;  // no TPG generation yet: nothing ranked (first SBBr phase)
  std::error_code ec;
  if (std::filesystem::exists(out_dir_ / "top", ec) && !std::filesystem::is_directory(out_dir_ / "top", ec))
    throw FileError(fmt::format("cannot write {}: it is not a directory", (out_dir_ / "top").string()));
  std::filesystem::create_directories(out_dir_ / "top");
  for (std::size_t i = 0; i < top_.size(); ++i)
    write_file_atomic(out_dir_ / "top" / fmt::format("agent_{}.json", i + 1), top_agent_json(i));
  write_file_atomic(out_dir_ / "champion.json", top_agent_json(0));
}

std::vector<std::uint64_t> Trainer::snapshots_due(std::uint64_t before, std::uint64_t after) const {
  std::vector<std::uint64_t> due;
  for (const std::uint64_t s : config_.saving.snapshot_env_steps)
    if (before < s && s <= after) due.push_back(s);
  return due;
}

// A snapshot is a run folder that `tpg analyze`, `tpg eval` and `tpg report` read as any other. Its
// files are written whole and atomically; a run stopped before its next checkpoint redoes the
// generation on resume and writes the same bytes again.
void Trainer::write_snapshot(std::uint64_t steps, const std::vector<AgentFile>& ranked) const {
  const std::filesystem::path dir = out_dir_ / "snapshots" / fmt::format("steps_{}", steps);
  std::filesystem::create_directories(dir / "top");
  write_file_atomic(dir / "config.toml", to_toml(config_));  // the run's config now (G as --generations set it)
  write_file_atomic(dir / "log.csv", read_file(out_dir_ / "log.csv"));
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    AgentFile f = ranked[i];
    f.config = config_;
    const std::string text = agent_file_json(f, env_);
    write_file_atomic(dir / "top" / fmt::format("agent_{}.json", i + 1), text);
    if (i == 0) write_file_atomic(dir / "champion.json", text);
  }
}

void Trainer::write_champion(std::size_t k) {
  const std::vector<TeamId> ranked = rank_roots(graph_);
  if (ranked.empty()) return;
  top_.clear();
  for (std::size_t i = 0; i < k && i < ranked.size(); ++i) {
    AgentFile f;
    f.graph = extract_agent(graph_, ranked[i]);
    f.root = ranked[i];
    f.generation = generation_;
    f.code_version = code_version();
    top_.push_back(std::move(f));
  }
  write_file_atomic(out_dir_ / "champion.json", top_agent_json(0));
}

// After a resume the ranking is the one the checkpoint's top/ files were written from (save_checkpoint
// writes them first); they are re-read so that a resumed run that ranks nothing new before its end
// writes what the uninterrupted run would.
void Trainer::load_top_agents() {
  top_.clear();
  for (std::size_t i = 1;; ++i) {
    const auto path = out_dir_ / "top" / fmt::format("agent_{}.json", i);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) break;
    AgentFile f;
    try {
      f = read_agent_file(path);
    } catch (const FileError&) {
      // Unreadable (an older format, damage): rank afresh at the next TPG generation instead.
      top_.clear();
      return;
    }
    // An agent of another run (another env, config or seed) would be written back as this run's
    // ranking, champion.json included: refuse it as a checkpoint of another run is refused (G aside,
    // which --generations extends).
    RunConfig own = config_;
    own.evo.G = f.config.evo.G;
    if (!(f.config == own)) {
      const auto [la, lb] = first_difference(f.config, own);
      throw FileError(
          fmt::format("{}: config_toml disagrees with the run in {}: `{}` in the agent, `{}` in the run's "
                      "config; top/ holds only the run's own agents",
                      path.string(), out_dir_.string(), la, lb));
    }
    f.config = RunConfig{};
    top_.push_back(std::move(f));
  }
}

}  // namespace tpg
