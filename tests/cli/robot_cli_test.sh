#!/usr/bin/env bash
# robogan-train urdf and render end to end: check_urdf (Debian liburdfdom-tools) accepts the
# URDF of a sample of designs (tools/check-urdf-all.sh does all 4096; tests/unit/urdf_test.cpp
# compares every design's numbers with the simulator's), render draws a PNG whose J is eval's,
# bad input gives one line and the right exit code, outputs are written atomically.
#   usage: robot_cli_test.sh path/to/robogan-train
set -u
T=${1:?usage: robot_cli_test.sh path/to/robogan-train}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
. "$(dirname "$0")/check_lib.sh"
command -v check_urdf >/dev/null || { echo "FAIL check_urdf not found: install Debian package liburdfdom-tools (tools/install-deps.sh)"; exit 1; }

check help-urdf 0 "" -- "$T" urdf --help
check help-render 0 "" -- "$T" render --help
check urdf-bad-design 2 '--design: design "lwq": expected 6 letters from n, l, w, b' -- "$T" urdf --design lwq --out "$dir/x.urdf"
check urdf-no-out 2 "--out" -- "$T" urdf --design lwblwb
check urdf-unwritable 1 "/nonexistent/dir/r.urdf" -- "$T" urdf --design lwblwb --out /nonexistent/dir/r.urdf
check render-bad-design 2 '--design: design "lwblwx": expected 6 letters' -- "$T" render --design lwblwx --terrain-seed 1 --out "$dir/x.png"
check render-no-terrain 2 "--terrain" -- "$T" render --design lwblwb --out "$dir/x.png"
check render-missing-terrain 1 "$dir/none.json" -- "$T" render --design lwblwb --terrain "$dir/none.json" --out "$dir/x.png"
check render-unwritable 1 "/nonexistent/dir/r.png" -- "$T" render --design lwblwb --terrain-seed 1 --duration 1 --out /nonexistent/dir/r.png
check render-bad-every 2 "--every" -- "$T" render --design lwblwb --terrain-seed 1 --every 0 --out "$dir/x.png"

# check_urdf accepts a spread of designs: the four uniform ones, the empty one, every 199th index
# (urdf_tests parses all 4096 with the same parser).
letters=(n l w b)
designs=(nnnnnn llllll wwwwww bbbbbb lwblwb)
for ((i = 5; i < 4096; i += 199)); do
  d=""
  for ((p = 5; p >= 0; p--)); do d+=${letters[$(( (i >> (2 * p)) & 3 ))]}; done
  designs+=("$d")
done
checked=0
for d in "${designs[@]}"; do
  "$T" urdf --design "$d" --out "$dir/$d.urdf" --json >"$dir/u.json" 2>"$dir/err" || { bad "urdf $d: $(cat "$dir/err")"; continue; }
  if ! check_urdf "$dir/$d.urdf" >"$dir/check.txt" 2>&1 || ! grep -q "Successfully Parsed XML" "$dir/check.txt"; then
    bad "check_urdf rejects $d: $(head -5 "$dir/check.txt")"; continue
  fi
  # chassis + 4 links per leg (J1 output, upper, lower) and leg-wheel (and its wheel), 1 per wheel
  n=$(( 1 + 3 * $(tr -cd l <<<"$d" | wc -c) + 4 * $(tr -cd b <<<"$d" | wc -c) + $(tr -cd w <<<"$d" | wc -c) ))
  links=$(sed -n 's/.*"links":\([0-9]*\).*/\1/p' "$dir/u.json") joints=$(sed -n 's/.*"joints":\([0-9]*\).*/\1/p' "$dir/u.json")
  [ "$links" = "$n" ] && [ "$joints" = $((n - 1)) ] && checked=$((checked+1)) || bad "urdf $d: $(cat "$dir/u.json"), want $n links"
done
[ "$checked" -eq "${#designs[@]}" ] && ok || bad "check_urdf accepted $checked of ${#designs[@]} designs"
"$T" urdf --design llllll --out "$dir/l.urdf" --json >"$dir/l.json" &&
  python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert abs(j["mass_kg"] - 17.374) < 1e-3, j' "$dir/l.json" &&
  ok || bad "llllll weighs 17.374 kg (README)"

# render: a PNG, the J of eval with the same options, from a seed and from a file alike.
"$T" terrain --seed 3 --out "$dir/t3.json" >/dev/null
for d in lwblwb wwwbbw; do
  check "render-$d" 0 "" -- "$T" render --design "$d" --terrain-seed 3 --duration 4 --every 1 --out "$dir/$d.png" --json
  cp "$dir/out" "$dir/render.json"
  check "render-file-$d" 0 "" -- "$T" render --design "$d" --terrain "$dir/t3.json" --duration 4 --every 1 --out "$dir/$d-file.png" --json
  cp "$dir/out" "$dir/render-file.json"
  "$T" eval --design "$d" --terrain-seed 3 --duration 4 --json >"$dir/eval.json"
  python3 - "$dir/render.json" "$dir/render-file.json" "$dir/eval.json" "$dir/$d.png" "$dir/$d-file.png" <<'PY' && ok || bad "render $d"
import json, sys
r, f, e = (json.load(open(p)) for p in sys.argv[1:4])
assert r["distance_m"] == e["distance_m"] and r["stop"] == e["stop"], (r, e)
assert f["distance_m"] == r["distance_m"], (f, r)
assert r["snapshots"] >= 4, r  # t = 0, every second, the end
png = open(sys.argv[4], "rb").read()
assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 10000 and len(png) == r["bytes"], len(png)
w, h = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
assert w >= 800 and h >= 500, (w, h)
PY
done
[ -z "$(ls "$dir" | grep '\.tmp\.')" ] && ok || bad "temporary file left behind: $(ls "$dir")"
echo "robot cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
