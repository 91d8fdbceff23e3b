#!/usr/bin/env bash
# End-to-end checks of the field terminal `robogan`: exit codes (0 ok, 1 failure, 2 usage),
# one-line errors naming the input, --json output, model verify/install and the fallback to the
# previous installed model when the newest is corrupt.
set -u
R=${1:?usage: runtime_cli_test.sh path/to/robogan path/to/make_test_model}
MAKE=${2:?usage: runtime_cli_test.sh path/to/robogan path/to/make_test_model}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
source "$(dirname "$0")/check_lib.sh"

# Nothing installed in the model directory that `design` reads first, unless a check says so.
export ROBOGAN_MODEL_DIR="$dir/no-installed-models"
"$MAKE" "$dir/m1.rgm" 1 && "$MAKE" "$dir/m2.rgm" 2 && "$MAKE" "$dir/m3.rgm" 3 || { echo "FAIL make_test_model"; exit 1; }
M=(--model "$dir/m1.rgm")

check help 0 "" -- "$R" --help
for sub in design model "model info" "model verify" "model install"; do check "help-$sub" 0 "" -- "$R" $sub --help; done
check no-subcommand 2 "" -- "$R"
check model-no-subcommand 2 "" -- "$R" model

# --max and the other options: usage errors (2) naming the input.
check max-unknown 2 '--max "hoof=2": unknown module type' -- "$R" design "${M[@]}" --terrain-seed 1 --max leg=2,hoof=2
check max-negative 2 '--max "leg=-1": count must be a whole number of modules (6 or more: no limit)' -- "$R" design "${M[@]}" --terrain-seed 1 --max leg=-1
# Eight wheels on hand limit nothing on six ports: the answer is the unlimited one.
check max-more-than-ports 0 "" -- "$R" design "${M[@]}" --terrain-seed 1 --max wheel=8,leg=2 --json
sed -E 's/"timing_us":[^,}]*//' "$dir/out" >"$dir/eight.json"
check max-six 0 "" -- "$R" design "${M[@]}" --terrain-seed 1 --max leg=2 --json
sed -E 's/"timing_us":[^,}]*//' "$dir/out" | cmp -s - "$dir/eight.json" && ok || bad "--max wheel=8 answered other than no wheel limit"
check max-syntax 2 '--max "leg"' -- "$R" design "${M[@]}" --terrain-seed 1 --max leg
check max-nothing 1 '--max leg=0,wheel=0,legwheel=0: limits leg <= 0, wheel <= 0, legwheel <= 0 leave no module to build with' -- "$R" design "${M[@]}" --terrain-seed 1 --max leg=0,wheel=0,legwheel=0
check max-none 2 'none' -- "$R" design "${M[@]}" --terrain-seed 1 --max none=1
check no-terrain 2 "--terrain" -- "$R" design "${M[@]}"
check both-terrains 2 "excludes" -- "$R" design "${M[@]}" --terrain x.json --terrain-seed 1
check listen-without-iface 2 "--listen-ms requires --iface" -- "$R" design "${M[@]}" --terrain-seed 1 --listen-ms 100
check count-zero 2 "--count" -- "$R" design "${M[@]}" --terrain-seed 1 --count 0
check samples-zero 2 "--samples" -- "$R" design "${M[@]}" --terrain-seed 1 --samples 0
check bad-mode 2 "--mode" -- "$R" design "${M[@]}" --terrain-seed 1 --mode greedy
check hedge-too-many 2 "--hedge" -- "$R" design "${M[@]}" --terrain-seed 1 --count 10 --hedge 4
check hedge-not-below-count 2 "--hedge 2: must be less than --count (2)" -- "$R" design "${M[@]}" --terrain-seed 1 --count 2 --hedge 2
check model-and-dir 2 "excludes" -- "$R" design --model a.rgm --model-dir d --terrain-seed 1

