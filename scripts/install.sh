#!/usr/bin/env bash
# Installs the built library, headers and pkg-config file under PREFIX (default /usr/local):
#   cargo build --release && scripts/install.sh /opt/grainkit
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${1:-/usr/local}
version=$(grep -m1 '^version' Cargo.toml | cut -d'"' -f2)
[ -f target/release/libgrainkit.so ] || { echo "run cargo build --release first" >&2; exit 1; }
mkdir -p "$prefix/lib/pkgconfig" "$prefix/include"
cp target/release/libgrainkit.so target/release/libgrainkit.a "$prefix/lib/"
cp include/grainkit.h bindings/cpp/grainkit.hpp "$prefix/include/"
sed -e "s|@PREFIX@|$prefix|" -e "s|@VERSION@|$version|" scripts/grainkit.pc.in >"$prefix/lib/pkgconfig/grainkit.pc"
echo "installed grainkit $version under $prefix"
