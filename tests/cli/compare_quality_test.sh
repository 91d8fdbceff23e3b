#!/usr/bin/env bash
# tools/compare-quality.py on made-up quality files: B - A and its interval over resampled
# terrains (not queries), the verdict, determinism from --seed; bad input gets one line.
#   usage: compare_quality_test.sh
set -u
R="$(dirname "$0")/../../tools/compare-quality.py"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
. "$(dirname "$0")/check_lib.sh"
python3 - "$dir" <<'PY'
import json, sys
d = sys.argv[1]
def write(name, ratio):  # ratio(terrain, k) of 10 terrains: one query with all available, 10 limited
    qs = []
    for t in range(1, 11):
        qs.append({"terrain_seed": t, "kind": "all", "limits": "", "model_ratio": ratio(t, -1)})
        qs += [{"terrain_seed": t, "kind": "one-short", "limits": "wheel=2", "model_ratio": ratio(t, k)} for k in range(10)]
    json.dump({"queries": qs}, open(f"{d}/{name}", "w"))
write("a.json", lambda t, k: 0.5 + 0.04 * t)
write("b-better.json", lambda t, k: 0.6 + 0.04 * t)                         # +0.1 everywhere
write("b-one.json", lambda t, k: 0.5 + 0.04 * t + (0.5 if t == 1 else 0))   # +0.5 on terrain 1 only
json.dump({"queries": json.load(open(f"{d}/a.json"))["queries"][:-1]}, open(f"{d}/short.json", "w"))
PY
check help 0 "" -- python3 "$R" --help
check same 0 "" -- python3 "$R" "$dir/a.json" "$dir/a.json" --json
python3 -c '
import json, sys
g = json.load(open(sys.argv[1]))["groups"]
assert list(g) == ["all", "limited", "one-short"], list(g)
for r in g.values():
    assert r["diff"] == 0 and r["interval"] == [0, 0] and r["verdict"] == "within noise", r
assert g["limited"]["queries"] == 100 and g["limited"]["terrains"] == 10, g["limited"]
' "$dir/out" && ok || bad "same: $(cat "$dir/out")"
check better 0 "" -- python3 "$R" "$dir/a.json" "$dir/b-better.json" --json
python3 -c '
import json, sys
g = json.load(open(sys.argv[1]))["groups"]
for name, r in g.items():
    assert abs(r["diff"] - 0.1) < 1e-12 and r["verdict"] == "B better", r
    # 10 queries with every module available: too few for a worst tenth worth an interval
    assert r["worst_tenth_verdict"] == ("too few queries" if name == "all" else "B better"), r
' "$dir/out" && ok || bad "better: $(cat "$dir/out")"
check worse 0 "" -- python3 "$R" "$dir/b-better.json" "$dir/a.json"
grep -q "^limited (100) .* A better$" "$dir/out" && ok || bad "worse: $(cat "$dir/out")"
# One terrain of ten carries the whole gain: 100 queries look convincing, 10 terrains do not
# (a resample leaves terrain 1 out about a third of the time).
check one-terrain 0 "" -- python3 "$R" "$dir/a.json" "$dir/b-one.json" --json
python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))["groups"]["limited"]
assert abs(r["diff"] - 0.05) < 1e-12 and r["interval"][0] == 0 and r["verdict"] == "within noise", r
' "$dir/out" && ok || bad "one terrain: $(cat "$dir/out")"
python3 "$R" "$dir/a.json" "$dir/b-one.json" --seed 7 >"$dir/s1" && python3 "$R" "$dir/a.json" "$dir/b-one.json" --seed 7 >"$dir/s2" &&
  cmp -s "$dir/s1" "$dir/s2" && ok || bad "the same seed gave another result"
