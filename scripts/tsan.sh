#!/usr/bin/env bash
# ThreadSanitizer over the C ABI from many threads (tests/ffi_threads.rs): std and grainkit
# rebuilt with -Zsanitizer=thread (nightly toolchain with rust-src; installed when missing).
#   scripts/tsan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
rustup component list --toolchain nightly | grep -q 'rust-src (installed)' ||
  rustup component add rust-src --toolchain nightly
target=$(rustc -vV | sed -n 's/^host: //p')
export RUSTFLAGS="-Zsanitizer=thread"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
# The library alone (no command line, so no clap/serde/indicatif and no binary to build).
cargo +nightly test -Zbuild-std --target "$target" --target-dir target/tsan --release \
  --no-default-features --test ffi_threads -- --nocapture