# Missing or bad models and terrains: failures (1) naming the file.
check missing-model 1 "$dir/none.rgm: cannot open model file" -- "$R" design --model "$dir/none.rgm" --terrain-seed 1
check missing-model-dir 1 "$dir/nodir: model directory does not exist" -- "$R" design --model-dir "$dir/nodir" --terrain-seed 1
touch "$dir/a-file.rgm"
check model-dir-is-a-file 1 "a-file.rgm: not a directory" -- "$R" design --model-dir "$dir/a-file.rgm" --terrain-seed 1
mkdir "$dir/empty"
check empty-model-dir 1 "$dir/empty: no installed model" -- "$R" design --model-dir "$dir/empty" --terrain-seed 1
# The shipped model lies beside the program (../share/robogan from its directory), never in
# the source tree; --help names it.
default_model=$("$R" design --help | sed -n 's/.*else the shipped \([^ ]*\.rgm\).*/\1/p' | head -1)
case "$default_model" in */share/robogan/default.rgm) ok ;; *) bad "help names the shipped model as '$default_model'" ;; esac
if [ -f "$default_model" ]; then
  check default-model 0 "" -- "$R" design --terrain-seed 1 --json
  python3 -c 'import json,sys; m=json.load(open(sys.argv[1]))["model"]; assert m == sys.argv[2], m' "$dir/out" "$default_model" && ok || bad "default model used: $(head -c 200 "$dir/out")"
else check default-model-missing 1 "the shipped $default_model is missing" -- "$R" design --terrain-seed 1; fi
# A model installed without --dir goes to $ROBOGAN_MODEL_DIR, and design takes it from there;
# a corrupt one there falls back to the shipped model with a warning.
check install-default-dir 0 "" -- env ROBOGAN_MODEL_DIR="$dir/field" "$R" model install "$dir/m2.rgm"
[ -f "$dir/field/model-000001.rgm" ] && ok || bad "model install without --dir: $(ls "$dir/field" 2>&1)"
env ROBOGAN_MODEL_DIR="$dir/field" "$R" design --terrain-seed 1 --json >"$dir/out" 2>"$dir/err" &&
  grep -qF "\"model\":\"$dir/field/model-000001.rgm\"" "$dir/out" && [ ! -s "$dir/err" ] && ok || bad "design reads ROBOGAN_MODEL_DIR: $(cat "$dir/err")"
if [ -f "$default_model" ]; then
  printf '\x55' | dd of="$dir/field/model-000001.rgm" bs=1 seek=7000 conv=notrunc status=none
  env ROBOGAN_MODEL_DIR="$dir/field" "$R" design --terrain-seed 1 --json >"$dir/out" 2>"$dir/err" &&
    grep -qF "\"model\":\"$default_model\"" "$dir/out" && grep -q "warning: $dir/field/model-000001.rgm: CRC32 mismatch.*; using the shipped $default_model" "$dir/err" &&
    ok || bad "corrupt installed model: fallback to the shipped one: $(cat "$dir/err")"
fi
touch "$dir/plainfile"
check install-unwritable 1 "$dir/plainfile/models: cannot create model directory" -- "$R" model install "$dir/m1.rgm" --dir "$dir/plainfile/models"
# Made under a strict umask (sudo on a hardened board), the model directory is still readable by
# the service and `robogan design`, which run as other users; a first install has no fallback.
check install-umask 0 "" -- sh -c 'umask 077; "$0" model install "$1" --dir "$2" --json' "$R" "$dir/m1.rgm" "$dir/um/var/models"
[ "$(stat -c %a "$dir/um" "$dir/um/var" "$dir/um/var/models" | tr '\n' ' ')" = "755 755 755 " ] && ok || bad "model dirs under umask 077: $(stat -c '%a %n' "$dir/um" "$dir/um/var" "$dir/um/var/models")"
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["previous"] is None and j["already_installed"] is False, j' "$dir/out" && ok || bad "first install JSON: $(cat "$dir/out")"

