#!/usr/bin/env python3
"""What hedged answers buy when a module type runs short after the designs were proposed.

For each terrain, `robogan design --count K --hedge H` proposes K designs with every module
available. Then each of the paper's emergencies happens (one type limited to 0, 1, 2 or 3: 12 in
all, equally likely): of the proposals, those that fit are built, the best of them by the
terrain's exhaustive table; when none fits, a random design that fits (its expected J: the mean
of the feasible designs). Printed per hedge count: the best proposal over the optimum with every
module available, and the mean J after a shortage. Usage:

  tools/hedge-figures.py --robogan build/release/runtime/robogan --model models/default.rgm \\
      --ground-truth gt --terrain-seeds 1001-1020 [--count 10] [--hedges 0,1,2] [--json]
"""
import json
import os
import sys

from robogan_tables import LETTER, Parser, Progress, executable, ratio, run_json, same_j, seeds_of, table
EMERGENCIES = [(t, c) for t in LETTER for c in range(4)]


def fits(design, emergency):
    t, c = emergency
    return design.count(LETTER[t]) <= c


def main():
    p = Parser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robogan", required=True, help="the field terminal, robogan")
    p.add_argument("--model", required=True, help="model file (.rgm)")
    p.add_argument("--ground-truth", required=True, help="directory of exhaustive-seed<N>-e2.csv tables")
    p.add_argument("--terrain-seeds", required=True, help="e.g. 1001-1020")
    p.add_argument("--count", type=int, default=10, help="designs proposed per terrain")
    p.add_argument("--hedges", default="0,1,2", help="hedge counts compared, e.g. 0,2")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    a = p.parse_args()
    try:
        seeds = seeds_of(a.terrain_seeds)
    except ValueError as e:
        print(f"--terrain-seeds {a.terrain_seeds}: {e}", file=sys.stderr)
        return 2
    try:
        hedges = [int(h) for h in a.hedges.split(",")]
    except ValueError:
        print(f"--hedges {a.hedges}: not a list of whole numbers such as 0,2", file=sys.stderr)
        return 2
    if len(set(hedges)) != len(hedges):
        print(f"--hedges {a.hedges}: a hedge count given twice", file=sys.stderr)
        return 2
    bad = executable(a.robogan, "--robogan")
    if bad:
        print(bad, file=sys.stderr)
        return 2
    if not 1 <= a.count <= 100:
        print(f"--count {a.count}: must be 1-100 (robogan design's range)", file=sys.stderr)
        return 2
    if any(h < 0 or h > 3 or h >= a.count for h in hedges):
        print(f"--hedges {a.hedges}: each must be 0-3 and less than --count ({a.count})", file=sys.stderr)
        return 2
    rows, first = [], None
    with Progress("hedge-figures", len(seeds) * len(hedges)) as progress:
        for s in seeds:
            path = os.path.join(a.ground_truth, f"exhaustive-seed{s}-e2.csv")
            try:
                j = table(path)
            except (OSError, ValueError) as err:
                print(f"table {path}: {err}", file=sys.stderr)
                return 1
            first = first or (path, j)
            differ = same_j([first, (path, j)])
            if differ:
                print(differ, file=sys.stderr)
                return 1
            optimum = max(j.values())
            fallback = {e: sum(v for d, v in j.items() if fits(d, e)) / sum(1 for d in j if fits(d, e)) for e in EMERGENCIES}
            for h in hedges:
                what = f"design on terrain {s}"
                try:
                    answer = run_json([a.robogan, "design", "--model", a.model, "--terrain-seed", str(s), "--count", str(a.count),
                                       "--hedge", str(h), "--json"], what)
                    proposed = [x["design"] for x in answer["designs"]]
                except RuntimeError as err:
                    print(err, file=sys.stderr)
                    return 1
                except (KeyError, TypeError):
                    print(f"{what}: not robogan design's --json", file=sys.stderr)
                    return 1
                if any(d not in j for d in proposed):
                    print(f"{what}: an answer is not a design of the table", file=sys.stderr)
                    return 1
                after = [max([j[d] for d in proposed if fits(d, e)], default=fallback[e]) for e in EMERGENCIES]
                rows.append({"terrain_seed": s, "hedge": h, "designs": proposed,
                             "best_ratio": ratio(max(j[d] for d in proposed), optimum), "after_shortage_m": sum(after) / len(after)})
                progress.update(len(rows))
    summary = {"count": a.count, "terrains": len(seeds), "per_hedge": [], "per_terrain": rows}
    for h in hedges:
        mine = [r for r in rows if r["hedge"] == h]
        summary["per_hedge"].append({"hedge": h, "mean_best_ratio": sum(r["best_ratio"] for r in mine) / len(mine),
                                     "mean_after_shortage_m": sum(r["after_shortage_m"] for r in mine) / len(mine)})
    if a.json:
        print(json.dumps(summary))
        return 0
    print(f"{a.count} designs proposed on {len(seeds)} terrains with every module available; then one type limited to 0-3")
    for x in summary["per_hedge"]:
        print(f"--hedge {x['hedge']}: best over the optimum {x['mean_best_ratio']:.3f}, mean J after a shortage {x['mean_after_shortage_m']:.2f} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
