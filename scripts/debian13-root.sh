#!/usr/bin/env bash
# A Debian 13 (trixie) root, made with debootstrap from the machine's own
# Debian mirror, for testing vtile against MeshLab 2022.02 and OpenMesh 11 on
# a Debian 12 machine. test.sh uses it; it can also be used by hand.
#
#   scripts/debian13-root.sh ensure ROOT        make ROOT once (cached; later calls
#                                               only add missing packages)
#   scripts/debian13-root.sh run ROOT CMD...    run CMD (a bash command line) in ROOT,
#                                               in the repository's folder
#   scripts/debian13-root.sh install ROOT PKG.. apt-get install more packages in ROOT
#   scripts/debian13-root.sh umount ROOT        unmount whatever a killed run left
#                                               mounted below ROOT (do this before
#                                               removing ROOT or build/: the bind
#                                               mounts lead into the repository and
#                                               /tmp, and rm's --one-file-system does
#                                               not stop at bind mounts of one disk)
#
# `run` mounts proc, dev, the host's /tmp (so that xvfb-run in the root and on
# the host see each other's displays), the repository at its own path, and
# ../shared/meshes read-only when present; everything is unmounted again when
# the command ends, fails or is interrupted. One user of ROOT at a time (a
# lock next to it). Needs root (debootstrap, mount, chroot) and the network
# to the Debian archive the first time: the machine's own mirror, or
# VTILE_DEBIAN_MIRROR.
set -euo pipefail

# The packages the tests need inside the root: MeshLab 2022.02 (with the
# libraries it recommends, without which three of its plugins fail to load)
# and its plugin's build dependencies, OpenMesh 11 with GoogleTest, xvfb.
PACKAGES=(meshlab libmuparser2v5 lib3ds-1-3 libopenctm1
          libopenmesh-dev libgtest-dev cmake g++ make pkg-config python3
          qtbase5-dev libqt5opengl5-dev libglew-dev libeigen3-dev xvfb xauth xz-utils)
SUITE=trixie

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

die() { echo "debian13-root.sh: $*" >&2; exit 1; }
usage() { sed -n '2,24p' "${BASH_SOURCE[0]}" >&2; exit 2; }

