#!/usr/bin/env bash
# The one command that runs every test of vtile: the Rust tests (unit,
# integration, doc, the header check), then the C API tests (with warnings as
# errors, and again under ASan/UBSan), the header compiled on its own as C and
# C++, and the C++ tests, through CMake and ctest.
#
# Works on a fresh Debian 12 with Rust installed: the Debian packages the C/C++
# side needs are installed first if any is missing (apt, as root or with sudo).
# Every step runs even when an earlier one failed (except the steps that need
# the CMake configure); the exit status is non-zero if any failed.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

step() { printf '\n==> %s\n' "$*"; }

# ---------------------------------------------------------------------------
# Debian packages.
packages=(cmake g++ make pkg-config libopenmesh-dev libgtest-dev meshlab qtbase5-dev
          libqt5opengl5-dev libglew-dev libeigen3-dev xvfb xauth)
missing=()
for p in "${packages[@]}"; do
    dpkg -s "$p" 2>/dev/null | grep -q '^Status: install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
    step "installing missing Debian packages: ${missing[*]}"
    sudo=()
    if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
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
run "cmake configure" cmake -S cpp -B build/cpp -DCMAKE_BUILD_TYPE=Release
if [[ " ${failed[*]-} " != *" cmake configure "* ]]; then
    run "cmake build" cmake --build build/cpp -j2
    if [[ " ${failed[*]-} " != *" cmake build "* ]]; then
        run "ctest" ctest --test-dir build/cpp --output-on-failure
    fi
fi

# ---------------------------------------------------------------------------
# The MeshLab plugin and its end-to-end tests (meshlabserver under xvfb-run).
# The configure fetches MeshLab's Debian source package (the headers) into
# build/meshlab once; cargo's output of the C/C++ build is reused.
run "meshlab configure" cmake -S meshlab-plugin -B build/meshlab -DCMAKE_BUILD_TYPE=Release \
    -DVTILE_CARGO_TARGET_DIR="$PWD/build/cpp/cargo"
if [[ " ${failed[*]-} " != *" meshlab configure "* ]]; then
    run "meshlab build" cmake --build build/meshlab -j2
    if [[ " ${failed[*]-} " != *" meshlab build "* ]]; then
        run "meshlab ctest" ctest --test-dir build/meshlab --output-on-failure
    fi
fi

# ---------------------------------------------------------------------------
if ((${#failed[@]})); then
    step "FAILED: ${failed[*]}"
    exit 1
fi
step "all tests passed"
