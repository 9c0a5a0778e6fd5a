#!/usr/bin/env bash
# ThreadSanitizer over the C ABI from many threads (tests/ffi_threads.rs): std and grainkit
# rebuilt with -Zsanitizer=thread (the nightly toolchain with rust-src, which
# scripts/setup-test-deps.sh installs).
#   scripts/tsan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
rustup component list --toolchain nightly 2>/dev/null | grep -q 'rust-src (installed)' || {
  echo "tsan.sh: needs the nightly toolchain with rust-src (scripts/setup-test-deps.sh)" >&2
  exit 1
}
target=$(rustc -vV | sed -n 's/^host: //p')
export RUSTFLAGS="-Zsanitizer=thread"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
# The library alone (no command line, so no clap/serde/indicatif and no binary to build).
cargo +nightly test -Zbuild-std --target "$target" --target-dir target/tsan --release \
  --no-default-features --test ffi_threads -- --nocapture
