#!/usr/bin/env python3
"""Writes the malformed-input corpus of tests/unit/test_malformed.cpp (issue 11) from the three valid
base files here (a CartPole-v1 TPGd champion and checkpoint, a Pendulum-v1 TPGr+SBBr checkpoint in its
first SBBr phase). Each case: kind (the reader), file, and the message the reader must give (a part of
it, after the file name, which the test checks separately). Run from anywhere; rewrites the folders
config/ agent/ checkpoint/ log/ wad/ and cases.json."""
import json, os, shutil, struct

here = os.path.dirname(os.path.abspath(__file__))
os.chdir(here)
cases = []


def case(kind, name, content, message):
    os.makedirs(kind, exist_ok=True)
    path = f"{kind}/{name}"
    mode = "wb" if isinstance(content, bytes) else "w"
    with open(path, mode) as f:
        f.write(content)
    cases.append({"kind": kind, "file": path, "message": message})


def load(name):
    with open(name) as f:
        return json.load(f)


def dump(d):
    return json.dumps(d, indent=1) + "\n"


for d in ("config", "agent", "checkpoint", "log", "wad"):
    shutil.rmtree(d, ignore_errors=True)

# --- configs (load_config)
env = 'env = "CartPole-v1"\naction = "discrete"\n'
case("config", "empty.toml", "", "key 'env' is missing")
case("config", "N_u32max.toml", env + "N = 4294967295\n", "key 'N' = 4294967295 is out of range; expected an integer in [2, 65536]")
case("config", "N_1e8.toml", env + "N = 1e8\n", "key 'N' = 100000000.0 has the wrong type")
case("config", "prog_maxInit_u32max.toml", env + "prog_maxInit = 4294967295\n", "key 'prog_maxInit' = 4294967295 is out of range; expected an integer in [1, 65536]")
case("config", "team_maxInit_1e6.toml", env + "team_maxInit = 1000000\nteam_max = 0\n", "key 'team_maxInit' = 1000000 is out of range")
case("config", "e_u32max.toml", env + "e = 4294967295\n", "key 'e' = 4294967295 is out of range; expected an integer in [1, 65536]")
case("config", "actProg_maxInit_1e9.toml", 'env = "Pendulum-v1"\naction = "program"\nactProg_maxInit = 1000000000\n', "key 'actProg_maxInit' = 1000000000 is out of range")
case("config", "N_times_e.toml", env + "N = 65536\ne = 65536\n", "keys 'N' = 65536 and 'e' = 65536 ask for 4294967296 episodes per generation; expected N x e <= 1048576")
case("config", "seed_negative.toml", env + "seed = -1\n", "key 'seed' = -1 is out of range; expected an integer in [0, 9223372036854775807]")
case("config", "seed_2_64.toml", env + "seed = 18446744073709551615\n", "TOML syntax error at line 3")
case("config", "env_params_bogus.toml", env + "[env_params]\nbogus = 1.0\n", "key 'env_params': CartPole-v1: unknown parameter 'bogus'")
case("config", "rampancy_huge.toml", env + "rampancy = [1, 1, 4294967295]\n", "key 'rampancy' = [1, 1, 4294967295] is out of range")

# --- agent files (read_agent_file)
base = load("base_agent.json")


def agent(name, edit, message):
    d = load("base_agent.json")
    text = edit(d)
    case("agent", name, text if isinstance(text, (str, bytes)) else dump(d), message)


def set_(path, value):
    def edit(d):
        o = d
        for k in path[:-1]:
            o = o[k]
        o[path[-1]] = value
    return edit


