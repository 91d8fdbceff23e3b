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
[ -x "$PY" ] || { echo "FAIL python-can: no $PY: install Debian packages python3 and python3-can (tools/install-deps.sh)"; exit 1; }
d=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$d"; }
trap cleanup EXIT
. "$(dirname "${BASH_SOURCE[0]}")/bus_test_lib.sh"  # ok, bad, wait_until, receivers, listening
# Python starts slowly on an emulated machine, so nothing here is timed by fixed sleeps: the
# python-can client writes a ready file once its bus is open and runs until a done file (or its own
# deadline); the shell polls with deadlines for those files and for the kernel's receive lists.

# One python-can process does every part (python's start costs tens of seconds on an emulated
# machine): the protocol as a third party reads it (the DBC's messages and signals, the prose's CRC-8),
# then one phase after another, each gated by files: PHASE.ready once it listens, PHASE.go /
# PHASE.done from the shell, PHASE.result ("ok ..." or "bad ...") at its end.
cat >"$d/client.py" <<'PY'
import os, re, sys, time, glob, traceback
iface, dbc, fix, d = sys.argv[1:5]
try:
    import can
except ImportError as e:  # the shell turns this into a FAIL naming the package
    open(os.path.join(d, "import.failed"), "w").write(str(e))
    sys.exit(1)
def crc8(can_id, data7):
    crc = 0xFF
    for b in [can_id & 0xFF, (can_id >> 8) & 0xFF] + list(data7):
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF
def dbc_messages(path):  # {name: {id, dlc, signals: {name: (start bit, length)}}}, little-endian unsigned
    msgs, cur = {}, None
    for line in open(path):
        m = re.match(r'BO_ (\d+) (\w+):\s*(\d+)', line)
        if m:
            cur = msgs[m.group(2)] = {"id": int(m.group(1)) & 0x1FFFFFFF, "dlc": int(m.group(3)), "signals": {}}
            continue
        m = re.match(r'\s+SG_ (\w+)\s*:\s*(\d+)\|(\d+)@1\+', line)
        if m and cur is not None: cur["signals"][m.group(1)] = (int(m.group(2)), int(m.group(3)))
    return msgs
def decode(msg, data):  # every signal of the DBC's message from the frame's bytes
    v = int.from_bytes(bytes(data), "little")
    return {name: (v >> start) & ((1 << n) - 1) for name, (start, n) in msg["signals"].items()}
MSGS = dbc_messages(dbc)
def heartbeat(node, state, mtype, health, counter, period_ms):
    can_id = 0x700 + node
    b = [state, mtype, health, counter & 0xFF, period_ms & 0xFF, period_ms >> 8, 1]
    return can_id, bytes(b + [crc8(can_id, b)])
def mark(name): open(os.path.join(d, name), "w").close()
def until(name, limit_s=90):  # an iterator: runs while the shell has not written NAME, within a deadline
    end = time.time() + limit_s
    while not os.path.exists(os.path.join(d, name)) and time.time() < end: yield

def recv():  # the kit's heartbeats, field by field as robogan.dbc lays them out
    hb = MSGS["Heartbeat"]  # the DBC's message is node 1's: node N sends on its id - 1 + N
    base = hb["id"] - 1
    bus = can.Bus(interface="socketcan", channel=iface, receive_own_messages=False)
    mark("recv.ready")
    seen, bad = {}, []
    for _ in until("recv.done"):
        m = bus.recv(0.2)
        if m is None or m.is_error_frame or not (base + 1 <= m.arbitration_id <= base + 127): continue
        if m.dlc != hb["dlc"]: bad.append("dlc %d" % m.dlc); continue
        f = decode(hb, m.data)
        if crc8(m.arbitration_id, m.data[:7]) != f["Crc8"]: bad.append("crc %s" % m.data.hex()); continue
        if f["ProtocolVersion"] != 1: bad.append("protocol version %d" % f["ProtocolVersion"]); continue
        seen.setdefault(m.arbitration_id - base, []).append((f["NmtState"], f["ModuleType"], f["AliveCounter"], f["PeriodMs"]))
    bus.shutdown()
    assert not bad, bad
    assert sorted(seen) == [1, 2, 3], sorted(seen)
    types = {n: v[-1][1] for n, v in seen.items()}
    assert types == {1: 1, 2: 1, 3: 2}, types
    for n, v in seen.items():
        assert all(p == 100 for _, _, _, p in v), v
        ops = [c for s, _, c, _ in v if s == 5]
        assert len(ops) >= 8, (n, len(ops))
        assert all((y - x) % 256 == 1 for x, y in zip(ops, ops[1:])), (n, ops)
    return "heartbeats per node: %s" % {n: len(v) for n, v in seen.items()}

