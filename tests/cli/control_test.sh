#!/usr/bin/env bash
# control-train and control-plot end to end: a short run, kill -9 mid-run and --resume ending in
# the uninterrupted run's state (checkpoint, policy and metrics byte for byte), the policy file
# taken by --controller learned=FILE (train too: kept in its run dir and named by its J),
# refusals in one line with the right exit code.
set -u
T=${1:?usage: control_test.sh path/to/robogan-train}
dir=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$dir"' EXIT
source "$(dirname "$0")/check_lib.sh"
small=(--pairs 2 --episode 1.5 --validate-every 2 --validation-tasks 2 --seed 4)

check help-train 0 "" -- "$T" control-train --help
check help-plot 0 "" -- "$T" control-plot --help
check no-run-dir 2 "--run-dir" -- "$T" control-train
check resume-nothing 1 "no checkpoint to resume" -- "$T" control-train --run-dir "$dir/none" --resume
check bad-pairs 2 "--pairs" -- "$T" control-train --run-dir "$dir/x" --pairs 0

check straight 0 "" -- "$T" control-train --run-dir "$dir/a" --iterations 6 --threads 2 "${small[@]}"
# --keep-policies keeps each validated policy and changes nothing else: the run's best is one of them.
check keep-policies 0 "" -- "$T" control-train --run-dir "$dir/k" --iterations 6 --threads 2 "${small[@]}" --keep-policies
[ "$(ls "$dir/k/policies" | tr '\n' ' ')" = "policy-000002.rgc policy-000004.rgc policy-000006.rgc " ] && ok || bad "kept policies: $(ls "$dir/k/policies")"
cmp -s "$dir/k/policy.rgc" "$dir/a/policy.rgc" && ok || bad "--keep-policies changed the run's policy"
for f in "$dir"/k/policies/*.rgc; do cmp -s "$f" "$dir/k/policy.rgc" && break; done && cmp -s "$f" "$dir/k/policy.rgc" && ok || bad "the best policy is none of the kept ones"
check again-refused 2 "already holds a run" -- "$T" control-train --run-dir "$dir/a" --iterations 6 "${small[@]}"
# A run in progress there (its lock held): neither a resume nor a new run may write to it.
hold_lock "$dir/a"
check locked-resume 1 "$dir/a is in use by another" -- "$T" control-train --run-dir "$dir/a" --resume --iterations 8
kill $holder; wait $holder 2>/dev/null
hold_lock "$dir/n"
check locked-fresh 1 "$dir/n is in use by another" -- "$T" control-train --run-dir "$dir/n" --iterations 6 "${small[@]}"
[ ! -e "$dir/n/metrics.csv" ] && ok || bad "a refused control-train wrote into its run dir"
kill $holder; wait $holder 2>/dev/null
# Interrupted: kill -9 once a few iterations are checkpointed, then resume with one worker.
"$T" control-train --run-dir "$dir/b" --iterations 6 --threads 2 "${small[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 400); do [ -f "$dir/b/metrics.csv" ] && [ "$(wc -l <"$dir/b/metrics.csv")" -ge 4 ] && break; sleep 0.05; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
killed_at=$(( $(wc -l <"$dir/b/metrics.csv") - 1 ))  # rows of iterations 0-6 when it ends
[ "$killed_at" -ge 3 ] && [ "$killed_at" -lt 7 ] && ok || bad "kill -9 did not land mid-run (rows $killed_at of 7)"
# SIGINT: the iteration in hand is checkpointed and the run exits 1 saying so (never 0, which a
# script would take for a finished policy); --resume ends as the straight run.
"$T" control-train --run-dir "$dir/i" --iterations 6 --threads 2 "${small[@]}" >"$dir/i.out" 2>"$dir/i.err" &
pid=$!
for _ in $(seq 400); do [ -f "$dir/i/metrics.csv" ] && [ "$(wc -l <"$dir/i/metrics.csv")" -ge 3 ] && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
[ "$rc" -eq 1 ] && [ "$(wc -l <"$dir/i.err")" -eq 1 ] && grep -q "interrupted after iteration [0-5]; .*checkpoint.bin saved, continue with --resume" "$dir/i.err" && [ ! -s "$dir/i.out" ] && ok ||
  { bad "SIGINT: exit $rc, want 1 and one line saying how to continue"; cat "$dir/i.err"; }
check resume-after-sigint 0 "" -- "$T" control-train --run-dir "$dir/i" --resume --threads 2
cmp -s "$dir/a/policy.rgc" "$dir/i/policy.rgc" && ok || bad "resumed after SIGINT: policy.rgc differs from the uninterrupted run's"
check resume 0 "" -- "$T" control-train --run-dir "$dir/b" --resume --threads 1 --json
cmp -s "$dir/a/policy.rgc" "$dir/b/policy.rgc" && ok || bad "resumed policy.rgc differs from the uninterrupted run's"
# The checkpoint: byte for byte but for the wall time it records (8 bytes after the 16-byte
# header, 84 bytes of settings, the iteration and the episode count: offset 112).
python3 - "$dir/a/checkpoint.bin" "$dir/b/checkpoint.bin" <<'PY' && ok || bad "resumed checkpoint.bin differs from the uninterrupted run's"
import sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
assert len(a) == len(b) and a[16:112] == b[16:112] and a[120:] == b[120:]
PY
# metrics.csv: the same rows but for wall time.
diff <(cut -d, -f1,2,4- "$dir/a/metrics.csv") <(cut -d, -f1,2,4- "$dir/b/metrics.csv") >/dev/null && ok || bad "resumed metrics.csv differs"
grep -q '"iterations":6' "$dir/out" && ok || bad "resume summary: $(cat "$dir/out")"
[ -z "$(ls "$dir/b" | grep '\.tmp')" ] && ok || bad "temporary files left in the run directory"
# The checkpoint fixes the run's settings: --resume refuses new ones instead of ignoring them.
check resume-with-settings 2 "--pairs: --resume continues with the run's own settings" -- "$T" control-train --run-dir "$dir/b" --resume --pairs 8
# A metrics.csv lost from a run dir: the resume says which rows are gone.
cp -r "$dir/b" "$dir/c" && rm "$dir/c/metrics.csv"
check resume-lost-metrics 0 "holds 0 of the 7 rows of iterations 0-6" -- "$T" control-train --run-dir "$dir/c" --resume --threads 1

# Fine-tuning: --init-policy starts from a policy file (its score is row 0's), with two-type
# mixes among the designs; a file that is not a policy is refused before anything is written.
check init-policy 0 "" -- "$T" control-train --run-dir "$dir/f" --iterations 2 --threads 2 "${small[@]}" --init-policy "$dir/a/policy.rgc" --mix-fraction 0.5 --json
[ "$(sed -n 2p "$dir/f/metrics.csv" | cut -d, -f5)" = "$(grep '^6,' "$dir/a/metrics.csv" | cut -d, -f6)" ] && ok ||
  bad "row 0 of a run from a's policy is not a's best validation: $(sed -n 2p "$dir/f/metrics.csv") / $(grep '^6,' "$dir/a/metrics.csv")"
check init-policy-resume-refused 2 "--mix-fraction: --resume continues" -- "$T" control-train --run-dir "$dir/f" --resume --mix-fraction 0.2
check init-policy-bad 1 "--init-policy: $dir/a/metrics.csv: not a robogan policy file" -- "$T" control-train --run-dir "$dir/g" --init-policy "$dir/a/metrics.csv"
[ ! -e "$dir/g" ] && ok || bad "a refused --init-policy left $dir/g behind"
# --knees: the start policy gains knee inputs and outputs at zero (a larger file), which drive
# servo knees, so the knee run's J differs from its start's; the checkpoint keeps it on --resume.
check knees 0 "" -- "$T" control-train --run-dir "$dir/kn" --iterations 2 --threads 2 "${small[@]}" --init-policy "$dir/a/policy.rgc" --knees
[ "$(stat -c %s "$dir/kn/policy.rgc")" -gt "$(stat -c %s "$dir/a/policy.rgc")" ] && ok || bad "a --knees run's policy is no larger than its start's"
check knees-resume-refused 2 "--knees: --resume continues" -- "$T" control-train --run-dir "$dir/kn" --resume --knees
check knees-resume 0 "" -- "$T" control-train --run-dir "$dir/kn" --resume --iterations 3 --threads 2
"$T" eval --design llllll --terrain-seed 1003 --controller "learned=$dir/a/policy.rgc" --json >"$dir/rigid.json"
"$T" eval --design llllll --terrain-seed 1003 --controller "learned=$dir/kn/policy.rgc" --json >"$dir/knees.json"
! cmp -s "$dir/rigid.json" "$dir/knees.json" && ok || bad "the knee policy drives llllll as its rigid-kneed start does"
# Servo knees have their own physics version in the J identity; a rigid policy's J has none.
"$T" exhaustive --terrain-seed 3 --duration 0.5 --top 0 --controller "learned=$dir/kn/policy.rgc" --out "$dir/tk.csv" >/dev/null 2>&1
head -1 "$dir/tk.csv" | grep -q "learned 1 policy [0-9a-f]\{8\}, servo knees 2," && ok || bad "knee table identity: $(head -1 "$dir/tk.csv")"
# A servo knee pressed to its stop while its servo pulls it off once blew this episode up in one
# step (216 rad/s at 11.5 s); the stop's fudge factor keeps it physical.
models=$(cd "$(dirname "$0")/../../models" && pwd)
check knee-stop-no-explosion 0 "" -- "$T" eval --design lwblnw --terrain-seed 1012 --episodes 1 --controller "learned=$models/controller/knees-fbafd4df.rgc" --json
grep -q '"distance_m":[1-9]' "$dir/out" && ok || bad "lwblnw on 1012 under the knee policy: $(cat "$dir/out")"
# Elites: each head-data terrain's best designs; a resume keeps them without the directory.
mkdir -p "$dir/hd"
"$T" head-data --out "$dir/hd" --terrains 8 --chunk-terrains 8 --designs-per-terrain 4 --duration 1 --threads 2 >/dev/null 2>&1
check elites 0 "" -- "$T" control-train --run-dir "$dir/e" --iterations 2 --threads 2 "${small[@]}" --elite-data "$dir/hd" --elite-fraction 0.5 --json
grep -q '"elites":{"training":21,"validation":3}' "$dir/out" && ok || bad "elite run summary: $(cat "$dir/out")"
plain_episodes=$(grep -o '"episodes":[0-9]*' "$dir/out" | cut -d: -f2)
# Elites picked under the starting policy: each training terrain's 4 best samples run again with
# the J (2 episodes each), so the run has 2 x 7 x 4 episodes more than the same run without.
check elites-rescored 0 "" -- "$T" control-train --run-dir "$dir/er" --iterations 2 --threads 2 "${small[@]}" --elite-data "$dir/hd" --elite-fraction 0.5 --elite-rescore 4 --json
grep -q '"elites":{"training":21,"validation":3}' "$dir/out" && ok || bad "rescored elite run summary: $(cat "$dir/out")"
[ "$(grep -o '"episodes":[0-9]*' "$dir/out" | cut -d: -f2)" = "$((plain_episodes + 56))" ] && ok ||
  bad "rescoring ran $(grep -o '"episodes":[0-9]*' "$dir/out") episodes, want $plain_episodes + 56"
# Elite data of another terrain version names other terrains: refused, nothing written.
mkdir -p "$dir/hd-v1" && sed '1s/^# j: terrain [0-9]*,/# j: terrain 1,/' "$dir/hd/head-samples-00000.csv" >"$dir/hd-v1/head-samples-00000.csv"
check elites-other-terrains 1 "--elite-data $dir/hd-v1: its J is \"terrain 1, robot" -- "$T" control-train --run-dir "$dir/hv" --elite-data "$dir/hd-v1" --elite-fraction 0.5 "${small[@]}"
[ ! -e "$dir/hv" ] && ok || bad "a refused --elite-data left $dir/hv behind"
check elites-rescore-too-few 2 "--elite-rescore" -- "$T" control-train --run-dir "$dir/h" --elite-data "$dir/hd" --elite-fraction 0.5 --elite-rescore 2
check elites-rescore-needs-fraction 2 "--elite-rescore requires --elite-fraction" -- "$T" control-train --run-dir "$dir/h" --elite-rescore 4
mv "$dir/hd" "$dir/hd-gone"
check elites-resume 0 "" -- "$T" control-train --run-dir "$dir/e" --resume --iterations 3 --threads 2
check elites-need-fraction 2 "--elite-data requires --elite-fraction" -- "$T" control-train --run-dir "$dir/h" --elite-data "$dir/hd-gone"
check elites-need-data 2 "--elite-fraction requires --elite-data" -- "$T" control-train --run-dir "$dir/h" --elite-fraction 0.5
check elites-not-head-data 1 "--elite-data: $dir/a: no head-samples-*.csv files" -- "$T" control-train --run-dir "$dir/h" --elite-data "$dir/a" --elite-fraction 0.5
[ ! -e "$dir/h" ] && ok || bad "a refused --elite-data left $dir/h behind"
check empty-policy-name 2 "the policy file name is empty" -- "$T" eval --design llllll --terrain-seed 3 --controller learned=

# The run's policy drives every simulating command; a damaged one is refused by name.
check eval-learned 0 "" -- "$T" eval --design bblwbb --terrain-seed 3 --duration 2 --controller "learned=$dir/a/policy.rgc" --json
grep -q '"distance_m"' "$dir/out" && ok || bad "eval --controller learned printed $(cat "$dir/out")"
cp "$dir/a/policy.rgc" "$dir/damaged.rgc"; printf '\x01' | dd of="$dir/damaged.rgc" bs=1 seek=40 conv=notrunc 2>/dev/null
check damaged-policy 1 "damaged.rgc: CRC mismatch" -- "$T" eval --design llllll --terrain-seed 3 --controller "learned=$dir/damaged.rgc"
check bad-controller 2 "--controller wheels" -- "$T" eval --design llllll --terrain-seed 3 --controller wheels
check tripod-file 2 "only learned takes a file" -- "$T" eval --design llllll --terrain-seed 3 --controller "tripod=$dir/a/policy.rgc"
"$T" exhaustive --terrain-seed 3 --duration 1 --top 0 --controller "learned=$dir/a/policy.rgc" --out "$dir/t.csv" >/dev/null 2>&1
head -1 "$dir/t.csv" | grep -q "learned 1 policy [0-9a-f]\{8\}" && ok || bad "exhaustive table identity: $(head -1 "$dir/t.csv")"

# train with the learned policy: the run dir keeps it, its J (checkpoint, tables, model) names it,
# and a resume after kill -9 drives with it again, to the uninterrupted run's state.
"$T" control-train --run-dir "$dir/o" --iterations 2 --threads 2 --pairs 2 --episode 1.5 --validate-every 2 --validation-tasks 2 --seed 5 >/dev/null 2>&1
hash=$(head -1 "$dir/t.csv" | sed -n 's/.*policy \([0-9a-f]\{8\}\).*/\1/p')
cat >"$dir/tiny.json" <<'JSON'
{"preset": "quick", "iterations": 8, "terrains_per_iteration": 2, "designs_per_terrain": 8,
 "bgan_samples": 4, "feature_dim": 8, "hidden": 16, "duration_s": 1.5, "checkpoint_every": 1}
