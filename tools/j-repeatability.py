#!/usr/bin/env python3
"""How far J repeats on a terrain: its best designs measured again from other starts.

J of 2 episodes is the mirror pair on the centre line; J of 4 is the mirror pairs started 5 cm to
either side, without the centre; J of 8 adds the pairs 10 cm aside (`--episodes`, README). So for
each terrain the exhaustive table's --top best designs run again from other starts: J_other is
`eval --episodes 4` for E = 2 (J_E from the table), and 2 J_8 - J_4 (the 10-cm pairs) for E = 4.
Either way J_other is a 4-episode J from starts J_E never used: a second measurement of the same
physics. Per terrain it prints J_other of J_E's best design over its J_E,
and the best of 10 designs picked by J_other (an oracle that knows the physics but not the
start's luck), scored by J_E, over J_E's best. Both only look among the table's top designs, so
they are optimistic. Usage:

  tools/j-repeatability.py --robogan-train build/release/trainer/robogan-train \\
      --ground-truth gt --terrain-seeds 1001-1020 [--episodes 2|4] [--top 200] [--jobs 2] [--json]
"""
import concurrent.futures
import json
import os
import sys

from robogan_tables import Parser, Progress, executable, ratio, run_json, same_j, seeds_of, table


def main():
    p = Parser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robogan-train", required=True, help="the robogan-train binary")
    p.add_argument("--ground-truth", required=True, help="directory of exhaustive-seed<N>-e2.csv tables")
    p.add_argument("--terrain-seeds", required=True, help="e.g. 1001-1020")
    p.add_argument("--episodes", type=int, choices=(2, 4), default=2, help="the J whose repeatability is measured")
    p.add_argument("--top", type=int, default=200, help="table designs re-measured per terrain")
    p.add_argument("--jobs", type=int, default=2, help="evaluations run at once")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    a = p.parse_args()
    try:
        seeds = seeds_of(a.terrain_seeds)
    except ValueError:
        print(f"--terrain-seeds {a.terrain_seeds}: not a list of seeds or ranges", file=sys.stderr)
        return 2
    bad = executable(a.robogan_train, "--robogan-train")
    if bad:
        print(bad, file=sys.stderr)
        return 2
    if a.jobs < 1:
        print(f"--jobs {a.jobs}: must be at least 1", file=sys.stderr)
        return 2
    if not 10 <= a.top <= 4096:
        print(f"--top {a.top}: must be 10-4096 (the designs of a table)", file=sys.stderr)
        return 2
    paths = {s: os.path.join(a.ground_truth, f"exhaustive-seed{s}-e2.csv") for s in seeds}
    tables = {}
    for s, path in paths.items():
        try:
            tables[s] = table(path)
        except (OSError, ValueError) as err:
            print(f"table {path}: {err}", file=sys.stderr)
            return 1
    differ = same_j((paths[s], tables[s]) for s in seeds)
    if differ:
        print(differ, file=sys.stderr)
        return 1

    def measure(job):
        s, design, episodes = job
        what = f"eval {design} on {s}"
        out = run_json([a.robogan_train, "eval", "--design", design, "--terrain-seed", str(s), "--episodes", str(episodes), "--json"], what)
        if not isinstance(out, dict) or not isinstance(out.get("distance_m"), (int, float)):
            raise RuntimeError(f"{what}: not robogan-train eval's --json")
        return s, design, episodes, out["distance_m"]

    e = a.episodes
    candidates = {s: sorted(tables[s], key=lambda d: -tables[s][d])[: a.top] for s in seeds}
    jobs = [(s, d, n) for s in seeds for d in candidates[s] for n in ((4,) if e == 2 else (4, 8))]
    measured = {}
    try:
        with Progress("j-repeatability", len(jobs)) as progress, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            for s, design, n, value in pool.map(measure, jobs):
                measured[(s, design, n)] = value
                progress.update(len(measured))
    except RuntimeError as err:
        print(err, file=sys.stderr)
        return 1
    rows = []
    for s in seeds:
        j = {d: tables[s][d] if e == 2 else measured[(s, d, e)] for d in candidates[s]}
        other = {d: measured[(s, d, 4)] if e == 2 else 2 * measured[(s, d, 8)] - j[d] for d in candidates[s]}
        best = max(j, key=j.get)
        picked = sorted(other, key=lambda d: -other[d])[:10]
        rows.append({"terrain_seed": s, "optimum_design": best, "optimum_m": j[best],
                     "optimum_shifted_m": other[best], "oracle_best_of_10_ratio": ratio(max(j[d] for d in picked), j[best])})
    summary = {"terrains": len(rows), "top": a.top, "episodes": e,
               "mean_oracle_best_of_10_ratio": sum(r["oracle_best_of_10_ratio"] for r in rows) / len(rows),
               "mean_optimum_shifted_ratio": sum(ratio(r["optimum_shifted_m"], r["optimum_m"]) for r in rows) / len(rows),
               "per_terrain": rows}
    if a.json:
        print(json.dumps(summary))
        return 0
    for r in rows:
        print(f"{r['terrain_seed']}: optimum {r['optimum_design']} {r['optimum_m']:.2f} m, from the shifted starts "
              f"{r['optimum_shifted_m']:.2f} m; oracle best of 10 {r['oracle_best_of_10_ratio']:.3f}")
    print(f"J of {e} episodes, mean over {len(rows)} terrains: the optimum from the shifted starts {summary['mean_optimum_shifted_ratio']:.3f} "
          f"of its J; oracle best of 10 {summary['mean_oracle_best_of_10_ratio']:.3f} of the optimum")
    return 0


if __name__ == "__main__":
    sys.exit(main())
