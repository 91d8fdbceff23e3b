#!/usr/bin/env bash
# python-can (Debian python3-can) as a third-party client of the robogan CAN protocol on the
# vcan interface $IFACE (made by real_socketcan.sh, directly or inside qemu):
#   - receives robogan-kit's heartbeats and checks them field by field against robogan.dbc;
#   - sends heartbeats it builds itself, which robogan inventory must accept;
#   - receives robogan inventory's report (0x6A0) and decodes the counts;
#   - reads our candump -L fixtures with its CanutilsLogReader, and writes a log with its
#     CanutilsLogWriter that robogan inventory --replay must read.
# Prints PASS/FAIL lines and "python-can: N passed, N failed".
#   usage: python_can_test.sh ROBOGAN ROBOGAN_KIT ROBOGAN_DBC FIXTURES_DIR
set -u
R=${1:?usage: python_can_test.sh ROBOGAN ROBOGAN_KIT ROBOGAN_DBC FIXTURES_DIR}
K=${2:?} DBC=${3:?} FIX=${4:?}
IF=${IFACE:?IFACE must name a vcan interface that is up}
PY=/usr/bin/python3  # Debian's python3, where python3-can is installed
[ -x "$PY" ] && "$PY" -c 'import can' 2>/dev/null ||
  { echo "FAIL python-can: $PY cannot import can: install Debian package python3-can (tools/install-deps.sh)"; exit 1; }
d=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$d"; }
trap cleanup EXIT
pass=0 fail=0
ok() { echo "PASS $1"; pass=$((pass+1)); }
bad() { echo "FAIL $1: $2"; fail=$((fail+1)); }
# Python starts slowly on an emulated machine, so nothing here is timed by fixed sleeps: each
# python-can script writes a ready file once its bus is open and runs until a done file (or its own
# deadline); the shell polls with deadlines for those files and for the kernel's receive lists.
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
wait_until() {  # SECONDS WHAT -- command...
  local limit_ms=$(( $1 * 1000 )) what=$2 t0; t0=$(now_ms); shift 3
  until "$@"; do
    if [ $(( $(now_ms) - t0 )) -gt "$limit_ms" ]; then echo "FAIL waiting for $what (over $((limit_ms / 1000)) s)"; fail=$((fail+1)); return 1; fi
    sleep 0.05
  done
}
receivers() { cat /proc/net/can/rcvlist_* 2>/dev/null | awk -v i="$1" '$1 == i' | wc -l; }
more_receivers() { [ "$(receivers "$1")" -gt "$2" ]; }
listening() {  # IFACE BASELINE WHAT
  if [ -r /proc/net/can/rcvlist_all ]; then wait_until 30 "$3 to listen on $1" -- more_receivers "$1" "$2"
  else sleep 1; fi
}

# The protocol, as a third party reads it: the DBC's message ids and the prose's CRC-8.
cat >"$d/rg.py" <<'PY'
import re, sys
def crc8(can_id, data7):
    crc = 0xFF
    for b in [can_id & 0xFF, (can_id >> 8) & 0xFF] + list(data7):
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF
def dbc_ids(path):
    ids = {}
    for line in open(path):
        m = re.match(r'BO_ (\d+) (\w+):\s*(\d+)', line)
        if m: ids[m.group(2)] = (int(m.group(1)) & 0x1FFFFFFF, int(m.group(3)))
    return ids
def heartbeat(node, state, mtype, health, counter, period_ms):
    can_id = 0x700 + node
    d = [state, mtype, health, counter & 0xFF, period_ms & 0xFF, period_ms >> 8, 1]
    return can_id, bytes(d + [crc8(can_id, d)])
def ready(path):
    open(path, "w").close()
def until(path, limit_s):  # True while the shell has not written PATH and the deadline is ahead
    import os, time
    global _deadline
    if "_deadline" not in globals(): _deadline = time.time() + limit_s
    return not os.path.exists(path) and time.time() < _deadline
PY

