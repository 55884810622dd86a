#!/usr/bin/env bash
# The showcase (thesis Fig. 3.6): an inverted, stationary PVTOL one unit below its target,
# recovered by the conventional cascade (3.23) and by the modified cascade with non-negative
# thrust (3.62), run for 15 s (the figure shows 10 s) so that both settle. Writes CSVs, JSON summaries and a PNG under out/, prints a side-by-side summary.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/release/vtolkit
PY=/usr/bin/python3
OUT=${OUT:-out}
mkdir -p "$OUT"
scenario=scenarios/thesis/fig3_6.yaml
for law in conventional modified-nonnegative; do
  "$BIN" run "$scenario" --quiet --set controller.thrust_law="$law" --set simulation.duration=15 \
    -o "$OUT/fig3_6_${law}.csv" --summary "$OUT/fig3_6_${law}.json"
done
"$PY" scripts/plot_run.py "$OUT/fig3_6.png" \
  "$OUT/fig3_6_conventional.csv:conventional (3.23)" \
  "$OUT/fig3_6_modified-nonnegative.csv:modified, non-negative thrust (3.62)" \
  --title "Thesis Fig. 3.6: recovery of an inverted PVTOL (theta(0) = pi, lambda_y(0) = -1)"
"$PY" scripts/compare_summaries.py \
  "$OUT/fig3_6_conventional.json:conventional" \
  "$OUT/fig3_6_modified-nonnegative.json:modified (non-negative)"
echo
echo "wrote $OUT/fig3_6_conventional.csv $OUT/fig3_6_modified-nonnegative.csv $OUT/fig3_6.png"
