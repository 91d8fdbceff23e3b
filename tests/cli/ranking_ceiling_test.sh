#!/usr/bin/env bash
# tools/ranking-ceiling.py on made-up tables: the oracle ranks the designs within each query's
# limits by the second table and is scored by the first; bad input gets one line and exit 1 or 2.
#   usage: ranking_ceiling_test.sh
set -u
R="$(dirname "$0")/../../tools/ranking-ceiling.py"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
. "$(dirname "$0")/check_lib.sh"
mkdir "$dir/e2" "$dir/e4"
# J by design: in the one J, wwwwww travels 10 m, wwwwwn 9 m, every other design 1 m; the second
# measurement likes bbbbbb best (8 m), then wwwwwn (7 m), then wwwwww (6 m), the rest 0.
python3 - "$dir" <<'PY'
import itertools, json, sys
d = sys.argv[1]
designs = ["".join(p) for p in itertools.product("nlwb", repeat=6)]
j2 = {x: 1.0 for x in designs} | {"wwwwww": 10.0, "wwwwwn": 9.0}
j4 = {x: 0.0 for x in designs} | {"bbbbbb": 8.0, "wwwwwn": 7.0, "wwwwww": 6.0}
for name, j, e in (("e2/exhaustive-seed7-e2.csv", j2, 2), ("e4/exhaustive-seed7-e4.csv", j4, 4)):
    with open(f"{d}/{name}", "w") as f:
        f.write(f"# j: made up, {e} episodes x 20 s\nrank,design,distance_m,stop,sim_time_s\n")
        for k, x in enumerate(sorted(designs, key=lambda x: -j[x])):
            f.write(f"{k + 1},{x},{j[x]},time_up,20.000\n")
queries = [{"terrain_seed": 7, "kind": "all", "limits": "", "model_ratio": 0.5, "constrained_optimum_m": 10.0,
            "designs": [{"design": "bbbbbb", "j_m": 1.0}, {"design": "wwwwww", "j_m": 10.0}]},
           {"terrain_seed": 7, "kind": "one-short", "limits": "legwheel=0", "model_ratio": 0.25},
           {"terrain_seed": 8, "kind": "all", "limits": "", "model_ratio": 0.0}]  # no second table: left out
json.dump({"queries": queries}, open(f"{d}/q.json", "w"))
PY
check help 0 "" -- python3 "$R" --help
check top-1 0 "" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4" --top 1 --json
# All available: the oracle's first pick is bbbbbb (1 m of 10); without leg-wheels, wwwwwn (9 of 10).
python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["terrains"] == [7] and d["queries"] == 2, d
got = [(r["limits"], r["oracle_ratio"], r["model_ratio"]) for r in d["rows"]]
assert got == [("", 0.1, 0.5), ("legwheel=0", 0.9, 0.25)], got
# Summed apart, as quality does: every module available, and limited.
g = d["groups"]
assert g["all"]["queries"] == 1 and g["limited"]["queries"] == 1, g
assert g["all"]["oracle_mean"] == 0.1 and g["all"]["model_mean"] == 0.5, g
assert g["limited"]["oracle_mean"] == 0.9 and g["limited"]["model_worst_tenth"] == 0.25, g
' "$dir/out" && ok || bad "top 1: $(cat "$dir/out")"
check top-3 0 "" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4" --top 3 --json
python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert [r["oracle_ratio"] for r in d["rows"]] == [1.0, 1.0], d["rows"]
' "$dir/out" && ok || bad "top 3: $(cat "$dir/out")"
# Within 1 m of the optimum (10 m) lie wwwwww and wwwwwn, with or without leg-wheels. The oracle's
# top 3 hold both in either query; the model's two designs of the first query hold one, and it has
# none in the second: half of min(3, 2) is held by the oracle in both queries, by the model in one.
check near 0 "" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4" --top 3 --near 1 --json
python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
got = [(r["oracle_near"], r["model_near"], r["all_near"]) for r in d["rows"]]
assert got == [(2, 1, 2), (2, 0, 2)], got
g = d["groups"]
assert g["all"]["oracle_half_held"] == 1.0 and g["all"]["model_half_held"] == 1.0 and g["all"]["model_near_mean"] == 1, g
assert g["limited"]["model_half_held"] == 0.0 and g["limited"]["model_near_mean"] == 0, g
' "$dir/out" && ok || bad "near: $(cat "$dir/out")"
# Only the model's first K designs count, as the oracle's: with K = 1 its first is bbbbbb (1 m).
check near-top-1 0 "" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4" --top 1 --near 1 --json
python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert [r["model_near"] for r in d["rows"]] == [0, 0], d["rows"]
' "$dir/out" && ok || bad "near, top 1: $(cat "$dir/out")"
check near-text 0 "" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4" --top 3 --near 1
grep -qF "queries with at least half of min(3, all): model 0.00, oracle 1.00" "$dir/out" && grep -q "^limited        1  0.250   1.000" "$dir/out" &&
  ok || bad "near text: $(cat "$dir/out")"
