#!/usr/bin/env bash
# robogan-train train/quality end to end with a tiny configuration: a run killed with -9 or
# stopped with SIGINT and resumed ends in the same state as an uninterrupted run; damaged
# checkpoints and configs give one clear line naming the file.
set -u
T=${1:?usage: train_test.sh path/to/robogan-train path/to/robogan}
R=${2:?usage: train_test.sh path/to/robogan-train path/to/robogan}
dir=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$dir"' EXIT
source "$(dirname "$0")/check_lib.sh"
digest() { sed -n 's/.*"state_digest":\([0-9]*\).*/\1/p' "$1"; }
# The learning columns of metrics.csv (not evaluations, cache hits or wall time, which depend
# on the cache and the machine).
learning() { cut -d, -f1,5-12 "$1"; }
rows() { [ -f "$1" ] && echo $(( $(wc -l <"$1") - 1 )) || echo 0; }

cat >"$dir/tiny.json" <<'JSON'
{"preset": "quick", "iterations": 14, "terrains_per_iteration": 2, "designs_per_terrain": 8,
 "bgan_samples": 4, "feature_dim": 8, "hidden": 16, "duration_s": 3, "checkpoint_every": 2,
 "inventory_conditioned": true}
JSON

for sub in train quality export; do check "help-$sub" 0 "" -- "$T" "$sub" --help; done

# Uninterrupted reference run.
check run-a 0 "" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/a" --threads 2 --json
cp "$dir/out" "$dir/a.json"
[ -n "$(digest "$dir/a.json")" ] && ok || bad "no state_digest in $(cat "$dir/a.json")"
[ "$(rows "$dir/a/metrics.csv")" -eq 14 ] && ok || bad "metrics.csv has $(rows "$dir/a/metrics.csv") rows, want 14"

# kill -9 in the middle, then --resume.
"$T" train --config "$dir/tiny.json" --run-dir "$dir/b" --threads 2 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do [ "$(rows "$dir/b/metrics.csv")" -ge 5 ] && break; sleep 0.05; done
kill -9 $pid; wait $pid 2>/dev/null
killed_at=$(rows "$dir/b/metrics.csv")
[ "$killed_at" -ge 5 ] && [ "$killed_at" -lt 14 ] && ok || bad "kill -9 did not land mid-run (rows $killed_at)"
# What a kill -9 inside an atomic write leaves behind; the resumed run removes it (checked at the end).
printf 'partial' >"$dir/b/checkpoint.bin.tmp.AbC123"
check resume-b 0 "" -- "$T" train --run-dir "$dir/b" --resume --threads 1 --json
[ "$(digest "$dir/out")" = "$(digest "$dir/a.json")" ] && ok || bad "resumed after kill -9: digest $(digest "$dir/out") != $(digest "$dir/a.json")"
diff <(learning "$dir/a/metrics.csv") <(learning "$dir/b/metrics.csv") >/dev/null && ok || bad "metrics differ after kill -9 and resume"

# SIGINT: checkpoint, exit 1 with a message saying how to continue, then resume.
"$T" train --config "$dir/tiny.json" --run-dir "$dir/c" --threads 2 >/dev/null 2>"$dir/c.err" &
pid=$!
for _ in $(seq 600); do [ "$(rows "$dir/c/metrics.csv")" -ge 3 ] && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
[ "$rc" -eq 1 ] && grep -q "continue with --resume" "$dir/c.err" && ok || { bad "SIGINT: exit $rc"; cat "$dir/c.err"; }
check resume-c 0 "" -- "$T" train --run-dir "$dir/c" --resume --json
[ "$(digest "$dir/out")" = "$(digest "$dir/a.json")" ] && ok || bad "resumed after SIGINT: digest differs"

