#!/usr/bin/env bash
# robogan-train experiment --quick end to end: every method ran on every test terrain
# and run, every figure is sane, every picture is a PNG; a rerun redoes nothing; a suite stopped
# with SIGINT continues to the same results; bad input gets one line and exit 2.
set -u
T=${1:?usage: experiment_test.sh path/to/robogan-train}
dir=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$dir"' EXIT
source "$(dirname "$0")/check_lib.sh"

check help 0 "" -- "$T" experiment --help
check bad-seeds 2 "--terrain-seeds" -- "$T" experiment --quick --out "$dir/x" --terrain-seeds 10x
check bad-controller 2 "--controller" -- "$T" experiment --quick --out "$dir/x" --controller neural
check no-out 2 "--out" -- "$T" experiment --quick
check bad-train-seeds 2 "--train-seeds" -- "$T" experiment --quick --out "$dir/x" --train-seeds 0
# Its training seeds are kept as JSON numbers, exact to 2^53: a larger seed failed after training.
check seed-too-large 2 "--seed: Value 18446744073709551615 not in range" -- "$T" experiment --quick --out "$dir/x" --seed 18446744073709551615
check zero-iterations 2 "--iterations" -- "$T" experiment --quick --out "$dir/x" --iterations 0
check validation-is-training 2 "--validation-seeds: 9223372036854775809 is a training terrain's seed" -- "$T" experiment --quick --out "$dir/x" --validation-seeds 9223372036854775809
check validation-is-test 2 "also a test terrain" -- "$T" experiment --quick --out "$dir/x" --validation-seeds 1002

