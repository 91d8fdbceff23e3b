#!/usr/bin/env bash
# Runs a test script against real SocketCAN. Directly, when this kernel has vcan and we are
# root; otherwise inside qemu booting Debian's kernel (this machine's kernel has no CAN): the host's / is shared
# read-only over 9p and the guest chroots into it, so every host path (binaries, /usr, python3)
# is the same inside; a vcan interface is created first. no_timer_check: a starved TCG guest
# otherwise can panic with "IO-APIC + timer doesn't work".
#   usage: real_socketcan.sh CACHE_DIR SCRIPT [ARGS...]   (the script finds the bus in $IFACE)
# With REAL_SOCKETCAN_KEEP=DIR, files the script writes to $RG_KEEP are copied to DIR.
# Exit: 0 pass, 1 fail. A missing prerequisite is a failure naming what to install; never a skip.
set -u
cache=${1:?usage: real_socketcan.sh CACHE_DIR SCRIPT [ARGS...]}
script=${2:?usage: real_socketcan.sh CACHE_DIR SCRIPT [ARGS...]}
shift 2
script=$(realpath "$script")
mkdir -p "$cache"
cache=$(realpath "$cache")
say() { echo "real_socketcan: $*"; }
need() { command -v "$1" >/dev/null 2>&1 || { say "FAIL: $1 not found: install Debian package $2 (tools/install-deps.sh)"; exit 1; }; }
for tool in candump:can-utils cansend:can-utils cangen:can-utils ip:iproute2 timeout:coreutils bc:bc file:file; do need "${tool%%:*}" "${tool#*:}"; done

# 1. This kernel has vcan: run directly.
probe=rgprobe$$
if [ "$(id -u)" -eq 0 ] && ip link add dev "$probe" type vcan 2>/dev/null; then
  ip link del "$probe"
  export IFACE=rgvcan$$
  [ -n "${REAL_SOCKETCAN_KEEP:-}" ] && mkdir -p "$REAL_SOCKETCAN_KEEP" && export RG_KEEP=$(realpath "$REAL_SOCKETCAN_KEEP")
  ip link add dev "$IFACE" type vcan && ip link set "$IFACE" up
  say "this kernel has vcan: running $script on $IFACE directly"
  timeout --kill-after=5 "${REAL_SOCKETCAN_TIMEOUT_S:-280}" bash "$script" "$@"
  rc=$?
  ip link del "$IFACE" 2>/dev/null
  exit $rc
fi

# 2. Otherwise qemu with a Debian kernel.
need qemu-system-x86_64 qemu-system-x86
busybox=$(command -v busybox || true)
[ -n "$busybox" ] && file -L "$busybox" 2>/dev/null | grep -q 'statically linked' ||
  { [ -x /bin/busybox ] && busybox=/bin/busybox; }
[ -x "$busybox" ] || { say "FAIL: busybox not found: install Debian package busybox-static (tools/install-deps.sh)"; exit 1; }

exec 9>"$cache/.lock"
flock 9  # parallel tests share the cache
pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
if [ -z "$pkg" ]; then
  apt-get update -qq >/dev/null 2>&1
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
fi
[ -n "$pkg" ] || { say "FAIL: apt-cache knows no linux-image-amd64 kernel package: run apt-get update (Debian package lists are needed to fetch the kernel)"; exit 1; }
kdir=$cache/$pkg
if [ ! -f "$kdir/vmlinuz" ]; then
  deb=$(ls "$cache/$pkg"_*.deb 2>/dev/null | head -1)
  if [ -z "$deb" ]; then
    say "fetching $pkg (about 70 MB, once; cached in $cache)"
    if ! out=$(cd "$cache" && timeout 300 apt-get download "$pkg" 2>&1); then
      say "FAIL: cannot fetch kernel package $pkg with apt-get download (needs Debian's archive): $(echo "$out" | grep -v '^W:' | tail -1)"
      exit 1
    fi
    deb=$(ls "$cache/$pkg"_*.deb | head -1)
  fi
  rm -rf "$kdir.tmp" && mkdir -p "$kdir.tmp"
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$kdir.tmp" --wildcards './boot/vmlinuz-*' \
    '*/kernel/net/can/*' '*/drivers/net/can/vcan.ko' '*/drivers/net/can/vxcan.ko' '*/drivers/net/can/dev/*' \
    '*/kernel/net/9p/*' '*/kernel/fs/9p/*' '*/kernel/fs/netfs/*' '*/kernel/fs/fscache/*' '*/kernel/drivers/virtio/*' ||
    { say "FAIL: cannot unpack $deb"; exit 1; }
  mv "$kdir.tmp"/boot/vmlinuz-* "$kdir.tmp/vmlinuz" && rm -rf "$kdir" && mv "$kdir.tmp" "$kdir"
  rm -f "$deb"
