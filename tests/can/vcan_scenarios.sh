#!/usr/bin/env bash
# Real-bus scenarios for robogan inventory and robogan-kit on the vcan interface $IFACE (made by
# real_socketcan.sh, directly or inside qemu). Prints PASS/FAIL lines, the measured removal
# latency and CPU time while a link is down, and "vcan: N passed, N failed".
#   usage: vcan_scenarios.sh ROBOGAN ROBOGAN_KIT MAKE_TEST_MODEL
set -u
R=${1:?usage: vcan_scenarios.sh ROBOGAN ROBOGAN_KIT MAKE_TEST_MODEL}
K=${2:?usage: vcan_scenarios.sh ROBOGAN ROBOGAN_KIT MAKE_TEST_MODEL}
MAKE=${3:?usage: vcan_scenarios.sh ROBOGAN ROBOGAN_KIT MAKE_TEST_MODEL}
IF=${IFACE:?IFACE must name a vcan interface that is up}
d=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; ip link del rglink 2>/dev/null; ip link del rgdown 2>/dev/null; ip link del rgspin 2>/dev/null; rm -rf "$d"; }
trap cleanup EXIT
trap "" PIPE  # a write to a dead kit's fifo fails the check, not the script
. "$(dirname "${BASH_SOURCE[0]}")/bus_test_lib.sh"  # ok, bad, wait_until, receivers, listening
# expect NAME RC STDERR_SUBSTRING -- command...
expect() {
  local name=$1 want=$2 needle=$3; shift 4
  "$@" >"$d/out" 2>"$d/err"; local rc=$?
  if [ "$rc" -ne "$want" ]; then bad "$name" "exit $rc, want $want: $(head -c 300 "$d/err")"; return; fi
  if [ -n "$needle" ] && ! grep -qF -- "$needle" "$d/err"; then bad "$name" "stderr lacks '$needle': $(head -c 300 "$d/err")"; return; fi
  if [ "$want" -ne 0 ] && [ "$(wc -l <"$d/err")" -ne 1 ]; then bad "$name" "error is not one line: $(cat "$d/err")"; return; fi
  ok "$name"
}
# The first --watch --json line (time_us) at or after time T_US matching an extended regex.
first_time_matching() {  # FILE REGEX [AFTER_US]
  awk -v after="${3:-0}" -v re="$2" '$0 ~ re { if (match($0, /"time_us":[0-9]+/)) { t = substr($0, RSTART + 10, RLENGTH - 10); if (t + 0 >= after + 0) { print t; exit } } }' "$1"
}
kit_time() { awk -v what="$2" 'index($0, what) { printf "%.0f\n", $1 * 1000000; exit }' "$1"; }  # KITLOG TEXT -> us
node_re() { echo "\"available\":$2,[^}]*\"node\":$1,[^}]*\"reason\":\"$3"; }
cpu_ms() { awk -v hz="$(getconf CLK_TCK)" '{ sub(/^.*\) /, ""); print int(($12 + $13) * 1000 / hz) }' "/proc/$1/stat"; }  # PID -> user+system CPU
lines_after() { tail -n +$(($2 + 1)) "$1" | grep -q -- "$3"; }  # FILE N REGEX: a line after the first N matches

echo "== errors: missing, down and non-CAN interfaces"
expect missing-iface 1 "can9: no such CAN interface" -- "$R" inventory --iface can9
ip link add dev rgdown type vcan
expect down-iface 1 "rgdown: interface is down" -- "$R" inventory --iface rgdown --listen-ms 100
expect not-can 1 "lo: not a CAN interface" -- "$R" inventory --iface lo
expect kit-missing-iface 1 "can9: no such CAN interface" -- "$K" --iface can9 --kit leg:1
expect kit-down-iface 1 "rgdown: interface is down" -- "$K" --iface rgdown --kit leg:1

