#!/usr/bin/env bash
# The MPI backend (issue 18) against the thread backend, on this machine:
#   tests/mpi/test_mpi_backend.sh BUILD_DIR
# 1. Byte-identical runs under `mpirun -np 3 --oversubscribe ... --backend mpi` (1 and 2 threads per
#    rank) for TPGd, population memory in 3 chains with hitchhiker removal (traces on the workers,
#    from the population's memory), TPGr+SBBr (hand-overs, recorded actions) and a curriculum: champion.json, checkpoint.json, top/, memory.json and log.csv (timing aside) equal.
# 2. Checkpoint and resume under MPI: a run stopped at generation 3 and resumed under MPI equals the
#    uninterrupted one.
# 3. A worker killed (SIGKILL) in the middle of a run: mpirun aborts the job, the files on disk are
#    whole, and `--resume` continues to exactly the uninterrupted run's files.
# 4. `tpg eval`, `tpg analyze` and `tpg generalize` with --backend mpi print / write what they print / write with threads.
set -euo pipefail
build=$(cd "$1" && pwd)
tpg="$build/tpg"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# mpirun runs as root only with its documented opt-in; the shared-memory transport only (one machine).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader OMPI_MCA_rmaps_base_oversubscribe=1
mpi() { mpirun -np "$1" "${@:2}"; }

# log.csv without the timing columns (wall_s, cpu_s), the only ones that differ between equal runs.
log_core() { cut -d, -f1,4- "$1"; }
same_run() {  # same_run DIR_A DIR_B
  for f in champion.json checkpoint.json config.toml; do
    cmp -s "$1/$f" "$2/$f" || { echo "FAIL: $1/$f and $2/$f differ"; exit 1; }
  done
  if [ -f "$1/memory.json" ] || [ -f "$2/memory.json" ]; then
    cmp -s "$1/memory.json" "$2/memory.json" || { echo "FAIL: memory.json differs ($1, $2)"; exit 1; }
  fi
  diff -r "$1/top" "$2/top" > /dev/null || { echo "FAIL: top/ differs ($1, $2)"; exit 1; }
  diff <(log_core "$1/log.csv") <(log_core "$2/log.csv") > /dev/null || { echo "FAIL: log.csv differs ($1, $2)"; exit 1; }
}

cat > "$tmp/tpgd.toml" <<'T'
env = "CartPole-v1"
action = "discrete"
N = 30
G = 6
e = 4
prog_maxInit = 16
rampancy = [3, 1, 2]
checkpoint_every = 1
seed = 4
T
cat > "$tmp/memory.toml" <<'T'
env = "CartPole-v1"
action = "discrete"
ops = "memory"
memory_scope = "population"
memory_columns = 10
memory_chains = 3
g_hh = 2
N = 16
G = 6
e = 2
frames = 60
prog_maxInit = 16
rampancy = [3, 1, 2]
checkpoint_every = 1
seed = 5
T
cat > "$tmp/sbbr.toml" <<'T'
action = "program"
env = "Pendulum-v1"
frames = 40
seed = 11
N = 12
G = 14
e = 2
rampancy = [3, 1, 2]
prog_maxInit = 12
actProg_maxInit = 12
checkpoint_every = 1
g_hh = 4
G_sbb = 5
g_fail = 2
n_sbb = 4
T
cat > "$tmp/curriculum.toml" <<'T'
action = "program"
N = 12
G = 8
e = 2
tau = 2
R = 2
frames = 50
prog_maxInit = 12
actProg_maxInit = 12
checkpoint_every = 1
seed = 3
[[tasks]]
env = "Pendulum-v1"
[[tasks]]
env = "Pendulum-v1"
env_params = { g = 12.0 }
T

for cfg in tpgd memory sbbr curriculum; do
  "$tpg" train "$tmp/$cfg.toml" --out "$tmp/$cfg-thread" --threads 2 2> /dev/null
  for t in 1 2; do
    mpi 3 "$tpg" train "$tmp/$cfg.toml" --out "$tmp/$cfg-mpi$t" --threads "$t" --backend mpi 2> "$tmp/$cfg-mpi$t.err" ||
      { cat "$tmp/$cfg-mpi$t.err"; exit 1; }
    same_run "$tmp/$cfg-thread" "$tmp/$cfg-mpi$t"
  done
  grep -q "^mpi: 3 ranks" "$tmp/$cfg-mpi1.err"
  echo "ok: $cfg identical under mpirun -np 3 (1 and 2 threads per rank)"
