"""What the tools share: seed lists ("1001-1020,2001"), exhaustive tables (J by design), the
one-line usage errors and the progress line of robogan's own commands."""
import argparse
import json
import math
import os
import re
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
    if os.sep not in path:  # run as a command: looked up on PATH only, never in this directory
        return None if shutil.which(path) else f"{what} {path}: no such program on PATH (./{path} for one here)"
    return None if os.path.isfile(path) and os.access(path, os.X_OK) else f"{what} {path}: not an executable program"


# A table's stop reasons, as robogan-train writes them (sim::stop_reason_name); a failed worker's
# row holds no J.
STOPS = {"time_up", "flipped", "off_course", "stuck", "exploded", "worker_failed"}
MAX_PLAUSIBLE_J_M = 1000.0  # sim::kMaxPlausibleJ_m: beyond it a row is damage, not a distance
IDENTITY_PREFIX = "# j: "


class Table(dict):
    """J (m) by design, and .identity: the J it holds, from the table's "# j: ..." line."""
    identity = ""


def table(path):
    """An exhaustive table `robogan-train exhaustive` wrote, all 4096 designs; ValueError naming
    the line on a damaged one, as robogan-train refuses it, and on one of no recorded J (which
    robogan-train recomputes rather than reads)."""
    j = Table()
    with open(path, newline="") as f:
        text = f.read()
    if text and not text.endswith("\n"):
        raise ValueError("its last line has no end (cut short)")
    lines = text.replace("\r", "").split("\n")
    if not lines[0].startswith(IDENTITY_PREFIX):
        raise ValueError('no "# j: ..." first line: a table of an unrecorded J (robogan-train recomputes it)')
    j.identity = lines[0][len(IDENTITY_PREFIX):]
    for number, line in enumerate(lines[1:], 2):
        if not line or line.startswith("rank"):
            continue
        fields = line.split(",")
        if len(fields) != 5:
            raise ValueError(f"line {number}: not rank,design,distance_m,stop,sim_time_s")
        _, design, value, stop, sim_time = fields
        if len(design) != 6 or not set(design) <= DESIGN_LETTERS:
            raise ValueError(f"line {number}: {design[:20]!r} is not a design")
        x, t = number_of(value), number_of(sim_time)
        if not (math.isfinite(x) and abs(x) <= MAX_PLAUSIBLE_J_M):
            raise ValueError(f"line {number}: {value[:20]!r} is not a J in metres")
        if stop not in STOPS:
            raise ValueError(f"line {number}: stop {stop[:20]!r} is not a stop reason")
        if stop == "worker_failed":
            raise ValueError(f"line {number}: design {design} holds no J (its worker failed)")
        if not (math.isfinite(t) and t >= 0):
            raise ValueError(f"line {number}: sim_time_s {sim_time[:20]!r} is not a time in seconds")
        if design in j:
            raise ValueError(f"line {number}: {design} appears twice")
        j[design] = x
    if not j:
        raise ValueError("no designs in it")
    if len(j) != 4096:
        raise ValueError(f"{len(j)} designs, not 4096")
    return j


def number_of(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def same_j(tables, episodes_apart=False):
    """None when every table holds one J, else the complaint naming two that differ; with
    episodes_apart, J of another episode count (the tables of --episodes 4) counts as the same."""
    def key(t):
        return re.sub(r"\b\d+ episodes\b", "N episodes", t.identity) if episodes_apart else t.identity
    first = None
    for name, t in tables:
        if first is None:
            first = (name, t)
        elif key(t) != key(first[1]):
            return f'{name} holds J of "{t.identity}", {first[0]} of "{first[1].identity}": tables of one J only'
    return None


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
