#!/usr/bin/env bash
# Builds the Debian packages from existing build trees (cpack; no rebuild) and checks them, then
# the installed tree as another program sees it. CI runs it after tools/cross-test.sh.
#   1. per build dir: robogan-runtime (and robogan-trainer from the release tree); dpkg-deb
#      says their architecture, dependencies and contents; the binaries are of that
#      architecture and need no newer C/C++ library than the package depends on
#   2. the amd64 robogan-runtime unpacked into a scratch root: `robogan design` runs from there
#      on the shipped model, answers as the build tree does, and says one line when the model
#      is gone; the systemd unit names the installed program
#   3. `cmake --install` into a scratch prefix; tests/consumer configured against it with
#      find_package(robogan) runs one design query through the public API and gets the answer
#      of the installed `robogan design`; cross-compiled against each unpacked arm64 and armhf
#      package and run under qemu-user, it gives the same design
#   4. a tree configured without its model is refused in one line
set -euo pipefail
usage() {
  cat <<'EOF'
usage: tools/package-test.sh [BUILD_DIR...]
  Packages and checks the given build trees (default: build/release build/aarch64 build/armhf,
  those that exist; build/release is required). Prints the packages and their sizes.
EOF
}
dirs=()
for a in "$@"; do
  case "$a" in
    -h|--help) usage; exit 0 ;;
    -*) echo "package-test: unknown option $a (see --help)" >&2; exit 2 ;;
    *) dirs+=("$a") ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
