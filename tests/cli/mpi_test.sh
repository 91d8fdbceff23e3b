#!/usr/bin/env bash
# robogan-train under mpirun, on this machine over loopback: exhaustive search, a short training
# run, the controller's training and the experiment suite give bit-identical results with 2 and 3 ranks and in a single process; a
# worker rank killed with -9 or stopped (hung) ends the job with a clear line and a checkpoint
# that --resume continues, with fewer ranks, to the state of the uninterrupted run.
set -u
T=${1:?usage: mpi_test.sh path/to/robogan-train path/to/mpirun}
MPIRUN=${2:?usage: mpi_test.sh path/to/robogan-train path/to/mpirun}
dir=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$dir"' EXIT
pass=0 fail=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
# Open MPI refuses root without these; as another user they change nothing.
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
# -np 2 talks over TCP on the loopback interface, -np 3 over shared memory: both transports.
mpi() {
  local n=$1; shift
  local btl="self,vader"
  [ "$n" -eq 2 ] && btl="self,tcp --mca btl_tcp_if_include lo"
  # After a rank dies mpirun gives the others 1 s between SIGTERM and SIGKILL; on a loaded test
  # machine rank 0 may not be scheduled in time to say why, so the test gives it 10 s.
  # shellcheck disable=SC2086
  "$MPIRUN" --oversubscribe -np "$n" --mca btl $btl --mca oob_tcp_if_include lo --mca odls_base_sigkill_timeout 10 "$T" "$@"
}
digest() { sed -n 's/.*"state_digest":\([0-9]*\).*/\1/p' "$1"; }
learning() { cut -d, -f1,5-12 "$1"; }
rows() { [ -f "$1" ] && echo $(( $(wc -l <"$1") - 1 )) || echo 0; }
# The pid of MPI rank $2 under the background job $1 (mpirun, or a subshell running it); a rank's
# own forked evaluator shares its environment but sits one level further down.
rank_pid() {
  local p c
  for p in "$1" $(pgrep -P "$1"); do
    for c in $(pgrep -P "$p"); do
      tr '\0' '\n' <"/proc/$c/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2" && { echo "$c"; return; }
    done
  done
}

# Exhaustive search: the same CSV (J to 17 digits, stop reasons) in one process and on 2 and 3 ranks.
ex=(exhaustive --terrain-seed 3 --duration 1 --episodes 1 --top 3 --json)
"$T" "${ex[@]}" --threads 2 --out "$dir/ex1.csv" >"$dir/ex1.json" 2>"$dir/err" || { bad "exhaustive local: $(cat "$dir/err")"; }
for n in 2 3; do
  if mpi "$n" "${ex[@]}" --out "$dir/ex$n.csv" >"$dir/ex$n.json" 2>"$dir/err"; then
    cmp -s "$dir/ex1.csv" "$dir/ex$n.csv" && ok || bad "exhaustive on $n ranks differs from the local run: $(diff "$dir/ex1.csv" "$dir/ex$n.csv" | head -4)"
    grep -q "\"threads\":$((n - 1))" "$dir/ex$n.json" && ok || bad "exhaustive on $n ranks: not $((n - 1)) evaluating ranks: $(cat "$dir/ex$n.json")"
  else
    bad "exhaustive on $n ranks failed: $(cat "$dir/err")"
  fi
done

# The learned controller: its policy travels to the ranks; the same table as one process.
"$T" control-train --run-dir "$dir/ctl" --iterations 2 --pairs 2 --episode 1 --validate-every 1 --validation-tasks 2 >/dev/null 2>&1 ||
  bad "control-train for the policy failed"
