#!/usr/bin/env bash
# The showcase (thesis Fig. 3.6): an inverted, stationary PVTOL one unit below its target,
# recovered by the conventional cascade (3.23) and by the modified cascade with non-negative
# thrust (3.62). Writes the CSVs, JSON summaries and a PNG under out/ and prints a side-by-side
# summary: the same path as `vtolkit reproduce fig3.6 --plot`.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-out}
build/release/vtolkit reproduce fig3.6 --plot --output-dir "$OUT"
