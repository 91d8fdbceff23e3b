#!/usr/bin/env bash
# check_urdf (Debian liburdfdom-tools) on the URDF of all 4096 designs, written by
# robogan-train urdf; tests/cli/robot_cli_test.sh checks a sample, tests/unit/urdf_test.cpp
# compares every design's masses and limits with the simulator's. About a minute on 2 idle cores.
set -euo pipefail
usage() { echo "usage: tools/check-urdf-all.sh [path/to/robogan-train]   (default: build/release/trainer/robogan-train)"; }
for a in "$@"; do case $a in -h|--help) usage; exit 0 ;; esac; done
case "${1:-}" in -*) echo "check-urdf-all: unknown option $1 (see --help)" >&2; exit 2 ;; esac
[ $# -le 1 ] || { echo "check-urdf-all: one argument at most, the robogan-train program (see --help)" >&2; exit 2; }
T=${1:-$(cd "$(dirname "$0")/.." && pwd)/build/release/trainer/robogan-train}
[ -x "$T" ] || { echo "check-urdf-all: $T: not built (cmake --build --preset release)" >&2; exit 1; }
command -v check_urdf >/dev/null || { echo "check-urdf-all: check_urdf not found: install liburdfdom-tools (tools/install-deps.sh)" >&2; exit 1; }
tmp=$(mktemp -d)
ticker=
trap '[ -z "$ticker" ] || kill "$ticker" 2>/dev/null; rm -rf "$tmp"' EXIT
letters=(n l w b)
start=$(date +%s)
: >"$tmp/done"
if [ -t 2 ]; then  # progress with an ETA on a terminal; nothing when piped
  while sleep 2; do
    n=$(wc -l <"$tmp/done"); spent=$(( $(date +%s) - start ))
    [ "$n" -gt 0 ] && printf '\rcheck-urdf-all: %d/4096 (%d%%), ETA %d s ' "$n" $(( n * 100 / 4096 )) $(( spent * (4096 - n) / n )) >&2
  done &
  ticker=$!
fi
# One design per index; two at a time (xargs -P 2). The first failure stops xargs (exit 255) and
# is told on stderr after the progress line is gone, with exit 1 (xargs' own "aborting" is not).
status=0
for ((i = 0; i < 4096; i++)); do
  d=""
  for ((p = 5; p >= 0; p--)); do d+=${letters[$(( (i >> (2 * p)) & 3 ))]}; done
  echo "$d"
done | xargs -P 2 -I{} sh -c '
  if ! "$0" urdf --design {} --out "$1/{}.urdf" >/dev/null 2>"$1/{}.txt"; then
    { echo "check-urdf-all: $0 urdf --design {} failed:"; head -5 "$1/{}.txt"; } >>"$1/failed"; exit 255
  fi
  if check_urdf "$1/{}.urdf" >"$1/{}.txt" 2>&1 && grep -q "Successfully Parsed XML" "$1/{}.txt"; then
    rm "$1/{}.urdf" "$1/{}.txt"; echo {} >>"$1/done"
  else
    { echo "check-urdf-all: check_urdf rejects {}:"; head -5 "$1/{}.txt"; } >>"$1/failed"; exit 255
  fi' "$T" "$tmp" 2>/dev/null || status=$?
[ -z "$ticker" ] || { kill "$ticker" 2>/dev/null; ticker=; printf '\r\033[K' >&2; }
if [ -s "$tmp/failed" ]; then cat "$tmp/failed" >&2; exit 1; fi
[ "$status" -eq 0 ] || { echo "check-urdf-all: xargs failed with status $status" >&2; exit 1; }
echo "check-urdf-all: check_urdf accepts all 4096 designs ($(( $(date +%s) - start )) s)"