done

# 2. Stop at generation 3 under MPI, resume under MPI (2 ranks) to the end.
# The reference: the same stop and resume with threads (config.toml records the G it was started with).
"$tpg" train "$tmp/memory.toml" --out "$tmp/resume-thread" --generations 3 --threads 2 2> /dev/null
"$tpg" train --resume "$tmp/resume-thread" --generations 6 --threads 2 2> /dev/null
mpi 3 "$tpg" train "$tmp/memory.toml" --out "$tmp/resume" --generations 3 --threads 1 --backend mpi 2> /dev/null
mpi 2 "$tpg" train --resume "$tmp/resume" --generations 6 --threads 1 --backend mpi 2> /dev/null
same_run "$tmp/resume-thread" "$tmp/resume"
cmp "$tmp/memory-thread/champion.json" "$tmp/resume/champion.json"
cmp "$tmp/memory-thread/memory.json" "$tmp/resume/memory.json"
echo "ok: checkpoint and resume under MPI"

# 3. Kill worker rank 1 once three generations are logged.
cat > "$tmp/long.toml" <<'T'
env = "CartPole-v1"
action = "discrete"
N = 40
G = 40
e = 6
prog_maxInit = 16
rampancy = [3, 1, 2]
checkpoint_every = 1
seed = 9
T
"$tpg" train "$tmp/long.toml" --out "$tmp/long-thread" --threads 2 2> /dev/null
set +e
mpi 3 "$tpg" train "$tmp/long.toml" --out "$tmp/long-killed" --threads 1 --backend mpi > "$tmp/killed.out" 2>&1 &
launcher=$!
killed=0
for _ in $(seq 1 600); do
  if [ -f "$tmp/long-killed/log.csv" ] && [ "$(grep -c '^[0-9]' "$tmp/long-killed/log.csv")" -ge 3 ]; then
    for p in $(pgrep -f "$tmp/long.toml"); do
      if tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then
        kill -9 "$p" && killed=1
      fi
    done
    break
  fi
  sleep 0.05
done
wait "$launcher"
rc=$?
set -e
[ "$killed" = 1 ] || { echo "FAIL: found no worker to kill"; cat "$tmp/killed.out"; exit 1; }
[ "$rc" != 0 ] || { echo "FAIL: mpirun exited 0 after a worker was killed"; exit 1; }
rows=$(grep -c '^[0-9]' "$tmp/long-killed/log.csv")
[ "$rows" -lt 40 ] || { echo "FAIL: the run finished before the worker was killed"; exit 1; }
"$tpg" train --resume "$tmp/long-killed" --threads 2 2> /dev/null
same_run "$tmp/long-thread" "$tmp/long-killed"
echo "ok: worker killed after $rows logged generations (mpirun exit $rc); --resume gives the uninterrupted run"

# 4. eval and analyze.
"$tpg" eval "$tmp/tpgd-thread/champion.json" --episodes 20 --seed 3 --json > "$tmp/eval-thread.json"
mpi 3 "$tpg" eval "$tmp/tpgd-thread/champion.json" --episodes 20 --seed 3 --json --backend mpi > "$tmp/eval-mpi.json" 2> /dev/null
cmp "$tmp/eval-thread.json" "$tmp/eval-mpi.json"
"$tpg" analyze "$tmp/tpgd-thread" --out "$tmp/an-thread" --threads 2 2> /dev/null
mpi 3 "$tpg" analyze "$tmp/tpgd-thread" --out "$tmp/an-mpi" --threads 1 --backend mpi 2> /dev/null
diff -r "$tmp/an-thread" "$tmp/an-mpi" > /dev/null || { echo "FAIL: analyze differs under MPI"; exit 1; }
"$tpg" generalize "$tmp/curriculum-thread" --out "$tmp/gen-thread" --episodes 4 --threads 2 2> /dev/null
mpi 3 "$tpg" generalize "$tmp/curriculum-thread" --out "$tmp/gen-mpi" --episodes 4 --threads 1 --backend mpi 2> /dev/null
diff -r "$tmp/gen-thread" "$tmp/gen-mpi" > /dev/null || { echo "FAIL: generalize differs under MPI"; exit 1; }
echo "ok: eval, analyze and generalize identical under MPI"
echo "1 passed, 0 failed"