# Oversized inputs are refused before they are read (sparse files: no disk, and no memory
# spent, in well under a second).
truncate -s 156M "$dir/huge.json"
start=$(date +%s%N)
check terrain-too-large 1 "huge.json: 156 MiB, more than the 8 MiB allowed; not read" -- "$R" design "${M[@]}" --terrain "$dir/huge.json"
[ $(( ($(date +%s%N) - start) / 1000000 )) -lt 2000 ] && ok || bad "oversized terrain took over 2 s"
truncate -s 65M "$dir/huge.rgm"
check model-too-large 1 "huge.rgm: 65 MiB, more than the 64 MiB a model file may be; not read" -- "$R" model verify "$dir/huge.rgm"
check terrain-not-a-file 1 "$dir: not a regular file" -- "$R" design "${M[@]}" --terrain "$dir"
check missing-terrain 1 "$dir/none.json" -- "$R" design "${M[@]}" --terrain "$dir/none.json"
python3 - "$dir" <<'PY'
import json, sys
d = sys.argv[1]
base = {"format": "robogan-terrain", "version": 1}
json.dump(dict(base, height_grid={"cells_x": 40, "cells_y": 20, "heights_m": [0.0] * 800}), open(d + "/grid40.json", "w"))
json.dump(dict(base, height_grid={"cells_x": 50, "cells_y": 20, "heights_m": [0.0] * 999}), open(d + "/grid999.json", "w"))
json.dump(dict(base, height_grid={"cells_x": 50, "cells_y": 20, "heights_m": [0.0] * 17 + ["nan"] + [0.0] * 982}), open(d + "/gridstr.json", "w"))
h = [0.0] * 1000
h[120] = 0.05
json.dump(dict(base, height_grid={"cells_x": 50, "cells_y": 20, "heights_m": h}), open(d + "/grid.json", "w"))
text = json.dumps(dict(base, height_grid={"cells_x": 50, "cells_y": 20, "heights_m": [0.0] * 1000}))
open(d + "/gridnan.json", "w").write(text.replace("0.0", "NaN", 1))
open(d + "/gridinf.json", "w").write(text.replace("0.0", "1e999", 1))
open(d + "/gridneg.json", "w").write(text.replace("0.0", "-0.5", 1))
PY
check grid-wrong-size 1 "grid40.json: height_grid: expected 50 x 20 cells" -- "$R" design "${M[@]}" --terrain "$dir/grid40.json"
check grid-wrong-count 1 "grid999.json: height_grid: \"heights_m\" must be an array of 1000 numbers" -- "$R" design "${M[@]}" --terrain "$dir/grid999.json"
check grid-nan 1 "gridnan.json: not valid JSON" -- "$R" design "${M[@]}" --terrain "$dir/gridnan.json"
check grid-inf 1 "gridinf.json: not valid JSON (a number out of range)" -- "$R" design "${M[@]}" --terrain "$dir/gridinf.json"
check grid-negative 1 "gridneg.json: height_grid: heights_m[0] must be finite and in [0, 2] m" -- "$R" design "${M[@]}" --terrain "$dir/gridneg.json"
check grid-not-number 1 "gridstr.json: height_grid: heights_m[17] is not a number" -- "$R" design "${M[@]}" --terrain "$dir/gridstr.json"
check grid-ok 0 "" -- "$R" design "${M[@]}" --terrain "$dir/grid.json"

# verify: 0 only for a valid model, each damage named.
check verify-ok 0 "" -- "$R" model verify "$dir/m1.rgm"
head -c 100000 "$dir/m1.rgm" >"$dir/truncated.rgm"
check verify-truncated 1 "truncated.rgm: model file is truncated" -- "$R" model verify "$dir/truncated.rgm"
cp "$dir/m1.rgm" "$dir/flipped.rgm"
printf '\x55' | dd of="$dir/flipped.rgm" bs=1 seek=5000 conv=notrunc status=none
check verify-flipped 1 "flipped.rgm: CRC32 mismatch" -- "$R" model verify "$dir/flipped.rgm"
head -c 300 /dev/urandom >"$dir/random.rgm"
check verify-random 1 "random.rgm: not a robogan model file" -- "$R" model verify "$dir/random.rgm"
check verify-missing 1 "$dir/none.rgm" -- "$R" model verify "$dir/none.rgm"
"$R" model verify --json "$dir/flipped.rgm" >"$dir/v.json" 2>/dev/null
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["valid"] is False and j["status"]=="crc_mismatch", j' "$dir/v.json" && ok || bad verify-json
"$R" model info --json "$dir/m1.rgm" >"$dir/i.json" && python3 -c '
import json,sys; j=json.load(open(sys.argv[1]))
assert j["latent_dim"]==64 and j["parameters"]==160888 and len(j["mlp"])==4 and j["arena_bytes_64_samples"]>0, j' "$dir/i.json" && ok || bad info-json

