#!/usr/bin/env bash
# Regenerates the candump -L fixtures in tests/can/fixtures from a real vcan bus:
#   REAL_SOCKETCAN_KEEP=tests/can/fixtures tests/can/real_socketcan.sh build/release/qemu-cache \
#     tests/can/capture_fixtures.sh build/release/tools/robogan-kit
set -eu
K=${1:?usage: capture_fixtures.sh ROBOGAN_KIT}
: "${RG_KEEP:?RG_KEEP must name the output folder}" "${IFACE:?}"
capture() {  # NAME KIT SCRIPT
  printf '%b' "$3" >/tmp/script
  candump -L "$IFACE" >"$RG_KEEP/$1.log" &
  local c=$!
  sleep 0.3
  "$K" --iface "$IFACE" --kit "$2" --period-ms 100 --seed 3 --script /tmp/script >/dev/null
  sleep 0.1
  kill "$c"; wait "$c" 2>/dev/null || true
}
capture healthy "leg:4,wheel:2,legwheel:2" 'sleep 650\nquit\n'
capture faults "leg:4,wheel:2,legwheel:2" 'sleep 350\nfail 3 0x2310\nremove 6\nstop 7\nsleep 550\nquit\n'
capture recovered "leg:2,wheel:1" 'sleep 250\nfail 1\nsleep 250\nrecover 1\nrestart 2\nsleep 250\nquit\n'
capture duplicate "leg:4" 'sleep 250\nclone 2\nclone 4 wheel\nsleep 450\nquit\n'