JSON
digest() { sed -n 's/.*"state_digest":\([0-9]*\).*/\1/p' "$1"; }
check train-learned 0 "" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/ra" --controller "learned=$dir/a/policy.rgc" --threads 2 --json
cp "$dir/out" "$dir/ra.json"
cmp -s "$dir/a/policy.rgc" "$dir/ra/controller.rgc" && ok || bad "the run dir does not keep the policy it trained with"
grep -q '"controller": "learned"' "$dir/ra/config.json" && grep -q "\"policy_hash\": \"$hash\"" "$dir/ra/config.json" && ok ||
  bad "config.json does not name the policy $hash: $(grep -E 'controller|policy' "$dir/ra/config.json")"
check train-tripod 0 "" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/rt" --threads 2 --json
[ "$(digest "$dir/out")" != "$(digest "$dir/ra.json")" ] && [ ! -e "$dir/rt/controller.rgc" ] && ok || bad "the tripod run equals the learned one"
"$T" train --config "$dir/tiny.json" --run-dir "$dir/rb" --controller "learned=$dir/a/policy.rgc" --threads 2 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do [ -f "$dir/rb/metrics.csv" ] && [ "$(wc -l <"$dir/rb/metrics.csv")" -ge 4 ] && break; sleep 0.02; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
killed_at=$(( $(wc -l <"$dir/rb/metrics.csv") - 1 ))  # 8 rows when it ends
[ "$killed_at" -ge 3 ] && [ "$killed_at" -lt 8 ] && ok || bad "kill -9 of the learned run did not land mid-run (rows $killed_at of 8)"
check train-learned-resume 0 "" -- "$T" train --run-dir "$dir/rb" --resume --threads 1 --json
[ -n "$(digest "$dir/out")" ] && [ "$(digest "$dir/out")" = "$(digest "$dir/ra.json")" ] && ok || bad "learned run resumed after kill -9: digest $(digest "$dir/out") != $(digest "$dir/ra.json")"
check quality-learned 0 "" -- "$T" quality --run-dir "$dir/ra" --terrain-seeds 3 --ground-truth "$dir/gt" --top 3 --samples 20 --sampled 8 --json
head -1 "$dir/gt/exhaustive-seed3-e1-d1.5-dt0.02-learned-$hash.csv" | grep -q "learned 1 policy $hash" && ok || bad "quality's table is not the learned policy's: $(ls "$dir/gt")"
check export-learned 0 "" -- "$T" export --run-dir "$dir/ra" --out "$dir/ra.rgm"
check export-tripod 0 "" -- "$T" export --run-dir "$dir/rt" --out "$dir/rt.rgm"
echo wheel=6 >"$dir/all.txt"
check quality-model-policy 0 "" -- "$T" quality --model "$dir/ra.rgm" --policy "$dir/a/policy.rgc" --limits "$dir/all.txt" --terrain-seeds 3 --ground-truth "$dir/gt"
check quality-model-other 1 "not $hash, the one its J names" -- "$T" quality --model "$dir/ra.rgm" --policy "$dir/o/policy.rgc" --limits "$dir/all.txt" --terrain-seeds 3 --ground-truth "$dir/gt"
check quality-tripod-model-policy 2 "was trained with the tripod controller, which takes no policy file" -- "$T" quality --model "$dir/rt.rgm" --policy "$dir/a/policy.rgc" --limits "$dir/all.txt" --terrain-seeds 3 --ground-truth "$dir/gt"
check quality-run-policy 2 "--policy goes with --model" -- "$T" quality --run-dir "$dir/ra" --policy "$dir/a/policy.rgc" --limits "$dir/all.txt" --terrain-seeds 3 --ground-truth "$dir/gt"
# A run trained with a knee policy: its checkpoint's J names the servo knees, which it can only do
# once the run's policy is loaded, so resume, export and quality load it first (they refused the
# run as of another J before).
check train-knees 0 "" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/rk" --controller "learned=$dir/kn/policy.rgc" --threads 2 --json
cp "$dir/out" "$dir/rk.json"
check train-knees-resume 0 "" -- "$T" train --run-dir "$dir/rk" --resume --threads 2 --json
[ -n "$(digest "$dir/out")" ] && [ "$(digest "$dir/out")" = "$(digest "$dir/rk.json")" ] && ok || bad "knee run resumed: digest $(digest "$dir/out") != $(digest "$dir/rk.json")"
check export-knees 0 "" -- "$T" export --run-dir "$dir/rk" --out "$dir/rk.rgm"
check quality-knees 0 "" -- "$T" quality --run-dir "$dir/rk" --terrain-seeds 3 --ground-truth "$dir/gt" --top 3 --samples 20 --sampled 8
khash=$(sed -n 's/.*"policy_hash": "\([0-9a-f]\{8\}\)".*/\1/p' "$dir/rk/config.json")
head -1 "$dir/gt/exhaustive-seed3-e1-d1.5-dt0.02-learned-$khash.csv" | grep -q "policy $khash, servo knees" && ok ||
  bad "the knee run's quality table does not name servo knees: $(head -1 "$dir/gt/exhaustive-seed3-e1-d1.5-dt0.02-learned-$khash.csv")"
