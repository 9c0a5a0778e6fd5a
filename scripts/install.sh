#!/usr/bin/env bash
# Installs the built library, headers, pkg-config file and CMake package under PREFIX
# (default /usr/local):
#   cargo build --release && scripts/install.sh /opt/grainkit
# lib/libgrainkit.so.<version> with its SONAME link libgrainkit.so.<ABI> and the development
# link libgrainkit.so; lib/libgrainkit.a; include/grainkit.h and grainkit.hpp;
# lib/pkgconfig/grainkit.pc; lib/cmake/grainkit/grainkitConfig{,Version}.cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${1:-/usr/local}
version=$(grep -m1 '^version' Cargo.toml | cut -d'"' -f2)
abi=$(sed -n 's/^pub const GK_ABI_VERSION: u32 = \([0-9]*\);/\1/p' src/ffi/version.rs)
[ -f target/release/libgrainkit.so ] || { echo "run cargo build --release first" >&2; exit 1; }
mkdir -p "$prefix/lib/pkgconfig" "$prefix/lib/cmake/grainkit" "$prefix/include"
install -m 755 target/release/libgrainkit.so "$prefix/lib/libgrainkit.so.$version"
ln -sf "libgrainkit.so.$version" "$prefix/lib/libgrainkit.so.$abi"
ln -sf "libgrainkit.so.$abi" "$prefix/lib/libgrainkit.so"
install -m 644 target/release/libgrainkit.a "$prefix/lib/"
install -m 644 include/grainkit.h bindings/cpp/grainkit.hpp "$prefix/include/"
sed -e "s|@PREFIX@|$prefix|" -e "s|@VERSION@|$version|" scripts/grainkit.pc.in >"$prefix/lib/pkgconfig/grainkit.pc"
for f in grainkitConfig grainkitConfigVersion; do
  sed -e "s|@VERSION@|$version|g" -e "s|@ABI@|$abi|g" "scripts/$f.cmake.in" \
    >"$prefix/lib/cmake/grainkit/$f.cmake"
done
echo "installed grainkit $version (ABI $abi) under $prefix"