exl=(exhaustive --terrain-seed 3 --duration 1 --episodes 1 --top 3 --controller "learned=$dir/ctl/policy.rgc")
"$T" "${exl[@]}" --threads 2 --out "$dir/exl1.csv" >/dev/null 2>"$dir/err" || bad "learned exhaustive local: $(cat "$dir/err")"
if mpi 2 "${exl[@]}" --out "$dir/exl2.csv" >/dev/null 2>"$dir/err"; then
  cmp -s "$dir/exl1.csv" "$dir/exl2.csv" && ok || bad "learned exhaustive on 2 ranks differs: $(diff "$dir/exl1.csv" "$dir/exl2.csv" | head -4)"
else
  bad "learned exhaustive on 2 ranks failed: $(cat "$dir/err")"
fi

# control-train itself: each iteration's perturbed policies travel with their jobs; the same
# checkpoint (but for the wall time it records), policy and metrics on 2 and 3 ranks as in one process.
ct=(control-train --iterations 3 --pairs 3 --episode 1 --validate-every 1 --validation-tasks 2 --seed 6)
"$T" "${ct[@]}" --run-dir "$dir/c1" --threads 2 >/dev/null 2>"$dir/err" || bad "control-train local: $(cat "$dir/err")"
for n in 2 3; do
  if mpi "$n" "${ct[@]}" --run-dir "$dir/c$n" >/dev/null 2>"$dir/err"; then
    python3 - "$dir/c1/checkpoint.bin" "$dir/c$n/checkpoint.bin" <<'PY' && ok || bad "control-train on $n ranks: checkpoint differs"
import sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
assert len(a) == len(b) and a[16:112] == b[16:112] and a[120:] == b[120:]  # wall time at 112 (checkpoint version 3)
PY
    cmp -s "$dir/c1/policy.rgc" "$dir/c$n/policy.rgc" && ok || bad "control-train on $n ranks: policy.rgc differs"
    diff <(cut -d, -f1,2,4- "$dir/c1/metrics.csv") <(cut -d, -f1,2,4- "$dir/c$n/metrics.csv") >/dev/null && ok ||
      bad "control-train on $n ranks: metrics differ"
  else
    bad "control-train on $n ranks failed: $(cat "$dir/err")"
  fi
done

# Training: the same state digest and learning metrics in one process and on 2 and 3 ranks.
cat >"$dir/tiny.json" <<'JSON'
{"preset": "quick", "iterations": 8, "terrains_per_iteration": 2, "designs_per_terrain": 8,
 "bgan_samples": 4, "feature_dim": 8, "hidden": 16, "duration_s": 3, "checkpoint_every": 2}
JSON
"$T" train --config "$dir/tiny.json" --run-dir "$dir/t1" --threads 2 --json >"$dir/t1.json" 2>"$dir/err" || bad "train local: $(cat "$dir/err")"
[ -n "$(digest "$dir/t1.json")" ] && ok || bad "no state_digest in $(cat "$dir/t1.json")"
for n in 2 3; do
  if mpi "$n" train --config "$dir/tiny.json" --run-dir "$dir/t$n" --json >"$dir/t$n.json" 2>"$dir/err"; then
    [ "$(digest "$dir/t$n.json")" = "$(digest "$dir/t1.json")" ] && ok || bad "train on $n ranks: digest $(digest "$dir/t$n.json") != $(digest "$dir/t1.json")"
    diff <(learning "$dir/t1/metrics.csv") <(learning "$dir/t$n/metrics.csv") >/dev/null && ok || bad "train on $n ranks: metrics differ"
  else
    bad "train on $n ranks failed: $(cat "$dir/err")"
  fi
done

