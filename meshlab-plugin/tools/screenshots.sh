#!/usr/bin/env bash
# Takes the README's screenshots of the plugin in MeshLab's GUI under Xvfb.
# With MeshLab 2020.09 (Debian 12):
#   docs/meshlab-filters-menu.png  Filters > Remeshing, with the filter's help
#   docs/meshlab-tiled.png         the retriangulated layer of a tiled mesh
# With MeshLab 2022.02 (Debian 13):
#   docs/meshlab-2022.02-filters-menu.png   the same menu
#
#   meshlab-plugin/tools/screenshots.sh [BUILD_DIR] [MESH]
#
# BUILD_DIR is the plugin's build folder after its tests ran (its private
# MeshLab prefix, tests/e2e/meshlab-prefix, is used); default build/meshlab.
# MESH defaults to ../shared/meshes/hoppe_bunny_holefilled.ply.
# Needs xdotool and imagemagick (apt-get install xdotool imagemagick); not
# part of the tests. The clicks below are positions in MeshLab's window at
# the size set here. For MeshLab 2022.02, in the Debian 13 root of test.sh:
#   scripts/debian13-root.sh install build/deb13/root xdotool imagemagick
#   scripts/debian13-root.sh run build/deb13/root \
#       meshlab-plugin/tools/screenshots.sh build/deb13/meshlab
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build/meshlab}
mesh=${2:-$root/../shared/meshes/hoppe_bunny_holefilled.ply}
prefix=$build/tests/e2e/meshlab-prefix
[ -x "$prefix/bin/meshlab" ] || { echo "no $prefix/bin/meshlab: run the plugin's ctest first" >&2; exit 1; }
for t in Xvfb xdotool import convert; do
    command -v $t >/dev/null || { echo "$t not found (apt-get install xvfb xdotool imagemagick)" >&2; exit 1; }
done
mesh=$(realpath "$mesh")
out=$root/docs
mkdir -p "$out"
tmp=$(mktemp -d)

display=:$((90 + RANDOM % 100))
Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >"$tmp/xvfb.log" 2>&1 &
xvfb=$!
export DISPLAY=$display
export XDG_CONFIG_HOME=$tmp/config # MeshLab's settings, not the user's
meshlab_pid=
cleanup() {
    [ -n "$meshlab_pid" ] && kill "$meshlab_pid" 2>/dev/null || true
    kill "$xvfb" 2>/dev/null || true
    rm -rf "$tmp"
}
trap cleanup EXIT
sleep 1

"$prefix/bin/meshlab" "$mesh" >"$tmp/meshlab.log" 2>&1 &
meshlab_pid=$!
win=
for _ in $(seq 30); do
    win=$(xdotool search --onlyvisible --name '^MeshLab' 2>/dev/null | head -n 1) && [ -n "$win" ] && break
    sleep 1
done
[ -n "$win" ] || { cat "$tmp/meshlab.log" >&2; echo "MeshLab's window did not appear" >&2; exit 1; }
sleep 3
# The layout below needs this size: set it until it holds.
for _ in $(seq 20); do
    xdotool windowsize "$win" 1100 700
    sleep 1
    xdotool getwindowgeometry "$win" | grep -q 'Geometry: 1100x700' && break
done
xdotool getwindowgeometry "$win" | grep -q 'Geometry: 1100x700' ||
    { echo "could not resize MeshLab's window" >&2; exit 1; }
sleep 2

# step X Y: moves there in two steps (Qt wants motion events), then waits.
step() { xdotool mousemove $(($1 - 10)) $(($2 - 2)); sleep 0.3; xdotool mousemove "$1" "$2"; sleep 0.5; }
shot() { import -window root "$tmp/shot.png"; convert "$tmp/shot.png" -crop "$1" +repage -colors 256 "PNG8:$2"; }

version=$(dpkg-query -W -f='${Version}' meshlab 2>/dev/null || echo unknown)
case $version in
    2022.02*)
        # Filters > Remeshing, Simplification and Reconstruction > our entry
        # (the second column of the submenu), its help in the tooltip.
        step 116 10; xdotool click 1; sleep 1
        step 250 148; xdotool click 1; sleep 1.5
        step 600 148; step 945 218; sleep 3
        shot 1280x800+0+0 "$out/meshlab-2022.02-filters-menu.png"
        ls -l "$out"/meshlab-2022.02-filters-menu.png
        exit 0
        ;;
    2020.09*) ;;
    *) echo "MeshLab $version: the clicks here are for 2020.09 and 2022.02" >&2; exit 1 ;;
esac

# Filters > Remeshing, Simplification and Reconstruction > our entry.
step 120 10; xdotool click 1; sleep 1
step 250 161; xdotool click 1; sleep 1
step 600 161; step 910 187; sleep 2.5 # the tooltip shows the help text
shot 1280x800+0+0 "$out/meshlab-filters-menu.png"

# Its dialog: 24 tiles, then Apply and Close.
xdotool click 1; sleep 2
step 330 352; xdotool click --repeat 3 1; xdotool type 24; sleep 0.5
step 426 603; xdotool click 1; sleep 5
step 147 603; xdotool click 1; sleep 2
# Hide the input layer (its eye in the layer dialog): the retriangulated one shows.
step 647 114; xdotool click 1; sleep 2
step 1000 250; sleep 1
shot 1100x700+0+0 "$out/meshlab-tiled.png"
ls -l "$out"/meshlab-filters-menu.png "$out"/meshlab-tiled.png