check run-a 0 "" -- "$T" experiment --suite paper --quick --out "$dir/a" --threads 2 --json
python3 - "$dir/a" <<'PY' && ok || bad "suite a: figures not sane"
import json, sys, os
d = sys.argv[1]
runs = json.load(open(f"{d}/runs.json"))
methods = ["random", "ga-20", "ga-50", "ga-crowding", "fit2form", "q-learning", "molgan", "robogan", "robogan-crowding"]
real_time = {"random", "fit2form", "q-learning", "molgan", "robogan", "robogan-crowding"}
problems = []
# Searches are timed on the test terrain of median block height (the lower of two).
heights = sorted(json.load(open(f"{d}/summary.json"))["terrains"], key=lambda t: t["max_height_m"])
timed_terrain = heights[(len(heights) - 1) // 2]["seed"]
learned = {"fit2form", "q-learning", "molgan", "robogan", "robogan-crowding"}
keys = {(r["method"], r["train_seed"], r["terrain_seed"], r["run"]) for r in runs}
want = {(m, s, t, k) for m in methods for s in ((0, 1) if m in learned else (0,)) for t in (1001, 1002) for k in (0, 1)}
if keys != want or len(runs) != len(want):
    problems.append(f"runs: {len(runs)} records, missing {sorted(want - keys)[:5]}")
for r in runs:
    tag = f'{r["method"]}/{r["terrain_seed"]}/{r["run"]}'
    if not (0 <= r["max_j_m"] <= r["optimum_m"] + 1e-9): problems.append(f"{tag}: max J {r['max_j_m']} vs optimum {r['optimum_m']}")
    if abs(r["regret_m"] - (r["optimum_m"] - r["max_j_m"])) > 1e-9: problems.append(f"{tag}: regret")
    if not (1 <= r["distinct"] <= r["candidates"]): problems.append(f"{tag}: distinct {r['distinct']} of {r['candidates']}")
    if not (r["true_near_optimal"] >= 1 and r["near_optimal_found"] <= r["true_near_optimal"]): problems.append(f"{tag}: near-optimal counts")
    if not r["limits"]: problems.append(f"{tag}: no emergency constraint")
    if r["method"] in real_time:
        for k in ("emergency_filter_j_m", "emergency_constrained_j_m"):
            if r[k] is None or not (0 <= r[k] <= r["emergency_optimum_m"] + 1e-9): problems.append(f"{tag}: {k} {r[k]}")
        for k in ("kit_filter_j_m", "kit_constrained_j_m"):
            if r[k] is None or not (0 <= r[k] <= r["kit_optimum_m"] + 1e-9): problems.append(f"{tag}: {k} {r[k]}")
        if not r["kit_limits"]: problems.append(f"{tag}: no random inventory")
        if not (r["query_s"] and r["query_s"] > 0): problems.append(f"{tag}: query time {r['query_s']}")
        if r["candidates"] < 1 or r["candidates"] > 10: problems.append(f"{tag}: {r['candidates']} candidates")
    else:
        if r["emergency_filter_j_m"] is not None: problems.append(f"{tag}: a search has an emergency figure")
        if r["evaluations"] < (20 if r["method"] == "ga-20" else 50): problems.append(f"{tag}: {r['evaluations']} evaluations")
        timed = r["terrain_seed"] == timed_terrain and r["run"] == 0
        if timed != (r["query_s"] is not None): problems.append(f"{tag}: query time on the wrong run")
# Summary: every method, its runs; the learned methods' budgets; every claim decided.
s = json.load(open(f"{d}/summary.json"))
by = {m["method"]: m for m in s["methods"]}
if sorted(by) != sorted(methods): problems.append(f"summary methods {sorted(by)}")
# Every learned method: two training runs, each within seed k's RoboGAN budget, queried at the
# checkpoint its validation.csv scored best (best.bin).
for k in (0, 1):
    budget = by["robogan"]["trainings"][k]["evaluations"]
    for m in learned:
        t = by[m]["trainings"]
        if len(t) != 2: problems.append(f"{m}: {len(t)} training runs"); continue
        if m != "robogan" and not (budget > 0 and t[k]["evaluations"] >= budget): problems.append(f"{m} seed {k}: trained {t[k]['evaluations']} of {budget}")
        rows = [l.split(",") for l in open(f"{d}/train/{m}/seed-{k}/validation.csv").read().split("\n")[1:] if l]
        best = max(rows, key=lambda x: float(x[1]))
        if int(best[0]) != t[k]["chosen_iteration"] or abs(float(best[1]) - t[k]["chosen_validation_score"]) > 1e-6:
            problems.append(f"{m} seed {k}: chose iteration {t[k]['chosen_iteration']}, validation best {best}")
        if not os.path.exists(f"{d}/train/{m}/seed-{k}/best.bin"): problems.append(f"{m} seed {k}: no best.bin")
        # Every learned method records its failed evaluations (a lost worker scores 0), as RoboGAN does.
        if type(t[k].get("failed_evaluations")) is not int: problems.append(f"{m} seed {k}: failed evaluations {t[k].get('failed_evaluations')}")
        if by[m]["max_j_m"]["train_seeds"] != 2: problems.append(f"{m}: figures over {by[m]['max_j_m']['train_seeds']} seeds")
for m in ("random", "ga-50"):
    if by[m]["trainings"] or by[m]["max_j_m"]["train_seeds"] != 1: problems.append(f"{m}: has training seeds")
if len(s["claims"]) != 5 or any(type(c["held"]) is not bool for c in s["claims"]): problems.append("claims")
report = open(f"{d}/report.md").read()
for needle in ["## Table I", "## Table II", "## Ground truth", "Regret", "GA-50", "RoboGAN-crowding", "MolGAN", "Q-learning", "Fit2form",
               "## Query-to-query spread", "Random inventory, constrained query", "| 5.73 ± 0.22 |", "validation terrains (2001,",
               "| Failed evaluations |"]:
    if needle not in report: problems.append(f"report lacks {needle}")
if report.lower().count("held**") != 5: problems.append("report: not 5 claims")  # "**Held**" and "**Not held**"
renders = sorted(f for f in os.listdir(d) if f.startswith("top_design_") and f.endswith(".png"))
if renders != ["top_design_1001.png", "top_design_1002.png"]: problems.append(f"top-design renders: {renders}")
for png in ["max_distance.png", "distinct.png", "emergency.png", "regret.png", "learning_curves.png"] + renders:
    b = open(f"{d}/{png}", "rb").read()
    if not (b.startswith(b"\x89PNG\r\n\x1a\n") and len(b) > 2000) or report.count(f"]({png})") != 1: problems.append(f"picture {png}")
if open(f"{d}/runs.csv").read().count("\n") != len(want) + 1: problems.append("runs.csv rows")
print("\n".join(problems))
sys.exit(1 if problems else 0)
PY

# A rerun finds everything done: same records, nothing redone.
cp "$dir/a/runs.json" "$dir/a-runs.json"
cp "$dir/a/summary.json" "$dir/a-summary.json"
check rerun 0 "" -- "$T" experiment --suite paper --quick --out "$dir/a" --threads 2
cmp -s "$dir/a/runs.json" "$dir/a-runs.json" && ok || bad "rerun changed runs.json"
# The reloaded runs' validation scores are the trained ones to the last bit (a resumed run compares
# new scores with them: rounded, a tie or a near-tie would choose another checkpoint).
python3 - "$dir/a-summary.json" "$dir/a/summary.json" <<'PY' && ok || bad "rerun changed the chosen checkpoints' validation scores"
import json, sys
def chosen(p):
    return {(m["method"], k): (t["chosen_iteration"], t["chosen_validation_score"])
            for m in json.load(open(p))["methods"] for k, t in enumerate(m.get("trainings", []))}
a, b = chosen(sys.argv[1]), chosen(sys.argv[2])
print([k for k in a if a[k] != b.get(k)][:3])
sys.exit(0 if a == b and a else 1)
PY
check other-settings 2 "other settings" -- "$T" experiment --quick --out "$dir/a" --runs 3
# A suite in progress there (its lock held): a second one may not write beside it.
hold_lock "$dir/a"
check locked-out 1 "$dir/a is in use by another" -- "$T" experiment --suite paper --quick --out "$dir/a" --threads 2
kill $holder; wait $holder 2>/dev/null
cmp -s "$dir/a/runs.json" "$dir/a-runs.json" && ok || bad "a refused experiment changed runs.json"
# --iterations sizes every learned method's budget: a suite of another budget is another suite.
check other-iterations 2 "other settings" -- "$T" experiment --quick --out "$dir/a" --iterations 4

# Stopped with SIGINT during training, then continued: the same results as the straight run.
"$T" experiment --suite paper --quick --out "$dir/b" --threads 2 >"$dir/b.out" 2>"$dir/b.err" &
pid=$!
for _ in $(seq 1 200); do [ -f "$dir/b/train/robogan-crowding/seed-0/checkpoint.bin" ] && break; sleep 0.1; done
kill -INT "$pid"
wait "$pid"; rc=$?
if [ "$rc" -eq 1 ]; then
  grep -qF "interrupted" "$dir/b.err" && ok || bad "SIGINT: no 'interrupted' message: $(cat "$dir/b.err")"
  [ -f "$dir/b/report.md" ] && bad "SIGINT: the stopped suite wrote a report" || ok
  # Its wall time is kept, and the continued suite adds to it.
  stopped_wall=$(cat "$dir/b/wall_s" 2>/dev/null) && ok || bad "SIGINT: the stopped suite kept no wall time"
else  # a quick suite takes minutes: exit 0 would mean the signal was ignored
  bad "SIGINT: exit $rc, want 1: $(cat "$dir/b.err")"
fi
# What a kill -9 inside an atomic write leaves behind; the continued suite removes it.
mkdir -p "$dir/b/train/robogan/seed-1" "$dir/b/ground-truth"
printf 'partial' >"$dir/b/runs.json.tmp.AbC123"
printf 'partial' >"$dir/b/train/robogan/seed-1/checkpoint.bin.tmp.AbC123"
printf 'partial' >"$dir/b/ground-truth/exhaustive-seed1001-e1.csv.tmp.AbC123"
touch -d '2 hours ago' "$dir/b/ground-truth/exhaustive-seed1001-e1.csv.tmp.AbC123"
# The ground-truth directory may be shared (another command's --ground-truth): a fresh temporary
# there is someone's write in progress, and stays.
printf 'writing' >"$dir/b/ground-truth/exhaustive-seed1002-e1.csv.tmp.XyZ789"
check resume-b 0 "" -- "$T" experiment --suite paper --quick --out "$dir/b" --threads 2
[ -f "$dir/b/ground-truth/exhaustive-seed1002-e1.csv.tmp.XyZ789" ] && ok || bad "the suite removed a fresh temporary of its shared ground-truth dir"
rm -f "$dir/b/ground-truth/exhaustive-seed1002-e1.csv.tmp.XyZ789"
python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["wall_s"] >= float(sys.argv[2]) else 1)' \
  "$dir/b/summary.json" "${stopped_wall:-0}" && ok || bad "the continued suite's wall time does not include the stopped session's"