# --min-ratio of a limits file without limits checks its queries (it passed whatever they scored).
"$T" quality --model "$dir/ra.rgm" --policy "$dir/a/policy.rgc" --limits "$dir/all.txt" --terrain-seeds 3 --ground-truth "$dir/gt" --json >"$dir/qa.json"
qmean=$(python3 -c 'import json, sys; q = json.load(open(sys.argv[1]))["queries"]; print(sum(x["model_ratio"] for x in q) / len(q))' "$dir/qa.json")
check min-ratio-met 0 "" -- "$T" quality --model "$dir/ra.rgm" --policy "$dir/a/policy.rgc" --limits "$dir/all.txt" --terrain-seeds 3 --ground-truth "$dir/gt" --min-ratio "$qmean"
if python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) < 0.999 else 1)' "$qmean"; then
  check min-ratio-missed 1 "is below 0.999" -- "$T" quality --model "$dir/ra.rgm" --policy "$dir/a/policy.rgc" --limits "$dir/all.txt" --terrain-seeds 3 --ground-truth "$dir/gt" --min-ratio 0.999
else
  bad "the tiny model's answers reach $qmean of the optimum: no ratio left to miss"
fi
check seed-beyond-2-53 2 "--seed" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/rs" --seed 9007199254740993
check quality-model-knees 0 "" -- "$T" quality --model "$dir/rk.rgm" --policy "$dir/kn/policy.rgc" --limits "$dir/all.txt" --terrain-seeds 3 --ground-truth "$dir/gt"
check resume-controller 2 "--controller" -- "$T" train --run-dir "$dir/ra" --resume --controller tripod
cp "$dir/o/policy.rgc" "$dir/rb/controller.rgc"
check resume-other-policy 1 "rb/controller.rgc is the learned policy" -- "$T" train --run-dir "$dir/rb" --resume
rm "$dir/rb/controller.rgc"
check resume-no-policy 1 "rb/controller.rgc" -- "$T" train --run-dir "$dir/rb" --resume
printf '{"preset": "quick", "controller": "learned", "policy_hash": "%s"}' "$hash" >"$dir/learned.json"
check config-learned-no-file 2 "pass --controller learned=FILE" -- "$T" train --config "$dir/learned.json" --run-dir "$dir/rc"
printf '{"preset": "quick", "controller": "learned", "policy_hash": "xyz"}' >"$dir/badhash.json"
check config-bad-hash 1 "\"policy_hash\" must be 8 hex digits" -- "$T" train --config "$dir/badhash.json" --run-dir "$dir/rc"

