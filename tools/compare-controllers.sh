#!/usr/bin/env bash
# The learned controller against the tripod on the test terrains (issue 17's checks): the mean
# exhaustive optimum over all terrains and over their roughest third (by highest block), J of
# six legs and six leg-wheels on that third, six wheels on flat ground. Exhaustive tables are
# read from (or computed into) the two ground-truth directories by `robogan-train landscape`.
# The figures as text on stdout, or with --json (-j) as one JSON object.
#   tools/compare-controllers.sh [-t robogan-train] [-p policy.rgc] [-s 1001-1020] [-g gt] [-l gt-learned] [--json]
set -eu
usage="usage: tools/compare-controllers.sh [-t robogan-train] [-p policy.rgc] [-s 1001-1020] [-g gt] [-l gt-learned] [--json]"
# Defaults from the checkout this script is in, so it runs from any directory.
root=$(cd "$(dirname "$0")/.." && pwd)
T=$root/build/release/trainer/robogan-train P=$root/models/controller.rgc S=1001-1020 G=ground-truth L=ground-truth-learned
for a in "$@"; do case $a in --help|-h) echo "$usage"; exit 0 ;; esac; done
json=0 args=()
for a in "$@"; do
  case $a in
    --json) args+=(-j) ;;
    --*) echo "compare-controllers: unknown option $a (see --help)" >&2; exit 2 ;;
    *) args+=("$a") ;;
  esac
done
set -- ${args[@]+"${args[@]}"}
while getopts :t:p:s:g:l:j o; do
  case $o in
    t) T=$OPTARG ;; p) P=$OPTARG ;; s) S=$OPTARG ;; g) G=$OPTARG ;; l) L=$OPTARG ;; j) json=1 ;;
    :) echo "compare-controllers: -$OPTARG needs a value (see --help)" >&2; exit 2 ;;
    *) echo "compare-controllers: unknown option -$OPTARG (see --help)" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -eq 0 ] || { echo "compare-controllers: unexpected argument \"$1\" (see --help)" >&2; exit 2; }
[[ $S =~ ^[0-9]+(-[0-9]+)?(,[0-9]+(-[0-9]+)?)*$ ]] ||
  { echo "compare-controllers: -s \"$S\": expected seeds and ranges such as 1001-1020,7" >&2; exit 2; }
[ -x "$T" ] || { echo "compare-controllers: $T: no robogan-train there (build it, or pass -t)" >&2; exit 1; }
# Before any table: a missing table costs a minute or more of simulation, so a mistyped -g or -l
# (or the defaults, which are relative to this directory) must not start the hour of them.
[ -f "$P" ] && [ -r "$P" ] || { echo "compare-controllers: -p $P: no policy file there" >&2; exit 1; }
for d in "$G" "$L"; do
  [ -d "$d" ] || { echo "compare-controllers: $d: no such ground-truth directory (mkdir it to compute the tables there, about an hour)" >&2; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$T" landscape --terrain-seeds "$S" --ground-truth "$G" --json >"$tmp/tripod.json"
"$T" landscape --terrain-seeds "$S" --ground-truth "$L" --controller "learned=$P" --json >"$tmp/learned.json"
"$T" terrain --flat --out "$tmp/flat.json" >/dev/null
for c in tripod "learned=$P"; do
  "$T" eval --design wwwwww --terrain "$tmp/flat.json" --controller "$c" --json >>"$tmp/flat-wheels.json"
done
for s in $(python3 -c "import json,sys; print(' '.join(str(t['terrain_seed']) for t in json.load(open(sys.argv[1]))['terrains']))" "$tmp/tripod.json"); do
  "$T" terrain --seed "$s" --out "$tmp/t.json" --json | python3 -c "import json,sys; print($s, json.load(sys.stdin)['max_height_m'])"
done >"$tmp/heights.txt"
python3 - "$tmp" "$G" "$L" "$json" <<'PY'
import csv, glob, json, os, sys
tmp, gdir, ldir = sys.argv[1:4]
as_json = sys.argv[4] == "1"
tri, lrn = (json.load(open(os.path.join(tmp, f))) for f in ("tripod.json", "learned.json"))
heights = dict((int(a), float(b)) for a, b in (l.split() for l in open(os.path.join(tmp, "heights.txt"))))
seeds = [t["terrain_seed"] for t in tri["terrains"]]
rough = sorted(seeds, key=lambda s: -heights[s])[: max(1, round(len(seeds) / 3))]  # one terrain at least
def table(d, s, learned):
    pat = f"exhaustive-seed{s}-e2-learned-*.csv" if learned else f"exhaustive-seed{s}-e2.csv"
    (path,) = [p for p in glob.glob(os.path.join(d, pat))
               if open(p).readline().strip() == "# j: " + (lrn if learned else tri)["j_identity"]]
    return {r["design"]: float(r["distance_m"]) for r in csv.DictReader(open(path).read().splitlines()[1:])}
tables = {s: (table(gdir, s, False), table(ldir, s, True)) for s in seeds}
mean = lambda xs: sum(xs) / len(xs)
opt = {s: (max(a.values()), max(b.values())) for s, (a, b) in tables.items()}
out = {"tripod_identity": tri["j_identity"], "learned_identity": lrn["j_identity"], "roughest_third": rough}
out["optimum_all"] = [mean([opt[s][0] for s in seeds]), mean([opt[s][1] for s in seeds])]
out["optimum_rough"] = [mean([opt[s][0] for s in rough]), mean([opt[s][1] for s in rough])]
for d in ("llllll", "bbbbbb", "wwwwww"):
    out[d + "_rough"] = [mean([tables[s][0][d] for s in rough]), mean([tables[s][1][d] for s in rough])]
flat = [json.loads(l)["distance_m"] for l in open(os.path.join(tmp, "flat-wheels.json"))]
out["wwwwww_flat"] = flat
out["families"] = [tri["families"], lrn["families"]]
out["per_terrain"] = [{"seed": s, "max_height_m": heights[s], "tripod_opt": opt[s][0], "learned_opt": opt[s][1],
                       "tripod_best": max(tables[s][0], key=tables[s][0].get), "learned_best": max(tables[s][1], key=tables[s][1].get)}
                      for s in seeds]
if as_json:
    print(json.dumps(out))
    sys.exit(0)
print(f"mean optimum, all {len(seeds)}: tripod {out['optimum_all'][0]:.2f} m, learned {out['optimum_all'][1]:.2f} m, "
      f"x{out['optimum_all'][1] / out['optimum_all'][0]:.3f} (goal 1.10)")
print(f"mean optimum, roughest third {rough}: tripod {out['optimum_rough'][0]:.2f}, learned {out['optimum_rough'][1]:.2f}, "
      f"x{out['optimum_rough'][1] / out['optimum_rough'][0]:.3f} (goal 1.3)")
for d in ("llllll", "bbbbbb", "wwwwww"):
    a, b = out[d + "_rough"]
    print(f"{d} on the roughest third: tripod {a:.2f}, learned {b:.2f}, x{b / a:.3f}" + (" (goal 1.5)" if d != "wwwwww" else ""))
print(f"wwwwww on flat ground: tripod {flat[0]:.2f}, learned {flat[1]:.2f} (goal: not slower)")
PY
