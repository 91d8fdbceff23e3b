#!/usr/bin/env bash
# The shell tools' own conventions (tools/*.sh): --help anywhere on the line, a bad argument is a
# usage error (exit 2, one line naming it), and a failure (exit 1) is told on stderr in words of
# the tool, not of a program it runs. Their real runs are CI's (.ci/run) or take minutes.
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
. "$(dirname "$0")/check_lib.sh"

for t in check-urdf-all compare-controllers cross-test runtime-sizes package-test; do
  check "help-$t" 0 "" -- "$root/tools/$t.sh" --help
  grep -q "^usage: tools/$t.sh" "$dir/out" && ok || bad "$t --help: no usage line on stdout: $(cat "$dir/out")"
done
check compare-unknown-long 2 "unknown option --bogus" -- "$root/tools/compare-controllers.sh" --bogus
check compare-unknown-short 2 "unknown option -x" -- "$root/tools/compare-controllers.sh" -x
check compare-help-last 0 "" -- "$root/tools/compare-controllers.sh" --json --help
check compare-bad-seeds 2 '-s "abc": expected seeds and ranges' -- "$root/tools/compare-controllers.sh" -s abc
check urdf-help-last 0 "" -- "$root/tools/check-urdf-all.sh" "$root/build/release/trainer/robogan-train" --help
check compare-no-policy 1 "-p $dir/none.rgc: no policy file there" -- "$root/tools/compare-controllers.sh" -t /bin/true -p "$dir/none.rgc"
: >"$dir/p.rgc"
check compare-no-tables 1 "$dir/gt: no such ground-truth directory" -- "$root/tools/compare-controllers.sh" -t /bin/true -p "$dir/p.rgc" -g "$dir/gt" -l "$dir"
check compare-no-learned-tables 1 "$dir/gtl: no such ground-truth directory" -- "$root/tools/compare-controllers.sh" -t /bin/true -p "$dir/p.rgc" -g "$dir" -l "$dir/gtl"
check cross-bad-preset 2 "nosuch: not a field-computer preset" -- "$root/tools/cross-test.sh" nosuch
check cross-help-last 0 "" -- "$root/tools/cross-test.sh" nosuch --help
check cross-unknown-option 2 "unknown option -x" -- "$root/tools/cross-test.sh" -x
check sizes-unknown-option 2 "unknown option --bogus" -- "$root/tools/runtime-sizes.sh" --bogus
check sizes-not-a-build 1 "$dir: not a CMake build directory" -- "$root/tools/runtime-sizes.sh" "$dir"
# A build dir whose program is not an ELF file: refused before the table's header is printed.
mkdir -p "$dir/b/runtime"
: >"$dir/b/CMakeCache.txt"; : >"$dir/b/runtime/robogan"; : >"$dir/b/runtime/librobogan_runtime.a"
check sizes-not-elf 1 "$dir/b/runtime/robogan: not an ELF program" -- "$root/tools/runtime-sizes.sh" "$dir/b"
[ ! -s "$dir/out" ] && ok || bad "runtime-sizes printed before its error: $(cat "$dir/out")"
check package-unknown-option 2 "unknown option --bogus" -- "$root/tools/package-test.sh" --bogus

# check-urdf-all with a robogan-train whose URDF check_urdf rejects, then with one whose urdf
# command fails: exit 1, nothing on stdout, and the first line on stderr says which.
if command -v check_urdf >/dev/null; then
  printf '#!/bin/sh\nfor a; do [ "$p" = --out ] && echo "<robot" >"$a"; p=$a; done\n' >"$dir/bad-urdf"
  printf '#!/bin/sh\necho "robogan-train: it broke" >&2; exit 1\n' >"$dir/failing"
  chmod +x "$dir/bad-urdf" "$dir/failing"
  for fake in bad-urdf failing; do
    "$root/tools/check-urdf-all.sh" "$dir/$fake" >"$dir/out" 2>"$dir/err"; rc=$?
    case $fake in bad-urdf) want="^check-urdf-all: check_urdf rejects [nlwb]\{6\}:$" ;; *) want="^check-urdf-all: $dir/failing urdf --design [nlwb]\{6\} failed:$" ;; esac
    [ "$rc" -eq 1 ] && [ ! -s "$dir/out" ] && head -1 "$dir/err" | grep -q "$want" && ! grep -q "xargs" "$dir/err" && ok ||
      bad "check-urdf-all with $fake: exit $rc, stdout '$(cat "$dir/out")', stderr: $(head -3 "$dir/err")"
  done
else
  bad "check_urdf not found: install Debian package liburdfdom-tools (tools/install-deps.sh)"
fi

echo "tools_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
