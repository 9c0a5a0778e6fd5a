#!/usr/bin/env bash
# The same exported deck in grainkit and in LMGC90: for each seed, `grainkit synth` grains,
# `grainkit export lmgc90` (the deck, command.py), `grainkit dem compress` on the same grains
# and options, and the deck's command.py in LMGC90; then one table of both results.
# Needs a pylmgc90 build: GRAINKIT_PYLMGC90=DIR (the folder holding pylmgc90), and
# GRAINKIT_PYTHON, the Python it was built for (default python3).
# Usage: scripts/lmgc90-compare.sh OUT [GRAINS [SEEDS [FRICTION]]]
#   e.g. scripts/lmgc90-compare.sh /tmp/cmp 40 "3 4 5 6" 0.3
# Finished runs are kept (resumable); each code runs on one thread.
set -euo pipefail
out=${1:?usage: lmgc90-compare.sh OUT [GRAINS [SEEDS [FRICTION]]]}
n=${2:-40}
seeds=${3:-3 4 5 6}
mu=${4:-0.3}
: "${GRAINKIT_PYLMGC90:?set GRAINKIT_PYLMGC90 to the folder holding pylmgc90}"
py=${GRAINKIT_PYTHON:-python3}
G=$(realpath "${GRAINKIT:-target/release/grainkit}")
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
for s in $seeds; do
  d="$out/n${n}_s${s}_mu${mu}"
  mkdir -p "$d"
  [ -d "$d/grains" ] || "$G" synth --grains "$n" --seed "$s" --out "$d/grains" > /dev/null
  [ -f "$d/deck/command.py" ] || "$G" export lmgc90 "$d/grains" --count "$n" --friction "$mu" \
    --out "$d/deck/DATBOX" 2> /dev/null
  [ -f "$d/grainkit.json" ] || RAYON_NUM_THREADS=1 "$G" dem compress "$d/grains" --count "$n" \
    --friction "$mu" --vtk-every 0 --json --out "$d/grainkit" > "$d/grainkit.json" 2> /dev/null
  [ -f "$d/deck/lmgc90_result.json" ] || (cd "$d/deck" && PYTHONPATH="$GRAINKIT_PYLMGC90" \
    "$py" command.py --threads 1 --quiet > lmgc90.log 2>&1)
done
python3 "$here/lmgc90-compare-table.py" "$out"
