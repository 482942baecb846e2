#!/usr/bin/env bash
# Repeats the README's "Two commands" on a minimal Debian 12 (debootstrap --variant=minbase bookworm, the package set
# of the debian:12 image, with its apt sources), as root, in a chroot with nothing installed beforehand:
#   1. copies this source tree in (tracked and untracked-but-not-ignored files, as they are in the working tree),
#   2. runs the README's first command (install + build + default study), the README's import of the installed
#      Python module (python3 -c "import relmc; print(relmc.__version__)", from /root), then its second command
#      (the whole test suite),
#   3. prints both commands with their wall times, the ctest summary line, and what the install cost (packages
#      installed, apt's download and disk figures, disk used by the system outside the source tree).
# The chroot and its mounts (proc, sys, dev) are removed on exit, whether the check passed, failed or was
# interrupted. Not part of CI (downloads ~350 MB from Debian's archive and builds everything: 20-30 min on 2 cores).
# Run as root on a Debian/Ubuntu host; installs debootstrap on the host if missing.
#   RELMC_CHECK_MIRROR  Debian mirror (default http://deb.debian.org/debian)
#   RELMC_CHECK_CACHE   a directory kept between runs for the downloaded .deb files (default: none, download all)
#   RELMC_CHECK_KEEP=1  leave the chroot in place for inspection (mounts are still removed)
#   RELMC_CHECK_RUN_ONLY=1  the first command (and the module's import) only, not the test suite
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
mirror=${RELMC_CHECK_MIRROR:-http://deb.debian.org/debian}
cache=${RELMC_CHECK_CACHE:-}
run_cmd="sh scripts/bootstrap.sh run"
test_cmd="sh scripts/bootstrap.sh test"

say() { echo "check-fresh-debian: $*"; }
die() { say "FAIL: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || die "must run as root (debootstrap, chroot, mount)"
for c in "$run_cmd" "$test_cmd"; do
  grep -qF -- "$c" "$src/README.md" || die "README.md does not contain the command '$c': update this script or README"
done
if ! command -v debootstrap >/dev/null; then
  say "installing debootstrap on the host"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q debootstrap >/dev/null
fi

work=$(mktemp -d /var/tmp/relmc-fresh-debian.XXXXXX)
root="$work/root"
mounts_under() { awk -v r="$1" '$2 == r || index($2, r "/") == 1 { print $2 }' /proc/mounts | sort -r; }
cleanup() {
  local rc=$? m
  for m in $(mounts_under "$work"); do umount "$m" 2>/dev/null || umount -l "$m" || true; done
  if [ -n "$(mounts_under "$work")" ]; then
    say "still mounted under $work, not removing it:" >&2; mounts_under "$work" >&2
  elif [ "${RELMC_CHECK_KEEP:-0}" = 1 ]; then
    say "chroot kept in $root (RELMC_CHECK_KEEP=1)"
  else
    rm -rf "$work"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { s = b - a; printf "%d min %02d s (%.0f s)", s / 60, s % 60, s }'; }
in_chroot() {
  chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin /bin/sh -c "$1"
}
installed_packages() { in_chroot "dpkg-query -W -f='\${db:Status-Abbrev}\n' | grep -c '^ii'"; }
system_mb() { du -sxm --exclude="$root/root/relmc" --exclude="$root/var/cache/apt/archives" "$root" | cut -f1; }

# --- 1. minimal Debian 12 ------------------------------------------------------------------------------------------
say "debootstrap --variant=minbase bookworm into $root (mirror $mirror)"
t0=$(now)
debootstrap_args=(--variant=minbase)
if [ -n "$cache" ]; then
  mkdir -p "$cache/debootstrap" "$cache/apt"
  debootstrap_args+=(--cache-dir="$(cd "$cache/debootstrap" && pwd)")
fi
debootstrap "${debootstrap_args[@]}" bookworm "$root" "$mirror" >"$work/debootstrap.log" 2>&1 \
  || { tail -20 "$work/debootstrap.log"; die "debootstrap failed"; }
t_debootstrap=$(elapsed "$t0" "$(now)")
# The apt sources of the debian:12 image: bookworm, bookworm-updates and bookworm-security.
rm -f "$root/etc/apt/sources.list"
cat >"$root/etc/apt/sources.list.d/debian.sources" <<SOURCES
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: ${mirror%/debian}/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
mount -t sysfs sysfs "$root/sys"
mount --bind /dev "$root/dev"
mount --bind /dev/pts "$root/dev/pts"
if mountpoint -q /dev/shm; then mount --bind /dev/shm "$root/dev/shm"; fi
[ -n "$cache" ] && mount --bind "$cache/apt" "$root/var/cache/apt/archives"
packages0=$(installed_packages)
mb0=$(system_mb)
for tool in make gcc g++ cmake git python3; do
  in_chroot "command -v $tool" >/dev/null && die "the minimal system already has $tool"
done
say "minimal Debian 12 ready in $t_debootstrap: $packages0 packages, $mb0 MB; no make, gcc, g++, cmake, git, python3"

# --- 2. the source tree --------------------------------------------------------------------------------------------
mkdir -p "$root/root/relmc"
(cd "$src" && git ls-files -z --cached --others --exclude-standard | while IFS= read -r -d '' f; do
   [ -e "$f" ] && printf '%s\0' "$f"; done | tar --null -T - -cf -) | tar -xf - -C "$root/root/relmc"
say "source tree copied to /root/relmc ($(find "$root/root/relmc" -type f | wc -l) files)"

# --- 3. the README's two commands ----------------------------------------------------------------------------------
run_step() { # NAME COMMAND: runs COMMAND in /root/relmc, its output to the console and $work/NAME.log
  local name="$1" cmd="$2" t rc
  say "running: $cmd"
  t=$(now)
  set +e
  in_chroot "cd /root/relmc && $cmd" 2>&1 | tee "$work/$name.log"
  rc=${PIPESTATUS[0]}
  set -e
  eval "t_$name=\"\$(elapsed \"\$t\" \"\$(now)\")\"; rc_$name=$rc"
}
run_step run "$run_cmd"
# The README's check after the first command: the installed module, from outside the source tree.
py_cmd='python3 -c "import relmc; print(relmc.__version__)"'
grep -qF -- "$py_cmd" "$src/README.md" || die "README.md does not show '$py_cmd'"
say "running (in /root): $py_cmd"
set +e
py_version=$(in_chroot "cd /root && $py_cmd" 2>&1)
rc_py=$?
set -e
say "$py_version (exit $rc_py)"
[ "${RELMC_CHECK_RUN_ONLY:-0}" = 1 ] && { t_test="(not run)"; rc_test=0; : >"$work/test.log"; } || run_step test "$test_cmd"

packages1=$(installed_packages)
mb1=$(system_mb)
build_mb=$(du -sxm "$root/root/relmc/build" 2>/dev/null | cut -f1 || echo 0)
apt_get=$(grep -h -m1 '^Need to get' "$work/run.log" || true)
apt_disk=$(grep -h -m1 'additional disk space will be used' "$work/run.log" || true)
summary=$(grep -h 'tests passed, ' "$work/test.log" | tail -1 || true)
study=$(grep -h -m1 '^Study default:' "$work/run.log" || true)

echo
echo "==== check-fresh-debian summary ($(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores," \
  "load $(cut -d' ' -f1-3 /proc/loadavg))"
echo "minimal Debian 12:   debootstrap --variant=minbase bookworm, $packages0 packages, $mb0 MB, in $t_debootstrap"
echo "1. $run_cmd:   exit $rc_run, wall $t_run"
echo "     ${study:-(no study summary line)}"
echo "   $py_cmd: exit $rc_py: $py_version"
echo "2. $test_cmd:  exit $rc_test, wall $t_test"
echo "     ${summary:-(no ctest summary line)}"
echo "install cost:        $((packages1 - packages0)) packages added ($packages1 installed);" \
  "system $mb0 -> $mb1 MB (+$((mb1 - mb0)) MB)"
echo "     apt: ${apt_get:-?} / ${apt_disk:-?}"
echo "     build tree: $build_mb MB"
[ "$rc_run" -eq 0 ] || die "'$run_cmd' exited $rc_run"
[ "$rc_py" -eq 0 ] || die "'$py_cmd' exited $rc_py"
[ "${RELMC_CHECK_RUN_ONLY:-0}" = 1 ] && { say "PASS (first command only: RELMC_CHECK_RUN_ONLY=1)"; exit 0; }
[ "$rc_test" -eq 0 ] || die "'$test_cmd' exited $rc_test"
[ -n "$summary" ] && grep -q '100% tests passed' <<<"$summary" || die "no '100% tests passed' line"
say "PASS"
