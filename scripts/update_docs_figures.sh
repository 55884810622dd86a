#!/usr/bin/env bash
# Regenerate the figures of docs/reproduction.md (docs/img/*.png) with `vtolkit reproduce --plot`.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p docs/img
for name in fig3.4 fig3.5 fig3.6 fig3.8 fig4.2 table-3.1 fig2.12; do
  build/release/vtolkit reproduce "$name" --plot --output-dir "$tmp/$name" > "$tmp/$name.txt"
  for png in "$tmp/$name"/*.png; do cp "$png" docs/img/; done
done
ls -l docs/img

# docs/img/report.png: the page of `vtolkit report` (docs/report.md) for a small 6DOF campaign,
# its replay of run 0 at a tenth of its horizon, screenshot by headless Chromium
build/release/vtolkit mc scenarios/chapter5/table5_1.yaml --set runs=40 --set set.simulation.duration=15 \
  --output-dir "$tmp/report_mc" > /dev/null
build/release/vtolkit report "$tmp/report_mc" -o "$tmp/report.html" --replay 0,1,2 > /dev/null
chromium --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader --hide-scrollbars \
  --window-size=1280,1000 --virtual-time-budget=5000 --screenshot="$tmp/report.png" \
  "file://$tmp/report.html#replay=0&t=0.1" 2>/dev/null
cp "$tmp/report.png" docs/img/report.png
