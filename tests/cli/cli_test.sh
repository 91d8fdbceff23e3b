#!/usr/bin/env bash
# End-to-end checks of robogan-train: exit codes (0 ok, 1 failure, 2 usage), one-line errors
# naming the input, atomic outputs, and identical rankings with 1 and 2 workers.
set -u
T=${1:?usage: cli_test.sh path/to/robogan-train}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
source "$(dirname "$0")/check_lib.sh"

check help 0 "" -- "$T" --help
for sub in terrain eval exhaustive fidelity; do check "help-$sub" 0 "" -- "$T" "$sub" --help; done
check no-subcommand 2 "" -- "$T"
check unknown-flag 2 "--bogus" -- "$T" eval --design llllll --terrain-seed 1 --bogus
check bad-design 2 '--design: design "lwq": expected 6 letters from n, l, w, b' -- "$T" eval --design lwq --terrain-seed 1
check no-terrain 2 "--terrain" -- "$T" eval --design llllll
check both-terrains 2 "excludes" -- "$T" eval --design llllll --terrain x.json --terrain-seed 1
check missing-file 1 "$dir/none.json" -- "$T" eval --design llllll --terrain "$dir/none.json"
printf '{"format":"robogan-terrain","version":1,"blocks":[{"x_m":1,' >"$dir/garbled.json"
check garbled-file 1 "garbled.json: not valid JSON" -- "$T" eval --design llllll --terrain "$dir/garbled.json"
head -c 300 /dev/urandom >"$dir/binary.json"
check binary-file 1 "binary.json" -- "$T" eval --design llllll --terrain "$dir/binary.json"
echo '{"format":"robogan-terrain","version":1,"blocks":[{"x_m":1,"y_m":0,"size_x_m":1,"size_y_m":1,"height_m":-0.2}]}' >"$dir/neg.json"
check negative-height 1 "negative height" -- "$T" eval --design llllll --terrain "$dir/neg.json"
echo '{"format":"robogan-terrain","version":1,"blocks":[{"x_m":1,"y_m":0,"size_x_m":1,"size_y_m":1,"height_m":NaN}]}' >"$dir/nan.json"
check nan-height 1 "nan.json" -- "$T" eval --design llllll --terrain "$dir/nan.json"
check bad-max-height 2 "--max-height" -- "$T" terrain --max-height -1 --out "$dir/x.json"
check unwritable-out 1 "/nonexistent/dir/t.json" -- "$T" terrain --seed 1 --out /nonexistent/dir/t.json
# A flat terrain has no blocks to size: asking for both is a usage error, and flat says so.
check flat-and-height 2 "--max-height excludes --flat" -- "$T" terrain --flat --max-height 0.1 --out "$dir/x.json"
check flat-and-spacing 2 "excludes --flat" -- "$T" terrain --flat --spacing 1 --out "$dir/x.json"
[ ! -e "$dir/x.json" ] && ok || bad "a refused terrain command wrote its file"
check flat 0 "" -- "$T" terrain --flat --out "$dir/flat.json"
grep -qx "$dir/flat.json: flat, no blocks" "$dir/out" && ok || bad "terrain --flat says: $(cat "$dir/out")"

# A terrain file and --terrain-seed give the same terrain, so the same J, bit for bit.
check make-terrain 0 "" -- "$T" terrain --seed 5 --out "$dir/t5.json"
[ -z "$(ls "$dir" | grep '\.tmp\.')" ] && pass=$((pass+1)) || { echo "FAIL temp file left behind"; fail=$((fail+1)); }
a=$("$T" eval --design bwlbwl --terrain "$dir/t5.json" --json)
b=$("$T" eval --design bwlbwl --terrain-seed 5 --json)
if [ "$a" = "$b" ] && echo "$a" | grep -q '"distance_m"'; then pass=$((pass+1)); else echo "FAIL file vs seed: $a / $b"; fail=$((fail+1)); fi

