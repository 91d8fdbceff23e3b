#!/usr/bin/env bash
# Learning works: after the quick preset, the generator's designs travel clearly further on
# fixed unseen terrains than the untrained generator's and than random designs.
set -eu
T=${1:?usage: learning_test.sh path/to/robogan-train}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$T" train --preset quick --run-dir "$dir/run" --json >"$dir/train.json"
"$T" quality --run-dir "$dir/run" --terrain-seeds 1001-1005 --sampled 32 --json >"$dir/quality.json"
python3 - "$dir/quality.json" <<'PY'
import json, sys
q = json.load(open(sys.argv[1]))
trained, untrained, rnd = q["mean_j_trained_m"], q["mean_j_untrained_m"], q["mean_j_random_m"]
print(f"mean J on 5 unseen terrains: trained {trained:.3f} m, untrained {untrained:.3f} m, random {rnd:.3f} m")
margin = 0.5  # metres in the quick preset's 5 s episodes
ok = trained >= untrained + margin and trained >= rnd + margin
sys.exit(0 if ok else 1)
PY
