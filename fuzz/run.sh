#!/usr/bin/env bash
# Run the libFuzzer harnesses (clang++, ASan + UBSan + float-cast-overflow) that the sanitizer
# build (`cmake --preset sanitize`) puts in BUILD_DIR: make the seed corpus (the repository's
# scenario, campaign and aero CSV files, copied at run time, plus --set seeds and the dictionary
# from the parameter table), replay every kept regression input (fuzz/regressions/HARNESS/*), then
# fuzz each harness for SECONDS.
#   fuzz/run.sh [SECONDS=10] [BUILD_DIR=build/sanitize/fuzz]
# ctest runs it as fuzz_short (`make test-sanitize`); `make fuzz` builds the harnesses and runs it
# for longer. New crashes are written to BUILD_DIR/crashes/HARNESS/: reduce, then keep them in
# fuzz/regressions/HARNESS/.
set -euo pipefail
seconds=${1:-10}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
build=${2:-$root/build/sanitize/fuzz}

for h in make_seeds scenario_fuzzer override_fuzzer campaign_fuzzer aero_csv_fuzzer; do
  if [ ! -x "$build/$h" ]; then
    echo "fuzz/run.sh: $build/$h is missing: build the harnesses first" \
         "(cmake --preset sanitize && cmake --build --preset sanitize --target fuzzers)" >&2
    exit 2
  fi
done

corpus=$build/corpus
rm -rf "$corpus"
mkdir -p "$corpus"/{scenario,override,campaign,aero_csv} "$build/crashes"
"$build/make_seeds" "$build/keys.dict" "$corpus/override"
for f in "$root"/scenarios/*/*.yaml; do
  if grep -q '^sampling:' "$f"; then cp "$f" "$corpus/campaign/"; else cp "$f" "$corpus/scenario/"; fi
done
for f in "$root"/data/aero/*.csv; do
  # the harness reads the first byte as the Re rule; keep the seeds small (the first 60 lines)
  { printf '\0'; head -n 60 "$f"; } > "$corpus/aero_csv/$(basename "$f")"
done

status=0
for h in scenario override campaign aero_csv; do
  bin=$build/${h}_fuzzer
  regressions=("$here/regressions/$h"/*)
  if [ -e "${regressions[0]}" ]; then
    echo "fuzz: $h: replaying ${#regressions[@]} regression inputs"
    "$bin" -runs=1 "${regressions[@]}" >"$build/$h.replay.log" 2>&1 || {
      echo "fuzz: $h: a regression input fails again:"; tail -n 30 "$build/$h.replay.log"; status=1; }
  fi
  mkdir -p "$build/crashes/$h"
  echo "fuzz: $h: ${seconds} s"
  "$bin" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -dict="$build/keys.dict" -artifact_prefix="$build/crashes/$h/" "$corpus/$h" \
    >"$build/$h.fuzz.log" 2>&1 || {
      echo "fuzz: $h: failed (input in $build/crashes/$h/):"; tail -n 40 "$build/$h.fuzz.log"; status=1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/$h.fuzz.log" | sed "s/^/fuzz: $h: /" || true
done
exit $status