if [ ${#dirs[@]} -eq 0 ]; then
  for d in release aarch64 armhf; do [ -f "build/$d/CMakeCache.txt" ] && dirs+=("build/$d"); done
fi
[ -f build/release/CMakeCache.txt ] || { echo "package-test: build/release: not built (cmake --preset release && cmake --build --preset release)" >&2; exit 1; }
start=$(date +%s)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
# expect NAME COND-COMMAND...: counts the check
expect() { local name=$1; shift; if "$@"; then ok; else bad "$name"; fi; }

# GLIBC_2.34 -> 2.34: the newest symbol version a binary needs from a library (the build's own
# objdump, which reads its target's binaries).
newest_version() {  # newest_version PREFIX FILE...
  local prefix=$1; shift
  "$objdump" -T "$@" 2>/dev/null | grep -o "${prefix}[0-9.]*" | sed "s/^$prefix//" | sort -V | tail -1
}

runtime_deb_amd64=""
cross_roots=()  # ARCH:DIR of the unpacked cross-built runtime packages
for d in "${dirs[@]}"; do
  [ -f "$d/CPackConfig.cmake" ] || { bad "$d: no CPackConfig.cmake (configure it again)"; continue; }
  rm -rf "$d/packages"
  if ! cpack --config "$d/CPackConfig.cmake" -B "$d/packages" >"$tmp/cpack.log" 2>&1; then
    bad "$d: cpack failed"; cat "$tmp/cpack.log"; continue
  fi
  objdump=$(sed -n 's/^CMAKE_OBJDUMP:FILEPATH=//p' "$d/CMakeCache.txt")
  [ -x "$objdump" ] || objdump=objdump
  machine=$(readelf -h "$d/runtime/robogan" | sed -n 's/^ *Machine: *//p')
  case "$machine" in *X86-64*) want=amd64 ;; *AArch64*) want=arm64 ;; *ARM*) want=armhf ;; *) want=unknown ;; esac
  for deb in "$d"/packages/*.deb; do
    name=$(dpkg-deb -f "$deb" Package) arch=$(dpkg-deb -f "$deb" Architecture) depends=$(dpkg-deb -f "$deb" Depends)
    expect "$deb: architecture $arch, want $want" [ "$arch" = "$want" ]
    expect "$deb: file name" [ "$(basename "$deb")" = "${name}_$(dpkg-deb -f "$deb" Version)_${arch}.deb" ]
    dpkg-deb -c "$deb" | awk '{print $NF}' | sed 's|^\./|/|' >"$tmp/contents"
    x="$tmp/x-$name-$arch"
    mkdir -p "$x" && dpkg-deb -x "$deb" "$x"
    case "$name" in
      robogan-runtime)
        libdir=$(find "$x/usr/lib" -name librobogan_runtime.a -printf '%h\n' | head -1)
        for f in /usr/bin/robogan /usr/bin/robogan-kit /usr/share/robogan/default.rgm /usr/share/robogan/robogan.dbc \
                 /usr/share/robogan/default.md /usr/lib/systemd/system/robogan-inventory@.service \
                 /usr/include/robogan/runtime/sampler.hpp /usr/include/robogan/can/tracker.hpp /usr/include/robogan/design.hpp \
                 "${libdir#"$x"}/librobogan_runtime.a" "${libdir#"$x"}/librobogan_can.a" "${libdir#"$x"}/cmake/robogan/robogan-config.cmake"; do
          expect "$deb lacks $f" grep -qxF "$f" "$tmp/contents"
        done
        expect "$deb: robogan-train does not belong here" sh -c "! grep -q robogan-train '$tmp/contents'"
        expect "$deb: model differs from the tree's" cmp -s "$x/usr/share/robogan/default.rgm" models/default.rgm
        expect "$deb: unit does not run /usr/bin/robogan inventory --iface %i" \
          grep -qxF 'ExecStart=/usr/bin/robogan inventory --iface %i --watch --report --json' "$x/usr/lib/systemd/system/robogan-inventory@.service"
        for s in postinst prerm postrm; do
          dpkg-deb --ctrl-tarfile "$deb" | tar -x -O "./$s" >"$tmp/$s" 2>/dev/null || true
          expect "$deb: maintainer script $s" sh -n "$tmp/$s"
        done
        # postinst with systemd present (a stand-in directory) and a systemctl that logs its calls:
        # an upgrade restarts the running inventory services, a first install starts none.
        mkdir -p "$tmp/sd/run" "$tmp/sd/bin"
        printf '#!/bin/sh\necho "$*" >>"%s"\n' "$tmp/sd/calls" >"$tmp/sd/bin/systemctl" && chmod +x "$tmp/sd/bin/systemctl"
        sed "s|/run/systemd/system|$tmp/sd/run|" "$tmp/postinst" >"$tmp/sd/postinst"
        rm -f "$tmp/sd/calls"; PATH="$tmp/sd/bin:$PATH" sh "$tmp/sd/postinst" configure 0.0.9
        expect "$deb: postinst of an upgrade does not restart the inventory services" grep -qF "try-restart robogan-inventory@*.service" "$tmp/sd/calls"
        rm -f "$tmp/sd/calls"; PATH="$tmp/sd/bin:$PATH" sh "$tmp/sd/postinst" configure
        expect "$deb: postinst of a first install restarts services" sh -c "! grep -q try-restart '$tmp/sd/calls'"
        bins=("$x/usr/bin/robogan" "$x/usr/bin/robogan-kit")
        if [ "$want" = amd64 ]; then runtime_deb_amd64=$deb; else cross_roots+=("$want:$x"); fi ;;
      robogan-trainer)
        expect "$deb lacks /usr/bin/robogan-train" grep -qxF /usr/bin/robogan-train "$tmp/contents"
        expect "$deb: depends on ODE and cairo ($depends)" sh -c "echo '$depends' | grep -q 'libode' && echo '$depends' | grep -q 'libcairo2'"
        expect "$deb lacks /usr/share/robogan/controller.rgc" grep -qxF /usr/share/robogan/controller.rgc "$tmp/contents"
        expect "$deb: the unpacked robogan-train drives with its shipped controller" \
          sh -c "'$x/usr/bin/robogan-train' eval --design bbbbbb --terrain-seed 3 --duration 1 --controller learned >/dev/null"
        bins=("$x/usr/bin/robogan-train") ;;
      *) bad "$deb: unexpected package $name"; continue ;;
    esac
    for b in "${bins[@]}"; do
      m=$(readelf -h "$b" | sed -n 's/^ *Machine: *//p')
      expect "$b: machine $m in a $arch package" [ "$m" = "$machine" ]
      expect "$b: not stripped" sh -c "! readelf -S '$b' | grep -q '\.symtab'"
    done
    # The C and C++ libraries: what the binaries need is no newer than the dependency says.
    libc=$(echo "$depends" | sed -n 's/.*libc6 (>= \([0-9.]*\)).*/\1/p')
    libstdcxx=$(echo "$depends" | sed -n 's/.*libstdc++6 (>= \([0-9.]*\)).*/\1/p')
    need_libc=$(newest_version GLIBC_ "${bins[@]}")
    need_cxx=$(newest_version GLIBCXX_3.4. "${bins[@]}")
    expect "$deb: no GLIBC/GLIBCXX symbol versions read with $objdump" sh -c "[ -n '$need_libc' ] && [ -n '$need_cxx' ]"
    expect "$deb: needs GLIBC $need_libc, depends on libc6 >= '$libc'" sh -c "[ -n '$libc' ] && printf '%s\n%s\n' '$need_libc' '$libc' | sort -V -C"
    # GLIBCXX_3.4.30 is GCC 12's libstdc++, 3.4.29 GCC 11's (and so on, one per major release).
    expect "$deb: needs GLIBCXX_3.4.$need_cxx, depends on libstdc++6 >= '$libstdcxx'" \
      sh -c "[ -n '$libstdcxx' ] && [ '$need_cxx' -le \$(( ${libstdcxx%%.*} + 18 )) ]"
    printf 'package-test: %-40s %8d bytes  %s\n' "$(basename "$deb")" "$(stat -c %s "$deb")" "Depends: $depends"
  done