# A failure: kill -9 (mpirun then ends the job) or SIGSTOP (rank 0's timeout notices) a worker
# rank mid-run; one clear line from rank 0, then --resume on fewer ranks ends as the uninterrupted run.
interrupt() {  # interrupt NAME SIGNAL EXPECTED_STDERR -- extra train options
  local name=$1 sig=$2 needle=$3; shift 4
  mpi 3 train --config "$dir/tiny.json" --run-dir "$dir/$name" "$@" >/dev/null 2>"$dir/$name.err" &
  local launcher=$! victim="" rc
  for _ in $(seq 1200); do [ "$(rows "$dir/$name/metrics.csv")" -ge 3 ] && break; sleep 0.05; done
  victim=$(rank_pid "$launcher" 1)
  [ -n "$victim" ] && kill "-$sig" "$victim"
  wait "$launcher"; rc=$?
  local at; at=$(rows "$dir/$name/metrics.csv")
  [ -n "$victim" ] && [ "$at" -lt 8 ] && ok || bad "$name: the rank was not stopped mid-run (pid '$victim', rows $at)"
  [ "$rc" -ne 0 ] && ok || bad "$name: mpirun exited 0"
  local lines; lines=$(grep -c '^robogan-train: ' "$dir/$name.err")
  grep -q "^robogan-train: $needle.*holds iteration [0-9]*: continue with --resume" "$dir/$name.err" && [ "$lines" -eq 1 ] && ok ||
    { bad "$name: want one line 'robogan-train: $needle ... continue with --resume':"; cat "$dir/$name.err"; }
  if mpi 2 train --run-dir "$dir/$name" --resume --json >"$dir/$name.json" 2>"$dir/err"; then
    [ "$(digest "$dir/$name.json")" = "$(digest "$dir/t1.json")" ] && ok || bad "$name: resumed digest $(digest "$dir/$name.json") != $(digest "$dir/t1.json")"
    diff <(learning "$dir/t1/metrics.csv") <(learning "$dir/$name/metrics.csv") >/dev/null && ok || bad "$name: metrics differ after resume"
  else
    bad "$name: resume on 2 ranks failed: $(cat "$dir/err")"
  fi
}
interrupt killed KILL "MPI job ended by SIGTERM" --
interrupt hung STOP "MPI rank [12] has sent nothing for [0-9]* s while holding work ([0-9]* jobs from design [nlwb]\{6\} on terrain seed [0-9]*)" -- --rank-timeout 3

# control-train: a worker rank killed mid-run ends the job with one line naming the checkpoint;
# --resume on 2 ranks ends in the uninterrupted run's checkpoint (but for wall time) and policy.
ck=(control-train --iterations 60 --pairs 4 --episode 3 --validate-every 10 --validation-tasks 2 --seed 7)
"$T" "${ck[@]}" --run-dir "$dir/k1" --threads 2 >/dev/null 2>"$dir/err" || bad "control-train local: $(cat "$dir/err")"
mpi 3 "${ck[@]}" --run-dir "$dir/k3" >/dev/null 2>"$dir/k3.err" &
launcher=$!
for _ in $(seq 1200); do [ "$(rows "$dir/k3/metrics.csv")" -ge 4 ] && break; sleep 0.02; done
victim=$(rank_pid "$launcher" 1)
[ -n "$victim" ] && kill -KILL "$victim"
wait "$launcher"; rc=$?
at=$(rows "$dir/k3/metrics.csv")
[ -n "$victim" ] && [ "$at" -lt 61 ] && [ "$rc" -ne 0 ] && ok || bad "control-train killed: not stopped mid-run (pid '$victim', rows $at, exit $rc)"
[ "$(grep -c '^robogan-train: ' "$dir/k3.err")" -eq 1 ] && grep -q "^robogan-train: MPI job ended by SIGTERM.*checkpoint.bin holds iteration [0-9]*: continue with --resume" "$dir/k3.err" && ok ||
  { bad "control-train killed: want one line naming the checkpoint:"; cat "$dir/k3.err"; }
if mpi 2 control-train --run-dir "$dir/k3" --resume >/dev/null 2>"$dir/err"; then
  python3 - "$dir/k1/checkpoint.bin" "$dir/k3/checkpoint.bin" <<'PY' && ok || bad "control-train resumed on 2 ranks: checkpoint differs"
import sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
assert len(a) == len(b) and a[16:112] == b[16:112] and a[120:] == b[120:]  # wall time at 112 (checkpoint version 3)
PY
  cmp -s "$dir/k1/policy.rgc" "$dir/k3/policy.rgc" && ok || bad "control-train resumed on 2 ranks: policy.rgc differs"
else
  bad "control-train resume on 2 ranks failed: $(cat "$dir/err")"
fi

# The whole job paused (kill -STOP of mpirun and every process under it, as Ctrl-Z does) for longer
# than --rank-timeout, then continued: no rank counts as hung, and the run ends as the straight one.
# Rank 0 forgives all of the pause, so a rank has its whole --rank-timeout after it to speak again.
# (Forgiving only what exceeded its loop's 2-s slack left a rank 3 s, which a loaded CI machine missed.)
tree() { local p; for p in $(pgrep -P "$1"); do echo "$p"; tree "$p"; done; }
mpi 3 train --config "$dir/tiny.json" --run-dir "$dir/paused" --rank-timeout 5 --json >"$dir/paused.json" 2>"$dir/paused.err" &
launcher=$!
for _ in $(seq 1200); do [ "$(rows "$dir/paused/metrics.csv")" -ge 2 ] && break; sleep 0.05; done
# Stopped until every process under the launcher is (one started between the listing and the
# stop, or missed by it, would keep running and see its peers fall silent: not the pause tested).
job="$launcher $(tree "$launcher")"
for _ in 1 2 3 4 5; do
  # shellcheck disable=SC2086
  kill -STOP $job 2>/dev/null
  job="$launcher $(tree "$launcher")"
  # shellcheck disable=SC2086
  [ -z "$(ps -o stat= -p "$(echo $job | tr ' ' ',')" | grep -v '^T')" ] && break
  sleep 0.05
done
# shellcheck disable=SC2086
stopped_ps=$(ps -o pid=,ppid=,stat=,comm= -p "$(echo $job | tr ' ' ',')")
sleep 7
# shellcheck disable=SC2086
kill -CONT $job 2>/dev/null
wait "$launcher" && ok || { bad "paused: the continued job failed (the job as stopped: $(echo $stopped_ps)):"; cat "$dir/paused.err"; }
[ "$(digest "$dir/paused.json")" = "$(digest "$dir/t1.json")" ] && ok || bad "paused: digest $(digest "$dir/paused.json") != $(digest "$dir/t1.json")"

# Usage errors keep exit 2 under mpirun, and the workers leave with rank 0.
mpi 2 exhaustive --duration 1 >/dev/null 2>"$dir/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "^robogan-train: one of --terrain FILE or --terrain-seed N is required" "$dir/err" && ok ||
  { bad "usage error under mpirun: exit $rc"; cat "$dir/err"; }

# The experiment suite: on 3 ranks the same records as in one process (but for wall times).
exq=(experiment --quick --train-seeds 1 --runs 1 --terrain-seeds 1001)
"$T" "${exq[@]}" --out "$dir/exp1" --threads 2 >/dev/null 2>"$dir/err" || bad "experiment local: $(cat "$dir/err")"
if mpi 3 "${exq[@]}" --out "$dir/exp3" --ground-truth "$dir/exp1/ground-truth" >/dev/null 2>"$dir/err"; then
  python3 - "$dir/exp1/runs.json" "$dir/exp3/runs.json" <<'PY' && ok || bad "experiment on 3 ranks differs from the local run"
import json, sys
def load(p):
    out = {}
    for r in json.load(open(p)):
        r.pop("query_s")
        out[(r["method"], r["train_seed"], r["terrain_seed"], r["run"])] = r
    return out
a, b = load(sys.argv[1]), load(sys.argv[2])
diff = [k for k in a if a[k] != b.get(k)]
print(diff[:5])
sys.exit(1 if diff or len(a) != len(b) or not a else 0)
PY
else
  bad "experiment on 3 ranks failed: $(cat "$dir/err")"
fi

echo "mpi_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
