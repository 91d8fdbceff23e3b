# Shared by the real-bus test scripts (vcan_scenarios.sh, python_can_test.sh); sourced, not run.
# PASS/FAIL counting, and waits that poll for a condition with a deadline instead of fixed sleeps,
# so a slow (emulated, loaded) machine only makes a test slower, not flaky.
pass=0 fail=0
ok() { echo "PASS $1"; pass=$((pass+1)); }
bad() { echo "FAIL $1: $2"; fail=$((fail+1)); }
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
# wait_until SECONDS WHAT -- command...: poll every 50 ms until the command succeeds; past the
# deadline a FAIL line naming WHAT.
wait_until() {
  local limit_ms=$(( $1 * 1000 )) what=$2 t0; t0=$(now_ms); shift 3
  until "$@"; do
    if [ $(( $(now_ms) - t0 )) -gt "$limit_ms" ]; then echo "FAIL waiting for $what (over $((limit_ms / 1000)) s)"; fail=$((fail+1)); return 1; fi
    sleep 0.05
  done
}
# CAN_RAW receive filters registered on interface $1, from the kernel's lists: a process that
# opened its socket adds at least one, so "more than before" means it is listening.
receivers() { cat /proc/net/can/rcvlist_* 2>/dev/null | awk -v i="$1" '$1 == i' | wc -l; }
more_receivers() { [ "$(receivers "$1")" -gt "$2" ]; }
# listening IFACE BASELINE WHAT: wait until a process started after BASELINE was taken listens.
listening() {
  if [ -r /proc/net/can/rcvlist_all ]; then wait_until 30 "$3 to listen on $1" -- more_receivers "$1" "$2"
  else sleep 1; fi
}
