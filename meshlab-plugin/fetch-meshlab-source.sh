#!/usr/bin/env bash
# Fetches the source of the installed MeshLab, 2020.09 or 2022.02 (the headers
# the plugin is compiled against), from the distribution's own archive, with
# apt-get source, and extracts it into DEST/meshlab. Run by CMake at configure
# time:
#
#   fetch-meshlab-source.sh DEST
#
# - The version asked for is exactly the installed `meshlab` package's, so the
#   headers match /usr/lib/<arch>/meshlab/libmeshlab-common.so.
# - The system's apt configuration is not touched: the machine's own sources
#   are copied as deb-src entries into DEST, with a private package index in
#   DEST/apt; apt checks the downloaded files against the archive's signed
#   index.
# - Cached: does nothing when DEST/meshlab is already extracted.
set -euo pipefail

if [ $# -ne 1 ]; then
    echo "usage: $0 DEST" >&2
    exit 2
fi
mkdir -p "$1"
dest=$(cd "$1" && pwd)
tree=$dest/meshlab
stamp=$tree/.vtile-extracted

if [ -f "$stamp" ]; then
    echo "MeshLab source already in $tree ($(cat "$stamp"))"
    exit 0
fi

fail() { echo "fetch-meshlab-source.sh: $*" >&2; exit 1; }

command -v apt-get >/dev/null || fail "apt-get not found: this script needs Debian or Ubuntu"
version=$(dpkg-query -W -f='${Version}' meshlab 2>/dev/null) ||
    fail "the meshlab package is not installed (apt-get install meshlab)"
upstream=${version#*:}       # drop an epoch
upstream=${upstream%-*}      # drop the Debian revision: 2020.09+dfsg1
case $upstream in
    2020.09* | 2022.02*) ;;
    *) echo "fetch-meshlab-source.sh: warning: installed MeshLab is $version;" \
            "the plugin is written for the plugin interfaces of MeshLab 2020.09 and 2022.02" >&2 ;;
esac

# A private apt state: the machine's sources as source entries.
aptdir=$dest/apt
mkdir -p "$aptdir/lists/partial" "$aptdir/cache/archives/partial" "$aptdir/sources.list.d"
rm -f "$aptdir"/sources.list.d/*
for f in /etc/apt/sources.list.d/*.sources; do
    [ -e "$f" ] || continue
    # deb822 files: every stanza becomes a source stanza.
    sed -E 's/^Types:.*/Types: deb-src/' "$f" \
        >"$aptdir/sources.list.d/$(basename "$f")"
done
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -e "$f" ] || continue
    # One-line files: "deb [opts] uri suite comps" -> "deb-src ...".
    sed -nE 's/^[[:space:]]*deb(-src)?([[:space:]])/deb-src\2/p' "$f" | sort -u \
        >"$aptdir/sources.list.d/$(basename "$f" .list)-$(echo "$f" | md5sum | cut -c1-8).list"
done
: >"$aptdir/empty.list"
apt_opts=(
    -o "Dir::Etc::SourceList=$aptdir/empty.list"
    -o "Dir::Etc::SourceParts=$aptdir/sources.list.d"
    -o "Dir::State::Lists=$aptdir/lists"
    -o "Dir::Cache=$aptdir/cache"
    -o "Debug::NoLocking=true"
)
# As root, apt downloads as user _apt, who cannot write into a root-owned
# build folder: download as root (what apt falls back to, with a warning).
if [ "$(id -u)" -eq 0 ]; then apt_opts+=(-o "APT::Sandbox::User=root"); fi

echo "fetching the source of meshlab $version (apt-get source, into $dest)"
apt-get "${apt_opts[@]}" -q update >"$aptdir/update.log" 2>&1 ||
    { cat "$aptdir/update.log" >&2; fail "apt-get update of the source index failed"; }
download=$dest/download
mkdir -p "$download"
source_rc=0
(cd "$download" && apt-get "${apt_opts[@]}" -q source --download-only "meshlab=$version") ||
    source_rc=$?

orig=$(ls "$download"/meshlab_*.orig.tar.* 2>/dev/null | head -n 1)
[ -n "$orig" ] ||
    fail "apt-get source meshlab=$version failed ($source_rc; no deb-src entry for this version?)"
# Some mirrors serve the upstream tarball but not the .dsc or the Debian
# patches (seen for trixie): the tarball holds all the headers a plugin needs.
if [ "$source_rc" -ne 0 ]; then
    echo "fetch-meshlab-source.sh: warning: apt-get source failed ($source_rc) but fetched" \
         "$(basename "$orig"); using it (the headers are upstream's)" >&2
fi

# The orig tarball holds one top folder (meshlab-<commit>): strip it.
rm -rf "$tree.partial"
mkdir -p "$tree.partial"
tar -C "$tree.partial" --strip-components=1 -xf "$orig"
# MeshLab 2020.09: src/common/interfaces.h, vcglib/; 2022.02:
# src/common/plugins/interfaces/filter_plugin.h, src/vcglib/.
{ [ -f "$tree.partial/src/common/interfaces.h" ] && [ -d "$tree.partial/vcglib/vcg" ]; } ||
    { [ -f "$tree.partial/src/common/plugins/interfaces/filter_plugin.h" ] &&
      [ -d "$tree.partial/src/vcglib/vcg" ]; } ||
    fail "$orig holds neither MeshLab 2020.09's src/common/interfaces.h and vcglib/ nor" \
         "2022.02's src/common/plugins/interfaces/filter_plugin.h and src/vcglib/"
rm -rf "$tree"
mv "$tree.partial" "$tree"
echo "meshlab $version from $(basename "$orig")" >"$stamp"
echo "MeshLab source extracted into $tree"