# design --json: ranked, within the limits, deterministic for a seed, timed.
"$R" design "${M[@]}" --terrain-seed 7 --max leg=2,wheel=4,legwheel=0 --seed 3 --json >"$dir/d1.json" &&
"$R" design "${M[@]}" --terrain-seed 7 --max leg=2,wheel=4,legwheel=0 --seed 3 --json >"$dir/d2.json" &&
"$R" design "${M[@]}" --terrain-seed 7 --max leg=2,wheel=4,legwheel=0 --seed 3 --mode filter --count 8 --json >"$dir/d3.json" &&
python3 - "$dir" <<'PY' && ok || bad design-json
import json, sys
d = sys.argv[1]
a, b, c = (json.load(open(f"{d}/{n}.json")) for n in ("d1", "d2", "d3"))
assert len(a["designs"]) == 5, a
assert [x["design"] for x in a["designs"]] == [x["design"] for x in b["designs"]]
assert [x["probability"] for x in a["designs"]] == [x["probability"] for x in b["designs"]]
p = [x["probability"] for x in a["designs"]]
assert p == sorted(p, reverse=True) and all(0 < v <= 1 for v in p)
for r in (a, c):
    for x in r["designs"]:
        s = x["design"]
        assert s.count("l") <= 2 and s.count("w") <= 4 and s.count("b") == 0, s
        assert x["inventory"] == {"leg": s.count("l"), "wheel": s.count("w"), "legwheel": s.count("b")}
assert a["limits"] == {"leg": 2, "wheel": 4, "legwheel": 0}
assert a["timing_us"] > 0 and c["mode"] == "filter" and len(c["designs"]) <= 8
PY
"$R" design "${M[@]}" --terrain-seed 7 --count 2 >"$dir/table.txt" && grep -q "front (+x)" "$dir/table.txt" && grep -qE '^ +1  [nlwb]{6} ' "$dir/table.txt" && ok || bad design-table

# The assembly sheet: per port the module and its HEBI actuators, counts, what is left over.
python3 - "$dir/d1.json" <<'PY' && ok || bad assembly-json
import json, sys
hebi = {"none": [], "leg": ["X8-9", "X8-16", "X5-9"], "wheel": ["X5-9", "X8-3"], "legwheel": ["X8-9", "X8-16", "X5-9", "X8-3"]}
letter = {"n": "none", "l": "leg", "w": "wheel", "b": "legwheel"}
limits = {"leg": 2, "wheel": 4, "legwheel": 0}
for x in json.load(open(sys.argv[1]))["designs"]:
    a = x["assembly"]
    assert [p["module"] for p in a["ports"]] == [letter[c] for c in x["design"]], a
    assert [p["position"] for p in a["ports"]] == ["front-left", "middle-left", "back-left", "front-right", "middle-right", "back-right"]
    want = {}
    for p in a["ports"]:
        assert [q["hebi"] for q in p["actuators"]] == hebi[p["module"]], p
        for h in hebi[p["module"]]: want[h] = want.get(h, 0) + 1
    assert {k: v for k, v in a["actuators"].items() if v} == want and a["actuators_total"] == sum(want.values()), a
    assert a["modules"] == x["inventory"] and a["empty_ports"] == x["design"].count("n")
    assert a["left_over"] == {t: limits[t] - x["inventory"][t] for t in limits}, a["left_over"]
PY
"$R" design "${M[@]}" --terrain-seed 7 --max wheel=3 --count 1 --sheet >"$dir/sheet.txt" &&
  grep -q "HEBI actuators" "$dir/sheet.txt" && grep -qE "left over in the inventory: leg not limited, wheel [0-3], legwheel not limited" "$dir/sheet.txt" &&
  [ "$(grep -cE '^ +[0-5]  (front|middle|back)-(left|right) ' "$dir/sheet.txt")" -eq 6 ] && ok || { bad design-sheet; cat "$dir/sheet.txt"; }