[ $# -ge 2 ] || usage
cmd=$1
mkdir -p "$(dirname "$2")"
root=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
shift 2
[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, mount and chroot)"

# The machine's own Debian mirror: the first URIs of its deb822 sources, or
# the first "deb" line of a sources.list.
mirror() {
    local m
    m=$(grep -h -m1 -E '^URIs:' /etc/apt/sources.list.d/*.sources 2>/dev/null |
        awk '{print $2}' | grep -v -- -security | head -n 1 || true)
    if [ -z "$m" ]; then
        m=$(grep -h -E '^[[:space:]]*deb[[:space:]]' /etc/apt/sources.list \
            /etc/apt/sources.list.d/*.list 2>/dev/null | grep -v -- -security |
            sed -E 's/^[[:space:]]*deb[[:space:]]+(\[[^]]*\][[:space:]]+)?([^[:space:]]+).*/\2/' |
            head -n 1 || true)
    fi
    echo "${m:-http://deb.debian.org/debian}"
}

# Unmounts everything mounted at or below $1, deepest first.
unmount_below() {
    local dir=$1 m
    awk '{print $2}' /proc/mounts | { grep -E "^${dir//./\\.}(/|$)" || true; } | sort -r |
        while read -r m; do
            umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null ||
                echo "debian13-root.sh: could not unmount $m" >&2
        done
}

mounted=()
cleanup_mounts() {
    local i
    for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
        umount "${mounted[i]}" 2>/dev/null || umount -l "${mounted[i]}" 2>/dev/null ||
            echo "debian13-root.sh: could not unmount ${mounted[i]}" >&2
    done
    mounted=()
}
trap cleanup_mounts EXIT
trap 'exit 130' INT TERM HUP

# bind SRC DEST [ro]
bind() {
    mkdir -p "$2"
    mount --bind "$1" "$2"
    mounted+=("$2")
    if [ "${3-}" = ro ]; then mount -o remount,bind,ro "$2"; fi
}

mount_all() {
    mkdir -p "$root/proc"
    mount -t proc proc "$root/proc"
    mounted+=("$root/proc")
    bind /dev "$root/dev"
    bind /tmp "$root/tmp"
    bind "$repo" "$root$repo"
    local shared
    shared=$(cd "$repo/.." && pwd)/shared/meshes
    if [ -d "$shared" ]; then bind "$shared" "$root$shared" ro; fi
}

in_root() {
    env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root \
        LANG=C.UTF-8 TERM="${TERM:-dumb}" DEBIAN_FRONTEND=noninteractive \
        chroot "$root" "$@"
}

apt_install() {
    in_root apt-get -q -o Acquire::Retries=3 install -y --no-install-recommends "$@"
}

missing_packages() {
    local p missing=()
    for p in "$@"; do
        in_root dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' ||
            missing+=("$p")
    done
    echo "${missing[*]-}"
}

ensure() {
    local stamp=$root/.vtile-root
    if [ ! -f "$stamp" ]; then
        command -v debootstrap >/dev/null ||
            die "debootstrap not found (apt-get install debootstrap)"
        local m
        m=${VTILE_DEBIAN_MIRROR:-$(mirror)}
        echo "making a Debian 13 ($SUITE) root in $root from $m (debootstrap, once)"
        unmount_below "$root"
        rm -rf --one-file-system "$root"
        local t0=$SECONDS
        debootstrap --variant=minbase "$SUITE" "$root" "$m" >"$root.debootstrap.log" 2>&1 || {
            tail -n 20 "$root.debootstrap.log" >&2
            unmount_below "$root"
            die "debootstrap $SUITE from $m failed (no network to the Debian archive?); log: $root.debootstrap.log"
        }
        echo "debootstrap: $((SECONDS - t0)) s"
        # Source entries too: the plugin's configure fetches MeshLab's source.
        echo "deb-src $m $SUITE main" >>"$root/etc/apt/sources.list"
        mount_all
        t0=$SECONDS
        local log=$root.apt.log
        { in_root apt-get -q -o Acquire::Retries=3 update && apt_install "${PACKAGES[@]}"; } \
            >"$log" 2>&1 || {
            tail -n 30 "$log" >&2
            die "apt-get install in the root failed (no network to the Debian archive?); log: $log"
        }
        in_root apt-get clean
        echo "packages: $((SECONDS - t0)) s"
        cleanup_mounts
        printf '%s\n' "$SUITE" "${PACKAGES[@]}" >"$stamp"
        echo "Debian 13 root ready in $root"
        return
    fi
    if ! printf '%s\n' "$SUITE" "${PACKAGES[@]}" | cmp -s - "$stamp"; then
        local missing
        missing=$(missing_packages "${PACKAGES[@]}")
        if [ -n "$missing" ]; then
            echo "adding packages to the Debian 13 root: $missing"
            mount_all
            { in_root apt-get -q update && apt_install $missing; } >"$root.apt.log" 2>&1 || {
                tail -n 30 "$root.apt.log" >&2
                die "apt-get install $missing in the root failed; log: $root.apt.log"
            }
            cleanup_mounts
        fi
        printf '%s\n' "$SUITE" "${PACKAGES[@]}" >"$stamp"
    fi
}

# One user of the root at a time.
exec 9>"$root.lock"
flock 9

case $cmd in
    ensure)
        ensure
        ;;
    run)
        [ $# -ge 1 ] || usage
        [ -f "$root/.vtile-root" ] || die "no Debian 13 root in $root (run: $0 ensure $root)"
        mount_all
        in_root bash -c "cd $(printf '%q' "$repo") && $*"
        ;;
    umount)
        unmount_below "$root"
        ;;
    install)
        [ -f "$root/.vtile-root" ] || die "no Debian 13 root in $root (run: $0 ensure $root)"
        mount_all
        apt_install "$@"
        ;;
    *)
        usage
        ;;
esac
