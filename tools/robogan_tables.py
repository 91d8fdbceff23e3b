"""Reading what the tools share: seed lists ("1001-1020,2001") and exhaustive tables (J by design)."""


def seeds_of(text):
    out = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        out.extend(range(int(a), int(b or a) + 1))
    return out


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