check plot 0 "" -- "$T" control-plot --run-dir "$dir/a" --designs llllll --terrain-seed 3 --json
for f in learning-curve.png trajectories.png; do
  [ "$(head -c 4 "$dir/a/$f" | od -An -c | tr -d ' ')" = "211PNG" ] && ok || bad "$f is not a PNG"
done
check plot-new-out 0 "" -- "$T" control-plot --run-dir "$dir/a" --designs llllll --terrain-seed 3 --out "$dir/plots/new"
[ -s "$dir/plots/new/learning-curve.png" ] && ok || bad "control-plot --out NEWDIR: $(ls "$dir/plots/new" 2>&1)"
check plot-no-run 1 "metrics" -- "$T" control-plot --run-dir "$dir/none" --policy "$dir/a/policy.rgc" --terrain-seed 3
# A failed command leaves no --out directory behind.
check plot-no-policy 1 "policy.rgc" -- "$T" control-plot --run-dir "$dir/none" --terrain-seed 3 --out "$dir/plots/never/sub"
[ ! -e "$dir/plots/never" ] && ok || bad "control-plot made --out although it failed"
mkdir -p "$dir/nan-run" && { head -2 "$dir/a/metrics.csv"; echo "3,500,1.0,nan,,4.0"; } >"$dir/nan-run/metrics.csv"
check plot-nan-metrics 1 'metrics.csv:3: train_mean_m "nan" is not a finite number' -- "$T" control-plot --run-dir "$dir/nan-run" --policy "$dir/a/policy.rgc" --terrain-seed 3 --out "$dir/nan-plots"

echo "control_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
