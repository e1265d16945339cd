#!/bin/sh
# The README's two commands, each on a Debian 12 machine made from nothing: for each command it
# debootstraps bookworm (minbase) into FOLDER/machine, brings it up to date from the updates and
# security suites as an installed machine is, clones this repository's HEAD into it and runs the
# command in a chroot, timing it. As root:
#
#   cmake/fresh_machine.sh [FOLDER]      (default /var/tmp/vkinterp-fresh)
#
# The chroot shares this machine's kernel, CPU and network and nothing else: none of its
# packages, caches or build trees (only the certificate authorities added to this machine, which
# its network may need). Only committed work is tried (a clone of HEAD). The commands
# run as root, as on a machine without sudo. The logs stay in FOLDER (debootstrap-N.log,
# command-N.log), the second machine in FOLDER/machine for a look inside (chroot
# FOLDER/machine); the next run empties FOLDER, which it refuses to do unless an earlier run
# made it. Exit status: that of the first command that failed.
set -eu

repo=$(cd "$(dirname "$0")/.." && pwd)
folder=$(realpath -m "${1:-/var/tmp/vkinterp-fresh}")
root=$folder/machine
marker=$folder/.vkinterp-fresh-machine
mirror=http://deb.debian.org/debian

if [ "$(id -u)" -ne 0 ]; then
  echo "fresh_machine: run as root (debootstrap and chroot)" >&2
  exit 2
fi
if [ -e "$folder" ] && [ ! -e "$marker" ] && [ -n "$(ls -A "$folder")" ]; then
  echo "fresh_machine: $folder is not empty and was not made by this script; give another folder" >&2
  exit 2
fi
if ! command -v debootstrap >/dev/null 2>&1; then
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap
fi

# The README's commands, as written there: the first two lines that start with ./cmake/setup.sh.
command1=$(grep -m 1 '^\./cmake/setup\.sh' "$repo/README.md")
command2=$(grep '^\./cmake/setup\.sh' "$repo/README.md" | sed -n 2p)
if [ -z "$command1" ] || [ -z "$command2" ]; then
  echo "fresh_machine: README.md has no two commands starting with ./cmake/setup.sh" >&2
  exit 2
fi

# Stops what still runs inside the machine (a command interrupted by Ctrl-C or a signal), then
# detaches its mounts: /dev and /proc must never be left inside a folder that rm -rf empties.
stop_and_unmount() {
  for p in /proc/[0-9]*; do
    case $(readlink "$p/root" 2>/dev/null) in
      "$root" | "$root"/*) kill -9 "${p#/proc/}" 2>/dev/null || true ;;
    esac
  done
  for m in dev/shm dev/pts dev sys proc; do
    if mountpoint -q "$root/$m" 2>/dev/null; then umount -l "$root/$m"; fi
  done
}
trap stop_and_unmount EXIT
trap 'exit 130' INT TERM HUP

# A new machine in $root: what debootstrap makes, brought up to date, with this repository.
make_machine() {
  n=$1
  stop_and_unmount
  if grep -qF " $root/" /proc/mounts; then
    echo "fresh_machine: something is still mounted under $root; not removing it" >&2
    exit 1
  fi
  rm -rf --one-file-system "$root"
  mkdir -p "$root"
  t0=$(date +%s)
  debootstrap --variant=minbase bookworm "$root" "$mirror" >"$folder/debootstrap-$n.log" 2>&1 ||
    { tail -n 20 "$folder/debootstrap-$n.log" >&2; exit 1; }
  cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
EOF
  cp /etc/resolv.conf "$root/etc/resolv.conf"
  # Certificate authorities this machine's administrator added (an intercepting proxy's, say):
  # the package registries are reached through this machine's network, so the new machine
  # trusts them too. setup.sh's ca-certificates picks them up as it installs.
  if ls /usr/local/share/ca-certificates/*.crt >/dev/null 2>&1; then
    mkdir -p "$root/usr/local/share/ca-certificates"
    cp /usr/local/share/ca-certificates/*.crt "$root/usr/local/share/ca-certificates/"
  fi
  mount -t proc proc "$root/proc"
  mount -t sysfs sys "$root/sys"
  mount --bind /dev "$root/dev"
  mount --make-rslave "$root/dev"
  mount --bind /dev/pts "$root/dev/pts"
  mount -t tmpfs shm "$root/dev/shm"
  chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive \
    sh -c 'apt-get update -q && apt-get upgrade -y -q' >>"$folder/debootstrap-$n.log" 2>&1 ||
    { tail -n 20 "$folder/debootstrap-$n.log" >&2; exit 1; }
  git clone -q --no-hardlinks "file://$repo" "$root/root/vkinterp"
  echo "fresh_machine: machine $n made in $(($(date +%s) - t0)) s (HEAD $(git -C "$repo" rev-parse --short HEAD))"
}

run() {
  n=$1 line=$2
  make_machine "$n"
  echo "fresh_machine: command $n: $line"
  t0=$(date +%s)
  status=0
  # In the background, so that a signal to this script is handled at once (wait returns).
  chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    sh -c "cd /root/vkinterp && $line" >"$folder/command-$n.log" 2>&1 &
  wait $! || status=$?
  t=$(($(date +%s) - t0))
  echo "fresh_machine: command $n: exit status $status in $((t / 60)) min $((t % 60)) s (log: $folder/command-$n.log)"
  if [ "$status" -ne 0 ]; then
    tail -n 40 "$folder/command-$n.log"
    exit "$status"
  fi
  tail -n 6 "$folder/command-$n.log"
}

mkdir -p "$folder"
touch "$marker"
run 1 "$command1"
run 2 "$command2"
echo "fresh_machine: both commands passed, each on a machine of its own"
