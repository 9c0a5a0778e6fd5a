#!/usr/bin/env bash
# Every grainkit test, on a fresh machine too: scripts/setup-test-deps.sh installs what is
# missing, then two tiers run.
#   ./tests/run-all.sh --fast   the fast tier: cargo test (the debug build and every Rust test)
#   ./tests/run-all.sh          the full tier (what CI runs): the fast tier, then the release
#                               suites and everything below
#   1. cargo test (unit, integration, CLI, header staleness)
#   2. the C/C++ suite (CMake + ctest: C11 smoke, misuse, C++ wrapper, CGAL cross-checks,
#      valgrind memory checks) against target/release/libgrainkit.so
#   3. the Python interop tests (pymeshlab, trimesh) and the pipeline report in headless
#      Chromium, with pytest
#   4. the Python binding (bindings/python: a maturin wheel installed in a fresh venv, tested
#      with no Rust toolchain on the path; its typed example under mypy --strict) and its
#      MeshLab bridge
#   5. the installed library (SONAME, no debug info) through pkg-config and through CMake's
#      find_package, as a downstream project links it
# The C/C++ suite includes the C++ examples (bindings/cpp/examples) and the Fortran binding's
# test program (bindings/fortran, gfortran).
set -euo pipefail
tier=full
case "${1:-}" in
  "") ;;
  --fast) tier=fast ;;
  --full) tier=full ;;
  *) echo "usage: tests/run-all.sh [--fast|--full]" >&2; exit 2 ;;
esac
cd "$(dirname "$0")/.."
root=$(pwd)

# Each section's wall time is printed when the next one starts, the total at the end.
started=$SECONDS
last=$SECONDS
section() {
  if [ -n "${current:-}" ]; then printf '(%s: %d s)\n' "$current" $((SECONDS - last)); fi
  current="$*"
  last=$SECONDS
  printf '\n==== %s ====\n' "$*"
}

section "dependencies (scripts/setup-test-deps.sh)"
scripts/setup-test-deps.sh

section "cargo test"
rm -f target/tmp/generate_validation.txt
# fuzzing: tests/fuzz_replay.rs replays the fuzz corpora through the library's targets.
cargo test --locked --features fuzzing 2>&1
echo "generation validation (two-sample KS, scanned vs generated; tests/generate.rs):"
cat target/tmp/generate_validation.txt

if [ "$tier" = fast ]; then
  section "the fast tier passed (./tests/run-all.sh runs the full tier)"
  echo "total: $((SECONDS - started)) s"
  exit 0
fi

section "cargo build --release (libgrainkit.so, grainkit CLI); the library alone"
cargo build --release --locked 2>&1
# The library without the command line's crates (clap, serde_json, indicatif).
cargo check --locked --lib --no-default-features 2>&1
cargo check --locked --lib --no-default-features --features serde 2>&1

section "Rust users: cargo doc with warnings as errors, cargo package"
RUSTDOCFLAGS="-D warnings" cargo doc --locked --no-deps 2>&1 | tail -2
# Builds the packaged crate alone (the include list leaves the test data out).
cargo package --locked --allow-dirty 2>&1 | grep -E '^ *(Packaged|Verifying|Finished)|error'

section "built-in crushed-rock grains against crushed aggregate's descriptors (release)"
cargo test --release --locked --test synth -- --nocapture 2>&1 | grep -E 'crushed defaults|test result'
cargo test --release --locked --test study_generation -- --nocapture --skip a_thousand_scanned_grains 2>&1 | grep -E 'k=4|: bar |test result'

section "DEM compression at reduced size (release; Ouhbi et al. 2017, §4 grid, 30 grains)"
cargo test --release --locked --test dem_compression -- --nocapture 2>&1

section "DEM energy audit (release; monolayer, squeezed grain, gas of grains)"
cargo test --release --locked --test dem_energy -- --nocapture 2>&1

section "LMGC90 cross-checks (release; the same scenes in compas_lmgc90's LMGC90 core)"
GRAINKIT_REQUIRE_LMGC90=1 cargo test --release --locked --test lmgc90_compas -- --nocapture --test-threads 1 2>&1

section "LMGC90 itself (pylmgc90): the exported gen_sample.py and command.py, when GRAINKIT_PYLMGC90 is set"
if [ -n "${GRAINKIT_PYLMGC90:-}" ]; then
  cargo test --release --locked --test lmgc90_pylmgc90 -- --ignored --nocapture --test-threads 1 2>&1
else
  echo "SKIPPED: LMGC90 tests (set GRAINKIT_PYLMGC90)"
fi

