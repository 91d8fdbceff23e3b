#!/usr/bin/env python3
"""What ranking by a second, independent measurement of J reaches, beside the model's answers.

Reads a `robogan-train quality --limits FILE|random --json` file (the model's queries: terrain, limits, the model's
ratio), the exhaustive tables of the one J (2 episodes, `exhaustive-seed<N>-e2.csv`) and, for
the same terrains, tables of the 4-episode J (`exhaustive --episodes 4 --out
exhaustive-seed<N>-e4.csv`: the mirror pairs started 5 cm to either side, which share no episode
with the one J). For every query it ranks all designs within the query's limits by the second
measurement and scores the best of its top K against the one J's table, as `quality` scores the
model: an oracle that knows the physics but not each start's luck, and so what any answer can
reach against the table. Only terrains with both tables are counted. With --near M it also counts
the designs within M metres of the table's optimum within the limits: among the oracle's top K,
among the model's first K (the designs in the quality file) and among all, and how many queries hold at
least half of min(K, all) of them (the near-optimal goal of issue 18).

  tools/ranking-ceiling.py --quality q.json --ground-truth gt --independent gt4 [--top 5] [--near 0.5] [--json]
"""
import json
import os
import sys

from robogan_tables import LETTER, Parser, quality_queries, quality_settings, ratio, same_j, table, worst_tenth


def limits_of(text):
    out = {}
    for item in filter(None, text.split(",")):
        name, _, count = item.partition("=")
        if name not in LETTER or not count.isdigit():
            raise ValueError(f'limits "{text}": "{item}" is not TYPE=COUNT')
        out[name] = int(count)
    return out


def feasible(design, limits):
    return all(design.count(LETTER[t]) <= n for t, n in limits.items())


def summarise(rows, top, near):
    """Means and worst tenths of the model's and the oracle's ratios over rows (and, with near, the
    near-optimal counts)."""
    def mean(key):
        return sum(r[key] for r in rows) / len(rows)
    out = {"queries": len(rows), "model_mean": mean("model_ratio"), "model_worst_tenth": worst_tenth([r["model_ratio"] for r in rows]),
           "oracle_mean": mean("oracle_ratio"), "oracle_worst_tenth": worst_tenth([r["oracle_ratio"] for r in rows])}
    if near is not None:
        def half_held(key):
            return sum(1 for r in rows if r[key] >= min(top, r["all_near"]) / 2) / len(rows)
        out.update(near_m=near, oracle_near_mean=mean("oracle_near"), model_near_mean=mean("model_near"),
                   all_near_mean=mean("all_near"), oracle_half_held=half_held("oracle_near"), model_half_held=half_held("model_near"))
    return out


