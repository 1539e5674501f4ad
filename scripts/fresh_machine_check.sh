#!/usr/bin/env bash
# The README's two commands on a fresh machine: builds a minimal Debian bookworm chroot
# (debootstrap --variant=minbase, from the mirror in this machine's own apt sources), clones
# the committed tree (HEAD; uncommitted changes are not part of it) into it, and runs there,
# exactly as the README writes them and as root:
#
#   bash scripts/quickstart.sh
#   bash scripts/test.sh
#
# It prints each command's result (exit status) and wall time, keeps each one's full output in
# the folder, unmounts everything it mounted on every way out, and exits non-zero if either
# command failed. Not part of CI: it downloads and installs every package (about 1 GB
# unpacked) and builds everything from scratch (tens of minutes on two cores).
#
#   sudo scripts/fresh_machine_check.sh [FOLDER]     (default: a new /tmp/forager-fresh.XXXXXX)
#   FORAGER_FRESH_KEEP=1: keep the chroot afterwards (default: removed when both passed)
#
# Needs root (debootstrap, chroot, mount); installs debootstrap on this machine if missing.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
suite=bookworm

if [[ $(id -u) -ne 0 ]]; then
  echo "fresh_machine_check: needs root (debootstrap, chroot, mount); run it with sudo" >&2
  exit 2
fi
top="$(git -C "$here" rev-parse --show-toplevel)"
commit="$(git -C "$top" rev-parse HEAD)"
if [[ -n "$(git -C "$top" status --porcelain --untracked-files=no)" ]]; then
  echo "fresh_machine_check: note: $top has uncommitted changes; they are not checked" \
       "(the chroot gets commit $commit)"
fi

# The mirror: the first Debian archive (not the security one) in this machine's apt sources,
# one-line (sources.list) or deb822 (*.sources) style.
mirror="" security=""
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
  [[ -f $f ]] || continue
  while read -r url; do
    [[ -z $url ]] && continue
    if [[ $url == *security* ]]; then
      [[ -z $security ]] && security="$url"
    elif [[ -z $mirror && $url == *debian* ]]; then
      mirror="$url"
    fi
  done < <(sed -n -e 's/^[[:space:]]*deb[[:space:]]\+\(\[[^]]*\][[:space:]]\+\)\?\([^[:space:]]\+\).*/\2/p' \
                  -e 's/^[[:space:]]*URIs:[[:space:]]*\([^[:space:]]\+\).*/\1/p' "$f")
done
if [[ -z $mirror ]]; then
  echo "fresh_machine_check: no Debian mirror found in /etc/apt/sources.list{,.d/}" >&2
  exit 2
fi

if ! command -v debootstrap > /dev/null; then
  echo "fresh_machine_check: installing debootstrap on this machine"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap \
    > /dev/null || { apt-get update -q > /dev/null &&
                     DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
                       --no-install-recommends debootstrap > /dev/null; }
fi

folder="${1:-}"
if [[ -z $folder ]]; then folder="$(mktemp -d /tmp/forager-fresh.XXXXXX)"; fi
mkdir -p "$folder"
folder="$(cd "$folder" && pwd)"
root="$folder/root"
if [[ -e $root ]]; then
  echo "fresh_machine_check: $root already exists; give a new folder" >&2
  exit 2
fi

mounted=()
cleanup() {
  local status=$?
  # Unmount in reverse order; lazily when busy (a process of the chroot still ending).
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount "${mounted[i]}" 2> /dev/null || umount -l "${mounted[i]}" 2> /dev/null || true
  done
  if grep -q " $root[/ ]" /proc/mounts; then
    echo "fresh_machine_check: still mounted under $root:" >&2
    grep " $root[/ ]" /proc/mounts >&2
  elif [[ $status -eq 0 && "${FORAGER_FRESH_KEEP:-0}" != 1 ]]; then
    rm -rf "$root"
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

echo "fresh_machine_check: debootstrap --variant=minbase $suite from $mirror into $root"
t0=$(date +%s)
debootstrap --variant=minbase "$suite" "$root" "$mirror" > "$folder/debootstrap.log" 2>&1 || {
  echo "fresh_machine_check: debootstrap failed; see $folder/debootstrap.log" >&2
  tail -n 20 "$folder/debootstrap.log" >&2
  exit 1
}
echo "fresh_machine_check: chroot ready in $(( $(date +%s) - t0 )) s"
{
  echo "deb $mirror $suite main"
  echo "deb $mirror $suite-updates main"
  if [[ -n $security ]]; then echo "deb $security $suite-security main"; fi
} > "$root/etc/apt/sources.list"
cp -L /etc/resolv.conf "$root/etc/resolv.conf" 2> /dev/null || true

# The chroot's / is a mount point of its own, as on a real machine (so that, inside it,
# `unshare -m` can make its mounts private, as the full-disk test does).
mount --bind "$root" "$root"
mounted+=("$root")

mount_into() {  # mount_into TARGET ARGS...
  local target="$root$1"; shift
  mkdir -p "$target"
  mount "$@" "$target"
  mounted+=("$target")
}
mount_into /proc -t proc proc
mount_into /sys -t sysfs sysfs
mount_into /dev --bind /dev
mount_into /dev/pts --bind /dev/pts
mount_into /dev/shm -t tmpfs -o mode=1777 shm
mount_into /tmp -t tmpfs -o mode=1777 tmp

# The committed tree, as a clone (git is not in minbase: it is cloned from here).
git clone --quiet --no-hardlinks "$top" "$root/root/forager"
git -C "$root/root/forager" checkout --quiet --detach "$commit"
echo "fresh_machine_check: cloned $commit into $root/root/forager"

overall=0
for cmd in "bash scripts/quickstart.sh" "bash scripts/test.sh"; do
  name="${cmd#bash scripts/}"; name="${name%.sh}"
  log="$folder/$name.log"
  echo "fresh_machine_check: running '$cmd' (output in $log)"
  start=$(date +%s)
  status=0
  chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    /bin/bash -c "cd /root/forager && $cmd" > "$log" 2>&1 || status=$?
  secs=$(( $(date +%s) - start ))
  echo "---- last lines of $name.log"
  tail -n 15 "$log"
  echo "----"
  printf 'fresh_machine_check: %-28s exit %d in %dm%02ds\n' "'$cmd'" "$status" \
    $((secs / 60)) $((secs % 60))
  if [[ $status -ne 0 ]]; then overall=1; fi
  echo "$name exit=$status seconds=$secs" >> "$folder/summary.txt"
done
if [[ $overall -eq 0 ]]; then
  echo "fresh_machine_check: PASS (both README commands on a fresh $suite minbase chroot)"
else
  echo "fresh_machine_check: FAIL (see the logs in $folder)"
fi
exit "$overall"