# install: atomic, keeps the previous model, the start-up falls back when the newest is corrupt.
D="$dir/models"
check install-1 0 "" -- "$R" model install "$dir/m1.rgm" --dir "$D"
check install-2 0 "" -- "$R" model install "$dir/m2.rgm" --dir "$D"
[ -f "$D/model-000001.rgm" ] && [ -f "$D/model-000002.rgm" ] && ok || bad "install keeps the previous model"
# Installs into one directory take turns: while another holds it, an install waits and writes
# nothing; eight at once each get a number of their own.
hold_lock "$dir/turns"
"$R" model install "$dir/m1.rgm" --dir "$dir/turns" >/dev/null 2>&1 & waiting=$!
blocked_on_lock $waiting && [ -z "$(ls "$dir/turns")" ] && ok || bad "an install did not wait for the directory's lock: $(ls "$dir/turns")"
kill $holder; wait $holder 2>/dev/null; wait $waiting && [ "$(ls "$dir/turns")" = model-000001.rgm ] && ok || bad "the waiting install: $(ls "$dir/turns")"
for i in 1 2 3 4; do "$R" model install "$dir/m2.rgm" --dir "$dir/turns" >>"$dir/turns.out" & "$R" model install "$dir/m3.rgm" --dir "$dir/turns" >>"$dir/turns.out" & done; wait
# (a run of the same model says "already installed as" the one before it)
[ "$(grep '^installed ' "$dir/turns.out" | sed 's/;.*//' | sort | uniq -d)" = "" ] && [ "$(wc -l <"$dir/turns.out")" -eq 8 ] && ok || bad "parallel installs: $(cat "$dir/turns.out")"
# A killed install's temporary goes with the next install; another program's stays.
printf x >"$D/model-000007.rgm.tmp.AbC123"; printf x >"$D/notes.txt.tmp.AbC123"
# The same model again (a retried install) installs nothing: the fallback stays the other model.
check install-2-again 0 "" -- "$R" model install "$dir/m2.rgm" --dir "$D" --json
[ ! -e "$D/model-000007.rgm.tmp.AbC123" ] && [ -e "$D/notes.txt.tmp.AbC123" ] && ok || bad "install and temporaries: $(ls "$D")"
rm -f "$D/notes.txt.tmp.AbC123"
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j=={"installed": sys.argv[2]+"/model-000002.rgm", "previous": sys.argv[2]+"/model-000001.rgm", "already_installed": True}, j' "$dir/out" "$D" &&
  [ "$(ls "$D")" = "$(printf 'model-000001.rgm\nmodel-000002.rgm')" ] && ok || bad "same model installed twice: $(cat "$dir/out"; ls "$D")"
check install-corrupt 1 "flipped.rgm: CRC32 mismatch" -- "$R" model install "$dir/flipped.rgm" --dir "$D"
[ "$(ls "$D")" = "$(printf 'model-000001.rgm\nmodel-000002.rgm')" ] && ok || { bad "corrupt install left files: $(ls "$D")"; }
want=$("$R" design --model "$dir/m2.rgm" --terrain-seed 4 --json | python3 -c 'import json,sys; print([d["design"] for d in json.load(sys.stdin)["designs"]])')
got=$("$R" design --model-dir "$D" --terrain-seed 4 --json 2>"$dir/err" | python3 -c 'import json,sys; print([d["design"] for d in json.load(sys.stdin)["designs"]])')
[ "$want" = "$got" ] && [ ! -s "$dir/err" ] && ok || bad "model-dir uses the newest: $want / $got"
printf '\x55' | dd of="$D/model-000002.rgm" bs=1 seek=7000 conv=notrunc status=none
want=$("$R" design --model "$dir/m1.rgm" --terrain-seed 4 --json | python3 -c 'import json,sys; print([d["design"] for d in json.load(sys.stdin)["designs"]])')
got=$("$R" design --model-dir "$D" --terrain-seed 4 --json 2>"$dir/err" | python3 -c 'import json,sys; print([d["design"] for d in json.load(sys.stdin)["designs"]])')
[ "$want" = "$got" ] && grep -q "warning: $D/model-000002.rgm: CRC32 mismatch" "$dir/err" && grep -q "using $D/model-000001.rgm" "$dir/err" && ok || { bad "fallback: $want / $got"; cat "$dir/err"; }
# The newest (000002) is corrupt: installing keeps the valid 000001 as the fallback, not it.
check install-3 0 "previous kept: $D/model-000001.rgm" -- sh -c '"$0" model install "$1" --dir "$2" >&2' "$R" "$dir/m3.rgm" "$D"
[ "$(ls "$D")" = "$(printf 'model-000001.rgm\nmodel-000003.rgm')" ] && ok || bad "install keeps the newest valid older model: $(ls "$D")"
printf '\x55' | dd of="$D/model-000003.rgm" bs=1 seek=7000 conv=notrunc status=none
printf '\x55' | dd of="$D/model-000001.rgm" bs=1 seek=7000 conv=notrunc status=none
check all-corrupt 1 "$D: no valid model" -- "$R" design --model-dir "$D" --terrain-seed 1
# The numbers end at 999999: an error, never a seventh digit that design would not read.
mkdir "$dir/full" && cp "$dir/m1.rgm" "$dir/full/model-999999.rgm"
check install-numbers-used-up 1 "model-999999.rgm: the last model number" -- "$R" model install "$dir/m2.rgm" --dir "$dir/full"
[ "$(ls "$dir/full")" = model-999999.rgm ] && ok || bad "numbers used up: $(ls "$dir/full")"