# An output that could not be written is refused before the simulations, not after them.
check exhaustive-out-nowhere 1 "--out $dir/none/r.csv: cannot write there" -- "$T" exhaustive --terrain-seed 3 --out "$dir/none/r.csv"
check exhaustive-out-directory 1 "--out $dir: is a directory" -- "$T" exhaustive --terrain-seed 3 --out "$dir"
check fidelity-out-nowhere 1 "--out $dir/none/f.csv: cannot write there" -- "$T" fidelity --terrain-seeds 1 --out "$dir/none/f.csv"
[ -z "$(ls -A "$dir" | grep robogan-probe)" ] && pass=$((pass+1)) || { echo "FAIL the writability probe was left in $dir"; fail=$((fail+1)); }

# exhaustive: identical ranking with 1 and 2 workers (short episodes keep this quick), all finite.
"$T" exhaustive --terrain-seed 3 --duration 1.5 --threads 1 --top 0 --json >"$dir/r1.json" 2>/dev/null
# A write of --out killed mid-way (kill -9) left its temporary: the next run removes it, and keeps
# another file's and one too fresh to be sure it is not a running write's.
for name in r2.csv.tmp.AbC123 r2.csv.tmp.XyZ789 r3.csv.tmp.AbC123; do echo x > "$dir/$name"; done
touch -d '2 hours ago' "$dir/r2.csv.tmp.AbC123" "$dir/r3.csv.tmp.AbC123"
"$T" exhaustive --terrain-seed 3 --duration 1.5 --threads 2 --top 0 --json --out "$dir/r2.csv" >"$dir/r2.json" 2>/dev/null
[ ! -e "$dir/r2.csv.tmp.AbC123" ] && [ -e "$dir/r2.csv.tmp.XyZ789" ] && [ -e "$dir/r3.csv.tmp.AbC123" ] && ok ||
  bad "exhaustive --out: a killed write's temporary not removed, or another kept one removed"
rm -f "$dir/r2.csv.tmp.XyZ789" "$dir/r3.csv.tmp.AbC123"
python3 - "$dir/r1.json" "$dir/r2.json" "$dir/r2.csv" <<'PY' && pass=$((pass+1)) || fail=$((fail+1))
import json, math, sys, csv
r1, r2 = (json.load(open(p)) for p in sys.argv[1:3])
assert r1["threads"] == 1 and r2["threads"] == 2, (r1["threads"], r2["threads"])
assert r1["evaluations"] == 4096 and len(r1["ranking"]) == 4096
assert r1["ranking"] == r2["ranking"], "rankings differ between 1 and 2 workers"
assert r1["failures"] == 0
d = [e["distance_m"] for e in r1["ranking"]]
assert all(isinstance(x, float) and math.isfinite(x) for x in d), "non-finite distance"
assert d == sorted(d, reverse=True)
lines = open(sys.argv[3]).read().splitlines()
assert lines[0].startswith("# j: terrain 2, robot 2, tripod 2, 2 episodes x 1.5 s"), lines[0]  # the J it holds
rows = list(csv.DictReader(lines[1:]))
assert [r["design"] for r in rows] == [e["design"] for e in r2["ranking"]]
PY

# fidelity: --out has every design's J at both steps; the shipped column is eval's J, and
# --reference-episodes sets the reference's ensemble alone.
check fidelity-bad-ref-episodes 2 "--reference-episodes" -- "$T" fidelity --designs 4 --reference-episodes 3
check fidelity-ref-episodes-fraction 2 '--reference-episodes: "2.0" is not a whole number' -- "$T" fidelity --designs 4 --reference-episodes 2.0
check eval-episodes-word 2 '--episodes: "abc" is not a number' -- "$T" eval --design llllll --terrain-seed 1 --episodes abc
"$T" fidelity --designs 6 --terrain-seeds 2 5 --duration 1.5 --episodes 1 --reference-episodes 2 --min-rho -1 --json \
  --out "$dir/fid.csv" >"$dir/fid.json" 2>/dev/null
