#!/usr/bin/env bash
# Prints the stripped sizes of the field runtime (librobogan_runtime.a, and the code and data
# it contributes) and of the `robogan` terminal, for each given build directory (default: the
# release, aarch64 and armhf preset directories that exist). Uses each build's own strip.
set -euo pipefail
usage() {
  cat <<'EOF'
usage: tools/runtime-sizes.sh [--json] [BUILD_DIR...]
  Stripped sizes of librobogan_runtime.a and robogan per build directory
  (default: build/release build/aarch64 build/armhf, those that exist).
  --json  one JSON object per line instead of the table
EOF
}
json=0
dirs=()
for a in "$@"; do
  case "$a" in
    -h|--help) usage; exit 0 ;;
    --json) json=1 ;;
    -*) echo "runtime-sizes: unknown option $a (see --help)" >&2; exit 2 ;;
    *) dirs+=("$a") ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
if [ ${#dirs[@]} -eq 0 ]; then
  for d in release aarch64 armhf; do [ -d "$root/build/$d" ] && dirs+=("$root/build/$d"); done
  [ ${#dirs[@]} -gt 0 ] || { echo "runtime-sizes: no build directory under $root/build; build a preset first" >&2; exit 1; }
fi
# Every directory is checked before anything is printed: no table header above an error.
for d in "${dirs[@]}"; do
  [ -f "$d/CMakeCache.txt" ] || { echo "runtime-sizes: $d: not a CMake build directory (no CMakeCache.txt)" >&2; exit 1; }
  for f in "$d/runtime/librobogan_runtime.a" "$d/runtime/robogan"; do
    [ -f "$f" ] || { echo "runtime-sizes: $f: missing; build $d first" >&2; exit 1; }
  done
  readelf -h "$d/runtime/robogan" >/dev/null 2>&1 || { echo "runtime-sizes: $d/runtime/robogan: not an ELF program; build $d again" >&2; exit 1; }
  strip=$(sed -n 's/^CMAKE_STRIP:FILEPATH=//p' "$d/CMakeCache.txt")
  [ -x "$strip" ] || { echo "runtime-sizes: $d/CMakeCache.txt: no usable CMAKE_STRIP" >&2; exit 1; }
done
# A JSON string of any directory name.
json_string() { python3 -c 'import json, sys; print(json.dumps(sys.argv[1]))' "$1"; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

[ "$json" -eq 1 ] || printf '%-10s %16s %18s %14s\n' target "lib stripped B" "lib text+data+bss" "robogan B"
for d in "${dirs[@]}"; do
  cache="$d/CMakeCache.txt"
  lib="$d/runtime/librobogan_runtime.a" exe="$d/runtime/robogan"
  strip=$(sed -n 's/^CMAKE_STRIP:FILEPATH=//p' "$cache")
  sizecmd="${strip%strip}size"
  arch=$(readelf -h "$exe" | sed -n 's/^ *Machine: *//p')
  case "$arch" in
    *X86-64*) arch=x86-64 ;; *AArch64*) arch=aarch64 ;; *ARM*) arch=armhf ;;
  esac
  cp "$lib" "$tmp/lib.a" && "$strip" --strip-unneeded "$tmp/lib.a"
  cp "$exe" "$tmp/robogan" && "$strip" "$tmp/robogan"
  lib_b=$(stat -c %s "$tmp/lib.a")
  exe_b=$(stat -c %s "$tmp/robogan")
  # text + data + bss of the archive's objects (what the runtime adds to a program)
  code_b=$("$sizecmd" -t "$lib" | awk '/\(TOTALS\)/ {print $1 + $2 + $3}')
  if [ "$json" -eq 1 ]; then
    printf '{"target":"%s","build_dir":%s,"lib_stripped_bytes":%d,"lib_text_data_bss_bytes":%d,"robogan_stripped_bytes":%d}\n' \
      "$arch" "$(json_string "$d")" "$lib_b" "$code_b" "$exe_b"
  else
    printf '%-10s %16d %18d %14d\n' "$arch" "$lib_b" "$code_b" "$exe_b"
  fi
done
