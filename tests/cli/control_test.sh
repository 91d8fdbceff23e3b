#!/usr/bin/env bash
# control-train and control-plot end to end: a short run, kill -9 mid-run and --resume ending in
# the uninterrupted run's state (checkpoint, policy and metrics byte for byte), the policy file
# taken by --controller learned=FILE, refusals in one line with the right exit code.
set -u
T=${1:?usage: control_test.sh path/to/robogan-train}
dir=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$dir"' EXIT
pass=0 fail=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
check() {  # check NAME EXPECTED_RC STDERR_SUBSTRING -- command...
  local name=$1 want=$2 needle=$3; shift 4
  "$@" >"$dir/out" 2>"$dir/err"; local rc=$?
  if [ "$rc" -ne "$want" ]; then bad "$name: exit $rc, want $want"; cat "$dir/err"; return; fi
  if [ -n "$needle" ] && ! grep -qF -- "$needle" "$dir/err"; then bad "$name: stderr lacks '$needle'"; cat "$dir/err"; return; fi
  if [ "$want" -ne 0 ] && [ "$(wc -l <"$dir/err")" -ne 1 ]; then bad "$name: error is not one line"; cat "$dir/err"; return; fi
  ok
}
small=(--pairs 2 --episode 1.5 --validate-every 2 --validation-tasks 2 --seed 4)

check help-train 0 "" -- "$T" control-train --help
check help-plot 0 "" -- "$T" control-plot --help
check no-run-dir 2 "--run-dir" -- "$T" control-train
check resume-nothing 1 "no checkpoint to resume" -- "$T" control-train --run-dir "$dir/none" --resume
check bad-pairs 2 "--pairs" -- "$T" control-train --run-dir "$dir/x" --pairs 0

check straight 0 "" -- "$T" control-train --run-dir "$dir/a" --iterations 6 --threads 2 "${small[@]}"
check again-refused 2 "already holds a run" -- "$T" control-train --run-dir "$dir/a" --iterations 6 "${small[@]}"
# Interrupted: kill -9 once a few iterations are checkpointed, then resume with one worker.
"$T" control-train --run-dir "$dir/b" --iterations 6 --threads 2 "${small[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 400); do [ -f "$dir/b/metrics.csv" ] && [ "$(wc -l <"$dir/b/metrics.csv")" -ge 4 ] && break; sleep 0.05; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
check resume 0 "" -- "$T" control-train --run-dir "$dir/b" --resume --threads 1 --json
cmp -s "$dir/a/policy.rgc" "$dir/b/policy.rgc" && ok || bad "resumed policy.rgc differs from the uninterrupted run's"
# The checkpoint: byte for byte but for the wall time it records (8 bytes after the 16-byte
# header, 64 bytes of settings, the iteration and the episode count: offset 92).
python3 - "$dir/a/checkpoint.bin" "$dir/b/checkpoint.bin" <<'PY' && ok || bad "resumed checkpoint.bin differs from the uninterrupted run's"
import sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
assert len(a) == len(b) and a[16:92] == b[16:92] and a[100:] == b[100:]
PY
# metrics.csv: the same rows but for wall time.
diff <(cut -d, -f1,2,4- "$dir/a/metrics.csv") <(cut -d, -f1,2,4- "$dir/b/metrics.csv") >/dev/null && ok || bad "resumed metrics.csv differs"
grep -q '"iterations":6' "$dir/out" && ok || bad "resume summary: $(cat "$dir/out")"
[ -z "$(ls "$dir/b" | grep '\.tmp')" ] && ok || bad "temporary files left in the run directory"

# The run's policy drives every simulating command; a damaged one is refused by name.
check eval-learned 0 "" -- "$T" eval --design bblwbb --terrain-seed 3 --duration 2 --controller "learned=$dir/a/policy.rgc" --json
grep -q '"distance_m"' "$dir/out" && ok || bad "eval --controller learned printed $(cat "$dir/out")"
cp "$dir/a/policy.rgc" "$dir/damaged.rgc"; printf '\x01' | dd of="$dir/damaged.rgc" bs=1 seek=40 conv=notrunc 2>/dev/null
check damaged-policy 1 "damaged.rgc: CRC mismatch" -- "$T" eval --design llllll --terrain-seed 3 --controller "learned=$dir/damaged.rgc"
check bad-controller 2 "--controller wheels" -- "$T" eval --design llllll --terrain-seed 3 --controller wheels
check tripod-file 2 "only learned takes a file" -- "$T" eval --design llllll --terrain-seed 3 --controller "tripod=$dir/a/policy.rgc"
"$T" exhaustive --terrain-seed 3 --duration 1 --top 0 --controller "learned=$dir/a/policy.rgc" --out "$dir/t.csv" >/dev/null 2>&1
head -1 "$dir/t.csv" | grep -q "learned 1 policy [0-9a-f]\{8\}" && ok || bad "exhaustive table identity: $(head -1 "$dir/t.csv")"

check plot 0 "" -- "$T" control-plot --run-dir "$dir/a" --designs llllll --terrain-seed 3 --json
for f in learning-curve.png trajectories.png; do
  [ "$(head -c 4 "$dir/a/$f" | od -An -c | tr -d ' ')" = "211PNG" ] && ok || bad "$f is not a PNG"
done
check plot-no-run 1 "metrics" -- "$T" control-plot --run-dir "$dir/none" --policy "$dir/a/policy.rgc" --terrain-seed 3

echo "control_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