done
[ -n "$runtime_deb_amd64" ] || bad "no amd64 robogan-runtime package (build/release)"

# 2. The amd64 package unpacked into a scratch root: robogan runs from there on its own model.
if [ -n "$runtime_deb_amd64" ]; then
  r="$tmp/root"
  mkdir -p "$r" "$tmp/no-models"
  dpkg-deb -x "$runtime_deb_amd64" "$r"
  export ROBOGAN_MODEL_DIR="$tmp/no-models"  # nothing installed: the shipped model answers
  q=(design --terrain-seed 7 --max leg=2,wheel=4,legwheel=0 --json)
  if "$r/usr/bin/robogan" "${q[@]}" >"$tmp/pkg.json" 2>"$tmp/err" && build/release/runtime/robogan "${q[@]}" >"$tmp/tree.json"; then
    expect "packaged robogan design: model, answer" python3 - "$tmp/pkg.json" "$tmp/tree.json" "$r/usr/share/robogan/default.rgm" <<'PY'
import json, sys
pkg, tree = (json.load(open(p)) for p in sys.argv[1:3])
assert pkg["model"] == sys.argv[3], pkg["model"]
assert [d["design"] for d in pkg["designs"]] == [d["design"] for d in tree["designs"]], (pkg["designs"], tree["designs"])
assert pkg["designs"][0]["assembly"]["left_over"]["leg"] is not None
PY
  else bad "packaged robogan design failed"; cat "$tmp/err"; fi
  rm "$r/usr/share/robogan/default.rgm"
  "$r/usr/bin/robogan" design --terrain-seed 7 >/dev/null 2>"$tmp/err" && rc=0 || rc=$?
  expect "package without its model: exit $rc, want 1, one line: $(cat "$tmp/err")" \
    sh -c "[ $rc -eq 1 ] && [ \$(wc -l <'$tmp/err') -eq 1 ] && grep -qF 'shipped $r/usr/share/robogan/default.rgm is missing' '$tmp/err'"
  if command -v systemd-analyze >/dev/null; then
    cp "$r/usr/lib/systemd/system/robogan-inventory@.service" "$tmp/"
    sed -i "s|ExecStart=/usr/bin/robogan|ExecStart=$r/usr/bin/robogan|" "$tmp/robogan-inventory@.service"
    expect "systemd-analyze verify robogan-inventory@can0.service" \
      sh -c "cd '$tmp' && SYSTEMD_LOG_LEVEL=err systemd-analyze verify --man=no './robogan-inventory@.service' >'$tmp/verify' 2>&1 || { cat '$tmp/verify'; false; }"
  fi
fi

# 3. cmake --install into a scratch prefix; a program outside the tree links the runtime.
p="$tmp/prefix"
cmake --install build/release --prefix "$p" --component runtime >/dev/null
expect "installed tree: unit names $p/bin/robogan" grep -qF "ExecStart=$p/bin/robogan inventory" "$p/lib/systemd/system/robogan-inventory@.service"
if cmake -S tests/consumer -B "$tmp/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$p" -DCMAKE_BUILD_TYPE=Release >"$tmp/consumer.log" 2>&1 &&
   cmake --build "$tmp/consumer" >>"$tmp/consumer.log" 2>&1; then
  mine=$("$tmp/consumer/robogan_consumer" "$p/share/robogan/default.rgm" 7 leg=2,wheel=4,legwheel=0)
  theirs=$("$p/bin/robogan" design --terrain-seed 7 --max leg=2,wheel=4,legwheel=0 --count 1 --json |
           python3 -c 'import json,sys; d=json.load(sys.stdin)["designs"][0]; print(d["design"], "%.9g" % d["probability"])')
  expect "consumer answers '$mine', installed robogan '$theirs'" [ "$mine" = "$theirs" ]
