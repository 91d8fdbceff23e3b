#!/usr/bin/env bash
# robogan-kit without a bus: --log runs a --script on a virtual clock and writes candump -L
# frames; a script that is no file of commands is refused in one line, quoting it safely.
#   usage: kit_cli_test.sh ROBOGAN_KIT
set -u
K=${1:?usage: kit_cli_test.sh ROBOGAN_KIT}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
source "$(dirname "$0")/../cli/check_lib.sh"

check help 0 "" -- "$K" --help
printf 'sleep 300\nfail 1\nsleep 300\n' >"$dir/script"
check log-run 0 "" -- "$K" --iface vcan0 --kit leg:2,wheel:1 --script "$dir/script" --log "$dir/kit.log"
grep -qE '^\(1700000000\.[0-9]{6}\) vcan0 [0-9A-F]{3}#[0-9A-F]*$' "$dir/kit.log" && ok || bad "kit.log holds no candump -L frames: $(head -3 "$dir/kit.log")"
# --json: the same event log as one JSON object a line, same times and texts.
check log-run-json 0 "" -- "$K" --iface vcan0 --kit leg:2,wheel:1 --script "$dir/script" --log "$dir/kit-json.log" --json
python3 - "$dir/out" <<'PY' && ok || bad "--json event log: $(head -3 "$dir/out")"
import json, sys
events = [json.loads(line) for line in open(sys.argv[1])]
assert [e["event"] for e in events] == ["kit leg:2,wheel:1 on vcan0, nodes 1-3, period 100 ms", "sleep 300", "fail 1", "sleep 300"], events
assert [e["time_us"] for e in events] == [1700000000000000, 1700000000000000, 1700000000300000, 1700000000300000], events
PY
cmp -s "$dir/kit.log" "$dir/kit-json.log" && ok || bad "--json changed the frames written"
check script-is-a-directory 1 "$dir: read error" -- "$K" --iface vcan0 --kit leg:2 --script "$dir" --log "$dir/dir.log"
printf 'fa\033[2Jil 1\n' >"$dir/escape"
check script-escape-quoted 1 'unknown command "fa?[2Jil"' -- "$K" --iface vcan0 --kit leg:2 --script "$dir/escape" --log "$dir/esc.log"
! grep -q $'\033' "$dir/err" && ok || bad "an escape byte of the script reached stderr"
check script-missing 1 "$dir/none: cannot open" -- "$K" --iface vcan0 --kit leg:2 --script "$dir/none" --log "$dir/none.log"
# A script that is no text of lines (here endless NUL bytes) is refused at once; it used to fill memory.
check script-endless 1 "/dev/zero:1: line longer than 256 characters" -- timeout 20 "$K" --iface vcan0 --kit leg:2 --script /dev/zero --log "$dir/zero.log"
# A log larger than robogan reads back is refused before it fills memory, and none is written.
printf 'sleep 700000\n' >"$dir/long"
check log-too-large 1 "--log $dir/long.log: the log would pass 256 MiB" -- timeout 60 "$K" --iface vcan0 --kit leg:127 --period-ms 10 --script "$dir/long" --log "$dir/long.log"
[ ! -e "$dir/long.log" ] && ! ls "$dir" | grep -q 'long.log.tmp' && ok || bad "a refused log was written, or its temporary left"
# Interrupted while it writes (seconds for a long log), it leaves neither log nor temporary.
for sig in TERM INT; do
  (trap - INT; exec "$K" --iface vcan0 --kit leg:40,wheel:40,legwheel:40 --period-ms 10 --script "$dir/long" --log "$dir/stopped.log" 2>"$dir/stop.err") &
  pid=$!
  for _ in $(seq 100); do ls "$dir" | grep -q 'stopped.log.tmp' && break; sleep 0.05; done
  kill -"$sig" "$pid"; wait "$pid"; rc=$?
  [ "$rc" -eq 1 ] && grep -q "stopped.log: interrupted; no log written" "$dir/stop.err" && [ ! -e "$dir/stopped.log" ] &&
    ! ls "$dir" | grep -q 'stopped.log.tmp' && ok || bad "SIG$sig during --log: exit $rc, $(cat "$dir/stop.err"; ls "$dir")"
done
# A script that ends before the first frame makes no log (replay would refuse an empty one).
printf 'sleep 0\n' >"$dir/at-once"
check log-empty 1 "--log $dir/empty.log: the script ended before the first frame; no log written" -- "$K" --iface vcan0 --kit leg:2 --script "$dir/at-once" --log "$dir/empty.log"
[ ! -e "$dir/empty.log" ] && ok || bad "an empty log was written"
# A log that cannot be written is refused before the script runs, not after.
check log-no-dir 1 "$dir/no-dir/kit.log: cannot create temporary file" -- timeout 60 "$K" --iface vcan0 --kit leg:127 --period-ms 10 --script "$dir/long" --log "$dir/no-dir/kit.log"

echo "kit_cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