def send():  # heartbeats built here and an emergency, for robogan inventory
    bus = can.Bus(interface="socketcan", channel=iface)
    mark("send.ready")
    for _ in until("send.go"): time.sleep(0.02)
    i = 0
    for _ in until("send.done"):
        for node, mtype in ((40, 2), (41, 3)):
            cid, data = heartbeat(node, 5, mtype, 0, i, 100)
            bus.send(can.Message(arbitration_id=cid, data=data, is_extended_id=False))
        if i == 6:  # node 41 reports a fault: EMCY 0x080 + node, code 0x2310, error register 1, type 3
            b = [0x10, 0x23, 0x01, 0x03, 0, 0, 0]
            bus.send(can.Message(arbitration_id=0x080 + 41, data=bytes(b + [crc8(0x080 + 41, b)]), is_extended_id=False))
        time.sleep(0.1)
        i += 1
    bus.shutdown()
    return "%d rounds sent" % i

def report():  # robogan inventory's report (0x6A0), decoded as robogan.dbc lays it out
    rp = MSGS["InventoryReport"]
    bus = can.Bus(interface="socketcan", channel=iface,
                  can_filters=[{"can_id": rp["id"], "can_mask": 0x7FF, "extended": False}])
    mark("report.ready")
    reports = []
    for _ in until("report.done"):
        m = bus.recv(0.2)
        if m is None: continue
        f = decode(rp, m.data)
        assert m.dlc == rp["dlc"] and crc8(rp["id"], m.data[:7]) == f["Crc8"], m.data.hex()
        reports.append((f["Sequence"], f["AvailableLeg"], f["AvailableWheel"], f["AvailableLegWheel"], f["Excluded"]))
    bus.shutdown()
    assert len(reports) >= 3, reports
    seqs = [r[0] for r in reports]
    assert all((y - x) % 256 == 1 for x, y in zip(seqs, seqs[1:])), seqs
    assert reports[-1][1:] == (1, 1, 1, 0), reports[-1]
    return "%d reports, last legs/wheels/legwheels/excluded %s" % (len(reports), reports[-1][1:])

def logs():  # our candump -L fixtures through its reader; a log from its writer
    n = 0
    for path in sorted(glob.glob(fix + "/*.log")):
        for m in can.CanutilsLogReader(path):
            n += 1
            if 0x701 <= m.arbitration_id <= 0x77F and m.dlc == 8:
                assert crc8(m.arbitration_id, m.data[:7]) == m.data[7], (path, m)
    assert n > 100, n
    # two legs and a wheel; node 3 falls silent (times out) at the end
    w = can.CanutilsLogWriter(os.path.join(d, "py.log"), channel="vcan0")
    t = 1700000000.0
    for i in range(10):
        for node, mtype in ((1, 1), (2, 1), (3, 2)):
            if node == 3 and i > 5: continue
            cid, data = heartbeat(node, 5, mtype, 0, i, 100)
            w.on_message_received(can.Message(timestamp=t + i * 0.1 + node * 0.001, arbitration_id=cid, data=data, is_extended_id=False))
    w.stop()
    return "%d fixture frames read" % n

