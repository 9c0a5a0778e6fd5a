#!/usr/bin/env bash
# Screenshot of a pipeline report for the docs: headless Chromium (Debian's `chromium`),
# full width, the first HEIGHT pixels.
#   scripts/report-screenshot.sh grainkit-pipeline/report.html report.png [HEIGHT]
set -euo pipefail
report=$(realpath "$1")
out=$(realpath -m "$2")
height=${3:-2400}
browser=$(command -v chromium || command -v chromium-browser || command -v google-chrome)
# --no-sandbox: Chromium refuses to run as root otherwise (CI containers).
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
  --window-size="1400,$height" --virtual-time-budget=5000 \
  --screenshot="$out" "file://$report" 2>/dev/null
test -s "$out"
echo "$out"