[ -z "$(find "$dir/b" -name '*.tmp.*')" ] && ok || bad "temporaries left in the suite dir: $(find "$dir/b" -name '*.tmp.*')"
python3 - "$dir/a/runs.json" "$dir/b/runs.json" <<'PY' && ok || bad "interrupted suite differs from the straight one"
import json, sys
def load(p):
    out = {}
    for r in json.load(open(p)):
        r.pop("query_s")  # wall time, the only figure that may differ
        out[(r["method"], r["train_seed"], r["terrain_seed"], r["run"])] = r
    return out
a, b = load(sys.argv[1]), load(sys.argv[2])
diff = [k for k in a if a[k] != b.get(k)]
print(diff[:5])
sys.exit(1 if diff or len(a) != len(b) else 0)
PY

# A table of another J (here: one recorded as terrain version 1) is never used: it is recomputed.
table=$(ls "$dir/a/ground-truth"/exhaustive-seed1001-*.csv | head -1)
want=$(head -1 "$table")
sed -i '1s/^# j: terrain [0-9]*/# j: terrain 1/' "$table"
# (With --no-robogan-head and --hedge 2 too, checked after.)
check other-j 0 "recomputing" -- "$T" experiment --suite paper --quick --out "$dir/c" --ground-truth "$dir/a/ground-truth" --train-seeds 1 --no-robogan-head --hedge 2 --threads 2
[ "$(head -1 "$table")" = "$want" ] && ok || bad "table of another J was not recomputed: $(head -1 "$table")"