section "degenerate-geometry suite (release; every case through every operation)"
cargo test --release --locked --test degenerate -- --nocapture 2>&1 | grep -v '^  '


section "ThreadSanitizer: the C ABI from 8 threads (nightly, std rebuilt)"
mkdir -p target
if ! scripts/tsan.sh > target/tsan.log 2>&1; then
  tail -100 target/tsan.log
  exit 1
fi
grep -E 'test result' target/tsan.log

section "C/C++ suite (ctest)"
build=tests/cpp/build
cmake -S tests/cpp -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
if ! cmake --build "$build" -j "$(nproc)" >"$build/build.log" 2>&1; then
  cat "$build/build.log"
  exit 1
fi
grep -E 'Built target' "$build/build.log"
(cd "$build" && ctest --output-on-failure -V)

section "Python interop (pymeshlab, trimesh) and the report in headless Chromium"
python3 -m pytest -q tests/python

section "Python binding (a maturin wheel in a fresh venv, no Rust on the path) and the MeshLab bridge"
wheels=$(mktemp -d)
(cd bindings/python && maturin build --release --locked -o "$wheels" 2>&1 | tail -1)
wheel=$(ls "$wheels"/grainkit-*.whl)
case "$(basename "$wheel")" in *-py3-none-any.whl) echo "not a platform wheel: $wheel"; exit 1;; esac
python3 -c "import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); \
  w = [n for n in z.namelist() if n.endswith('.dist-info/WHEEL')][0]; \
  assert 'Root-Is-Purelib: false' in z.read(w).decode().splitlines(), 'purelib wheel'" "$wheel"

# numpy, cffi, pytest and pymeshlab come from the system site; grainkit only from the wheel.
venv=$(mktemp -d)/venv
python3 -m venv --system-site-packages "$venv"
"$venv/bin/pip" install -q --no-deps --force-reinstall "$wheel"
norust="$venv/bin:/usr/local/bin:/usr/bin:/bin"
(cd "$(mktemp -d)" && env PATH="$norust" "$venv/bin/python" -c "import grainkit, sys; \
  assert grainkit.__file__.startswith(sys.prefix), grainkit.__file__; print('wheel:', grainkit.__file__)")
(cd "$(mktemp -d)" && env PATH="$norust" "$venv/bin/python" -m pytest -q "$root/bindings/python/tests")
env PATH="$norust" "$venv/bin/python" bindings/python/examples/chain.py
python3 -m mypy --strict --python-executable "$venv/bin/python" bindings/python/examples/chain.py

section "installed: SONAME, pkg-config and CMake find_package consumers"
soname=$(readelf -d target/release/libgrainkit.so | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
abi=$(sed -n 's/^pub const GK_ABI_VERSION: u32 = \([0-9]*\);/\1/p' src/ffi/version.rs)
[ "$soname" = "libgrainkit.so.$abi" ] || { echo "SONAME is '$soname', not libgrainkit.so.$abi"; exit 1; }
if readelf -S target/release/libgrainkit.so | grep -q '\.debug_info'; then
  echo "the release libgrainkit.so carries debug info"; exit 1
fi
echo "SONAME $soname; $(du -h target/release/libgrainkit.so | cut -f1) without debug info"
prefix=$(mktemp -d)
scripts/install.sh "$prefix"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
# shellcheck disable=SC2046
cc -std=c11 -Wall -Werror -Itests/cpp tests/cpp/c_smoke.c $(pkg-config --cflags --libs grainkit) -lm -o "$prefix/c_smoke"
# The program records the SONAME, and runs through the installed symlink.
readelf -d "$prefix/c_smoke" | grep -q "NEEDED.*\[libgrainkit.so.$abi\]"
LD_LIBRARY_PATH="$prefix/lib" "$prefix/c_smoke" "$root/tests/data"
# The build tree as cargo leaves it: linked against target/release, run from there (the
# libgrainkit.so.<ABI> link build.rs makes).
cc -std=c11 -Wall -Werror -Itests/cpp -Iinclude tests/cpp/c_smoke.c -Ltarget/release -lgrainkit -lm -o "$prefix/c_smoke_tree"
LD_LIBRARY_PATH="$root/target/release" "$prefix/c_smoke_tree" "$root/tests/data"
cmake -S tests/cpp/consumer -B "$prefix/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$prefix/consumer" -j 2 >/dev/null
"$prefix/consumer/consumer_c" "$root/tests/data"
mkdir -p "$prefix/generated"
"$prefix/consumer/consumer_cpp" "$prefix/generated" 3
ls "$prefix/generated" | head -3
rm -rf "$prefix"

section "all grainkit tests passed"
echo "total: $((SECONDS - started)) s"