fi
# PVH: the uncompressed kernel (an ELF with the Xen PVH entry note) boots without the bzImage's
# in-guest decompression, seconds under TCG. Made once; the bzImage is the fallback.
if [ ! -f "$kdir/vmlinux" ] && command -v xz >/dev/null 2>&1; then
  off=$(LC_ALL=C grep -abo $'\xfd7zXZ' "$kdir/vmlinuz" 2>/dev/null | head -1 | cut -d: -f1)
  if [ -n "$off" ] && tail -c +$((off + 1)) "$kdir/vmlinuz" | xz -dc 2>/dev/null >"$kdir/vmlinux.tmp"; [ -s "$kdir/vmlinux.tmp" ] &&
     readelf -n "$kdir/vmlinux.tmp" 2>/dev/null | grep -q 'Xen.*(0x00000012)'; then
    mv "$kdir/vmlinux.tmp" "$kdir/vmlinux"
  else
    rm -f "$kdir/vmlinux.tmp"
  fi
fi
kernel=$kdir/vmlinuz
[ -f "$kdir/vmlinux" ] && kernel=$kdir/vmlinux

# The initramfs: static busybox, the modules, and an /init that mounts the host and runs the test.
init=$(cat <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
m=$(echo /lib/modules/*/kernel)
for mod in net/can/can net/can/can-raw net/can/can-bcm net/can/can-gw drivers/net/can/dev/can-dev \
           drivers/net/can/vcan drivers/net/can/vxcan drivers/virtio/virtio_ring drivers/virtio/virtio \
           drivers/virtio/virtio_pci_modern_dev drivers/virtio/virtio_pci_legacy_dev drivers/virtio/virtio_pci \
           net/9p/9pnet net/9p/9pnet_virtio fs/netfs/netfs fs/fscache/fscache fs/9p/9p; do
  [ -f "$m/$mod.ko" ] && insmod "$m/$mod.ko" 2>/dev/null
done
out=$(sed -n 's/.*rg.out=\([^ ]*\).*/\1/p' /proc/cmdline)
report() { printf "\\$(printf %o "$1")" | dd of=/dev/port bs=1 seek=244 count=1 2>/dev/null; poweroff -f; }
mkdir -p /host
mount -t 9p -o trans=virtio,version=9p2000.L,ro hostroot /host || { echo "guest: cannot mount the host's /"; report 2; }
mount -t 9p -o trans=virtio,version=9p2000.L out "/host$out" || { echo "guest: cannot mount $out"; report 2; }
mount -t proc proc /host/proc; mount -t sysfs sys /host/sys; mount -t devtmpfs dev /host/dev
mount -t tmpfs tmp /host/tmp; mount -t tmpfs run /host/run
ip link set lo up
chroot /host /bin/bash "$out/run.sh"
rc=$?
echo "$rc" > "/host$out/rc"
sync
report "$rc"
INIT
)
initrd=$kdir/initrd-$(echo "$init" | md5sum | cut -c1-12).gz
if [ ! -f "$initrd" ]; then
  root=$(mktemp -d)
  mkdir -p "$root/bin" "$root/proc" "$root/sys" "$root/dev"
  cp "$busybox" "$root/bin/busybox"
  cp -r "$kdir/lib" "$root/lib"
  printf '%s\n' "$init" >"$root/init" && chmod +x "$root/init"
  (cd "$root" && find . | "$busybox" cpio -o -H newc 2>/dev/null | gzip -1 >"$initrd.tmp") && mv "$initrd.tmp" "$initrd"
  rm -rf "$root"
fi
flock -u 9

out=$(mktemp -d "$cache/run.XXXXXX")
trap 'rm -rf "$out"' EXIT
{
  # RG_OWN_CLOCK: the guest's clock is its own, so a scenario may step it.
  echo "export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin IFACE=vcan0 HOME=/tmp RG_KEEP=$out/keep RG_OWN_CLOCK=1"
  echo "mkdir -p $out/keep"
  echo "ip link add dev vcan0 type vcan && ip link set vcan0 up || exit 3"
  printf 'cd %q && exec bash %q' "$PWD" "$script"
  printf ' %q' "$@"
  echo
} >"$out/run.sh"
say "booting $pkg ($(basename "$kernel")) under qemu (no KVM) to run $(basename "$script")"
t0=$(date +%s.%N)
timeout --kill-after=5 "${REAL_SOCKETCAN_TIMEOUT_S:-280}" qemu-system-x86_64 -m 512M -smp 1 -nographic -no-reboot \
  -nodefaults -serial stdio -net none -device isa-debug-exit,iobase=0xf4,iosize=0x01 \
  -kernel "$kernel" -initrd "$initrd" -append "console=ttyS0 quiet loglevel=3 panic=-1 no_timer_check rg.out=$out" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
  -virtfs local,path="$out",mount_tag=out,security_model=none,multidevs=remap </dev/null
qrc=$?
say "qemu wall time $(echo "$(date +%s.%N) - $t0" | bc) s"
if [ "$qrc" -eq 124 ] || [ "$qrc" -eq 137 ]; then say "FAIL: qemu did not finish within ${REAL_SOCKETCAN_TIMEOUT_S:-280} s"; exit 1; fi
[ -f "$out/rc" ] || { say "FAIL: the guest never reported (qemu exit $qrc)"; exit 1; }
rc=$(cat "$out/rc")
if [ -n "${REAL_SOCKETCAN_KEEP:-}" ]; then mkdir -p "$REAL_SOCKETCAN_KEEP" && cp -r "$out/keep/." "$REAL_SOCKETCAN_KEEP/"; fi
[ "$rc" -eq 0 ] || say "FAIL: the test script exited $rc in the guest"
exit "$rc"
