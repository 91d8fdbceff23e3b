#!/usr/bin/env bash
# robogan inventory --replay and robogan design --inventory-log on the committed candump -L
# fixtures (written by robogan-kit --log, capture_fixtures.sh), usage errors
# and their exit codes; runs on any machine, with or without CAN in the kernel.
#   usage: inventory_cli_test.sh ROBOGAN FIXTURES_DIR MAKE_TEST_MODEL
set -u
R=${1:?usage: inventory_cli_test.sh ROBOGAN FIXTURES_DIR MAKE_TEST_MODEL}
F=${2:?usage: inventory_cli_test.sh ROBOGAN FIXTURES_DIR MAKE_TEST_MODEL}
MAKE=${3:?usage: inventory_cli_test.sh ROBOGAN FIXTURES_DIR MAKE_TEST_MODEL}
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
pass=0 fail=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $1: $2"; fail=$((fail+1)); }
check() {  # check NAME EXPECTED_RC STDERR_SUBSTRING -- command...
  local name=$1 want=$2 needle=$3; shift 4
  "$@" >"$d/out" 2>"$d/err"; local rc=$?
  if [ "$rc" -ne "$want" ]; then bad "$name" "exit $rc, want $want: $(head -c 300 "$d/err")"; return 1; fi
  if [ -n "$needle" ] && ! grep -qF -- "$needle" "$d/err"; then bad "$name" "stderr lacks '$needle': $(head -c 300 "$d/err")"; return 1; fi
  if [ "$want" -ne 0 ] && [ "$(wc -l <"$d/err")" -ne 1 ]; then bad "$name" "error is not one line: $(cat "$d/err")"; return 1; fi
  ok
}
out_has() {  # NAME FIXED_STRING
  grep -qF -- "$2" "$d/out" && ok || bad "$1" "output lacks '$2': $(head -c 600 "$d/out")"
}
for f in healthy faults recovered duplicate eight-legs; do
  [ -s "$F/$f.log" ] || { echo "FAIL fixture $F/$f.log missing (regenerate with tests/can/capture_fixtures.sh)"; exit 1; }
done

check help 0 "" -- "$R" inventory --help && out_has help-replay "--replay"
check no-source 2 "inventory: give one of --iface IFACE or --replay FILE" -- "$R" inventory
check both-sources 2 "inventory: give one of --iface IFACE or --replay FILE" -- "$R" inventory --iface can0 --replay "$F/healthy.log"
check replay-watch 2 "inventory: --watch and --report need --iface" -- "$R" inventory --replay "$F/healthy.log" --watch
check json-and-limits 2 "--json excludes --limits" -- "$R" inventory --replay "$F/healthy.log" --json --limits
# Options that belong to another are refused without it, not ignored.
check duration-without-watch 2 "--duration-ms requires --watch" -- "$R" inventory --iface can0 --duration-ms 500
check listen-with-watch 2 "excludes" -- "$R" inventory --iface can0 --watch --listen-ms 500
check period-without-report 2 "--report-period-ms requires --report" -- "$R" inventory --iface can0 --report-period-ms 500
check bad-timeout 2 "--timeout-periods" -- "$R" inventory --replay "$F/healthy.log" --timeout-periods 0
check missing-log 1 "$d/none.log: cannot open" -- "$R" inventory --replay "$d/none.log"
{ head -3 "$F/healthy.log"; echo "(1700000000.5) can0 7O1#00"; } >"$d/garbage.log"
check garbage-log 1 "$d/garbage.log:4: not a candump -L line" -- "$R" inventory --replay "$d/garbage.log"
# A log without a frame is no bus: limits of zero from it designed an empty robot, exit 0.
printf '\n\n' >"$d/empty.log"
check empty-log 1 "$d/empty.log: no CAN frames in it" -- "$R" inventory --replay "$d/empty.log"
# A `candump -L any` log of two buses (two robots' node ids) is refused, not merged.
{ cat "$F/healthy.log"; sed -n 1p "$F/healthy.log" | sed 's/ can0 / can1 /'; } >"$d/two-buses.log"
check two-buses 1 "$d/two-buses.log:$(($(wc -l <"$F/healthy.log") + 1)): frames of can1 after can0: a log of one bus is needed" -- "$R" inventory --replay "$d/two-buses.log"
check two-buses-design 1 "frames of can1 after can0" -- "$R" design --terrain-seed 1001 --inventory-log "$d/two-buses.log"
check replay-listen 2 "--replay excludes --listen-ms" -- "$R" inventory --replay "$F/healthy.log" --listen-ms 5
check missing-iface 1 "can9: no such CAN interface" -- "$R" inventory --iface can9