first=$(sed -n 2p "$dir/fid.csv" | cut -d, -f2)
one=$("$T" eval --design "$first" --terrain-seed 2 --duration 1.5 --episodes 1 --json)
python3 - "$dir/fid.json" "$dir/fid.csv" "$one" <<'PY' && pass=$((pass+1)) || fail=$((fail+1))
import json, sys, csv
f = json.load(open(sys.argv[1]))
assert f["episodes"] == 1 and f["reference_episodes"] == 2, f
assert f["reference_dt_s"] == f["shipped_dt_s"] / 4
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 12 and [r["terrain_seed"] for r in rows] == ["2"] * 6 + ["5"] * 6, rows
assert len({r["design"] for r in rows[:6]}) == 6
assert float(rows[0]["shipped_m"]) == json.loads(sys.argv[3])["distance_m"], (rows[0], sys.argv[3])
PY
[ -z "$(ls "$dir" | grep '\.tmp\.')" ] && pass=$((pass+1)) || { echo "FAIL temp file left behind"; fail=$((fail+1)); }

# landscape: the tables it computes name their J; the figures follow from the tables; bad input
# is a usage error.
check landscape-help 0 "" -- "$T" landscape --help
check landscape-seeds 2 "--terrain-seeds" -- "$T" landscape --terrain-seeds 3-x
check landscape-episodes 2 "--episodes" -- "$T" landscape --episodes 3
check landscape-picture-terrains-alone 2 "--picture-terrains requires --picture" -- "$T" landscape --terrain-seeds 2 --picture-terrains 2
check landscape-picture-nowhere 1 "--picture $dir/none/land.png: cannot write there" -- "$T" landscape --terrain-seeds 2,5 --duration 1.5 --episodes 1 --ground-truth "$dir/lgt" --picture "$dir/none/land.png"
# A table's write killed mid-way left its temporary in the ground-truth directory: computing a
# table removes it, but not one fresh enough to be another command's write in progress.
mkdir -p "$dir/lgt" && echo x > "$dir/lgt/exhaustive-seed2-e1-d1.5.csv.tmp.AbC123" && echo x > "$dir/lgt/exhaustive-seed5-e1-d1.5.csv.tmp.XyZ789"
touch -d '2 hours ago' "$dir/lgt/exhaustive-seed2-e1-d1.5.csv.tmp.AbC123"
check landscape-run 0 "" -- "$T" landscape --terrain-seeds 2,5 --duration 1.5 --episodes 1 --threads 2 --ground-truth "$dir/lgt" --json --picture "$dir/land.png"
[ ! -e "$dir/lgt/exhaustive-seed2-e1-d1.5.csv.tmp.AbC123" ] && [ -e "$dir/lgt/exhaustive-seed5-e1-d1.5.csv.tmp.XyZ789" ] && ok ||
  bad "ground truth: a killed table write's temporary not removed, or a fresh one removed"
rm -f "$dir/lgt/exhaustive-seed5-e1-d1.5.csv.tmp.XyZ789"
python3 - "$dir/out" "$dir/lgt" "$dir/land.png" "$T" <<'PY' && pass=$((pass+1)) || { echo "FAIL landscape figures do not follow from its tables"; fail=$((fail+1)); }
import json, subprocess, sys, glob
out = json.load(open(sys.argv[1]))
assert out["j_identity"].startswith("terrain 2, ") and "1 episodes x 1.5 s" in out["j_identity"], out["j_identity"]
assert [t["terrain_seed"] for t in out["terrains"]] == [2, 5]
ratios = {}
for t in out["terrains"]:
    path = glob.glob(f'{sys.argv[2]}/exhaustive-seed{t["terrain_seed"]}-e1-d1.5*.csv')[0]
    lines = open(path).read().splitlines()
    assert lines[0] == "# j: " + out["j_identity"], lines[0]
    j = {l.split(",")[1]: float(l.split(",")[2]) for l in lines[2:]}
    assert len(j) == 4096
    assert max(j.values()) == t["optimum_m"] and j[t["optimum_design"]] == t["optimum_m"]
    assert t["within_0_5_m"] == sum(v >= t["optimum_m"] - 0.5 for v in j.values())
    assert j[out["best_fixed_design"]] == t["fixed_design_m"]
    assert 0 < t["random_best_of_10_m"] <= t["optimum_m"]
    terrain_file = f'{sys.argv[2]}/terrain-{t["terrain_seed"]}.json'
    subprocess.run([sys.argv[4], "terrain", "--seed", str(t["terrain_seed"]), "--out", terrain_file], capture_output=True, check=True)
    params = json.load(open(terrain_file))["params"]
    assert (t["max_height_m"], t["min_spacing_m"]) == (params["max_height_m"], params["min_spacing_m"]), (t, params)
