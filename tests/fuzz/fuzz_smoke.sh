#!/usr/bin/env bash
# Bounded run of the loader fuzzer from seeds made here: a tiny valid model as a whole file
# (first byte even) and as a payload to be sealed (first byte odd), plus the default model's
# file. Fails on any crash, sanitizer report or timeout.
#   fuzz_smoke.sh FUZZER MAKE_TEST_MODEL SECONDS [extra libFuzzer flags]
set -eu
fuzzer=${1:?} make=${2:?} seconds=${3:?}
shift 3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/seeds" "$dir/corpus"
"$make" "$dir/tiny.rgm" 1 --tiny
{ printf '\x00'; cat "$dir/tiny.rgm"; } >"$dir/seeds/tiny_file"
{ printf '\x01'; tail -c +17 "$dir/tiny.rgm"; } >"$dir/seeds/tiny_payload"
"$make" "$dir/tiny2.rgm" 2 --tiny
{ printf '\x01'; tail -c +17 "$dir/tiny2.rgm"; } >"$dir/seeds/tiny2_payload"
rc=0
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 "$@" \
  "$dir/corpus" "$dir/seeds" >"$dir/log" 2>&1 || rc=$?
grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb|INFO: seed corpus)|ERROR|SUMMARY" "$dir/log" || true
[ "$rc" -eq 0 ] || { tail -40 "$dir/log"; echo "fuzz_smoke: fuzzer exit $rc"; exit 1; }
echo "fuzz_smoke: $(ls "$dir/corpus" | wc -l) corpus inputs, no crash"