# Misuse and damage.
check rerun-without-resume 2 "already holds a run" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/a"
check resume-with-preset 2 "--resume continues" -- "$T" train --preset paper --run-dir "$dir/a" --resume
check resume-with-config 2 "--resume continues" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/a" --resume
check resume-nothing 1 "no checkpoint.bin" -- "$T" train --run-dir "$dir/empty" --resume
# One writer per run dir: a run holds its lock while it runs (here stopped mid-run, which keeps
# it), and a second train on that dir, new or resumed, is refused and changes nothing there.
"$T" train --config "$dir/tiny.json" --run-dir "$dir/l" --threads 1 --json >"$dir/l.json" 2>/dev/null &
pid=$!
for _ in $(seq 600); do [ "$(rows "$dir/l/metrics.csv")" -ge 3 ] && break; sleep 0.05; done
kill -STOP $pid
cp "$dir/l/metrics.csv" "$dir/l-metrics.csv"
check lock-resume 1 "$dir/l is in use by another robogan-train (pid $pid, train)" -- "$T" train --run-dir "$dir/l" --resume
check lock-new 1 "$dir/l is in use by another robogan-train (pid $pid, train)" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/l"
flock -n "$dir/l/.lock" true && bad "lock: a running train does not hold $dir/l/.lock" || ok
cmp -s "$dir/l/metrics.csv" "$dir/l-metrics.csv" && ok || bad "lock: a refused train changed the run's metrics"
kill -CONT $pid; wait $pid; rc=$?
[ "$rc" -eq 0 ] && [ "$(digest "$dir/l.json")" = "$(digest "$dir/a.json")" ] && ok || bad "lock: the run went wrong beside a refused one (exit $rc)"
hold_lock "$dir/m"
check lock-fresh 1 "$dir/m is in use by another" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/m"
[ ! -e "$dir/m/config.json" ] && ok || bad "lock: a refused fresh train wrote config.json"
kill $holder; wait $holder 2>/dev/null
check missing-config 1 "$dir/none.json" -- "$T" train --config "$dir/none.json" --run-dir "$dir/d"
echo '{"iterations": 5, "lr": 0.1}' >"$dir/typo.json"
check config-unknown-key 1 "typo.json: unknown setting \"lr\"" -- "$T" train --config "$dir/typo.json" --run-dir "$dir/d"
printf '{"iterations": 5,' >"$dir/cut.json"
check config-truncated 1 "cut.json: not valid JSON" -- "$T" train --config "$dir/cut.json" --run-dir "$dir/d"
check bad-preset 2 "--preset" -- "$T" train --preset fastest --run-dir "$dir/d"
cp -r "$dir/a" "$dir/trunc"
head -c 1000 "$dir/a/checkpoint.bin" >"$dir/trunc/checkpoint.bin"
check truncated-checkpoint 1 "checkpoint $dir/trunc/checkpoint.bin: truncated" -- "$T" train --run-dir "$dir/trunc" --resume
cp -r "$dir/a" "$dir/flip"
python3 - "$dir/flip/checkpoint.bin" <<'PY'
import sys
p = sys.argv[1]; b = bytearray(open(p, 'rb').read()); b[len(b) // 2] ^= 0x04; open(p, 'wb').write(b)
PY
check corrupt-checkpoint 1 "checkpoint $dir/flip/checkpoint.bin: corrupted (CRC mismatch)" -- "$T" quality --run-dir "$dir/flip" --terrain-seeds 1
check bad-seed-range 2 "--terrain-seeds" -- "$T" quality --run-dir "$dir/a" --terrain-seeds 9-3
# Refused before any work: before, the whole evaluation ran and printed its table, then exit 2.
check min-ratio-alone 2 "--min-ratio needs --ground-truth" -- "$T" quality --run-dir "$dir/a" --terrain-seeds 1 --min-ratio 0.5
[ ! -s "$dir/out" ] && ok || bad "quality --min-ratio without --ground-truth printed results: $(head -c 200 "$dir/out")"
# Export: the runtime loads what the trainer writes; a failed write keeps the previous model.
check export-a 0 "" -- "$T" export --run-dir "$dir/a" --out "$dir/a.rgm"
check verify-a 0 "" -- "$R" model verify "$dir/a.rgm"
check design-a 0 "" -- "$R" design --model "$dir/a.rgm" --terrain-seed 1001 --count 3 --json
grep -q '"designs"' "$dir/out" && ok || bad "design on the exported model: $(cat "$dir/out")"
check export-b 0 "" -- "$T" export --run-dir "$dir/b" --out "$dir/b.rgm" --json
grep -q '"iteration":14' "$dir/out" && ok || bad "export --json: $(cat "$dir/out")"
cp "$dir/a.rgm" "$dir/keep.rgm"
check export-cut 1 "$dir/a.rgm: write failed: File too large" -- bash -c "ulimit -f 16; exec '$T' export --run-dir '$dir/b' --out '$dir/a.rgm'"
cmp -s "$dir/a.rgm" "$dir/keep.rgm" && ok || bad "an interrupted export changed the previous model"
check export-no-run 1 "no checkpoint.bin" -- "$T" export --run-dir "$dir/empty" --out "$dir/x.rgm"
[ ! -e "$dir/x.rgm" ] && ok || bad "a failed export wrote $dir/x.rgm"
check export-no-out 2 "--out" -- "$T" export --run-dir "$dir/a"
[ -z "$(find "$dir" -name '*.tmp.*')" ] && ok || bad "temp files left behind: $(find "$dir" -name '*.tmp.*')"

# Model selection on validation terrains: every checkpoint scored as `quality` scores it, the best
# kept as best.bin; training itself is unchanged, and a killed validating run resumes exactly.
# (the terrain-only generator here: its validation score is exactly the quality figure.)
sed 's/"inventory_conditioned": true/"inventory_conditioned": false/' "$dir/tiny.json" >"$dir/tiny-paper.json"
check run-v 0 "" -- "$T" train --config "$dir/tiny-paper.json" --run-dir "$dir/v" --threads 2 --validate-seeds 2001 --ground-truth "$dir/gt" --json
cp "$dir/out" "$dir/v.json"
[ "$(rows "$dir/v/validation.csv")" -eq 7 ] && ok || bad "validation.csv has $(rows "$dir/v/validation.csv") rows, want 7 (every 2nd of 14)"
[ -s "$dir/v/best.bin" ] && ls "$dir/gt"/exhaustive-seed2001-e1-d3*.csv >/dev/null 2>&1 && ok || bad "no best.bin or no table: $(ls "$dir/v" "$dir/gt")"
check quality-best 0 "" -- "$T" quality --run-dir "$dir/v" --best --terrain-seeds 2001 --ground-truth "$dir/gt" --sampled 2 --json
python3 - "$dir/v/validation.csv" "$dir/v.json" "$dir/out" <<'PY' && ok || bad "best.bin is not the best-scoring checkpoint"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
best = max(rows, key=lambda r: float(r["validation_score"]))
summary, quality = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
assert summary["best_iteration"] == int(best["iteration"]), (summary, best)
assert abs(quality["mean_ratio"] - float(best["validation_score"])) < 1e-12, (quality["mean_ratio"], best)
PY
"$T" train --config "$dir/tiny-paper.json" --run-dir "$dir/w" --threads 2 --validate-seeds 2001 --ground-truth "$dir/gt" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do [ "$(rows "$dir/w/metrics.csv")" -ge 7 ] && break; sleep 0.05; done
kill -9 $pid; wait $pid 2>/dev/null
killed_at=$(rows "$dir/w/metrics.csv")
[ "$killed_at" -ge 7 ] && [ "$killed_at" -lt 14 ] && ok || bad "kill -9 of the validating run did not land mid-run (rows $killed_at of 14)"
# A row the kill cut short ("1" of "15,0.21..."): not read back as iteration 1 scoring 1.0, which
# kept best.bin at an early checkpoint and a stray row in metrics.csv.
printf '1' >>"$dir/w/validation.csv"
printf '1' >>"$dir/w/metrics.csv"
check resume-w 0 "" -- "$T" train --run-dir "$dir/w" --resume --threads 1 --json
# (best.bin's bytes also hold wall time and cache counts; what it proposes must be the same.)
"$T" quality --run-dir "$dir/v" --best --terrain-seeds 2001 --ground-truth "$dir/gt" --sampled 2 --json >"$dir/qv.json" 2>&1
"$T" quality --run-dir "$dir/w" --best --terrain-seeds 2001 --ground-truth "$dir/gt" --sampled 2 --json >"$dir/qw.json" 2>&1
cmp -s "$dir/v/validation.csv" "$dir/w/validation.csv" && diff <(sed 's/"run_dir":"[^"]*"//' "$dir/qv.json") <(sed 's/"run_dir":"[^"]*"//' "$dir/qw.json") >/dev/null && ok ||
  bad "validating run resumed after kill -9 differs: $(diff "$dir/v/validation.csv" "$dir/w/validation.csv"; diff "$dir/qv.json" "$dir/qw.json" | head -c 300)"
# Stopped with SIGINT between two validations (every 7th of 14 iterations here): the checkpoint
# the stop writes is not scored, so the resumed run validates where a straight one does.
sed 's/"checkpoint_every": 2/"checkpoint_every": 7/' "$dir/tiny-paper.json" >"$dir/tiny-7.json"
"$T" train --config "$dir/tiny-7.json" --run-dir "$dir/s" --threads 2 --validate-seeds 2001 --ground-truth "$dir/gt" --json >"$dir/s-stop.json" 2>/dev/null &
pid=$!
for _ in $(seq 600); do [ "$(rows "$dir/s/metrics.csv")" -ge 2 ] && break; sleep 0.05; done
kill -INT $pid; wait $pid
stopped_at=$(rows "$dir/s/metrics.csv")
# Its --json names no best checkpoint before the first validation (iteration 0 is never one).
python3 - "$dir/s-stop.json" "$stopped_at" <<'PY' && ok || bad "stopped at iteration $stopped_at: --json said $(cat "$dir/s-stop.json")"
import json, sys
j, at = json.load(open(sys.argv[1])), int(sys.argv[2])
assert j["finished"] is False and j["iterations"] == at
assert (j["best_iteration"], j["best_validation_ratio"] is None) == ((None, True) if at < 7 else (7, False)), j
PY
validated() { tail -n +2 "$1" | cut -d, -f1 | tr '\n' ' '; }
check resume-s 0 "" -- "$T" train --run-dir "$dir/s" --resume --threads 2 --json
[ "$(validated "$dir/s/validation.csv")" = "7 14 " ] && ok ||
  bad "stopped at iteration $stopped_at and resumed: validated at $(validated "$dir/s/validation.csv"), want 7 14"
# SIGINT while the validation tables are computed: the run ends after the table in hand (not
# after all of them), exit 1, and the same command continues from the tables written.
mkdir -p "$dir/gt-int" && cp "$dir"/gt/exhaustive-seed2001-* "$dir/gt-int/"
vt=(train --config "$dir/tiny-paper.json" --run-dir "$dir/vi" --threads 2 --validate-seeds 2002,2001 --ground-truth "$dir/gt-int")
"$T" "${vt[@]}" >/dev/null 2>"$dir/vi.err" &
pid=$!
# Workers running: the first table is being computed.
for _ in $(seq 600); do [ -n "$(pgrep -P $pid)" ] && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
[ "$rc" -eq 1 ] && [ "$(wc -l <"$dir/vi.err")" -eq 1 ] && grep -q "interrupted with 1 of 2 validation tables in $dir/gt-int; run the same command again to continue" "$dir/vi.err" && ok ||
  { bad "SIGINT during the validation tables: exit $rc"; cat "$dir/vi.err"; }
check validation-tables-continue 0 "" -- "$T" "${vt[@]}"
# A second SIGINT does not wait for the table in hand: the process ends at once (128 + SIGINT),
# leaving no table, temporary or checkpoint behind.
"$T" train --config "$dir/tiny-paper.json" --run-dir "$dir/vk" --threads 2 --validate-seeds 2003 --ground-truth "$dir/gt-kill" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do [ -n "$(pgrep -P $pid)" ] && break; sleep 0.05; done
kill -INT $pid; sleep 0.3; kill -INT $pid; wait $pid; rc=$?
[ "$rc" -eq 130 ] && [ -z "$(ls -A "$dir/gt-kill" 2>/dev/null)" ] && [ ! -e "$dir/vk/checkpoint.bin" ] && ok ||
  bad "a second SIGINT: exit $rc, want 130; left: $(ls -A "$dir/gt-kill" "$dir/vk" 2>&1 | tr '\n' ' ')"
check export-best 0 "" -- "$T" export --run-dir "$dir/v" --best --out "$dir/v.rgm" --json
grep -q "\"iteration\":$(python3 -c "import json; print(json.load(open('$dir/v.json'))['best_iteration'])")," "$dir/out" && ok || bad "export --best: $(cat "$dir/out")"
check export-best-none 1 "no best.bin" -- "$T" export --run-dir "$dir/a" --best --out "$dir/x.rgm"
check validate-alone 2 "go together" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/x" --validate-seeds 2001
check resume-with-validate 2 "--resume continues" -- "$T" train --run-dir "$dir/v" --resume --validate-seeds 2001 --ground-truth "$dir/gt"

# An inventory-conditioned run validates on its answers with and without limits; best.bin is the
# best score.
check run-cv 0 "" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/cv" --threads 2 --validate-seeds 2001 --ground-truth "$dir/gt" --json
[ "$(digest "$dir/out")" = "$(digest "$dir/a.json")" ] && ok || bad "validation changed training: digest $(digest "$dir/out")"
python3 - "$dir/cv/validation.csv" "$dir/out" <<'PY' && ok || bad "conditioned run: best.bin is not the best score"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 7 and json.load(open(sys.argv[2]))["best_iteration"] == int(max(rows, key=lambda r: float(r["validation_score"]))["iteration"])
PY
check export-cv 0 "" -- "$T" export --run-dir "$dir/cv" --best --out "$dir/cv.rgm"
# Emergency answers: from the run (exported in memory) and from its model file alike; per-kind
# figures; a list of limits from a file; bad input.
check limits-run 0 "" -- "$T" quality --run-dir "$dir/cv" --best --terrain-seeds 2001 --ground-truth "$dir/gt" --limits random --inventories 4 --json
cp "$dir/out" "$dir/lr.json"
check limits-model 0 "" -- "$T" quality --model "$dir/cv.rgm" --terrain-seeds 2001 --ground-truth "$dir/gt" --limits random --inventories 4 --json
python3 - "$dir/lr.json" "$dir/out" <<'PY' && ok || bad "quality --limits: run and model file differ, or figures insane"
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert a["queries"] == b["queries"], "run and its model file answer differently"
assert len(a["queries"]) == 5 and {q["kind"] for q in a["queries"]} == {"all", "one-missing", "one-short", "two-short", "random-kit"}
for q in a["queries"]:
    assert 0 <= q["model_ratio"] <= 1 + 1e-12 and len(q["designs"]) <= 5, q
assert a["limited"]["model"]["queries"] == 4
PY
# Options that only mean something beside another are refused without it, not ignored.
echo "wheel=2" >"$dir/one-limit.txt"
check limits-file-inventories 2 "--inventories goes with --limits random" -- "$T" quality --model "$dir/cv.rgm" --terrain-seeds 2001 --ground-truth "$dir/gt" --limits "$dir/one-limit.txt" --inventories 4
# A model records its J: one made by a build of another J (here its "robot 2" made "robot 1", the
# container's CRC redone) is refused, not scored against this build's tables.
python3 - "$dir/cv.rgm" "$dir/cv-other-j.rgm" <<'PY' || bad "could not make a model of another J"
import struct, sys, zlib
b = bytearray(open(sys.argv[1], "rb").read())
k = b.index(b", robot 2, ")
b[k + 8] = ord("1")
b[12:16] = struct.pack("<I", zlib.crc32(bytes(b[16:])))
open(sys.argv[2], "wb").write(b)
PY
check limits-model-other-j 1 "trained with J \"terrain 2, robot 1," -- "$T" quality --model "$dir/cv-other-j.rgm" --terrain-seeds 2001 --ground-truth "$dir/gt" --limits random --inventories 4
check limits-model-best 2 "excludes" -- "$T" quality --model "$dir/cv.rgm" --best --terrain-seeds 2001 --ground-truth "$dir/gt" --limits random
printf '# kits\nwheel=0\n\nall\nleg=1,legwheel=0\n' >"$dir/kits.txt"
check limits-file 0 "" -- "$T" quality --model "$dir/cv.rgm" --terrain-seeds 2001 --ground-truth "$dir/gt" --limits "$dir/kits.txt" --json
python3 -c "import json,sys; q=json.load(open('$dir/out'))['queries']; assert [x['limits'] for x in q]==['wheel=0','','leg=1,legwheel=0'], q" && ok || bad "limits file: $(head -c 300 "$dir/out")"
printf 'wheel=x\n' >"$dir/bad-kits.txt"
check limits-bad-file 1 "bad-kits.txt:1: \"wheel=x\": count must be a whole number of modules" -- "$T" quality --model "$dir/cv.rgm" --terrain-seeds 2001 --ground-truth "$dir/gt" --limits "$dir/bad-kits.txt"
printf 'leg=1,leg=2\n' >"$dir/twice-kits.txt"
check limits-twice 1 'twice-kits.txt:1: "leg=2": this module type is limited twice' -- "$T" quality --model "$dir/cv.rgm" --terrain-seeds 2001 --ground-truth "$dir/gt" --limits "$dir/twice-kits.txt"
printf 'wheel=2\nleg=0,wheel=0,legwheel=0\n' >"$dir/empty-kits.txt"
check limits-empty-kit 1 'empty-kits.txt:2: "leg=0,wheel=0,legwheel=0": leaves no module to build with' -- "$T" quality --model "$dir/cv.rgm" --terrain-seeds 2001 --ground-truth "$dir/gt" --limits "$dir/empty-kits.txt"
printf 'all\nleg=2\0\n' >"$dir/nul-kits.txt"
check limits-nul-byte 1 'nul-kits.txt:2: "leg=2?": count must be' -- "$T" quality --model "$dir/cv.rgm" --terrain-seeds 2001 --ground-truth "$dir/gt" --limits "$dir/nul-kits.txt"
check limits-no-gt 2 "--ground-truth" -- "$T" quality --model "$dir/cv.rgm" --terrain-seeds 2001 --limits random
check model-no-limits 2 "--model needs --limits" -- "$T" quality --model "$dir/cv.rgm" --terrain-seeds 2001
check quality-nothing 2 "--run-dir" -- "$T" quality --terrain-seeds 2001

# An option left without its value (`--run-dir $UNSET --resume`) is a usage error: CLI11 took the
# next option as the value, and a fresh run started in ./--resume.
check value-is-option 2 '"--resume" is an option: the value is missing' -- env -C "$dir" "$T" train --config "$dir/tiny.json" --run-dir --resume
[ ! -e "$dir/--resume" ] && ok || bad "a run was started in ./--resume"
# Files in a directory of no run are someone's own: never removed by a fresh run there.
mkdir "$dir/mine" && echo kept >"$dir/mine/best.bin"
check not-a-run-dir 2 "run dir $dir/mine holds best.bin but no run (no config.json)" -- "$T" train --config "$dir/tiny.json" --run-dir "$dir/mine" --threads 1
[ "$(cat "$dir/mine/best.bin")" = kept ] && ok || bad "train removed the best.bin of a directory of no run"

echo "train_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