check healthy 0 "" -- "$R" inventory --replay "$F/healthy.log" --limits && out_has healthy-limits "leg=4,wheel=2,legwheel=2"
check healthy-table 0 "" -- "$R" inventory --replay "$F/healthy.log"
[ "$(grep -c ' available$' "$d/out")" -eq 8 ] && ok || bad healthy-eight "not 8 available rows: $(cat "$d/out")"
check faults 0 "" -- "$R" inventory --replay "$F/faults.log"
out_has faults-emcy "excluded: fault: emergency 0x2310"
out_has faults-removed "excluded: timed out: silent"
out_has faults-stopped "excluded: not operational: stopped"
out_has faults-counts "available: leg 3, wheel 1, legwheel 1"
check recovered 0 "" -- "$R" inventory --replay "$F/recovered.log" --limits && out_has recovered-limits "leg=2,wheel=1,legwheel=0"
check duplicate 0 "" -- "$R" inventory --replay "$F/duplicate.log"
out_has duplicate-node "excluded: duplicate node id"
out_has duplicate-conflict "excluded: conflicting types: leg and wheel"
out_has duplicate-counts "available: leg 2, wheel 0, legwheel 0"
# A leg silent past its timeout (3 x 1 s) replaced by a wheel whose first frame is an emergency
# (an error reset before its boot-up): a replacement (PROTOCOL.md), not conflicting types.
cat >"$d/replaced.log" <<'LOG'
(1700000000.000000) can0 705#05010001E80301AA
(1700000001.000000) can0 705#05010002E8030110
(1700000002.000000) can0 705#05010003E803018D
(1700000010.000000) can0 085#0000000200000047
(1700000010.001000) can0 705#00020000E80301C9
(1700000011.001000) can0 705#05020001E8030160
(1700000012.001000) can0 705#05020002E80301DA
(1700000013.001000) can0 705#05020003E8030147
LOG
check replaced-by-emergency 0 "" -- "$R" inventory --replay "$d/replaced.log" --json
out_has replaced-available '"available":{"leg":0,"legwheel":0,"wheel":1}'
out_has replaced-no-conflict '"type_conflicts":0'
# Emergencies of two types on one id before any heartbeat: a conflict held (no period is known:
# for the protocol's slowest, 10 s), not for 0 ms.
cat >"$d/emcy2.log" <<'LOG'
(1700000000.000000) can0 087#0010010100000049
(1700000000.001000) can0 087#00100102000000F3
(1700000000.002000) can0 087#0000000100000037
(1700000000.010000) can0 707#050100016400017E
(1700000000.110000) can0 707#05010002640001C4
(1700000000.210000) can0 707#0501000364000159
LOG
check emergencies-conflict 0 "" -- "$R" inventory --replay "$d/emcy2.log"
out_has emergencies-conflict-excluded "excluded: conflicting types: leg and wheel"
out_has emergencies-conflict-counts "available: leg 0, wheel 0, legwheel 0"
check faults-json 0 "" -- "$R" inventory --replay "$F/faults.log" --json
out_has json-fault '"fault":"0x2310"'
out_has json-limits '"limits_text":"leg=3,wheel=1,legwheel=1"'
# A shorter timeout makes the log's jitter matter less, a longer one keeps removed nodes longer.
check long-timeout 0 "" -- "$R" inventory --replay "$F/faults.log" --timeout-periods 100 --limits
out_has long-timeout-keeps-removed "leg=3,wheel=2,legwheel=1"
# Deterministic: the same log gives the same bytes.
"$R" inventory --replay "$F/duplicate.log" --json >"$d/a" 2>&1; "$R" inventory --replay "$F/duplicate.log" --json >"$d/b" 2>&1
cmp -s "$d/a" "$d/b" && ok || bad deterministic "two replays differ"

# robogan design takes the inventory of a log as its limits and names what it excluded.
"$MAKE" "$d/m.rgm" 1 >/dev/null || { echo "FAIL make_test_model"; exit 1; }
check design-log 0 "" -- "$R" design --model "$d/m.rgm" --terrain-seed 1 --inventory-log "$F/faults.log" --count 3
out_has design-log-summary "inventory from $F/faults.log: 8 modules heard, available leg=3,wheel=1,legwheel=1; excluded 3:"
out_has design-log-node3 "node 3 leg: fault: emergency 0x2310"
out_has design-log-node7 "node 7 legwheel: not operational: stopped"
out_has design-log-limits "limits: leg <= 3, wheel <= 1, legwheel <= 1"
check design-log-max 0 "" -- "$R" design --model "$d/m.rgm" --terrain-seed 1 --inventory-log "$F/faults.log" --max leg=2 --json
out_has design-log-max-tighter '"limits":{"leg":2,"legwheel":1,"wheel":1}'
# Limits that leave no module: one line naming where the zeros come from, exit 1, not the empty
# chassis as an answer (faults.log has a leg, a wheel and a leg-wheel available).
check design-log-nothing 1 "--max leg=0,wheel=0,legwheel=0: limits leg <= 0, wheel <= 0, legwheel <= 0 leave no module to build with" -- \
  "$R" design --model "$d/m.rgm" --terrain-seed 1 --inventory-log "$F/faults.log" --max leg=0,wheel=0,legwheel=0