assert sum(out["families"].values()) == 2
assert 0 < out["best_fixed_mean_ratio"] <= 1 and 0 < out["random_best_of_10_mean_ratio"] < out["best_fixed_mean_ratio"]
assert open(sys.argv[3], "rb").read(8) == b"\x89PNG\r\n\x1a\n"
PY

# A damaged table is refused with the row named, never read as zeros; CRLF line ends are not damage.
L=(landscape --terrain-seeds 2 --duration 1.5 --episodes 1 --threads 2)
t2=$(ls "$dir"/lgt/exhaustive-seed2-e1-d1.5*.csv)
mkdir -p "$dir/bad-abc" "$dir/bad-twice" "$dir/crlf"
sed '5s/^\([0-9]*,[nlwb]*\),[^,]*,/\1,abc,/' "$t2" >"$dir/bad-abc/$(basename "$t2")"
check table-not-a-number 1 'row 3: distance "abc" is not a J in metres' -- "$T" "${L[@]}" --ground-truth "$dir/bad-abc"
# An input's escape sequences are quoted as '?', never sent to the terminal.
mkdir -p "$dir/bad-esc"
awk -F, -v OFS=, 'NR == 5 { $2 = "\033[2J\033[31mEVIL" } { print }' "$t2" >"$dir/bad-esc/$(basename "$t2")"
check table-escape-quoted 1 'bad design "?[2J?[31mEVIL"' -- "$T" "${L[@]}" --ground-truth "$dir/bad-esc"
! grep -q $'\033' "$dir/err" && pass=$((pass+1)) || { echo "FAIL an escape byte reached stderr"; fail=$((fail+1)); }
awk -F, -v OFS=, 'NR == 4 { d = $2 } NR == 5 { $2 = d } { print }' "$t2" >"$dir/bad-twice/$(basename "$t2")"
check table-design-twice 1 "appears twice" -- "$T" "${L[@]}" --ground-truth "$dir/bad-twice"
# A row an older build wrote for a failed worker (J 0) is no J: the table is refused, not trusted.
mkdir -p "$dir/bad-worker"
awk -F, -v OFS=, 'NR == 6 { d = $2; $3 = 0; $4 = "worker_failed" } { print }' "$t2" >"$dir/bad-worker/$(basename "$t2")"
check table-worker-failed 1 "row 4: design $(sed -n 6p "$t2" | cut -d, -f2) holds no J (its worker failed); delete it to recompute" -- "$T" "${L[@]}" --ground-truth "$dir/bad-worker"
# A table cut short, a row without its stop or time, or with a stop no build writes, is damage.
mkdir -p "$dir/bad-cut" "$dir/bad-stop" "$dir/bad-time"
head -c -3 "$t2" >"$dir/bad-cut/$(basename "$t2")"
check table-cut-short 1 "its last line has no end (cut short)" -- "$T" "${L[@]}" --ground-truth "$dir/bad-cut"
awk -F, -v OFS=, 'NR == 5 { $4 = "walked" } { print }' "$t2" >"$dir/bad-stop/$(basename "$t2")"
check table-bad-stop 1 'row 3: stop "walked" is not a stop reason' -- "$T" "${L[@]}" --ground-truth "$dir/bad-stop"
awk -F, -v OFS=, 'NR == 5 { NF = 4 } { print }' "$t2" >"$dir/bad-time/$(basename "$t2")"
check table-no-time 1 'row 3: sim_time_s "" is not a time in seconds' -- "$T" "${L[@]}" --ground-truth "$dir/bad-time"
sed 's/$/\r/' "$t2" >"$dir/crlf/$(basename "$t2")"
check table-crlf 0 "" -- "$T" "${L[@]}" --ground-truth "$dir/crlf" --json
[ ! -s "$dir/err" ] && cmp -s "$dir/crlf/$(basename "$t2")" <(sed 's/$/\r/' "$t2") && pass=$((pass+1)) ||
  { echo "FAIL a CRLF table was recomputed: $(cat "$dir/err")"; fail=$((fail+1)); }
