#!/usr/bin/env bash
# tools/j-repeatability.py end to end: J from the other starts is eval's --episodes 4 for E = 2
# (the table's J, centre pair) and 2 J_8 - J_4 for E = 4 (the 10-cm pairs), the optimum is J_E's
# best, and bad input gets
# one line with exit 2 (usage) or 1 (a missing table).
#   usage: j_repeatability_test.sh path/to/robogan-train
set -u
T=${1:?usage: j_repeatability_test.sh path/to/robogan-train}
R="$(dirname "$0")/../../tools/j-repeatability.py"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
. "$(dirname "$0")/check_lib.sh"

check help 0 "" -- python3 "$R" --help
check bad-seeds 2 "--terrain-seeds abc" -- python3 "$R" --robogan-train "$T" --ground-truth "$dir" --terrain-seeds abc
check small-top 2 "--top 5" -- python3 "$R" --robogan-train "$T" --ground-truth "$dir" --terrain-seeds 1001 --top 5
check no-table 1 "exhaustive-seed1001-e2.csv" -- python3 "$R" --robogan-train "$T" --ground-truth "$dir" --terrain-seeds 1001
check no-arguments 2 "the following arguments are required" -- python3 "$R"
mkdir "$dir/empty" && printf '# j: made up\nrank,design,distance_m,stop,sim_time_s\n' >"$dir/empty/exhaustive-seed1001-e2.csv"
check header-only-table 1 "no designs in it" -- python3 "$R" --robogan-train "$T" --ground-truth "$dir/empty" --terrain-seeds 1001 --top 10

# A table whose 20 best designs have made-up J, 20 m down to 1 m, the rest 0 m (the tool trusts
# the table for E = 2 and re-measures the rest). The oracle's 10 of the 20 are the best by the
# other starts' J: whether they hold the table's best decides its ratio, so picking the wrong half shows.
designs="wwwwww bbbbbb llllll wnwnwn bwbwbw lwlwlw wwbbww nwwwww bbwwbb lblblb nnwwww llwwll bwwwwb wlwlwl nbnbnb lnlnln wwnnww bnwwnb wbwbwb lwwwwl"
{ echo "# j: made up for the test"; echo "rank,design,distance_m,stop,sim_time_s"
  k=1; for d in $designs; do echo "$k,$d,$((21 - k)).0,time_up,20.000"; k=$((k + 1)); done
  python3 -c '
import itertools, sys
top = set(sys.argv[1].split())
rest = ["".join(t) for t in itertools.product("nlwb", repeat=6) if "".join(t) not in top]
print("\n".join(f"{21 + k},{d},0.0,time_up,20.000" for k, d in enumerate(rest)))' "$designs"; } >"$dir/exhaustive-seed1001-e2.csv"
check big-top 2 "--top 5000: must be 10-4096" -- python3 "$R" --robogan-train "$T" --ground-truth "$dir" --terrain-seeds 1001 --top 5000
head -30 "$dir/exhaustive-seed1001-e2.csv" >"$dir/empty/exhaustive-seed1001-e2.csv"
check short-table 1 "28 designs, not 4096" -- python3 "$R" --robogan-train "$T" --ground-truth "$dir/empty" --terrain-seeds 1001 --top 20
{ echo "# j: another simulator"; tail -n +2 "$dir/exhaustive-seed1001-e2.csv"; } >"$dir/exhaustive-seed1002-e2.csv"
check other-j 1 'exhaustive-seed1002-e2.csv holds J of "another simulator"' -- python3 "$R" --robogan-train "$T" --ground-truth "$dir" --terrain-seeds 1001-1002 --top 20
check not-robogan-train 1 "printed no JSON" -- python3 "$R" --robogan-train /bin/true --ground-truth "$dir" --terrain-seeds 1001 --top 20
for e in 2 4; do
  check run-e$e 0 "" -- python3 "$R" --robogan-train "$T" --ground-truth "$dir" --terrain-seeds 1001 --top 20 --episodes $e --json
  cp "$dir/out" "$dir/e$e.json"
done
for d in $designs; do
  for n in 4 8; do echo "$d $n $("$T" eval --design $d --terrain-seed 1001 --episodes $n --json)"; done
done >"$dir/eval.txt"
python3 - "$dir" <<'PY' && ok || bad "figures differ from eval's"
import json, sys
d = sys.argv[1]
table = {l.split(",")[1]: float(l.split(",")[2]) for l in open(f"{d}/exhaustive-seed1001-e2.csv") if l[0].isdigit()}
table = {k: v for k, v in table.items() if v > 0}  # the 20 re-measured
ev = {}
for line in open(f"{d}/eval.txt"):
    design, n, js = line.split(" ", 2)
    ev[(design, int(n))] = json.loads(js)["distance_m"]
problems = []
for e, j in ((2, table), (4, {k: ev[(k, 4)] for k in table})):
    r = json.load(open(f"{d}/e{e}.json"))
    row = r["per_terrain"][0]
    best = max(j, key=j.get)
    other = {k: ev[(k, 4)] if e == 2 else 2 * ev[(k, 8)] - j[k] for k in j}
    if row["optimum_design"] != best or abs(row["optimum_m"] - j[best]) > 1e-9: problems.append(f"E={e}: optimum {row}")
    if abs(row["optimum_shifted_m"] - other[best]) > 1e-9: problems.append(f"E={e}: shifted {row['optimum_shifted_m']} != {other[best]}")
    picked = sorted(other, key=lambda k: -other[k])[:10]
    want = max(j[k] for k in picked) / j[best]
    if abs(row["oracle_best_of_10_ratio"] - want) > 1e-9: problems.append(f"E={e}: oracle ratio {row['oracle_best_of_10_ratio']} != {want}")
    if r["episodes"] != e or r["terrains"] != 1: problems.append(f"E={e}: header {r}")
print("\n".join(problems))
sys.exit(1 if problems else 0)
PY
echo "j_repeatability_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