agent("learner_id_near_max.json", set_(["learners", 0, "id"], 67108863), "field 'learners[0].id' = 67108863 is out of range; expected an integer in [0, 1048575]")
agent("team_id_float.json", lambda d: dump(d).replace('"id": 1,', '"id": 4294967296.0,', 1), "field 'teams[0].id' = 4294967296.0 has the wrong type; expected an integer in [0, 1048575]")
agent("uid_1e74.json", lambda d: dump(d).replace('"meta": [', '"meta": [1.1e74, 0, 0, 0, 0], "x": [', 1), "has the wrong type; expected an integer in [0, 18446744073709551615]")
agent("fitness_string.json", set_(["teams", 0, "fitness"], "high"), "field 'teams[0].fitness' = \"high\" has the wrong type; expected a number or \"inf\"/\"-inf\"/\"nan\"")
agent("number_1e400.json", lambda d: dump(d).replace('"generation": ', '"generation": 1e400, "g": ', 1), "not valid JSON for tpg: number overflow parsing '1e400'")
agent("env_number.json", set_(["env"], 5), "field 'env' = 5 has the wrong type; expected an object")
agent("generation_negative.json", set_(["generation"], -1), "field 'generation' = -1 is out of range; expected an integer in [0, 4294967295]")
agent("generation_2_32.json", set_(["generation"], 4294967296), "field 'generation' = 4294967296 is out of range; expected an integer in [0, 4294967295]")
agent("root_missing.json", lambda d: d.pop("root"), "field 'root' is missing")
agent("root_not_root.json", set_(["root"], 7), "field 'root' = 7 is not a root team of the file")
agent("version_string.json", set_(["version"], "1"), "tpg-agent version \"1\" is not supported")
agent("instruction_op.json", set_(["learners", 0, "bid", 0, 1], 99), "field 'learners[0].bid[0][1]' = 99 is out of range; expected an integer in [0, 11]")
agent("instruction_short.json", set_(["learners", 0, "bid", 0], [0, 1]), "field 'learners[0].bid[0]' = [0,1] has the wrong type; expected an instruction [mode, op, dest, src]")
agent("atomic_2_63.json", lambda d: dump(d).replace('"atomic": ', '"atomic": 9223372036854775808, "a": ', 1), "is out of range; expected an integer in [-9223372036854775808, 9223372036854775807]")
agent("config_other_env.json", lambda d: dump(d).replace('env = \\"CartPole-v1\\"', 'env = \\"Acrobot-v1\\"'), "field 'env.id' = \"CartPole-v1\" disagrees with config_toml (env = \"Acrobot-v1\")")
agent("config_env_params.json", lambda d: dump(d).replace('[env_params]\\n', '[env_params]\\nbogus = 1.0\\n'), "(config_toml): key 'env_params': CartPole-v1: unknown parameter 'bogus'")
agent("origin_2.json", set_(["teams", 0, "meta", 3], 2), "field 'teams[0].meta[3]' = 2 is out of range; expected an integer in [0, 1]")
# Instructions the run could not have made: a dest past the program's registers (once wrapped modulo
# prog_regs), an op outside the file's op set, a memory op without a memory.
agent("instruction_dest.json", set_(["learners", 0, "bid", 0, 2], 8), "field 'learners[0].bid[0][2]' = 8 is out of range; expected an integer in [0, 7] (a register of the bid program: prog_regs = 8)")
agent("instruction_read_no_memory.json", set_(["learners", 0, "bid", 0, 1], 10), "field 'learners[0].bid[0][1]' = 10 (read) is a memory op, but the run has no memory (memory_scope = \"off\"); expected an op of its op set: 0 (add), 1 (sub), 2 (mul), 3 (div), 5 (neg_if_less), 7 (cos)")
agent("instruction_write_no_memory.json", set_(["learners", 1, "bid", 0, 1], 11), "field 'learners[1].bid[0][1]' = 11 (write) is a memory op, but the run has no memory")
agent("instruction_op_not_in_ops.json", set_(["learners", 0, "bid", 0, 1], 9), "field 'learners[0].bid[0][1]' = 9 (exp) is not in the run's op set (config_toml's ops); expected one of 0 (add), 1 (sub), 2 (mul), 3 (div), 5 (neg_if_less), 7 (cos)")
agent("action_atomic_and_team.json", set_(["learners", 0, "action"], {"atomic": 0, "team": 1}), "field 'learners[0].action' = {\"atomic\":0,\"team\":1} holds more than one of \"atomic\", \"team\" and \"program\"; expected exactly one")
agent("fitness_nan.json", set_(["teams", 0, "fitness"], "nan"), "field 'teams[0].fitness' = \"nan\" is not a fitness; expected a number, \"inf\"/\"-inf\" or null")
# Top-level fields that restate config_toml or the environment and contradict them.
agent("prog_regs_contradicts.json", set_(["prog_regs"], 4), "field 'prog_regs' = 4 disagrees with config_toml (prog_regs = 8)")
agent("actProg_regs_contradicts.json", set_(["actProg_regs"], 2), "field 'actProg_regs' = 2 disagrees with config_toml (actProg_regs = 8)")
agent("registers_contradicts.json", set_(["registers"], "decision"), "field 'registers' = \"decision\" disagrees with config_toml (registers = \"episode\")")
agent("ops_contradicts.json", set_(["ops"], ["add", "sub"]), "field 'ops' = [\"add\",\"sub\"] disagrees with config_toml (ops = [\"add\",\"sub\",\"mul\",\"div\",\"neg_if_less\",\"cos\"])")
agent("algorithm_contradicts.json", set_(["algorithm"], "sbb"), "field 'algorithm' = \"sbb\" disagrees with config_toml (algorithm = \"tpg\")")
agent("action_contradicts.json", set_(["action"], "program"), "field 'action' = \"program\" disagrees with config_toml (action = \"discrete\")")
agent("memory_contradicts.json", set_(["memory"], {"scope": "population", "columns": 100, "rows": 8}), "field 'memory' = {\"columns\":100,\"rows\":8,\"scope\":\"population\"} disagrees with config_toml (memory_scope = \"off\"; expected null)")
agent("action_space_contradicts.json", set_(["env", "action_space"], {"kind": "discrete", "n": 3}), "field 'env.action_space' = {\"kind\":\"discrete\",\"n\":3} disagrees with CartPole-v1 (expected {\"kind\":\"discrete\",\"n\":2})")
agent("max_episode_steps_contradicts.json", set_(["env", "max_episode_steps"], 200), "field 'env.max_episode_steps' = 200 disagrees with CartPole-v1 (max_episode_steps = 500)")
agent("frames_contradicts.json", set_(["env", "frames"], 100), "field 'env.frames' = 100 disagrees with config_toml (frames = 0)")
agent("env_params_contradicts.json", set_(["env", "params"], {"gravity": 9.8}), "field 'env.params' = {\"gravity\":9.8} disagrees with config_toml (env_params: expected {})")
agent("config_toml_empty.json", set_(["config_toml"], ""), "config_toml is empty; expected the run's config")
agent("not_utf8.json", lambda d: dump(d).encode().replace(b'"CartPole-v1"', b'"CartPole\xff-v1"', 1), "not valid JSON: byte offset 1456 holds 0xFF, which is not UTF-8; expected a UTF-8 text file")

