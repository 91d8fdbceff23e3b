#!/usr/bin/env bash
# Installs the Debian packages robogan builds and tests with. Idempotent: packages already
# present are left alone and apt is not touched at all when nothing is missing.
set -euo pipefail
case "${1-}" in
  "") ;;
  -h|--help) echo "usage: tools/install-deps.sh   (installs the Debian packages robogan builds and tests with; no options)"; exit 0 ;;
  *) echo "install-deps: unknown argument \"$1\" (see --help)" >&2; exit 2 ;;
esac

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libode-dev libflatbuffers-dev flatbuffers-compiler
  libcli11-dev nlohmann-json3-dev
  python3  # test scripts (bit flips, JSON checks)
  libgtest-dev libgmock-dev libbenchmark-dev googletest
  # The loader's libFuzzer target (clang++ -fsanitize=fuzzer; the runtime library is a Recommends).
  clang libclang-rt-14-dev
  # Field computers: cross compilers for the aarch64 and armhf presets, qemu-user to run their tests.
  crossbuild-essential-arm64 crossbuild-essential-armhf qemu-user
)
# CAN inventory: real-bus tests boot Debian's kernel under qemu with vcan (tests/can/real_socketcan.sh);
# can-utils and python3-can are the third-party clients; the kernel .deb itself is fetched by
# the test with apt-get download and cached in the build tree (build/*/qemu-cache).
packages+=(
  qemu-system-x86 busybox-static can-utils python3-can iproute2 file bc
)
# Scale-out: Open MPI for `mpirun -np N robogan-train ...`. Optional at build time
# (ROBOGAN_MPI=AUTO builds without it when absent); installed here so the MPI tests run.
packages+=(
  libopenmpi-dev openmpi-bin
)

# Experiments: the report's pictures are drawn with cairo.
packages+=(
  libcairo2-dev
)
# URDF of designs: urdfdom parses it in the tests (liburdfdom-dev), check_urdf checks it
# (liburdfdom-tools). Packages: dpkg-deb, dpkg-shlibdeps (dpkg-dev), systemd-analyze (systemd)
# for tools/package-test.sh; GNU time for the README's memory figure.
packages+=(
  liburdfdom-dev liburdfdom-tools dpkg-dev systemd time
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
