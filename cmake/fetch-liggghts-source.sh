#!/usr/bin/env bash
# Fetch Debian's LIGGGHTS-PUBLIC 3.8.0 orig tarball into a cache folder and verify its checksum.
#
# Usage: cmake/fetch-liggghts-source.sh CACHE_DIR
#
# deb-src entries are derived at run time from the system's own /etc/apt/sources.list.d/*.sources
# (and /etc/apt/sources.list) by switching "Types: deb" to "deb-src"; the system's apt setup is
# never touched. `apt-get source` fails afterwards on the missing .debian.tar.xz, which is expected:
# only the orig tarball is needed, and its SHA-256 decides success.
set -euo pipefail

TARBALL=liggghts_3.8.0+repack1.orig.tar.xz
SHA256=c18721d9a870c5170f03b91e4f1ffe13335c66ed1f0ff2c64ebd3be91c37867a

cache=${1:?usage: $0 CACHE_DIR}
mkdir -p "$cache"
cache=$(cd "$cache" && pwd)

verify() { echo "$SHA256  $cache/$TARBALL" | sha256sum --check --status; }

if [ -f "$cache/$TARBALL" ] && verify; then
  echo "LIGGGHTS source: cached $cache/$TARBALL"
  exit 0
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/sources.list.d" "$work/lists/partial" "$work/archives/partial"

n=0
for f in /etc/apt/sources.list.d/*.sources; do
  [ -f "$f" ] || continue
  sed -E 's/^Types:.*/Types: deb-src/' "$f" > "$work/sources.list.d/src$n.sources"
  n=$((n + 1))
done
if [ -f /etc/apt/sources.list ]; then
  grep -E '^deb ' /etc/apt/sources.list | sed -E 's/^deb /deb-src /' > "$work/sources.list.d/src.list" || true
fi
if [ "$n" = 0 ] && [ ! -s "$work/sources.list.d/src.list" ]; then
  echo "error: no Debian apt sources found in /etc/apt; pass -DLIGGGHTS_TARBALL=<path to $TARBALL>" >&2
  exit 1
fi

opts=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$work/sources.list.d"
      -o Dir::State::Lists="$work/lists" -o Dir::Cache::Archives="$work/archives"
      -o Debug::NoLocking=1 -o APT::Sandbox::User=root)
echo "LIGGGHTS source: fetching $TARBALL through apt-get source (private deb-src configuration)"
apt-get "${opts[@]}" -qq update
echo "LIGGGHTS source: apt-get source downloads the .dsc and the orig tarball; Debian's archive has no"
echo "  .debian.tar.xz for this version, so apt reports '404 Not Found' for it and fails: expected, the"
echo "  orig tarball is all the build needs and its SHA-256 is checked next"
( cd "$work" && apt-get "${opts[@]}" -qq source --download-only liggghts ) || true

if [ ! -f "$work/$TARBALL" ]; then
  echo "error: apt-get source did not deliver $TARBALL; pass -DLIGGGHTS_TARBALL=<path> instead" >&2
  exit 1
fi
mv "$work/$TARBALL" "$cache/$TARBALL"
if ! verify; then
  echo "error: SHA-256 of $cache/$TARBALL is not $SHA256" >&2
  mv "$cache/$TARBALL" "$cache/$TARBALL.bad"
  exit 1
fi
echo "LIGGGHTS source: verified $cache/$TARBALL"
