"""Reading what the tools share: seed lists ("1001-1020,2001") and exhaustive tables (J by design)."""
import os
import shutil

# Module types as robogan's --max names them, and their letters in a design.
LETTER = {"leg": "l", "wheel": "w", "legwheel": "b"}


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
    return out


def executable(path, what):
    """None when path is a program that can run, else the one-line complaint."""
    if os.sep not in path and shutil.which(path):
        return None
    return None if os.path.isfile(path) and os.access(path, os.X_OK) else f"{what} {path}: not an executable program"


def table(path, complete=False):
    """J (m) by design of an exhaustive table `robogan-train exhaustive` wrote; complete: all 4096 or ValueError."""
    j = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("rank"):
                continue
            _, design, value = line.split(",")[:3]
            j[design] = float(value)
    if complete and len(j) != 4096:
        raise ValueError(f"{len(j)} designs, not 4096")
    return j