else
  bad "tests/consumer against $p"; cat "$tmp/consumer.log"
fi

# The cross-built packages: the same consumer, cross-compiled against the unpacked package
# (its CMake package in lib/<multiarch>), run under qemu-user, gives the same design.
declare -A toolchain_of=([arm64]=aarch64-linux-gnu [armhf]=arm-linux-gnueabihf)
declare -A qemu_of=([arm64]=qemu-aarch64 [armhf]=qemu-arm)
for entry in "${cross_roots[@]}"; do
  arch=${entry%%:*} x=${entry#*:} triple=${toolchain_of[${entry%%:*}]}
  [ -n "${mine:-}" ] || break
  tc=cmake/$triple.cmake
  if cmake -S tests/consumer -B "$tmp/consumer-$arch" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$root/$tc" -DCMAKE_PREFIX_PATH="$x/usr" \
       -DCMAKE_BUILD_TYPE=Release >"$tmp/consumer-$arch.log" 2>&1 && cmake --build "$tmp/consumer-$arch" >>"$tmp/consumer-$arch.log" 2>&1; then
    theirs_arch=$("${qemu_of[$arch]}" -L "/usr/$triple" "$tmp/consumer-$arch/robogan_consumer" "$x/usr/share/robogan/default.rgm" 7 leg=2,wheel=4,legwheel=0)
    expect "$arch consumer answers '$theirs_arch', amd64 '$mine'" [ "${theirs_arch%% *}" = "${mine%% *}" ]
  else
    bad "tests/consumer cross-built against the $arch package"; cat "$tmp/consumer-$arch.log"
  fi
  # The packaged robogan under qemu-user answers as amd64's does to the last bit, probabilities
  # and predicted J included (CMakeLists.txt builds every target with -ffp-contract=off).
  for query in "--terrain-seed 1003 --count 10" "--terrain-seed 7 --max wheel=0 --count 5" \
               "--terrain-seed 2001 --max leg=1,wheel=2 --count 5 --hedge 2" "--terrain-seed 41 --max legwheel=1 --count 3 --mode filter"; do
    # shellcheck disable=SC2086
    "${qemu_of[$arch]}" -L "/usr/$triple" "$x/usr/bin/robogan" design --model "$x/usr/share/robogan/default.rgm" $query --json \
      >"$tmp/answer-$arch.json" 2>"$tmp/err" || { bad "$arch robogan design $query: $(cat "$tmp/err")"; continue; }
    # shellcheck disable=SC2086
    build/release/runtime/robogan design --model models/default.rgm $query --json >"$tmp/answer-amd64.json"
    expect "$arch robogan design $query: the amd64 answer" python3 - "$tmp/answer-$arch.json" "$tmp/answer-amd64.json" <<'PY'
import json, sys
theirs, mine = (json.load(open(p)) for p in sys.argv[1:3])
for d in (theirs, mine):
    d.pop("timing_us"), d.pop("model")
assert theirs == mine and mine["designs"], [(a["design"], a["probability"], b["design"], b["probability"])
                                            for a, b in zip(theirs["designs"], mine["designs"]) if a != b][:3]
PY
  done
done

# 4. A tree without its model is refused at configure time, in one line naming the file.
cmake -S . -B "$tmp/nomodel" -DROBOGAN_MODEL="$tmp/missing.rgm" >"$tmp/out" 2>"$tmp/err" && rc=0 || rc=$?
expect "configure without a model: exit $rc, want non-zero, naming it" \
  sh -c "[ $rc -ne 0 ] && [ \$(grep -c 'missing.rgm' '$tmp/err') -eq 1 ] && grep -qF 'ROBOGAN_MODEL=$tmp/missing.rgm: no such model file' '$tmp/err'"

echo "package-test: done in $(( $(date +%s) - start )) s"
echo "package-test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