check bad-near 2 "--near -1.0: must be a distance" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4" --near -1
check bad-top 2 "--top 0" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4" --top 0
check no-second-tables 1 "no exhaustive-seed<N>-e4.csv" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e2"
check no-arguments 2 "the following arguments are required" -- python3 "$R"
python3 -c 'import json, sys; q = json.load(open(sys.argv[1])); q["queries"][0]["model_ratio"] = float("nan"); json.dump(q, open(sys.argv[2], "w"))' "$dir/q.json" "$dir/nan.json"
check nan-quality 1 "model_ratio (a finite number)" -- python3 "$R" --quality "$dir/nan.json" --ground-truth "$dir/e2" --independent "$dir/e4"
python3 -c 'import json, sys; q = json.load(open(sys.argv[1])); q["top"] = 10; json.dump(q, open(sys.argv[2], "w"))' "$dir/q.json" "$dir/top10.json"
check other-top 2 "--top 3: $dir/top10.json was made with --top 10" -- python3 "$R" --quality "$dir/top10.json" --ground-truth "$dir/e2" --independent "$dir/e4" --top 3
echo '{"queries": 5}' >"$dir/bad.json"
check bad-quality 1 "bad.json: not a quality --json file" -- python3 "$R" --quality "$dir/bad.json" --ground-truth "$dir/e2" --independent "$dir/e4"
# Tables of another J, or a quality file scored against other tables, are no comparison.
python3 -c 'import json, sys; q = json.load(open(sys.argv[1])); q["queries"][0]["constrained_optimum_m"] = 12.5; json.dump(q, open(sys.argv[2], "w"))' "$dir/q.json" "$dir/other.json"
check other-optimum 1 "scored against an optimum of 12.500 m, the table's is 10.000 m" -- python3 "$R" --quality "$dir/other.json" --ground-truth "$dir/e2" --independent "$dir/e4"
cp "$dir/e4/exhaustive-seed7-e4.csv" "$dir/keep.csv"
sed -i '1s/.*/# j: another simulator, 4 episodes x 20 s/' "$dir/e4/exhaustive-seed7-e4.csv"
check other-j 1 'holds J of "another simulator, 4 episodes x 20 s"' -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4"
sed -i '1d' "$dir/e4/exhaustive-seed7-e4.csv"
check no-identity 1 'no "# j: ..." first line' -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4"
cp "$dir/keep.csv" "$dir/e4/exhaustive-seed7-e4.csv"
sed '5s/time_up/worker_failed/' "$dir/keep.csv" >"$dir/e4/exhaustive-seed7-e4.csv"
check failed-worker 1 "holds no J (its worker failed)" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4"
head -c -1 "$dir/keep.csv" >"$dir/e4/exhaustive-seed7-e4.csv"
check cut-short 1 "its last line has no end (cut short)" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4"
cp "$dir/keep.csv" "$dir/e4/exhaustive-seed7-e4.csv"
head -100 "$dir/e4/exhaustive-seed7-e4.csv" >"$dir/short.csv" && mv "$dir/short.csv" "$dir/e4/exhaustive-seed7-e4.csv"
check short-table 1 "terrain 7: 98 designs, not 4096" -- python3 "$R" --quality "$dir/q.json" --ground-truth "$dir/e2" --independent "$dir/e4"
echo "ranking-ceiling: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