# A GP agent (BipedalWalker-v3, 4 actions) from tests/data/export: a team of two learners; an actProg_regs
# below the action size (train and export refused it, eval and play read past the registers).
def gp_agent(name, edit, message):
    d = load("../export/bipedal_gp_seed1.json")
    edit(d)
    case("agent", name, dump(d), message)


def gp_two_learners(d):
    second = json.loads(json.dumps(d["learners"][0]))
    second["id"] = d["learners"][0]["id"] + 1
    d["learners"].append(second)
    d["teams"][0]["learners"].append(second["id"])


def gp_actprog_regs_2(d):
    d["config_toml"] = d["config_toml"].replace("actProg_regs = 8", "actProg_regs = 2")
    d["actProg_regs"] = 2


gp_agent("gp_team_two_learners.json", gp_two_learners, "field 'teams[0].learners' holds 2 learners; expected 1 (algorithm = \"gp\": an agent is a single action program)")
gp_agent("gp_actProg_regs_2.json", gp_actprog_regs_2, "field 'actProg_regs' = 2 is smaller than the action size of BipedalWalker-v3")

case("agent", "deep_nesting.json", "[" * 1000 + "]" * 1000, "not a tpg file: JSON nested deeper than 32 levels")
case("agent", "truncated.json", dump(base)[:500], "not valid JSON (truncated or corrupt?)")