def main():
    p = Parser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quality", required=True, help="robogan-train quality --limits ... --json output (its queries)")
    p.add_argument("--ground-truth", required=True, help="directory of exhaustive-seed<N>-e2.csv tables (the one J)")
    p.add_argument("--independent", required=True, help="directory of exhaustive-seed<N>-e4.csv tables (starts 5 cm aside)")
    p.add_argument("--top", type=int, default=5, help="designs the oracle proposes per query (quality's --top)")
    p.add_argument("--near", type=float, help="also count designs within this many metres of the optimum")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    a = p.parse_args()
    if a.top < 1:
        print(f"--top {a.top}: must be at least 1", file=sys.stderr)
        return 2
    if a.near is not None and not a.near >= 0:
        print(f"--near {a.near}: must be a distance of at least 0 m", file=sys.stderr)
        return 2
    try:
        queries = quality_queries(a.quality)
        made_with = quality_settings(a.quality)["top"]
    except (OSError, ValueError) as err:
        print(f"--quality {a.quality}: {err}", file=sys.stderr)
        return 1
    if made_with is not None and made_with != a.top:
        # The model's best of its top N against the oracle's best of another N is no comparison.
        print(f"--top {a.top}: {a.quality} was made with --top {made_with}", file=sys.stderr)
        return 2
    tables, rows, one_j = {}, [], None
    for q in queries:
        s = q["terrain_seed"]
        if s not in tables:
            second = os.path.join(a.independent, f"exhaustive-seed{s}-e4.csv")
            if not os.path.exists(second):
                tables[s] = None
                continue
            first = os.path.join(a.ground_truth, f"exhaustive-seed{s}-e2.csv")
            try:
                tables[s] = (table(first), table(second))
            except (OSError, ValueError) as err:
                print(f"terrain {s}: {err}", file=sys.stderr)
                return 1
            # One J throughout, and the second measurement of that J (its other starts) only.
            one_j = one_j or (first, tables[s][0])
            differ = same_j([one_j, (first, tables[s][0])]) or same_j([(first, tables[s][0]), (second, tables[s][1])], episodes_apart=True)
            if differ:
                print(f"terrain {s}: {differ}", file=sys.stderr)
                return 1
        if tables[s] is None:
            continue
        j, j_second = tables[s]
        try:
            limits = limits_of(q["limits"])
        except ValueError as err:
            print(f"--quality {a.quality}: {err}", file=sys.stderr)
            return 1
        within = [d for d in j if feasible(d, limits)]
        optimum = max(j[d] for d in within)
        scored = q.get("constrained_optimum_m")
        if isinstance(scored, (int, float)) and abs(scored - max(0.0, optimum)) > 1e-6:
            print(f"--quality {a.quality}: terrain {s}: scored against an optimum of {scored:.3f} m, the table's is "
                  f"{optimum:.3f} m: made with other tables", file=sys.stderr)
            return 1
        picks = sorted(within, key=lambda d: -j_second[d])[: a.top]
        oracle = ratio(max(j[d] for d in picks), optimum)
        row = {"terrain_seed": s, "kind": q["kind"], "limits": q["limits"], "model_ratio": q["model_ratio"],
               "oracle_ratio": oracle}
        if a.near is not None:
            def near(designs):
                return sum(1 for d in designs if j[d] >= optimum - a.near)
            mine = [x.get("design") for x in q.get("designs", []) if isinstance(x, dict)][: a.top]
            if any(d not in j for d in mine):
                print(f"--quality {a.quality}: terrain {s}: a design of the model is not a design name", file=sys.stderr)
                return 1
            row.update(oracle_near=near(picks), model_near=near(mine), all_near=near(within))
        rows.append(row)
    if not rows:
        print(f"--independent {a.independent}: no exhaustive-seed<N>-e4.csv for the terrains of {a.quality}", file=sys.stderr)
        return 1
    seeds = sorted({r["terrain_seed"] for r in rows})
    # As quality counts them: the queries with every module available apart from the limited ones.
    groups = {}
    for name, members in (("all", [r for r in rows if not r["limits"]]), ("limited", [r for r in rows if r["limits"]])):
        if members:
            groups[name] = summarise(members, a.top, a.near)
    if a.json:
        print(json.dumps({"terrains": seeds, "queries": len(rows), "top": a.top, "groups": groups, "rows": rows}))
        return 0
    print(f"terrain  queries  model   oracle   (best of the top {a.top} over the table's optimum within the limits)")
    for s in seeds:
        mine = [r for r in rows if r["terrain_seed"] == s]
        print(f"{s:7d}  {len(mine):7d}  {sum(r['model_ratio'] for r in mine) / len(mine):.3f}   "
              f"{sum(r['oracle_ratio'] for r in mine) / len(mine):.3f}")
    for name, g in groups.items():
        print(f"{name:<8} {g['queries']:7d}  {g['model_mean']:.3f}   {g['oracle_mean']:.3f}   "
              f"(worst tenth: model {g['model_worst_tenth']:.3f}, oracle {g['oracle_worst_tenth']:.3f})")
        if a.near is not None:
            print(f"  within {a.near:g} m of the optimum, per query: model {g['model_near_mean']:.2f}, oracle "
                  f"{g['oracle_near_mean']:.2f} of its top {a.top}, all {g['all_near_mean']:.2f}; queries with at "
                  f"least half of min({a.top}, all): model {g['model_half_held']:.2f}, oracle {g['oracle_half_held']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
