"""What the tools share: seed lists ("1001-1020,2001"), exhaustive tables (J by design), the
one-line usage errors and the progress line of robogan's own commands."""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

# Module types as robogan's --max names them, and their letters in a design.
LETTER = {"leg": "l", "wheel": "w", "legwheel": "b"}
DESIGN_LETTERS = set("nlwb")


class Parser(argparse.ArgumentParser):
    """argparse with robogan's usage errors: one line naming the problem, exit 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: {message} (see --help)\n")
        sys.exit(2)


def seeds_of(text):
    """Seeds of "1001-1020,7" as robogan-train reads them; ValueError on anything else."""
    out = []
    for part in text.split(","):
        a, dash, b = part.partition("-")
        if not a.isdigit() or (dash and not b.isdigit()):
            raise ValueError(f'"{part}" is not a seed or a range A-B')
        lo, hi = int(a), int(b) if dash else int(a)
        if hi < lo:
            raise ValueError(f'"{part}" runs backwards')
        out.extend(range(lo, hi + 1))
    if len(set(out)) != len(out):
        raise ValueError("a seed appears twice")
    return out


def executable(path, what):
    """None when path is a program that can run, else the one-line complaint."""
    if os.sep not in path and shutil.which(path):
        return None
    return None if os.path.isfile(path) and os.access(path, os.X_OK) else f"{what} {path}: not an executable program"


def table(path, complete=False):
    """J (m) by design of an exhaustive table `robogan-train exhaustive` wrote; ValueError naming
    the row on a damaged one (as robogan-train refuses it); complete: all 4096 designs."""
    j = {}
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\r\n")
            if not line or line.startswith("#") or line.startswith("rank"):
                continue
            fields = line.split(",")
            if len(fields) < 3:
                raise ValueError(f"line {number}: not rank,design,J")
            design, value = fields[1], fields[2]
            if len(design) != 6 or not set(design) <= DESIGN_LETTERS:
                raise ValueError(f"line {number}: {design[:20]!r} is not a design")
            try:
                x = float(value)
            except ValueError:
                x = math.nan
            if not math.isfinite(x):
                raise ValueError(f"line {number}: {value[:20]!r} is not a J in metres")
            if design in j:
                raise ValueError(f"line {number}: {design} appears twice")
            j[design] = x
    if not j:
        raise ValueError("no designs in it")
    if complete and len(j) != 4096:
        raise ValueError(f"{len(j)} designs, not 4096")
    return j


def ratio(value, optimum):
    """value over the optimum, as robogan-train's quality scores it (1 where nothing moves)."""
    return value / optimum if optimum > 0 else 1.0


def worst_tenth(values):
    """Mean of the worst 10 % of values (at least one), as quality's worst_tenth_mean."""
    values = sorted(values)
    n = max(1, (len(values) + 9) // 10)  # a tenth rounded up, as quality counts it
    return sum(values[:n]) / n


def quality_queries(path):
    """The queries of a `robogan-train quality --limits ... --json` file: a list of dicts with
    terrain_seed, kind, limits and a finite model_ratio; ValueError saying what is wrong."""
    try:
        with open(path) as f:
            queries = json.load(f)["queries"]
    except (KeyError, TypeError) as err:
        raise ValueError(f"not a quality --json file (no {err})") from None
    except json.JSONDecodeError as err:
        raise ValueError(f"not a quality --json file ({err})") from None
    if not isinstance(queries, list) or not all(
            isinstance(q, dict) and isinstance(q.get("terrain_seed"), int) and isinstance(q.get("limits"), str)
            and isinstance(q.get("model_ratio"), (int, float)) and math.isfinite(q["model_ratio"])
            and isinstance(q.get("kind"), str)
            for q in queries):
        raise ValueError('not a quality --json file ("queries" must be a list of {terrain_seed, kind, limits, '
                         'model_ratio (a finite number)})')
    return queries


def quality_settings(path):
    """The top and seed a `quality --limits ... --json` file was made with (None where absent)."""
    with open(path) as f:
        q = json.load(f)
    return {k: q.get(k) for k in ("top", "seed")} if isinstance(q, dict) else {"top": None, "seed": None}


def run_json(argv, what):
    """stdout of a robogan command as JSON; RuntimeError with one line on failure."""
    r = subprocess.run(argv, capture_output=True, text=True)
    if r.returncode != 0:
        err = r.stderr.strip().splitlines()
        raise RuntimeError(f"{what}: {err[-1] if err else f'exit {r.returncode}'}")
    try:
        return json.loads(r.stdout)
    except ValueError:
        raise RuntimeError(f"{what}: {os.path.basename(argv[0])} printed no JSON (is it the right program?)") from None


class Progress:
    """done/total with an ETA on stderr while it is a terminal; nothing when piped. A context
    manager: the line is cleared however the block is left."""

    def __init__(self, what, total):
        self.what, self.total, self.start = what, total, time.monotonic()
        self.on = sys.stderr.isatty() and total > 0

    def __enter__(self):
        return self

    def __exit__(self, *_):
        self.end()

    def update(self, done):
        if not self.on:
            return
        spent = time.monotonic() - self.start
        eta = spent / done * (self.total - done) if done else 0
        sys.stderr.write(f"\r{self.what}: {done}/{self.total} ({100 * done // self.total}%), ETA {eta:.0f} s ")
        sys.stderr.flush()

    def end(self):
        if self.on:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()