# --- checkpoints (read_checkpoint)
def checkpoint(name, edit, message, src="base_checkpoint.json"):
    d = load(src)
    text = edit(d)
    case("checkpoint", name, text if isinstance(text, str) else dump(d), message)


checkpoint("generation_negative.json", set_(["generation"], -1), "field 'generation' = -1 is out of range; expected an integer in [0, 2]")
checkpoint("generation_2_32.json", set_(["generation"], 4294967296), "field 'generation' = 4294967296 is out of range; expected an integer in [0, 2]")
checkpoint("generation_float.json", set_(["generation"], 2.0), "field 'generation' = 2.0 has the wrong type; expected an integer in [0, 2]")
checkpoint("tpg_generations_past.json", set_(["tpg_generations"], 3), "field 'tpg_generations' = 3 is out of range; expected an integer in [0, 2]")
checkpoint("stall_past.json", set_(["stall"], 9), "field 'stall' = 9 is out of range; expected an integer in [0, 2]")


def empty_population(d):
    d["teams"] = []
    d["learners"] = []


checkpoint("empty_population.json", empty_population, "field 'teams' holds no root team; expected a population of 4 roots (N)")


def sbb_points_at_team(d):
    l = d["sbb"]["learners"][0]
    l["action"] = {"team": d["sbb"]["teams"][-1]["id"]}


checkpoint("sbb_learner_points_at_team.json", sbb_points_at_team, "field 'sbb.learners[0].action.team' points learner 0 at a team; an SBBr learner's action is atomic (act_atom = 1)", "base_sbb_checkpoint.json")
checkpoint("sbb_generation_past.json", set_(["sbb", "generation"], 4), "field 'sbb.generation' = 4 is out of range; expected an integer in [0, 3]", "base_sbb_checkpoint.json")
checkpoint("sbb_champion_float.json", set_(["sbb", "champion"], 1.5), "field 'sbb.champion' = 1.5 has the wrong type", "base_sbb_checkpoint.json")
checkpoint("not_checkpoint.json", lambda d: dump(base), "not a tpg-checkpoint file (field \"format\" must be \"tpg-checkpoint\")")
checkpoint("best_ever_nan.json", set_(["best_ever"], "nan"), "field 'best_ever' = \"nan\" is not a fitness; expected a number (\"-inf\" before the first generation)")
checkpoint("team_fitness_nan.json", set_(["teams", 0, "fitness"], "nan"), "field 'teams[0].fitness' = \"nan\" is not a fitness")
checkpoint("sbb_best_nan.json", set_(["sbb", "best"], "nan"), "field 'sbb.best' = \"nan\" is not a fitness", "base_sbb_checkpoint.json")
# uid_counter is the last uid given out (the next genome gets uid_counter + 1).
checkpoint("uid_counter_below.json", set_(["uid_counter"], 25), "field 'uid_counter' = 25 is out of range; expected an integer in [26, 18446744073709551614] (the last uid given out: at least the largest uid of its population, 26, and below the top of the range)")
checkpoint("uid_counter_top.json", set_(["uid_counter"], 18446744073709551615), "field 'uid_counter' = 18446744073709551615 is out of range; expected an integer in [26, 18446744073709551614]")
checkpoint("sbb_uid_counter_below.json", set_(["sbb", "uid_counter"], 12), "field 'sbb.uid_counter' = 12 is out of range; expected an integer in [29, 18446744073709551614]", "base_sbb_checkpoint.json")
checkpoint("rng_missing.json", lambda d: d.pop("rng"), "field 'rng' is missing")
checkpoint("rng_scheme.json", set_(["rng", "scheme"], "mt19937"), "field 'rng.scheme' = \"mt19937\" is not an RNG scheme this build knows; expected \"numpy-pcg64-seedsequence-keyed-v1\"")
checkpoint("rng_run_seed.json", set_(["rng", "run_seed"], 2), "field 'rng.run_seed' = 2 disagrees with config_toml (seed = 1)")
checkpoint("config_toml_empty.json", set_(["config_toml"], ""), "config_toml is empty; expected the run's config")
checkpoint("instruction_dest.json", set_(["learners", 0, "bid", 0, 2], 8), "field 'learners[0].bid[0][2]' = 8 is out of range; expected an integer in [0, 7] (a register of the bid program: prog_regs = 8)")
checkpoint("sbb_action_dest.json", set_(["sbb", "learners", 0, "action", "program", 0, 2], 8), "field 'sbb.learners[0].action.program[0][2]' = 8 is out of range; expected an integer in [0, 7] (a register of the action program: actProg_regs = 8)", "base_sbb_checkpoint.json")