# A directory where a table belongs is refused at once, not simulated over; a blank last line is no damage.
mkdir -p "$dir/gt-dir/$(basename "$t2")"
check table-is-a-directory 1 "$(basename "$t2"): is a directory" -- "$T" "${L[@]}" --ground-truth "$dir/gt-dir"
mkdir -p "$dir/blank-end" && { cat "$t2"; echo; } >"$dir/blank-end/$(basename "$t2")"
check table-blank-last-line 0 "" -- "$T" "${L[@]}" --ground-truth "$dir/blank-end" --json
check min-rho-range 2 "--min-rho" -- "$T" fidelity --min-rho 2
check near-negative 2 "--near" -- "$T" quality --run-dir "$dir/none" --near -3
check min-ratio-range 2 "--min-ratio" -- "$T" quality --run-dir "$dir/none" --min-ratio 5
touch "$dir/gt-file"
check table-dir-not-writable 1 "ground truth $dir/gt-file: not a writable directory" -- "$T" "${L[@]}" --ground-truth "$dir/gt-file"
# Seed lists and numbers: all of the text, in range, finite.
check seeds-trailing 2 '--terrain-seeds "1001-1002-1003"' -- "$T" landscape --terrain-seeds 1001-1002-1003
check seeds-junk 2 '--terrain-seeds "1001x"' -- "$T" landscape --terrain-seeds 1001x
check seeds-twice 2 'seed 1001 is given twice' -- "$T" landscape --terrain-seeds 1001-1003,1001
check fidelity-seed-range 2 '--terrain-seeds "3-1"' -- "$T" fidelity --terrain-seeds 3-1
check seeds-dangling-comma 2 '--terrain-seeds "7,"' -- "$T" landscape --terrain-seeds 7,
check seeds-too-many 2 "more than 100000 seeds" -- "$T" landscape --terrain-seeds 0-18446744073709551615
check seeds-training-terrain 2 "--terrain-seeds: 9223372036854775808 is a training terrain's seed (bit 63 set)" -- "$T" quality --model "$dir/none.rgm" --limits random --ground-truth "$dir" --terrain-seeds 1001,9223372036854775807-9223372036854775809
check seed-negative 2 '--terrain-seed: "-3": expected a whole number' -- "$T" eval --design wwwwww --terrain-seed -3
check nan-height 2 '--max-height: "nan": expected a finite number' -- "$T" terrain --seed 1 --max-height nan --out "$dir/nan.json"
check nan-list 2 '--spacings: "nan": expected a finite number' -- "$T" sweep --designs llllll --max-heights 0.04 --spacings 0.5,nan
check empty-out 2 "--out: must not be empty" -- "$T" terrain --seed 1 --out ""
check unknown-command 2 'unknown command "bogus" (commands: train,' -- "$T" bogus
check unknown-option 2 'unknown option "--bogus" (see --help)' -- "$T" --bogus
check unknown-sub-option 2 'unknown option "--bogus" for eval' -- "$T" eval --bogus=3 --design wwwwww
check unknown-option-after-known 2 'unknown option "--terrain-file" for eval' -- "$T" eval --design llllll --terrain-file x.json
check not-a-number 2 '--pairs: "abc" is not a number' -- "$T" control-train --run-dir "$dir/nan-run" --pairs abc
check number-out-of-range 2 '--pairs: Value 0 not in range' -- "$T" control-train --run-dir "$dir/nan-run" --pairs 0

