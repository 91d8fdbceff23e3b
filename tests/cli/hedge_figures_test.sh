#!/usr/bin/env bash
# tools/hedge-figures.py end to end on a model with a head and a made-up table: the proposals are
# robogan design's own (hedged as asked), the figures follow from the table (best proposal over the
# optimum; after each of the 12 shortages the best proposal that fits, else the mean design that
# fits), and bad input gets one line with exit 2 (usage) or 1 (a missing or short table).
#   usage: hedge_figures_test.sh path/to/robogan path/to/make_test_model
set -u
R=${1:?usage: hedge_figures_test.sh path/to/robogan path/to/make_test_model}
MAKE=${2:?usage: hedge_figures_test.sh path/to/robogan path/to/make_test_model}
H="$(dirname "$0")/../../tools/hedge-figures.py"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
. "$(dirname "$0")/check_lib.sh"
"$MAKE" "$dir/head.rgm" 3 --head || { echo "FAIL make_test_model"; exit 1; }
A=(--robogan "$R" --model "$dir/head.rgm" --ground-truth "$dir")

check help 0 "" -- python3 "$H" --help
check bad-seeds 2 "--terrain-seeds abc" -- python3 "$H" "${A[@]}" --terrain-seeds abc
check bad-hedges 2 "--hedges 0,x: not a list of whole numbers" -- python3 "$H" "${A[@]}" --terrain-seeds 1001 --hedges 0,x
check hedge-too-many 2 "--hedges 0,4" -- python3 "$H" "${A[@]}" --terrain-seeds 1001 --hedges 0,4
check hedge-not-below-count 2 "less than --count (2)" -- python3 "$H" "${A[@]}" --terrain-seeds 1001 --count 2 --hedges 2
check no-table 1 "exhaustive-seed1001-e2.csv" -- python3 "$H" "${A[@]}" --terrain-seeds 1001
check count-too-many 2 "--count 200: must be 1-100" -- python3 "$H" "${A[@]}" --terrain-seeds 1001 --count 200
check unknown-option 2 "unrecognized arguments: --bogus" -- python3 "$H" "${A[@]}" --terrain-seeds 1001 --bogus

# Made-up J: wheels far, leg-wheels less, legs little, from a hash so that no two designs tie.
python3 - "$dir/exhaustive-seed1001-e2.csv" <<'PY'
import itertools, sys, zlib
rows = []
for t in itertools.product("nlwb", repeat=6):
    d = "".join(t)
    rows.append((3 * d.count("w") + 2 * d.count("b") + d.count("l") + (zlib.crc32(d.encode()) % 1000) / 1000, d))
rows.sort(reverse=True)
with open(sys.argv[1], "w") as f:
    f.write("# j: made up\nrank,design,distance_m,stop,sim_time_s\n")
    for k, (j, d) in enumerate(rows, 1):
        f.write(f"{k},{d},{j:.6f},time_up,20.000\n")
PY
mkdir "$dir/short" && head -100 "$dir/exhaustive-seed1001-e2.csv" >"$dir/short/exhaustive-seed1001-e2.csv"
check short-table 1 "not 4096" -- python3 "$H" --robogan "$R" --model "$dir/head.rgm" --ground-truth "$dir/short" --terrain-seeds 1001

# A table is refused with its line named when a J is no finite number; a blank last line is no damage.
mkdir "$dir/nan" "$dir/blank"
sed '3s/,[^,]*,time_up/,nan,time_up/' "$dir/exhaustive-seed1001-e2.csv" >"$dir/nan/exhaustive-seed1001-e2.csv"
check nan-table 1 "line 3: 'nan' is not a J in metres" -- python3 "$H" --robogan "$R" --model "$dir/head.rgm" --ground-truth "$dir/nan" --terrain-seeds 1001
{ cat "$dir/exhaustive-seed1001-e2.csv"; echo; } >"$dir/blank/exhaustive-seed1001-e2.csv"
check blank-last-line 0 "" -- python3 "$H" --robogan "$R" --model "$dir/head.rgm" --ground-truth "$dir/blank" --terrain-seeds 1001 --hedges 0
check not-robogan 1 "printed no JSON" -- python3 "$H" --robogan /bin/true --model "$dir/head.rgm" --ground-truth "$dir" --terrain-seeds 1001 --hedges 0

check figures 0 "" -- python3 "$H" "${A[@]}" --terrain-seeds 1001 --count 8 --hedges 0,2 --json
for h in 0 2; do "$R" design --model "$dir/head.rgm" --terrain-seed 1001 --count 8 --hedge $h --json >"$dir/design$h.json"; done
python3 - "$dir" <<'PY' && ok || bad "hedge-figures' figures do not follow from the designs and the table"
import json, sys
d = sys.argv[1]
got = json.load(open(f"{d}/out"))
j = {l.split(",")[1]: float(l.split(",")[2]) for l in open(f"{d}/exhaustive-seed1001-e2.csv") if l[0].isdigit()}
letters = {"leg": "l", "wheel": "w", "legwheel": "b"}
for row in got["per_terrain"]:
    want = [x["design"] for x in json.load(open(f"{d}/design{row['hedge']}.json"))["designs"]]
    assert row["designs"] == want, (row, want)
    assert abs(row["best_ratio"] - max(j[x] for x in want) / max(j.values())) < 1e-9, row
    after = []
    for t, letter in letters.items():
        for cap in range(4):
            ok = [x for x in j if x.count(letter) <= cap]
            built = [j[x] for x in want if x.count(letter) <= cap]
            after.append(max(built) if built else sum(j[x] for x in ok) / len(ok))
    assert abs(row["after_shortage_m"] - sum(after) / 12) < 1e-9, row
assert [x["hedge"] for x in got["per_hedge"]] == [0, 2], got["per_hedge"]
PY
echo "hedge_figures_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
