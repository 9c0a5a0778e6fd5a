#!/usr/bin/env bash
# Ouhbi et al. (2017)'s Table 3 at full size (the true-sphere deposition protocol): 300 grains generated (the
# face-preserving KDE) from a POD of 300 built-in crushed-rock grains for N = 1, 11 and all
# modes, each compressed at μ = 0, 0.3 and 0.8 (100 faces, deposited spheres, F = 500 N,
# T = 1.2 s). Two runs at a time, one thread each; finished runs are kept (resumable).
# The cell is sized to the grains (Ouhbi et al.'s grains per D² and stress); CELL="--section 0.3
# --force 500" runs Ouhbi et al.'s literal cell (the protocol of the grid's first rows).
# Usage: scripts/dem-grid.sh OUT [GRAINKIT], then scripts/dem-grid-table.py OUT.
set -uo pipefail
out=${1:?usage: dem-grid.sh OUT [GRAINKIT]}
G=$(realpath "${2:-target/release/grainkit}")
mkdir -p "$out" && cd "$out"
[ -d pop ] || $G synth --grains 300 --seed 1 --resolution 12 --out pop > synth.log 2>&1
[ -d model ] || $G pod fit pop --out model > fit.log 2>&1
modes_all=$(( $(ls pop/*.ply | wc -l) - 1 ))
for N in 1 11 $modes_all; do
  [ -d gen$N ] || $G generate model --count 300 --modes $N --method kde-faces --seed 7 --out gen$N > gen$N.log 2>&1
done
run() {
  local N=$1 mu=$2 o=run_N$1_mu$2
  [ -f $o/result.json ] && return
  local start=$(date +%s)
  RAYON_NUM_THREADS=1 $G dem compress gen$N --count 300 --faces 100 --friction $mu ${CELL:-} \
    --compression-time 1.2 --max-time 8 --vtk-every 0 --out $o --json > $o.json 2> $o.err
  echo "$o rc=$? $(( $(date +%s) - start )) s" >> times.log
}
export -f run; export G CELL
# μ = 0.3 first (Ouhbi et al.'s reference friction), the slow frictionless runs last.
printf '%s\n' "1 0.3" "11 0.3" "$modes_all 0.3" "1 0.8" "11 0.8" "$modes_all 0.8" "1 0" "11 0" \
  "$modes_all 0" | xargs -P 2 -L 1 bash -c 'run $0 $1'
echo done >> times.log