echo "== the kit's modules appear; failing, removing and stopping modules excludes them"
cat >"$d/script" <<'S'
sleep 900
fail 3
sleep 600
remove 6
sleep 700
stop 7
sleep 600
restart 3
sleep 3500
quit
S
b=$(receivers "$IF")
candump -L "$IF,6A0:7FF" >"$d/reports.log" 2>&1 &
pids+=($!); cpid=$!
listening "$IF" "$b" candump
b=$(receivers "$IF")
"$R" inventory --iface "$IF" --watch --json --report --report-period-ms 1000 --duration-ms 5200 >"$d/watch.jsonl" 2>"$d/watch.err" &
pids+=($!); wpid=$!
listening "$IF" "$b" "robogan inventory --watch"
"$K" --iface "$IF" --kit leg:4,wheel:2,legwheel:2 --period-ms 100 --seed 7 --script "$d/script" >"$d/kit.log" 2>&1
wait "$wpid"; wrc=$?
sleep 0.2; kill "$cpid" 2>/dev/null
[ "$wrc" -eq 0 ] && ok watch-exit || bad watch-exit "inventory --watch exited $wrc: $(cat "$d/watch.err")"
grep -q '"limits_text":"leg=4,wheel=2,legwheel=2"' "$d/watch.jsonl" && ok all-eight-appear || bad all-eight-appear "never leg=4,wheel=2,legwheel=2: $(tail -2 "$d/watch.jsonl")"
t_fail=$(kit_time "$d/kit.log" " fail 3")
t_seen=$(first_time_matching "$d/watch.jsonl" "$(node_re 3 false 'fault: emergency 0x5000')" "$t_fail")
if [ -n "$t_fail" ] && [ -n "$t_seen" ] && [ $((t_seen - t_fail)) -le 100000 ]; then
  ok "fail-excludes (emergency to exclusion $(( (t_seen - t_fail) / 1000 )) ms)"
else bad fail-excludes "fail at '$t_fail', exclusion at '$t_seen'"; fi
t_last=$(awk '/ remove 6 / { sub(/.*last_heartbeat=/, ""); printf "%.0f\n", $1 * 1000000; exit }' "$d/kit.log")
t_gone=$(first_time_matching "$d/watch.jsonl" "$(node_re 6 false 'timed out')" "${t_last:-0}")
if [ -n "$t_last" ] && [ -n "$t_gone" ] && [ $((t_gone - t_last)) -le 400000 ]; then
  ok "remove-excludes-within-timeout-plus-period"
  echo "MEASURED removal latency (last heartbeat to exclusion, timeout 3 x 100 ms): $(( (t_gone - t_last) / 1000 )) ms"