check design-log-nothing-together 1 "--max leg=0,wheel=0 with the modules of $F/eight-legs.log: limits leg <= 0, wheel <= 0, legwheel <= 0" -- \
  "$R" design --model "$d/m.rgm" --terrain-seed 1 --inventory-log "$F/eight-legs.log" --max leg=0,wheel=0
# The log's inventory drives a model's query exactly as --max does: an inventory-conditioned
# model (the limits are the network's input) and one with a performance head (they bound the
# designs it scores). log_as_max NAME MODEL_KIND SEED
log_as_max() {
  "$MAKE" "$d/$1.rgm" "$3" "$2" >/dev/null || { bad "$1" "make_test_model $2"; return; }
  "$R" design --model "$d/$1.rgm" --terrain-seed 1 --inventory-log "$F/faults.log" --json >"$d/$1-log.json" 2>/dev/null
  "$R" design --model "$d/$1.rgm" --terrain-seed 1 --max leg=3,wheel=1,legwheel=1 --json >"$d/$1-max.json" 2>/dev/null
  python3 - "$d/$1-log.json" "$d/$1-max.json" <<'PY' && ok || bad "$1" "a CAN inventory does not drive the query as --max does"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
key = lambda d: [(x["design"], x["probability"], x["predicted_j_m"]) for x in d["designs"]]
assert key(a) == key(b) and a["designs"], (key(a)[:3], key(b)[:3])
for x in a["designs"]:
    assert x["inventory"]["leg"] <= 3 and x["inventory"]["wheel"] <= 1 and x["inventory"]["legwheel"] <= 1, x
PY
}
log_as_max conditioned-log --conditioned 2
log_as_max head-log --head 3
grep -q '"ranking":"predicted_j"' "$d/head-log-log.json" && ok || bad head-log "the head model did not rank by predicted J"
check design-log-missing 1 "$d/none.log: cannot open" -- "$R" design --model "$d/m.rgm" --terrain-seed 1 --inventory-log "$d/none.log"
check design-both 2 "excludes" -- "$R" design --model "$d/m.rgm" --terrain-seed 1 --inventory-log "$F/faults.log" --iface can0
check design-empty-log 1 "$d/empty.log: no CAN frames in it" -- "$R" design --model "$d/m.rgm" --terrain-seed 1 --inventory-log "$d/empty.log"
check design-timeout-alone 2 "--timeout-periods needs --iface or --inventory-log" -- "$R" design --model "$d/m.rgm" --terrain-seed 1 --timeout-periods 5
check design-missing-iface 1 "can9: no such CAN interface" -- "$R" design --model "$d/m.rgm" --terrain-seed 1 --iface can9

# Oversized logs are refused before they are read: the file by its size (a sparse file), a
# line longer than any candump -L line by its length.
truncate -s 300M "$d/huge.log"
check replay-too-large 1 "huge.log: 300 MiB, more than the 256 MiB a candump log may be; not read" -- "$R" inventory --replay "$d/huge.log"
{ head -3 "$F/healthy.log"; head -c 100000 /dev/zero | tr '\0' 'x'; echo; } >"$d/longline.log"
check replay-long-line 1 "longline.log:4: line longer than 512 characters" -- "$R" inventory --replay "$d/longline.log"
check design-log-long-line 1 "longline.log:4: line longer than 512 characters" -- "$R" design --model "$d/m.rgm" --terrain-seed 1 --inventory-log "$d/longline.log"

# More modules of a type than a design has ports: the limit is six, but the sheet and the
# summaries count what is on hand.
check eight-legs-sheet 0 "" -- "$R" design --model "$d/m.rgm" --terrain-seed 1 --inventory-log "$F/eight-legs.log" --count 1 --sheet --max wheel=0 &&
  out_has eight-legs-available "available leg=8,wheel=1,legwheel=0" &&
  python3 - "$d/out" <<'PY' && ok || bad eight-legs-left-over "$(grep 'left over' "$d/out")"
import re, sys
text = open(sys.argv[1]).read()
design = re.search(r"^ +1  ([nlwb]{6})  ", text, re.M).group(1)
left = re.search(r"left over in the inventory: leg (\d+), wheel (\d+), legwheel (\d+)", text)
assert left and int(left.group(1)) == 8 - design.count("l") and int(left.group(2)) == 1 - design.count("w"), (design, left)
PY
check eight-legs-replay 0 "" -- "$R" inventory --replay "$F/eight-legs.log" && out_has eight-legs-replay-available "available: leg 8, wheel 1, legwheel 0  (limits leg=6,wheel=1,legwheel=0)"

echo "inventory_cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