# A schema-version-1 model (before inventory conditioning) answers as it did then: the same
# designs in the same order, the same figures to float precision (other CPUs round differently).
fix=$(dirname "$0")/../fixtures
n=0
for lim in "" "wheel=1" "leg=0,legwheel=2"; do
  n=$((n+1))
  args=(design --model "$fix/model-schema1.rgm" --terrain-seed 1001 --count 5 --seed 3 --json)
  [ -n "$lim" ] && args+=(--max "$lim")
  "$R" "${args[@]}" >"$dir/s1.json" 2>"$dir/err"
  sed -n "${n}p" "$fix/model-schema1.answers.jsonl" >"$dir/s1-want.json"
  python3 - "$dir/s1.json" "$dir/s1-want.json" <<'PY' && ok || bad "schema-1 model answers differ with limits '$lim'"
import json, math, sys
got, want = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("timing_us", "model"):
    got.pop(k, None); want.pop(k, None)
# The assembly sheet and the performance head's fields came later: the sheet is derived from the
# design and limits alone, and a model without a head ranks by probability with no prediction.
assert got.pop("ranking") == "probability"
assert got.pop("hedge") == 0
assert got.pop("prior_weight_m") is None
for x in got["designs"]:
    x.pop("assembly")
    assert x.pop("predicted_j_m") is None
    assert x.pop("hedges") is None
def same(a, b):
    if isinstance(a, float) or isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-4, abs_tol=1e-9)
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return a == b
assert same(got, want), (got, want)
PY
done
# Hedged answers, with a head and without: the first answers are the unhedged ones, each hedge
# does without the type every answer above it uses and is the best answer without it.
"$MAKE" "$dir/head.rgm" 5 --head || bad "make_test_model --head"
for model in "$dir/head.rgm" "$dir/m1.rgm"; do
  for lim in "" "leg=2"; do
    ok_all=1
    for h in 0 2; do
      "$R" design --model "$model" --terrain-seed 1001 --count 8 --hedge $h ${lim:+--max $lim} --json >"$dir/hedge$h.json" 2>"$dir/err" || ok_all=0
    done
    for t in leg wheel legwheel; do
      without="${lim:+$lim,}$t=0"
      [ "${lim%%=*}" = "$t" ] && without="$t=0"  # a type is limited once
      "$R" design --model "$model" --terrain-seed 1001 --count 1 --max "$without" --json >"$dir/without-$t.json" 2>"$dir/err" || ok_all=0
    done
    [ $ok_all = 1 ] && python3 - "$dir" <<'PY' && ok || bad "hedged answers of $model with limits '$lim'"
import json, sys
d = sys.argv[1]
plain, hedged = (json.load(open(f"{d}/hedge{h}.json")) for h in (0, 2))
assert hedged["hedge"] == 2
p, h = plain["designs"], hedged["designs"]
assert [x["design"] for x in h[:len(p) - 2]] == [x["design"] for x in p[:len(p) - 2]], (p, h)
assert len({x["design"] for x in h}) == len(h), h
for i, x in enumerate(h):
    if x["hedges"] is None:
        continue
    assert i >= len(p) - 2, (i, x)
    t = x["hedges"]
    assert x["inventory"][t] == 0, x
    assert all(y["inventory"][t] > 0 for y in h[:i]), (t, h[:i])
    assert x["design"] == json.load(open(f"{d}/without-{t}.json"))["designs"][0]["design"], x
PY
  done
done
"$R" design --model "$dir/head.rgm" --terrain-seed 1001 --count 8 --hedge 2 >"$dir/out" 2>"$dir/err" && grep -q "hedge: no " "$dir/out" && ok || bad "the text output names the type a hedged design does without"

