#!/usr/bin/env bash
# Cross-builds the field runtime, the robogan terminal and their tests for the field computers
# (presets aarch64 and armhf, cmake/*.cmake toolchains) and runs the tests under qemu-user;
# then prints the stripped sizes per target. CI runs it after the README's test command.
set -euo pipefail
usage() { echo "usage: tools/cross-test.sh [PRESET...]   (default: aarch64 armhf)"; }
for a in "$@"; do case "$a" in -h|--help) usage; exit 0 ;; esac; done
for a in "$@"; do
  case "$a" in
    -*) echo "cross-test: unknown option $a (see --help)" >&2; exit 2 ;;
    aarch64|armhf) ;;
    *) echo "cross-test: $a: not a field-computer preset (aarch64, armhf)" >&2; exit 2 ;;
  esac
done
cd "$(dirname "$0")/.."
presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(aarch64 armhf)
for p in "${presets[@]}"; do
  start=$(date +%s)
  cmake --preset "$p" >/dev/null
  cmake --build --preset "$p"
  ctest --preset "$p"
  echo "cross-test: $p built and tested under qemu-user in $(( $(date +%s) - start )) s"
done
dirs=()
[ -d build/release ] && dirs+=(build/release)
for p in "${presets[@]}"; do dirs+=("build/$p"); done
tools/runtime-sizes.sh "${dirs[@]}"
