#!/usr/bin/env bash
# Regenerates the candump -L fixtures in tests/can/fixtures with robogan-kit's virtual clock
# (--log: the frames the kit would send, deterministic, no bus needed):
#   tests/can/capture_fixtures.sh build/release/tools/robogan-kit tests/can/fixtures
set -eu
K=${1:?usage: capture_fixtures.sh ROBOGAN_KIT OUT_DIR}
out=${2:?usage: capture_fixtures.sh ROBOGAN_KIT OUT_DIR}
mkdir -p "$out"
s=$(mktemp)
trap 'rm -f "$s"' EXIT
capture() {  # NAME KIT SCRIPT
  printf '%b' "$3" >"$s"
  "$K" --iface can0 --kit "$2" --period-ms 100 --seed 3 --script "$s" --log "$out/$1.log" >/dev/null
}
capture healthy "leg:4,wheel:2,legwheel:2" 'sleep 650\nquit\n'
capture faults "leg:4,wheel:2,legwheel:2" 'sleep 350\nfail 3 0x2310\nremove 6\nstop 7\nsleep 550\nquit\n'
capture recovered "leg:2,wheel:1" 'sleep 250\nfail 1\nsleep 250\nrecover 1\nrestart 2\nsleep 250\nquit\n'
capture duplicate "leg:4" 'sleep 250\nclone 2\nclone 4 wheel\nsleep 450\nquit\n'
capture eight-legs "leg:8,wheel:1" 'sleep 350\nquit\n'
