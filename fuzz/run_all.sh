#!/usr/bin/env bash
# Runs every fuzz target for SECONDS (default 600), PARALLEL at a time (default 2), each on
# its corpus (fuzz/corpus/<target>, grown in place), with AddressSanitizer (cargo-fuzz's
# default; needs the nightly toolchain). Crashes land in fuzz/artifacts/<target>/.
# Prints one line per target: executions, coverage (cov, ft), corpus size, crashes.
#   fuzz/run_all.sh [SECONDS] [PARALLEL] [TARGET...]
set -uo pipefail
cd "$(dirname "$0")"
secs=${1:-600}
par=${2:-2}
shift 2 2>/dev/null || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && mapfile -t targets < <(cargo +nightly fuzz list)
mkdir -p logs
cargo +nightly fuzz build -O >/dev/null 2>&1 || { echo "fuzz build failed"; exit 1; }
run() {
  local t=$1
  cargo +nightly fuzz run -O "$t" -- -max_total_time="$secs" -timeout=10 -rss_limit_mb=4096 \
    -print_final_stats=1 > "logs/$t.log" 2>&1
  local execs cov ft corp crashes
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "logs/$t.log" | grep -o '[0-9]*$')
  cov=$(grep -o 'cov: [0-9]*' "logs/$t.log" | tail -1 | grep -o '[0-9]*')
  ft=$(grep -o 'ft: [0-9]*' "logs/$t.log" | tail -1 | grep -o '[0-9]*')
  corp=$(ls "corpus/$t" | wc -l)
  crashes=$(ls "artifacts/$t" 2>/dev/null | wc -l)
  printf '%-16s %8ss %12s execs  cov %6s  ft %6s  corpus %5s  crashes %s\n' "$t" "$secs" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$corp" "$crashes"
}
i=0
for t in "${targets[@]}"; do
  run "$t" &
  i=$((i + 1))
  if [ $((i % par)) -eq 0 ]; then wait; fi
done
wait
