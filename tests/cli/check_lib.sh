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
# hold_lock DIR: another process holds DIR's run lock (as a running train would) until
# `kill $holder`; returns once it is held.
hold_lock() {
  mkdir -p "$1"
  flock -o "$1/.lock" sleep 60 & holder=$!  # -o: the lock is flock's, gone with `kill $holder`
  for _ in $(seq 200); do flock -n "$1/.lock" true || return 0; sleep 0.05; done
  bad "hold_lock: $1/.lock was never held"
}