check not-same-queries 1 "short.json: has no query terrain 10, one-short (wheel=2) (1 missing)" -- python3 "$R" "$dir/a.json" "$dir/short.json"
echo '{"queries": [{"terrain_seed": 1}]}' >"$dir/bad.json"
check bad-file 1 "bad.json: not a quality --json file" -- python3 "$R" "$dir/a.json" "$dir/bad.json"
echo 'garbage' >"$dir/garbage.json"
check garbage 1 "garbage.json: not a quality --json file" -- python3 "$R" "$dir/garbage.json" "$dir/a.json"
check missing-file 1 "nothing.json" -- python3 "$R" "$dir/a.json" "$dir/nothing.json"
check bad-resamples 2 "--resamples 5: must be at least 100" -- python3 "$R" "$dir/a.json" "$dir/a.json" --resamples 5
check bad-level 2 "--level 1.0: must be in [0.5, 1)" -- python3 "$R" "$dir/a.json" "$dir/a.json" --level 1
check one-file 2 "the following arguments are required" -- python3 "$R" "$dir/a.json"
# Files of other settings are not the same queries, whatever their keys.
python3 -c '
import json, sys
q = json.load(open(sys.argv[1])); q.update(top=5, seed=1); json.dump(q, open(sys.argv[2], "w"))
q["top"] = 10; json.dump(q, open(sys.argv[3], "w"))' "$dir/a.json" "$dir/top5.json" "$dir/top10.json"
check other-top 1 "top10.json: made with --top 10, $dir/top5.json with 5" -- python3 "$R" "$dir/top5.json" "$dir/top10.json"
# A limits file's "all" line (kind "file", no limits) is not a limited query, as quality counts it;
# the worst tenth of 15 queries is the mean of 2, as quality takes it (a tenth rounded up).
python3 -c '
import json, sys
qs = [{"terrain_seed": t, "kind": "file", "limits": "" if k == 0 else "wheel=1", "model_ratio": 0.1 * k} for t in (1, 2, 3) for k in range(5)]
json.dump({"queries": qs}, open(sys.argv[1], "w"))' "$dir/file.json"
check file-all-line 0 "" -- python3 "$R" "$dir/file.json" "$dir/file.json" --json
python3 -c '
import json, sys
g = json.load(open(sys.argv[1]))["groups"]
assert g["limited"]["queries"] == 12 and g["file"]["queries"] == 15, g
' "$dir/out" && ok || bad "file-all-line: $(cat "$dir/out")"
# A limits file of "all" lines only (every module available): no limited row, so the file's own row
# is shown; it was left out as if a limited row said it.
python3 -c '
import json, sys
json.dump({"queries": [{"terrain_seed": t, "kind": "file", "limits": "", "model_ratio": 0.5} for t in range(1, 11)]},
          open(sys.argv[1], "w"))
' "$dir/unlimited.json"
check unlimited-text 0 "" -- python3 "$R" "$dir/unlimited.json" "$dir/unlimited.json"
grep -q "^file (10) .* within noise$" "$dir/out" && ok || bad "unlimited-text: $(cat "$dir/out")"
python3 -c '
import sys; sys.path.insert(0, sys.argv[1])
from robogan_tables import executable, worst_tenth, seeds_of
import os, tempfile
# A bare name is a command, run from PATH only: a program of that name here does not count.
with tempfile.TemporaryDirectory() as d:
    os.chdir(d)
    open("robogan-here", "w").close(); os.chmod("robogan-here", 0o755)
    assert "no such program on PATH (./robogan-here" in executable("robogan-here", "--robogan"), "a bare name here was taken"
    assert executable("./robogan-here", "--robogan") is None and executable("sh", "--robogan") is None
assert abs(worst_tenth([0.1 * k for k in range(15)]) - 0.05) < 1e-12, worst_tenth([0.1 * k for k in range(15)])
try:
    seeds_of("1001,1001-1002"); sys.exit("a seed twice was taken")
except ValueError as e:
    assert "twice" in str(e), e
' "$(dirname "$0")/../../tools" && ok || bad "worst tenth or seed list"
echo "compare-quality: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