# sweep: bad designs are usage errors; on flat ground (highest block 0) six wheels outrun six legs,
# the cell's means are the J of each design, and 1 and 2 workers agree.
check sweep-help 0 "" -- "$T" sweep --help
check sweep-bad-design 2 'design "lwq"' -- "$T" sweep --designs llllll,lwq
check sweep-bad-height 2 "--max-heights" -- "$T" sweep --max-heights 0.1,-3
check sweep-design-twice 2 "--designs: llllll is given twice" -- "$T" sweep --designs llllll,wwwwww,llllll
check sweep-height-twice 2 "--max-heights: 0.1 is given twice" -- "$T" sweep --designs llllll --max-heights 0.1,0.1
check sweep-run 0 "" -- "$T" sweep --designs llllll,wwwwww --max-heights 0,0.2 --spacings 0.4 --terrains 2 --duration 3 --threads 2 --json
cp "$dir/out" "$dir/sweep2.json"
"$T" sweep --designs llllll,wwwwww --max-heights 0,0.2 --spacings 0.4 --terrains 2 --duration 3 --threads 1 --json >"$dir/sweep1.json" 2>/dev/null
python3 - "$dir/sweep1.json" "$dir/sweep2.json" <<'PY' && pass=$((pass+1)) || { echo "FAIL sweep"; fail=$((fail+1)); }
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["cells"] == b["cells"], "1 and 2 workers differ"
assert "2 episodes x 3 s" in a["j_identity"] and a["terrains_per_cell"] == 2
cells = {c["max_height_m"]: c for c in a["cells"]}
flat = cells[0.0]["mean_j_m"]
assert cells[0.0]["best"] == "wwwwww" and flat["wwwwww"] > 1.5 * flat["llllll"] > 0, flat
rough = cells[0.2]["mean_j_m"]
assert cells[0.2]["best"] == max(rough, key=rough.get)
PY

# A file name is any bytes: --json says it (the byte that is not UTF-8 as U+FFFD) instead of
# failing after the work is done.
check non-utf8-name 0 "" -- "$T" terrain --seed 5 --out "$dir/caf"$'\xe9'".json" --json
python3 -c 'import json, sys; d = json.load(open(sys.argv[1], encoding="utf-8")); assert d["file"].endswith("caf\ufffd.json"), d' "$dir/out" &&
  [ -f "$dir/caf"$'\xe9'".json" ] && ok || bad "non-UTF-8 name: $(cat "$dir/out")"
# A short option is an option too: `--out -h` is a usage error, not a file named -h.
check value-is-short-option 2 '"-h" is an option: the value is missing' -- env -C "$dir" "$T" terrain --seed 1 --out -h
[ ! -e "$dir/-h" ] && ok || bad "terrain wrote a file named -h"
# An endless input is refused once it passes what any input of robogan could be, not read until
# the memory runs out.
check endless-input 1 "/dev/zero: more than 256 MiB" -- "$T" quality --model /dev/zero --limits random --ground-truth "$dir" --terrain-seeds 1001
# A reader that goes early keeps nothing from being written: the CSV is there, and the lost
# output is a failure (exit 1, said), not a death by SIGPIPE.
"$T" exhaustive --terrain-seed 7 --duration 0.1 --episodes 1 --top 0 --threads 2 --out "$dir/early.csv" 2>"$dir/early.err" | head -1 >/dev/null
rc=${PIPESTATUS[0]}
[ "$rc" -eq 1 ] && grep -q "cannot write standard output" "$dir/early.err" && [ "$(wc -l <"$dir/early.csv")" -eq 4098 ] && ok ||
  bad "exhaustive | head: exit $rc, $(wc -l <"$dir/early.csv" 2>/dev/null) lines in the CSV, stderr: $(cat "$dir/early.err")"

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