def bipedal_actprog_regs_2(d):
    d["config_toml"] = d["config_toml"].replace('env = "Pendulum-v1"', 'env = "BipedalWalker-v3"').replace("actProg_regs = 8", "actProg_regs = 2")


checkpoint("actProg_regs_2.json", bipedal_actprog_regs_2, "(config_toml): key 'actProg_regs' = 2 is smaller than the action size of BipedalWalker-v3", "base_sbb_checkpoint.json")
checkpoint("learners_object.json", set_(["learners"], {"a": 1}), "field 'learners' = {\"a\":1} has the wrong type; expected an array of learners")

# --- log.csv on resume (log_before, cut at generation 2)
preamble = "# tpg log.csv schema 2\n" + "generation,wall_s,cpu_s,evaluated,fit_min,fit_mean,fit_max,best_ever,champ_mean,champ_sd,champ_teams,champ_learners,champ_learners_bidding,champ_learners_winning,champ_inst_reach_all,champ_inst_reach_eff,champ_inst_exec_all,champ_inst_exec_eff,roots,teams,learners,hitchhikers_removed,deleted,children,population,phase,phase_generation,stall,sbb_best,sbb_teams,sbb_learners,external_teams\n"
row = lambda g: f"{g},0.010,0.010,4,9,9.5,10,10,10,0,1,2,2,1,6,6,6,6,4,5,6,0,2,2,tpg,0,0,0,0,0,0,0\n"
case("log", "garbage_generation.csv", preamble + row(0) + "x1" + row(1)[1:], "line 4: generation 'x1' is not an integer in [0, 4294967295]")
case("log", "short_row.csv", preamble + row(0) + "1,0.5,0.5\n", "line 4: 3 columns where the header has 32")
case("log", "generation_gap.csv", preamble + row(0) + row(5), "line 4: the row of generation 5 follows the row of generation 0")
case("log", "row_before_header.csv", row(0), "line 1: a row before the header line")

# --- WAD (Wad::open, decode_texture_defs and compose)
def wad(lumps):
    data = b""
    directory = b""
    offset = 12
    for name, body in lumps:
        directory += struct.pack("<ii8s", offset, len(body), name.encode())
        data += body
        offset += len(body)
    return b"PWAD" + struct.pack("<ii", len(lumps), 12 + len(data)) + data + directory


pnames = struct.pack("<i", 1) + b"PATCH1\0\0"


def texture1(width, height, patches):
    body = b"BIGTEX\0\0" + struct.pack("<ihhih", 0, width, height, 0, patches) + b"\0" * 10 * patches
    return struct.pack("<ii", 1, 8) + body


case("wad", "texture_32767.wad", wad([("PNAMES", pnames), ("TEXTURE1", texture1(32767, 32767, 1))]), "lump 'TEXTURE1': texture 'BIGTEX' is 32767x32767; expected at most 1024x1024")
case("wad", "texture_patches.wad", wad([("PNAMES", pnames), ("TEXTURE1", texture1(64, 64, 300))]), "lump 'TEXTURE1': texture 'BIGTEX' has 300 patches; expected at most 256")
case("wad", "directory_past_end.wad", b"IWAD" + struct.pack("<ii", 1000000, 12), "1000000 entries at offset 12 do not fit in the file's 12 bytes")
case("wad", "lump_past_end.wad", b"PWAD" + struct.pack("<ii", 1, 12) + struct.pack("<ii8s", 12, 1 << 30, b"PNAMES"), "lump 'PNAMES': directory entry 0 points at bytes 12..1073741836 outside the file's 28 bytes")

with open("cases.json", "w") as f:
    json.dump(cases, f, indent=1)
    f.write("\n")
print(len(cases), "cases")
