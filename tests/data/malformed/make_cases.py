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
    case("agent", name, text if isinstance(text, str) else dump(d), message)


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
