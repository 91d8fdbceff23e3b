# Shared by the command-line tests (source it after setting $dir to a scratch directory):
#   check NAME EXPECTED_RC STDERR_SUBSTRING -- command...
# runs the command with stdout in $dir/out and stderr in $dir/err, and counts a failure when the
# exit code differs, stderr lacks the substring, or a failing command's error is not one line.
pass=0 fail=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
check() {
  local name=$1 want=$2 needle=$3; shift 4
  "$@" >"$dir/out" 2>"$dir/err"; local rc=$?
  if [ "$rc" -ne "$want" ]; then bad "$name: exit $rc, want $want"; cat "$dir/err"; return; fi
  if [ -n "$needle" ] && ! grep -qF -- "$needle" "$dir/err"; then bad "$name: stderr lacks '$needle':"; cat "$dir/err"; return; fi
  if [ "$want" -ne 0 ] && [ "$(wc -l <"$dir/err")" -ne 1 ]; then bad "$name: error is not one line"; cat "$dir/err"; return; fi
  ok
}
# hold_lock DIR: another process holds DIR's lock (as a running train would) until
# `kill $holder`; returns once it is held.
# blocked_on_lock PID: PID waits for an flock (a "->" line of /proc/locks); false after 10 s.
blocked_on_lock() {
  for _ in $(seq 200); do grep -qE -- "-> +FLOCK +ADVISORY +WRITE +$1 " /proc/locks && return 0; sleep 0.05; done
  return 1
}
hold_lock() {
  mkdir -p "$1"
  # The killed process is the one holding it: no child left to keep the lock (or ctest) waiting.
  sh -c 'exec 9>>"$1" && flock 9 && exec sleep 60' hold_lock "$1/.lock" & holder=$!
  for _ in $(seq 200); do flock -n "$1/.lock" true || return 0; sleep 0.05; done
  bad "hold_lock: $1/.lock was never held"
}