for phase in (recv, send, report, logs):
    try: result = "ok " + phase()
    except Exception: result = "bad " + " | ".join(traceback.format_exc().strip().splitlines()[-3:])
    with open(os.path.join(d, phase.__name__ + ".result.tmp"), "w") as f: f.write(result + "\n")
    os.rename(os.path.join(d, phase.__name__ + ".result.tmp"), os.path.join(d, phase.__name__ + ".result"))
PY
"$PY" "$d/client.py" "$IF" "$DBC" "$FIX" "$d" >"$d/client.out" 2>&1 &
pp=$!; pids+=($pp)
result() {  # PHASE CHECK_NAME
  wait_until 90 "python-can's $1 part" -- test -e "$d/$1.result" || { bad "$2" "$(tail -3 "$d/client.out")"; return; }
  local r; r=$(cat "$d/$1.result")
  case $r in "ok "*) ok "$2 (${r#ok })" ;; *) bad "$2" "${r#bad }" ;; esac
}

echo "== python-can receives the kit's heartbeats"
wait_until 90 "python-can to open $IF (python3 starting)" -- test -e "$d/recv.ready" -o -e "$d/import.failed"
[ -e "$d/import.failed" ] &&
  { echo "FAIL python-can: $PY cannot import can ($(cat "$d/import.failed")): install Debian package python3-can (tools/install-deps.sh)"; exit 1; }
"$K" --iface "$IF" --kit leg:2,wheel:1 --period-ms 100 --duration-ms 1500 >/dev/null 2>&1
touch "$d/recv.done"
result recv python-can-receives-heartbeats

echo "== python-can sends heartbeats and an emergency; robogan inventory understands them"
wait_until 30 "python-can to open $IF" -- test -e "$d/send.ready"
b=$(receivers "$IF")
"$R" inventory --iface "$IF" --listen-ms 2500 --json >"$d/inv.json" 2>"$d/inv.err" &
ip_=$!; pids+=($ip_)
listening "$IF" "$b" "robogan inventory"
touch "$d/send.go"
wait "$ip_"
touch "$d/send.done"
result send python-can-send
if grep -q '"available":true,[^}]*"node":40,[^}]*"type":"wheel"' "$d/inv.json" &&
   grep -q '"available":false,[^}]*"node":41,[^}]*"reason":"fault: emergency 0x2310"' "$d/inv.json" &&
   grep -q '"limits":{"leg":0,"legwheel":0,"wheel":1}' "$d/inv.json"; then
  ok python-can-sends-understood
else bad python-can-sends-understood "$(head -c 600 "$d/inv.json") $(cat "$d/inv.err")"; fi

echo "== python-can receives robogan's inventory report"
wait_until 30 "python-can to open $IF" -- test -e "$d/report.ready"
"$K" --iface "$IF" --kit leg:1,wheel:1,legwheel:1 --period-ms 100 >"$d/kit.log" 2>&1 &
kp=$!; pids+=($kp)
wait_until 30 "robogan-kit to start" -- grep -q 'period 100 ms' "$d/kit.log"
"$R" inventory --iface "$IF" --watch --report --report-period-ms 300 --duration-ms 2700 --json >/dev/null 2>&1
kill "$kp"; wait "$kp"
touch "$d/report.done"
result report python-can-receives-reports

echo "== python-can's candump -L reader and writer"
result logs python-can-reads-our-logs
"$R" inventory --replay "$d/py.log" --json >"$d/py.json" 2>"$d/py.err" &&
  grep -q '"limits":{"leg":2,"legwheel":0,"wheel":0}' "$d/py.json" && grep -q '"node":3,[^}]*"reason":"timed out' "$d/py.json" &&
  ok python-can-log-replayed || bad python-can-log-replayed "$(head -c 500 "$d/py.json") $(cat "$d/py.err")"
wait "$pp"

echo "python-can: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