echo "== python-can receives the kit's heartbeats"
cat >"$d/recv.py" <<'PY'
import sys, can
sys.path.insert(0, sys.argv[3]); import rg
iface, dbc, ready, done = sys.argv[1], sys.argv[2], sys.argv[4], sys.argv[5]
ids = rg.dbc_ids(dbc)
bus = can.Bus(interface="socketcan", channel=iface, receive_own_messages=False)
rg.ready(ready)
seen, bad = {}, []
while rg.until(done, 60):
    m = bus.recv(0.2)
    if m is None or m.is_error_frame or not (0x701 <= m.arbitration_id <= 0x77F): continue
    d = m.data
    if m.dlc != 8: bad.append("dlc %d" % m.dlc); continue
    if rg.crc8(m.arbitration_id, d[:7]) != d[7]: bad.append("crc %s" % d.hex()); continue
    period = d[4] | d[5] << 8
    seen.setdefault(m.arbitration_id - 0x700, []).append((d[0], d[1], d[3], period))
bus.shutdown()
hb = [k for k in ids if k.lower().startswith("heartbeat")]
print("dbc heartbeat messages:", hb, "nodes seen:", sorted(seen))
assert hb, "robogan.dbc has no heartbeat message"
assert not bad, bad
assert sorted(seen) == [1, 2, 3], sorted(seen)
types = {n: v[-1][1] for n, v in seen.items()}
assert types == {1: 1, 2: 1, 3: 2}, types
for n, v in seen.items():
    assert all(p == 100 for _, _, _, p in v), v
    ops = [c for s, _, c, _ in v if s == 5]
    assert len(ops) >= 8, (n, len(ops))
    assert all((b - a) % 256 == 1 for a, b in zip(ops, ops[1:])), (n, ops)
print("heartbeats per node:", {n: len(v) for n, v in seen.items()})
PY
"$PY" "$d/recv.py" "$IF" "$DBC" "$d" "$d/recv.ready" "$d/recv.done" >"$d/recv.out" 2>&1 &
pp=$!; pids+=($pp)
wait_until 60 "python-can to open $IF" -- test -e "$d/recv.ready"
"$K" --iface "$IF" --kit leg:2,wheel:1 --period-ms 100 --duration-ms 1500 >/dev/null 2>&1
touch "$d/recv.done"
wait "$pp" && ok "python-can-receives-heartbeats ($(tail -1 "$d/recv.out"))" ||
  bad python-can-receives-heartbeats "$(tail -5 "$d/recv.out")"

echo "== python-can sends heartbeats and an emergency; robogan inventory understands them"
cat >"$d/send.py" <<'PY'
import sys, time, can
sys.path.insert(0, sys.argv[2]); import rg
bus = can.Bus(interface="socketcan", channel=sys.argv[1])
rg.ready(sys.argv[3])
while rg.until(sys.argv[4], 60): time.sleep(0.02)  # the go file: robogan inventory listens
i = 0
while rg.until(sys.argv[5], 60):  # until robogan inventory has printed
    for node, mtype in ((40, 2), (41, 3)):
        cid, data = rg.heartbeat(node, 5, mtype, 0, i, 100)
        bus.send(can.Message(arbitration_id=cid, data=data, is_extended_id=False))
    if i == 6:  # node 41 reports a fault: EMCY 0x080 + node, code 0x2310, error register 1, type 3
        d = [0x10, 0x23, 0x01, 0x03, 0, 0, 0]
        bus.send(can.Message(arbitration_id=0x080 + 41, data=bytes(d + [rg.crc8(0x080 + 41, d)]), is_extended_id=False))
    time.sleep(0.1)
    i += 1
bus.shutdown()
PY
"$PY" "$d/send.py" "$IF" "$d" "$d/send.ready" "$d/send.go" "$d/send.done" >"$d/send.out" 2>&1 &
pp=$!; pids+=($pp)
wait_until 60 "python-can to open $IF" -- test -e "$d/send.ready"
b=$(receivers "$IF")
"$R" inventory --iface "$IF" --listen-ms 2500 --json >"$d/inv.json" 2>"$d/inv.err" &
ip_=$!; pids+=($ip_)
listening "$IF" "$b" "robogan inventory"
touch "$d/send.go"
wait "$ip_"
touch "$d/send.done"
wait "$pp" || bad python-can-send "$(tail -3 "$d/send.out")"
if grep -q '"available":true,[^}]*"node":40,[^}]*"type":"wheel"' "$d/inv.json" &&
   grep -q '"available":false,[^}]*"node":41,[^}]*"reason":"fault: emergency 0x2310"' "$d/inv.json" &&
   grep -q '"limits":{"leg":0,"legwheel":0,"wheel":1}' "$d/inv.json"; then
  ok python-can-sends-understood
