#!/bin/sh
# The README's two commands on a Debian 12 machine made from nothing: debootstraps bookworm
# (minbase, with its updates and security suites) into a folder, clones this repository's HEAD
# into it and runs command 1, then command 2, in a chroot, timing each. As root:
#
#   cmake/fresh_machine.sh [FOLDER]      (default /var/tmp/vkinterp-fresh, emptied first)
#
# The chroot shares this machine's kernel, CPU and network and nothing else: none of its
# packages, caches or build trees. Only committed work is tried (a clone of HEAD). The log of
# each command is kept in FOLDER/root/command-1.log and command-2.log; the folder is left for a
# look inside (chroot FOLDER) and is removed by the next run. Exit status: that of the first
# command that failed.
set -eu

repo=$(cd "$(dirname "$0")/.." && pwd)
root=${1:-/var/tmp/vkinterp-fresh}
mirror=http://deb.debian.org/debian

if [ "$(id -u)" -ne 0 ]; then
  echo "fresh_machine: run as root (debootstrap and chroot)" >&2
  exit 2
fi
if ! command -v debootstrap >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap
fi

# The README's commands, as written there: the first two lines that start with ./cmake/setup.sh.
command1=$(grep -m 1 '^\./cmake/setup\.sh' "$repo/README.md")
command2=$(grep '^\./cmake/setup\.sh' "$repo/README.md" | sed -n 2p)
if [ -z "$command1" ] || [ -z "$command2" ]; then
  echo "fresh_machine: README.md has no two commands starting with ./cmake/setup.sh" >&2
  exit 2
fi

unmount() {
  for m in dev/pts dev sys proc; do
    if mountpoint -q "$root/$m" 2>/dev/null; then umount -l "$root/$m"; fi
  done
}
trap unmount EXIT
unmount
rm -rf "$root"
mkdir -p "$root"

start=$(date +%s)
echo "fresh_machine: debootstrap bookworm (minbase) into $root"
debootstrap --variant=minbase bookworm "$root" "$mirror" >"$root.debootstrap.log" 2>&1 ||
  { tail -n 20 "$root.debootstrap.log" >&2; exit 1; }
mv "$root.debootstrap.log" "$root/root/debootstrap.log"
cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
EOF
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
mount -t sysfs sys "$root/sys"
mount --bind /dev "$root/dev"
mount --bind /dev/pts "$root/dev/pts"
git clone -q --no-hardlinks "file://$repo" "$root/root/vkinterp"
echo "fresh_machine: debootstrap and clone: $(($(date +%s) - start)) s; HEAD $(git -C "$repo" rev-parse --short HEAD)"

run() {
  n=$1 line=$2
  echo "fresh_machine: command $n: $line"
  t0=$(date +%s)
  status=0
  chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    sh -c "cd /root/vkinterp && $line" >"$root/root/command-$n.log" 2>&1 || status=$?
  t=$(($(date +%s) - t0))
  echo "fresh_machine: command $n: exit status $status in $((t / 60)) min $((t % 60)) s (log: $root/root/command-$n.log)"
  if [ "$status" -ne 0 ]; then
    tail -n 40 "$root/root/command-$n.log"
    exit "$status"
  fi
  tail -n 6 "$root/root/command-$n.log"
}
run 1 "$command1"
run 2 "$command2"
echo "fresh_machine: both commands passed"
