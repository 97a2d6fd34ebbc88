#!/usr/bin/env bash
# The one command that runs every test of vtile: the Rust tests (unit,
# integration, doc, the header check), then the C API tests (with warnings as
# errors, and again under ASan/UBSan), the header compiled on its own as C and
# C++, and the C++ tests, through CMake and ctest; the MeshLab plugin's
# end-to-end tests. All of this against Debian 12's MeshLab 2020.09 and
# OpenMesh 9, then the C/C++ and MeshLab tests again against Debian 13's
# MeshLab 2022.02 and OpenMesh 11, built and run inside a Debian 13 root
# (scripts/debian13-root.sh: made once with debootstrap into build/deb13/root,
# about 3 minutes, then reused; the Rust library built here is passed in).
#
# Works on a fresh Debian 12 with Rust installed: the Debian packages the C/C++
# side needs are installed first if any is missing (apt, as root or with sudo).
# Every step runs even when an earlier one failed (except the steps that need
# the CMake configure); the exit status is non-zero if any failed.
# VTILE_SKIP_DEBIAN13=1 skips the Debian 13 part.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

step() { printf '\n==> %s\n' "$*"; }

# ---------------------------------------------------------------------------
# Debian packages.
packages=(cmake g++ make pkg-config libopenmesh-dev libgtest-dev meshlab qtbase5-dev
          libqt5opengl5-dev libglew-dev libeigen3-dev xvfb xauth)
sudo=()
if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
missing=()
for p in "${packages[@]}"; do
    dpkg -s "$p" 2>/dev/null | grep -q '^Status: install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
    step "installing missing Debian packages: ${missing[*]}"
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
        "${packages[@]}"
fi
command -v cargo >/dev/null || { echo "test.sh: cargo not found (install Rust)" >&2; exit 1; }

failed=()
# run NAME COMMAND...: runs one step, remembering a failure.
run() {
    local name=$1
    shift
    step "$name: $*"
    if "$@"; then :; else failed+=("$name"); fi
}

# ---------------------------------------------------------------------------
# Rust.
run "cargo test" cargo test --release --no-fail-fast

# ---------------------------------------------------------------------------
# C and C++ (CMake builds the Rust static library itself).
# The CMake builds reuse the release build of `cargo test` (target/): one
# build of the Rust dependencies, not two.
run "cmake configure" cmake -S cpp -B build/cpp -DCMAKE_BUILD_TYPE=Release \
    -DVTILE_CARGO_TARGET_DIR="$PWD/target"
if [[ " ${failed[*]-} " != *" cmake configure "* ]]; then
    run "cmake build" cmake --build build/cpp -j2
    if [[ " ${failed[*]-} " != *" cmake build "* ]]; then
        run "ctest" ctest --test-dir build/cpp --output-on-failure
    fi
fi

# ---------------------------------------------------------------------------
# The MeshLab plugin and its end-to-end tests (meshlabserver under xvfb-run).
# The configure fetches MeshLab's Debian source package (the headers) into
# build/meshlab once; cargo's release build in target/ is reused.
run "meshlab configure" cmake -S meshlab-plugin -B build/meshlab -DCMAKE_BUILD_TYPE=Release -DVTILE_MESHLAB_TESTS=ON \
    -DVTILE_CARGO_TARGET_DIR="$PWD/target"
if [[ " ${failed[*]-} " != *" meshlab configure "* ]]; then
    run "meshlab build" cmake --build build/meshlab -j2
    if [[ " ${failed[*]-} " != *" meshlab build "* ]]; then
        run "meshlab ctest" ctest --test-dir build/meshlab --output-on-failure
    fi
fi

# ---------------------------------------------------------------------------
# Debian 13: MeshLab 2022.02 (no meshlabserver: the tests use meshlab_runner)
# and OpenMesh 11, in a Debian 13 root. The same CMake projects and tests,
# with the Rust library and command line built above (VTILE_PREBUILT_RUST_DIR).
root13=build/deb13/root
rust_release=$PWD/target/release
# in13 NAME COMMAND...: runs one step inside the root (mounts cleaned up by
# debian13-root.sh whatever happens).
in13() {
    local name=$1 line
    shift
    printf -v line '%q ' "$@"
    run "$name" "${sudo[@]}" scripts/debian13-root.sh run "$root13" "$line"
}
if [ "${VTILE_SKIP_DEBIAN13:-0}" = 1 ]; then
    step "Debian 13 (MeshLab 2022.02, OpenMesh 11): skipped (VTILE_SKIP_DEBIAN13=1)"
else
    # debootstrap only to make the root; its absence fails only this part.
    if [ ! -f "$root13/.vtile-root" ] && ! command -v debootstrap >/dev/null &&
        ! dpkg -s debootstrap 2>/dev/null | grep -q '^Status: install ok installed'; then
        step "installing debootstrap (for the Debian 13 root)"
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
            debootstrap || echo "test.sh: could not install debootstrap" >&2
    fi
    run "debian13 root" "${sudo[@]}" scripts/debian13-root.sh ensure "$root13"
    if [[ " ${failed[*]-} " == *" debian13 root "* ]]; then
        step "the Debian 13 root could not be made (see above; no network to the Debian" \
             "archive?): the MeshLab 2022.02 and OpenMesh 11 tests did NOT run"
    else
        in13 "debian13 cmake configure" cmake -S cpp -B build/deb13/cpp -DCMAKE_BUILD_TYPE=Release \
            -DVTILE_PREBUILT_RUST_DIR="$rust_release"
        if [[ " ${failed[*]-} " != *" debian13 cmake configure "* ]]; then
            in13 "debian13 cmake build" cmake --build build/deb13/cpp -j2
            if [[ " ${failed[*]-} " != *" debian13 cmake build "* ]]; then
                in13 "debian13 ctest" ctest --test-dir build/deb13/cpp --output-on-failure
            fi
        fi
        in13 "debian13 meshlab configure" cmake -S meshlab-plugin -B build/deb13/meshlab \
            -DCMAKE_BUILD_TYPE=Release -DVTILE_MESHLAB_TESTS=ON -DVTILE_PREBUILT_RUST_DIR="$rust_release"
        if [[ " ${failed[*]-} " != *" debian13 meshlab configure "* ]]; then
            in13 "debian13 meshlab build" cmake --build build/deb13/meshlab -j2
            if [[ " ${failed[*]-} " != *" debian13 meshlab build "* ]]; then
                in13 "debian13 meshlab ctest" ctest --test-dir build/deb13/meshlab --output-on-failure
            fi
        fi
    fi
fi

# ---------------------------------------------------------------------------
if ((${#failed[@]})); then
    step "FAILED: ${failed[*]}"
    exit 1
fi
step "all tests passed"