else bad python-can-sends-understood "$(head -c 600 "$d/inv.json") $(cat "$d/inv.err")"; fi

echo "== python-can receives robogan's inventory report"
cat >"$d/report.py" <<'PY'
import sys, time, can
sys.path.insert(0, sys.argv[2]); import rg
bus = can.Bus(interface="socketcan", channel=sys.argv[1],
              can_filters=[{"can_id": 0x6A0, "can_mask": 0x7FF, "extended": False}])
rg.ready(sys.argv[3])
reports = []
while rg.until(sys.argv[4], 60):
    m = bus.recv(0.2)
    if m is None: continue
    d = m.data
    assert m.dlc == 8 and rg.crc8(0x6A0, d[:7]) == d[7], d.hex()
    reports.append((d[0], d[2], d[3], d[4], d[5]))
bus.shutdown()
assert len(reports) >= 3, reports
seqs = [r[0] for r in reports]
assert all((b - a) % 256 == 1 for a, b in zip(seqs, seqs[1:])), seqs
assert reports[-1][1:] == (1, 1, 1, 0), reports[-1]
print(len(reports), "reports, last legs/wheels/legwheels/excluded", reports[-1][1:])
PY
"$PY" "$d/report.py" "$IF" "$d" "$d/report.ready" "$d/report.done" >"$d/report.out" 2>&1 &
pp=$!; pids+=($pp)
wait_until 60 "python-can to open $IF" -- test -e "$d/report.ready"
"$K" --iface "$IF" --kit leg:1,wheel:1,legwheel:1 --period-ms 100 >"$d/kit.log" 2>&1 &
kp=$!; pids+=($kp)
wait_until 30 "robogan-kit to start" -- grep -q 'period 100 ms' "$d/kit.log"
"$R" inventory --iface "$IF" --watch --report --report-period-ms 300 --duration-ms 2700 --json >/dev/null 2>&1
kill "$kp"; wait "$kp"
touch "$d/report.done"
wait "$pp" && ok "python-can-receives-reports ($(tail -1 "$d/report.out"))" ||
  bad python-can-receives-reports "$(tail -5 "$d/report.out")"

echo "== python-can's candump -L reader and writer"
cat >"$d/logs.py" <<'PY'
import sys, glob, can
sys.path.insert(0, sys.argv[2]); import rg
fix, out = sys.argv[1], sys.argv[3]
n = 0
for path in sorted(glob.glob(fix + "/*.log")):
    for m in can.CanutilsLogReader(path):
        n += 1
        if 0x701 <= m.arbitration_id <= 0x77F and m.dlc == 8:
            assert rg.crc8(m.arbitration_id, m.data[:7]) == m.data[7], (path, m)
assert n > 100, n
# A log written by python-can: two legs and a wheel, node 3 times out at the end.
w = can.CanutilsLogWriter(out, channel="vcan0")
t = 1700000000.0
for i in range(10):
    for node, mtype in ((1, 1), (2, 1), (3, 2)):
        if node == 3 and i > 5: continue
        cid, data = rg.heartbeat(node, 5, mtype, 0, i, 100)
        w.on_message_received(can.Message(timestamp=t + i * 0.1 + node * 0.001, arbitration_id=cid, data=data, is_extended_id=False))
w.stop()
print(n, "fixture frames read")
PY
"$PY" "$d/logs.py" "$FIX" "$d" "$d/py.log" >"$d/logs.out" 2>&1 && ok "python-can-reads-our-logs ($(tail -1 "$d/logs.out"))" ||
  bad python-can-reads-our-logs "$(tail -5 "$d/logs.out")"
"$R" inventory --replay "$d/py.log" --json >"$d/py.json" 2>"$d/py.err" &&
  grep -q '"limits":{"leg":2,"legwheel":0,"wheel":0}' "$d/py.json" && grep -q '"node":3,[^}]*"reason":"timed out' "$d/py.json" &&
  ok python-can-log-replayed || bad python-can-log-replayed "$(head -c 500 "$d/py.json") $(cat "$d/py.err")"

echo "python-can: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