else bad remove-excludes-within-timeout-plus-period "last heartbeat '$t_last', exclusion '$t_gone' (limit 400 ms)"; fi
grep -q "$(node_re 7 false 'not operational: stopped')" "$d/watch.jsonl" && ok stop-excludes || bad stop-excludes "node 7 never 'stopped'"
last=$(tail -1 "$d/watch.jsonl")
echo "$last" | grep -q '"limits_text":"leg=4,wheel=1,legwheel=1"' && ok restart-returns || bad restart-returns "final limits: $(echo "$last" | grep -o '"limits_text":"[^"]*"')"

echo "== robogan design --iface: the live counts are the limits"
"$MAKE" "$d/m.rgm" 1 >/dev/null || bad make-test-model "make_test_model failed"
# The kit takes its commands on stdin (a fifo), sent once the design listening is known to listen.
mkfifo "$d/kitin"
"$K" --iface "$IF" --kit leg:4,wheel:2,legwheel:2 --period-ms 100 <"$d/kitin" >"$d/dkit.log" 2>&1 &
dk=$!; pids+=($dk)
exec 7>"$d/kitin"
wait_until 30 "robogan-kit to start" -- grep -q 'period 100 ms' "$d/dkit.log"
"$R" design --iface "$IF" --listen-ms 700 --model "$d/m.rgm" --terrain-seed 1 --count 5 --json >"$d/design1.json" 2>"$d/design1.err"; d1=$?
b=$(receivers "$IF")
"$R" design --iface "$IF" --listen-ms 3000 --model "$d/m.rgm" --terrain-seed 1 --count 5 --json >"$d/design2.json" 2>"$d/design2.err" &
dp2=$!
listening "$IF" "$b" "robogan design --iface"
sleep 0.3  # node 7 is heard for three periods before it goes
printf 'fail 3\nremove 7\n' >&7
wait "$dp2"; d2=$?
"$R" design --iface "$IF" --listen-ms 500 --model "$d/m.rgm" --terrain-seed 1 --count 3 >"$d/design3.txt" 2>&1; d3=$?
echo quit >&7
exec 7>&-
wait "$dk"
[ "$d1" -eq 0 ] && grep -q '"available":{"leg":4,"legwheel":2,"wheel":2},[^}]*"excluded":\[\]' "$d/design1.json" &&
  ok design-iface-all-available || bad design-iface-all-available "exit $d1: $(head -c 400 "$d/design1.json") $(cat "$d/design1.err")"
if [ "$d2" -eq 0 ] && grep -q '"available":{"leg":3,"legwheel":1,"wheel":2}' "$d/design2.json" &&
   grep -q '{"node":3,"reason":"fault: emergency 0x5000","type":"leg"}' "$d/design2.json" &&
   grep -q '{"node":7,"reason":"timed out: silent [0-9]* ms > 3 x 100 ms","type":"legwheel"}' "$d/design2.json"; then
  ok design-iface-excludes-failed-and-removed
else bad design-iface-excludes-failed-and-removed "exit $d2: $(head -c 600 "$d/design2.json") $(cat "$d/design2.err")"; fi
# every design within the live limits (leg <= 3, legwheel <= 1)
viol=$(grep -o '"inventory":{"leg":[0-9],"legwheel":[0-9],"wheel":[0-9]}' "$d/design2.json" | awk -F'[:,}]' '$3 > 3 || $5 > 1' | wc -l)
ndes=$(grep -o '"rank":' "$d/design2.json" | wc -l)
[ "$ndes" -ge 1 ] && [ "$viol" -eq 0 ] && ok "design-iface-respects-limits ($ndes designs)" || bad design-iface-respects-limits "$viol of $ndes designs exceed leg<=3,legwheel<=1"
[ "$d3" -eq 0 ] && grep -q 'inventory from '"$IF"': ' "$d/design3.txt" && grep -q 'limits: leg <= 3, wheel <= 2, legwheel <= 1' "$d/design3.txt" &&
  ok design-iface-text || bad design-iface-text "exit $d3: $(head -5 "$d/design3.txt")"
expect design-missing-iface 1 "can9: no such CAN interface" -- "$R" design --iface can9 --model "$d/m.rgm" --terrain-seed 1

echo "== inventory reports on the bus (candump)"
nrep=$(grep -c ' 6A0#' "$d/reports.log")
[ "$nrep" -ge 9 ] && ok "reports-periodic-and-on-change ($nrep frames)" || bad reports-periodic-and-on-change "$nrep report frames in 5 s: $(head -3 "$d/reports.log")"
# bytes 2-4 are the available leg, wheel, legwheel counts
tail -1 "$d/reports.log" | grep -Eq ' 6A0#....040101' && ok report-counts || bad report-counts "last report $(tail -1 "$d/reports.log")"
t_rep=$(awk -v after="$t_fail" '/ 6A0#....030202/ { t = substr($1, 2, length($1) - 2) * 1000000; if (t >= after) { printf "%.0f\n", t; exit } }' "$d/reports.log")
if [ -n "$t_rep" ] && [ $((t_rep - t_fail)) -lt 300000 ]; then ok "report-on-change ($(( (t_rep - t_fail) / 1000 )) ms after the fault, period 1000 ms)"
else bad report-on-change "fault at '$t_fail', first leg=3 report at '$t_rep'"; fi
expect replay-own-reports 0 "" -- "$R" inventory --replay "$d/reports.log" --json
grep -q "\"reports\":$nrep," "$d/out" && ok reports-decode || bad reports-decode "replay of the candump log: $(grep -o '"stats":{[^}]*}' "$d/out")"

echo "== frames typed with cansend are understood; garbage is counted, not trusted"
b=$(receivers "$IF")
# 10 s, not 2: under qemu without KVM each cansend is a slow process start, and on CI twelve of
# them once took longer than 2 s, so the listen ended after seven heartbeats.
"$R" inventory --iface "$IF" --listen-ms 10000 --json >"$d/typed.json" 2>"$d/err" &
tp=$!
listening "$IF" "$b" "robogan inventory"
for f in 714#0502000164000105 714#05020002640001BF 714#0502000364000122 714#05020004640001D6 \
           714#050200056400014B 714#05020006640001F1 714#050200076400016C 714#0502000864000104; do
  cansend "$IF" "$f"; sleep 0.1; done
cansend "$IF" 714#0102; cansend "$IF" 714#0502000964000100; cansend "$IF" 12345678#00; cansend "$IF" 714#R
wait "$tp"
# Node 20 decoded as an operational wheel from all 8 typed heartbeats. Whether it is still
# available when the 2-s listen ends depends on how fast cansend ran (it times out 300 ms after
# the last one), so availability is not part of this check.
grep -q '"node":20,"period_ms":100,[^}]*"state":"operational","type":"wheel"' "$d/typed.json" &&
  grep -q '"heartbeats":8,' "$d/typed.json" && ok cansend-heartbeat || bad cansend-heartbeat "$(cat "$d/typed.json" "$d/err")"
b=$(receivers "$IF")
"$R" inventory --iface "$IF" --listen-ms 5000 --json >"$d/garbage.json" 2>&1 &
gp=$!
listening "$IF" "$b" "robogan inventory"
cansend "$IF" 714#0102; cansend "$IF" 714#0502000964000100; cansend "$IF" 094#0050010200000013
wait "$gp"
grep -q '"bad_length":1,' "$d/garbage.json" && grep -q '"bad_checksum":2,' "$d/garbage.json" && ok garbage-counted ||
  bad garbage-counted "$(grep -o '"stats":{[^}]*}' "$d/garbage.json")"

echo "== duplicate node ids and conflicting types"
printf 'sleep 500\nclone 2\nsleep 600\nunclone 2\nclone 4 wheel\nsleep 700\nquit\n' >"$d/dup"
b=$(receivers "$IF")
"$R" inventory --iface "$IF" --watch --json >"$d/dup.jsonl" 2>&1 &
dp=$!
listening "$IF" "$b" "robogan inventory --watch"
"$K" --iface "$IF" --kit leg:4 --period-ms 100 --script "$d/dup" >/dev/null 2>&1
sleep 0.3; kill -INT "$dp"; wait "$dp"  # the watch runs until the kit's script is over
grep -q "$(node_re 2 false 'duplicate node id')" "$d/dup.jsonl" && ok duplicate-detected || bad duplicate-detected "node 2 never 'duplicate'"
grep -q "$(node_re 4 false 'conflicting types: leg and wheel')" "$d/dup.jsonl" && ok conflict-detected || bad conflict-detected "node 4 never 'conflicting'"

echo "== link down / up, interface removed / re-added, bus-off"
ip link add dev rglink type vcan && ip link set rglink up
"$R" inventory --iface rglink --watch --json >"$d/link.jsonl" 2>"$d/link.err" &
lp=$!
listening rglink 0 "robogan inventory --watch"
"$K" --iface rglink --kit wheel:2 --period-ms 100 >"$d/linkkit.log" 2>&1 &
kp=$!
wait_until 30 "robogan-kit to start" -- grep -q 'period 100 ms' "$d/linkkit.log"
sleep 0.6; ip link set rglink down; sleep 0.6; ip link set rglink up; sleep 1.2
ip link del rglink; sleep 0.6; ip link add dev rglink type vcan && ip link set rglink up; sleep 1.2
cansend rglink 20000040#0000000000000000; sleep 0.4; cansend rglink 20000100#0000000000000000
# both run until SIGINT, sent once the watch has shown the controller's restart (or a deadline)
wait_until 30 "the watch to show the bus-off restart" -- grep -q '"restarts":1' "$d/link.jsonl"
# Bus-off again, then the interface down and up: that restarts the controller without a
# CAN_ERR_RESTARTED frame, so the link back up must clear the bus-off it showed.
cansend rglink 20000040#0000000000000000
wait_until 30 "the watch to show the second bus-off" -- grep -q '"bus_off":true,"bus_off_events":2,' "$d/link.jsonl"
n=$(wc -l <"$d/link.jsonl")
ip link set rglink down
wait_until 30 "the watch to see rglink down again" -- lines_after "$d/link.jsonl" "$n" '"link":"down"'
ip link set rglink up
wait_until 30 "the watch to see rglink up again" -- lines_after "$d/link.jsonl" "$n" '"link":"up"'
kill -INT "$lp" "$kp"; wait "$lp"; lrc=$?; wait "$kp"
up_again=$(tail -n +$((n + 1)) "$d/link.jsonl" | grep -m1 '"link":"up"')
echo "$up_again" | grep -q '"bus_off":false,' && ok bus-off-cleared-by-link-restart ||
  bad bus-off-cleared-by-link-restart "after down/up: $(echo "$up_again" | grep -o '"bus":{[^}]*}')"
[ "$lrc" -eq 0 ] && ok link-watch-survives || bad link-watch-survives "exit $lrc: $(cat "$d/link.err")"
t_down=$(first_time_matching "$d/link.jsonl" '"link":"down"')
t_up=$(first_time_matching "$d/link.jsonl" '"link":"up".*' "${t_down:-0}")
t_gone=$(first_time_matching "$d/link.jsonl" '"link":"gone"' "${t_up:-0}")
t_back=$(first_time_matching "$d/link.jsonl" '"limits_text":"leg=0,wheel=2,legwheel=0"' "${t_gone:-0}")
[ -n "$t_down" ] && ok link-down-reported || bad link-down-reported "no \"link\":\"down\" line"
[ -n "$t_up" ] && ok link-up-reconnected || bad link-up-reconnected "no \"link\":\"up\" after down"
[ -n "$t_gone" ] && ok link-removed-reported || bad link-removed-reported "no \"link\":\"gone\" line"
[ -n "$t_back" ] && ok modules-back-after-readd || bad modules-back-after-readd "modules not back after re-adding rglink"
grep -q 'interface is down; retrying' "$d/linkkit.log" && grep -q 'link up' "$d/linkkit.log" && ok kit-reconnects || bad kit-reconnects "$(cat "$d/linkkit.log")"
t_off=$(first_time_matching "$d/link.jsonl" '"bus_off":true')
t_on=$(first_time_matching "$d/link.jsonl" '"bus_off":false.*"restarts":1' "${t_off:-0}")
[ -n "$t_off" ] && [ -n "$t_on" ] && ok bus-off-and-restart || bad bus-off-and-restart "bus-off '$t_off', restarted '$t_on'"

echo "== a link down under --report waits for it (no busy loop)"
# The packaged unit's command. A report is not sent while the link is down, so its time passes;
# it used to make every wait 0 ms: 100 % CPU until the interface came back.
ip link add dev rgspin type vcan && ip link set rgspin up
"$R" inventory --iface rgspin --watch --json --report --report-period-ms 100 >"$d/spin.jsonl" 2>"$d/spin.err" &
sp=$!; pids+=($sp)
listening rgspin 0 "robogan inventory --watch --report"
sleep 0.3
ip link set rgspin down
wait_until 30 "the watch to see rgspin down" -- grep -q '"link":"down"' "$d/spin.jsonl"
sleep 0.3  # past the next report's time
c0=$(cpu_ms "$sp"); t0=$(now_ms); sleep 1.5; c1=$(cpu_ms "$sp"); t1=$(now_ms)
ip link set rgspin up
wait_until 30 "the watch to see rgspin up" -- grep -q '"link":"up",[^}]*"reconnects":1,' "$d/spin.jsonl"
kill -INT "$sp"; wait "$sp"; src=$?
used=$((c1 - c0)) span=$((t1 - t0))
echo "MEASURED CPU while the link was down: $used ms in $span ms"
[ $((used * 5)) -lt "$span" ] && ok "link-down-no-busy-loop ($used ms CPU in $span ms)" ||
  bad link-down-no-busy-loop "$used ms of CPU in $span ms with the link down"
[ "$src" -eq 0 ] && ok link-down-report-exit || bad link-down-report-exit "exit $src: $(cat "$d/spin.err")"
ip link del rgspin

echo "== random frames (cangen: random ids, lengths, data) beside the kit"
"$K" --iface "$IF" --kit leg:2,legwheel:1 --period-ms 100 >"$d/fkit.log" 2>&1 &
fk=$!; pids+=($fk)
wait_until 30 "robogan-kit to start" -- grep -q 'period 100 ms' "$d/fkit.log"
b=$(receivers "$IF")
"$R" inventory --iface "$IF" --listen-ms 2500 --json >"$d/flood.json" 2>&1 &
fi_=$!
listening "$IF" "$b" "robogan inventory"
timeout 2 cangen "$IF" -g 0.2 -I r -L r -D r -n 5000 -i 2>/dev/null
wait "$fi_"; frc=$?; kill "$fk"; wait "$fk"
frames=$(grep -o '"frames":[0-9]*' "$d/flood.json" | cut -d: -f2)
# The kit alone sends about 75 frames in 2.5 s (cangen adds about 700 under qemu): 200 or more say
# there were random frames to ignore.
[ "$frc" -eq 0 ] && [ "${frames:-0}" -ge 200 ] && grep -q '"limits_text":"leg=2,wheel=0,legwheel=1"' "$d/flood.json" && ok "random-frames-state-exact ($frames frames)" ||
  bad random-frames-state-exact "exit $frc: $(head -c 400 "$d/flood.json")"

echo "== a step of the wall clock (NTP setting a board without a clock battery) moves no timeout"
# Only where the clock is the test's own (real_socketcan.sh's qemu guest sets RG_OWN_CLOCK):
# stepping this machine's clock would disturb everything else on it. Node 30's heartbeats are
# sent 500 ms apart by relative sleeps (canplayer schedules on the wall clock), twice per the
# 1000 ms period they declare: a timeout of 3 s, which a stall of the sender in a loaded qemu
# guest does not reach, while a step of an hour would show at any period. Node 31 is robogan-kit
# live, which schedules on CLOCK_MONOTONIC: on the wall clock the step back stalled it for 2 h.
if [ -z "${RG_OWN_CLOCK:-}" ]; then
  echo "NOTE clock-step: not run here (only in the qemu guest, whose clock it may step)"
else
  printf 'sleep 10000\nquit\n' >"$d/clkscript"
  "$K" --iface "$IF" --kit wheel:1 --first-node 30 --period-ms 1000 --script "$d/clkscript" --log "$d/clk.log" >/dev/null 2>&1 ||
    bad clock-kit-log "robogan-kit --log failed"
  b=$(receivers "$IF")
  "$R" inventory --iface "$IF" --watch --json >"$d/clock.jsonl" 2>"$d/clock.err" &
  ckp=$!; pids+=($ckp)
  listening "$IF" "$b" "robogan inventory --watch"
  python3 - "$IF" "$d/clk.log" <<'PY' &
import socket, struct, sys, time
s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
s.bind((sys.argv[1],))
for line in open(sys.argv[2]):
    ident, data = line.split()[2].split("#")
    data = bytes.fromhex(data)
    s.send(struct.pack("=IB3x8s", int(ident, 16), len(data), data))
    time.sleep(0.5)
PY
  cpp=$!; pids+=($cpp)
  "$K" --iface "$IF" --kit legwheel:1 --first-node 31 --period-ms 1000 >"$d/clkkit.log" 2>&1 &
  ckk=$!; pids+=($ckk)
  wait_until 30 "node 30 to be available" -- grep -q "$(node_re 30 true '')" "$d/clock.jsonl"
  wait_until 30 "node 31 (robogan-kit live) to be available" -- grep -q "$(node_re 31 true '')" "$d/clock.jsonl"
  n0=$(wc -l <"$d/clock.jsonl")
  n=$(wc -l <"$d/clock.jsonl")
  sleep 0.3; date -s "@$(( $(date +%s) + 3600 ))" >/dev/null
  sleep 1.2; date -s "@$(( $(date +%s) - 7200 ))" >/dev/null
  sleep 1.2
  early=$(tail -n +$((n + 1)) "$d/clock.jsonl" | grep -c "$(node_re 30 false '')")
  [ "$early" -eq 0 ] && ok clock-step-no-false-timeout ||
    bad clock-step-no-false-timeout "node 30 excluded while heard: $(tail -n +$((n + 1)) "$d/clock.jsonl" | grep -m1 -o '"node":30,[^}]*')"
  n=$(wc -l <"$d/clock.jsonl")
  kill "$cpp"; wait "$cpp" 2>/dev/null
  t_stop=$(( $(date +%s%N) / 1000 ))
  wait_until 10 "node 30 to time out after its heartbeats stopped" -- lines_after "$d/clock.jsonl" "$n" "$(node_re 30 false 'timed out')"
  t_gone=$(tail -n +$((n + 1)) "$d/clock.jsonl" | first_time_matching /dev/stdin "$(node_re 30 false 'timed out')")
  [ -n "$t_gone" ] && [ $((t_gone - t_stop)) -le 4000000 ] && ok "clock-step-timeout-still-runs ($(( (t_gone - t_stop) / 1000 )) ms after the heartbeats stopped)" ||
    bad clock-step-timeout-still-runs "heartbeats stopped at $t_stop, timed out at '$t_gone'"
  # By now over 4 s have passed since the step back: a kit stalled by it would have timed out.
  kit_lost=$(tail -n +$((n0 + 1)) "$d/clock.jsonl" | grep -c "$(node_re 31 false '')")
  [ "$kit_lost" -eq 0 ] && kill -0 "$ckk" 2>/dev/null && ok clock-step-kit-keeps-sending ||
    bad clock-step-kit-keeps-sending "node 31 (robogan-kit live) excluded after the clock steps: $(tail -n +$((n0 + 1)) "$d/clock.jsonl" | grep -m1 -o '"node":31,[^}]*')"
  kill -INT "$ckk"; wait "$ckk"
  date -s "@$(( $(date +%s) + 3600 ))" >/dev/null
  kill -INT "$ckp"; wait "$ckp"
fi

echo "vcan: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