# The head (the default): each RoboGAN run keeps its own evaluations, every simulated (terrain,
# design) once, and its performance head (head-itN.bin) trained on those up to its chosen
# checkpoint's iteration N alone; the J it recorded is the simulator's. --no-robogan-head trains none.
for m in robogan robogan-crowding; do
  run="$dir/a/train/$m/seed-0"
  python3 - "$run" "$dir/a/summary.json" "$m" <<'PY' && ok || bad "$m: evaluations.csv does not hold the run's evaluations"
import json, sys
run, summary, m = sys.argv[1:4]
rows = [l.split(",") for l in open(f"{run}/evaluations.csv").read().split("\n")[1:] if l]
pairs = {(r[1], r[2]) for r in rows}
trained = [x for x in json.load(open(summary))["methods"] if x["method"] == m][0]["trainings"][0]
ok = len(pairs) == len(rows) == trained["evaluations"] and all(1 <= int(r[0]) <= trained["iterations"] for r in rows)
print(len(rows), len(pairs), trained["evaluations"])
sys.exit(0 if ok else 1)
PY
  chosen=$(python3 -c 'import json, sys; print([x for x in json.load(open(sys.argv[1]))["methods"] if x["method"] == sys.argv[2]][0]["trainings"][0]["chosen_iteration"])' "$dir/a/summary.json" "$m")
  [ "$(ls "$run" | grep -c '^head-it.*\.bin$')" -eq 1 ] && head -c 4 "$run/head-it$chosen.bin" | grep -q RGH1 && ok ||
    bad "$m: no head-it$chosen.bin, the head of its chosen checkpoint, alone: $(ls "$run")"
  ls "$dir/c/train/$m/seed-0" | grep -q '^head' && bad "$m: --no-robogan-head trained a head" || ok
done
row=$(sed -n 2p "$dir/a/train/robogan/seed-0/evaluations.csv")
IFS=, read -r _ seed design j <<<"$row"
# To the last bit: a resumed run's head trains on these rows, a straight run's on the values themselves.
got=$("$T" eval --design "$design" --terrain-seed "$seed" --episodes 1 --duration 3 --json | python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["distance_m"]))')
python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) == float(sys.argv[2]) else 1)' "$got" "$j" && ok ||
  bad "evaluations.csv J $j of $design on $seed, the simulator's $got"
python3 - "$dir/c/suite.json" "$dir/a/suite.json" <<'PY' && ok || bad "suite.json: robogan_head not recorded (or recorded when unset)"
import json, sys
c, a = (json.load(open(p)) for p in sys.argv[1:3])
sys.exit(0 if a.get("robogan_head") is True and "robogan_head" not in c else 1)
PY
grep -q "performance head trained on each run's own evaluations" "$dir/a/report.md" && ok || bad "report.md of a does not say it ranks by a head"
grep -q "performance head" "$dir/c/report.md" && bad "report.md of c names a head it did not train" || ok
# Hedged proposals (--hedge 2) are recorded and named; the default, 0, is the paper's protocol.
python3 - "$dir/c/suite.json" "$dir/a/suite.json" <<'PY' && ok || bad "suite.json: hedge not recorded (or recorded when 0)"
import json, sys
c, a = (json.load(open(p)) for p in sys.argv[1:3])
sys.exit(0 if c.get("hedge") == 2 and "hedge" not in a else 1)
PY
grep -q "every real-time method hedges: the last 2 of its proposals" "$dir/c/report.md" && ok || bad "report.md of c does not say its proposals are hedged"
grep -q "hedges" "$dir/a/report.md" && bad "report.md of a names hedging it did not do" || ok
check hedge-too-many 2 "--hedge" -- "$T" experiment --quick --out "$dir/d" --hedge 4

# A suite of the learned policy: its RoboGAN runs keep the policy as train's run dirs do, so the
# command run again reloads them and answers as before; a run dir of an earlier build, without the
# copy, gets it (running it again once failed: "controller.rgc: cannot open").
exl=(experiment --quick --train-seeds 1 --runs 1 --terrain-seeds 1001 --iterations 4 --controller learned --threads 2)
check learned-suite 0 "" -- "$T" "${exl[@]}" --out "$dir/l"
cp "$dir/l/runs.json" "$dir/l-runs.json"
[ -s "$dir/l/train/robogan/seed-0/controller.rgc" ] && ok || bad "the learned suite's RoboGAN run keeps no controller.rgc"
rm -f "$dir/l/train/robogan/seed-0/controller.rgc"
check learned-suite-again 0 "" -- "$T" "${exl[@]}" --out "$dir/l"
cmp -s "$dir/l/runs.json" "$dir/l-runs.json" && ok || bad "the learned suite run again changed runs.json"

echo "experiment_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
