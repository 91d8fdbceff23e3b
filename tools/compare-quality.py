#!/usr/bin/env python3
"""Whether model B answers better than model A, or the difference is the terrains' luck.

Reads two `robogan-train quality --limits ... --json` files made on the same terrains with the
same queries (the same --terrain-seeds, --limits, --inventories and --seed), and for every
inventory kind, for all limited queries together and for every module available, prints the mean
of each model, B - A, and a bootstrap interval of B - A that resamples terrains, not queries: a
terrain's queries share its blocks and rise or fall together, so the terrain is what was drawn.
The same for the worst tenth of queries (from 40 queries up). A difference whose interval holds 0
is "within noise": on 20 terrains five heads trained alike with other seeds span 0.018 in the
best of the top 10 and 0.026 in the limited mean (models/default.md).

  tools/compare-quality.py A.json B.json [--resamples 10000] [--level 0.95] [--seed 1] [--json]
"""
import json
import random
import sys

from robogan_tables import Parser, quality_queries, quality_settings, worst_tenth

MIN_QUERIES_FOR_WORST_TENTH = 40


def keyed(queries):
    """Each query's ratio under (terrain, kind, limits, n-th such query)."""
    out, seen = {}, {}
    for q in queries:
        k = (q["terrain_seed"], q["kind"], q["limits"])
        seen[k] = seen.get(k, 0) + 1
        out[k + (seen[k],)] = q["model_ratio"]
    return out


def describe(key):
    terrain, kind, limits, _ = key
    return f"terrain {terrain}, {kind}" + (f" ({limits})" if limits else "")


def compare(pairs, resamples, level, rng):
    """pairs: {terrain: [(a, b), ...]}. Means, worst tenths, B - A and its bootstrap interval."""
    terrains = sorted(pairs)

    def stats(chosen):
        a = [x for t in chosen for x, _ in pairs[t]]
        b = [y for t in chosen for _, y in pairs[t]]
        return sum(a) / len(a), sum(b) / len(b), worst_tenth(a), worst_tenth(b)

    mean_a, mean_b, worst_a, worst_b = stats(terrains)
    diffs, worst_diffs = [], []
    for _ in range(resamples):
        s = stats([rng.choice(terrains) for _ in terrains])
        diffs.append(s[1] - s[0])
        worst_diffs.append(s[3] - s[2])

    def interval(values):
        values = sorted(values)
        lo = int((1 - level) / 2 * len(values))
        return values[lo], values[len(values) - 1 - lo]

    def verdict(low, high):
        return "B better" if low > 0 else "A better" if high < 0 else "within noise"

    queries = sum(len(v) for v in pairs.values())
    low, high = interval(diffs)
    # The worst tenth of a few queries is one or two of them: no interval is worth printing.
    worst = list(interval(worst_diffs)) if queries >= MIN_QUERIES_FOR_WORST_TENTH else None
    return {"terrains": len(terrains), "queries": queries,
            "a_mean": mean_a, "b_mean": mean_b, "diff": mean_b - mean_a, "interval": [low, high], "verdict": verdict(low, high),
            "a_worst_tenth": worst_a, "b_worst_tenth": worst_b, "worst_tenth_diff": worst_b - worst_a,
            "worst_tenth_interval": worst, "worst_tenth_verdict": verdict(*worst) if worst else "too few queries"}


def main():
    p = Parser(description=__doc__.split("\n\n")[0])
    p.add_argument("a", metavar="A.json", help="quality --limits --json of the first model")
    p.add_argument("b", metavar="B.json", help="the same queries answered by the second model")
    p.add_argument("--resamples", type=int, default=10000, help="bootstrap resamples of the terrains")
    p.add_argument("--level", type=float, default=0.95, help="coverage of the interval")
    p.add_argument("--seed", type=int, default=1, help="seed of the resampling")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    a = p.parse_args()
    if a.resamples < 100:
        p.error(f"--resamples {a.resamples}: must be at least 100")
    if not 0.5 <= a.level < 1:
        p.error(f"--level {a.level}: must be in [0.5, 1)")
    ratios = []
    for path in (a.a, a.b):
        try:
            ratios.append(keyed(quality_queries(path)))
        except (OSError, ValueError) as err:
            print(f"{path}: {err}", file=sys.stderr)
            return 1
    ra, rb = ratios
    sa, sb = quality_settings(a.a), quality_settings(a.b)
    for k in ("top", "seed"):
        if sa[k] != sb[k]:
            print(f"{a.b}: made with --{k} {sb[k]}, {a.a} with {sa[k]}: not the same queries", file=sys.stderr)
            return 1
    for one, other, path in ((ra, rb, a.b), (rb, ra, a.a)):
        missing = sorted(set(one) - set(other))
        if missing:
            print(f"{path}: has no query {describe(missing[0])} ({len(missing)} missing): not the same queries "
                  f"(same --terrain-seeds, --limits, --inventories and --seed?)", file=sys.stderr)
            return 1
    if not ra:
        print(f"{a.a}: no queries", file=sys.stderr)
        return 1
    groups = {}
    for key, x in ra.items():
        kind, limits = key[1], key[2]
        # Limited: a query with limits, as quality counts it (a limits file's "all" line has none).
        for g in (kind, "limited") if limits else (kind,):
            groups.setdefault(g, {}).setdefault(key[0], []).append((x, rb[key]))
    rng = random.Random(a.seed)
    order = ["all", "limited"] + sorted(g for g in groups if g not in ("all", "limited"))
    result = {g: compare(groups[g], a.resamples, a.level, rng) for g in order if g in groups}
    if a.json:
        print(json.dumps({"a": a.a, "b": a.b, "resamples": a.resamples, "level": a.level, "seed": a.seed, "groups": result}))
        return 0
    pct = f"{100 * a.level:g} %"
    print(f"best of each model's answers over the optimum; B - A with its {pct} interval over resampled terrains")
    print(f"{'queries':<22} {'terrains':>8}  {'A':>6} {'B':>6} {'B - A':>7}  {'interval':<17} verdict")
    kinds = [g for g in result if g not in ("all", "limited")]
    for g, r in result.items():
        if g in kinds and len(kinds) == 1 and "limited" in result and result["limited"]["queries"] == r["queries"]:
            continue  # the limited row already says it
        for label, m, n, d, iv, v in (
                (f"{g} ({r['queries']})", r["a_mean"], r["b_mean"], r["diff"], r["interval"], r["verdict"]),
                ("  worst tenth", r["a_worst_tenth"], r["b_worst_tenth"], r["worst_tenth_diff"], r["worst_tenth_interval"],
                 r["worst_tenth_verdict"])):
            shown = f"[{iv[0]:+.3f}, {iv[1]:+.3f}]" if iv else "-"
            print(f"{label:<22} {r['terrains']:>8}  {m:6.3f} {n:6.3f} {d:+7.3f}  {shown:<17} {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