# An inventory-conditioned model: the limits reach the network, the answers stay feasible.
"$MAKE" "$dir/cond.rgm" 4 --conditioned || bad "make_test_model --conditioned"
for lim in "wheel=0" "leg=1,legwheel=0"; do
  "$R" design --model "$dir/cond.rgm" --terrain-seed 1001 --max "$lim" --json >"$dir/cond.json" 2>"$dir/err" &&
    python3 - "$dir/cond.json" "$lim" <<'PY' && ok || bad "conditioned model with --max $lim"
import json, sys
d = json.load(open(sys.argv[1]))
lim = dict(kv.split("=") for kv in sys.argv[2].split(","))
assert d["designs"], "no designs"
for x in d["designs"]:
    for t, n in lim.items():
        assert x["inventory"][t] <= int(n), (x, t)
PY
done
# Inputs no option takes: an empty value (an unset shell variable), a negative or overflowing
# seed, a type limited twice or a dangling comma; a FIFO as the model does not hang.
check empty-inventory-log 2 "--inventory-log: must not be empty" -- "$R" design "${M[@]}" --terrain-seed 1 --inventory-log ""
check empty-model 2 "--model: must not be empty" -- "$R" design --model "" --terrain-seed 1
check empty-install-dir 2 "--dir: must not be empty" -- "$R" model install "$dir/m1.rgm" --dir ""
check negative-seed 2 '--seed: "-1": expected a whole number' -- "$R" design "${M[@]}" --terrain-seed 1 --seed -1
check huge-terrain-seed 2 '--terrain-seed: "99999999999999999999": expected a whole number' -- "$R" design "${M[@]}" --terrain-seed 99999999999999999999
check max-twice 2 '--max "leg=3": this module type is limited twice' -- "$R" design "${M[@]}" --terrain-seed 1 --max leg=2,leg=3
check max-trailing-comma 2 '--max "": expected TYPE=COUNT' -- "$R" design "${M[@]}" --terrain-seed 1 --max leg=2,
mkfifo "$dir/fifo.rgm"
check fifo-model 1 "fifo.rgm: cannot open model file" -- timeout 10 "$R" model verify "$dir/fifo.rgm"
check unknown-command 2 'unknown command "bogus" (commands: design, model, inventory)' -- "$R" bogus
check unknown-model-command 2 'unknown command "bogus" (commands: info, verify, install)' -- "$R" model bogus
check unknown-option 2 'unknown option "--bogus" (see --help)' -- "$R" --bogus
check unknown-option-after-known 2 'unknown option "--limits" for design' -- "$R" design --terrain-seed 1 --limits lim.txt
check unknown-option-after-positional 2 'unknown option "--bogus" for verify' -- "$R" model verify x.rgm --bogus
# An answer that cannot be written is a failure, not a success with the answer lost.
if [ -w /dev/full ]; then
  check stdout-full 1 "cannot write standard output: No space left on device" -- sh -c '"$0" design --model "$1" --terrain-seed 1 --json >/dev/full' "$R" "$dir/m1.rgm"
  check help-full 1 "cannot write standard output: No space left on device" -- sh -c '"$0" design --help >/dev/full' "$R"
fi
printf '{"format": 5, "version": 1, "blocks": []}' >"$dir/format5.json"
check terrain-format-type 1 '"format" must be "robogan-terrain"' -- "$R" design "${M[@]}" --terrain "$dir/format5.json"
printf '{"format": "robogan-terrain", "version": 4294967297, "blocks": []}' >"$dir/version-wraps.json"
check terrain-version-wraps 1 'unsupported "version"' -- "$R" design "${M[@]}" --terrain "$dir/version-wraps.json"

# A file name is any bytes: --json names it (the byte that is not UTF-8 as U+FFFD), and a valid
# model stays valid, where the JSON writer threw and verify called it a failure.
cp "$dir/m1.rgm" "$dir/mod"$'\xe9'"l.rgm"
check non-utf8-verify 0 "" -- "$R" model verify --json "$dir/mod"$'\xe9'"l.rgm"
python3 -c 'import json, sys; d = json.load(open(sys.argv[1], encoding="utf-8")); assert d["valid"] and d["file"].endswith("mod\ufffdl.rgm"), d' "$dir/out" &&
  ok || bad "non-UTF-8 model name: $(cat "$dir/out")"
check non-utf8-design 0 "" -- "$R" design --model "$dir/mod"$'\xe9'"l.rgm" --terrain-seed 1 --json

echo "runtime cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
