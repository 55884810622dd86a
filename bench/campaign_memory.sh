#!/usr/bin/env bash
# Campaign memory and throughput:
#   1. peak resident memory of a 10^3-run and a 10^5-run campaign (Table 3.1's, with a 2 s horizon
#      so that the 10^5 one takes a minute or so): streamed output and bounded buffers mean the
#      two should be about the same;
#   2. runs per second of the full Table 3.1 campaign (10^3 runs x 2 controllers, 40 s, dopri5 at
#      rtol = atol = 1e-9) on 1 and 2 threads, the best of REPEAT runs each, and the parallel
#      efficiency rate(2) / (2 rate(1)).
#
#   bench/campaign_memory.sh [VTOLKIT_BIN]     (default build/release/vtolkit; REPEAT=3, BIG=100000)
#
# Peak RSS from /usr/bin/time -v when it exists, otherwise from a small python3 wrapper that
# reads resource.getrusage(RUSAGE_CHILDREN).ru_maxrss. Nothing is installed.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(dirname "$here")"
bin="${1:-${VTOLKIT_BIN:-$repo/build/release/vtolkit}}"
campaign="$repo/scenarios/thesis/table3_1.yaml"
repeat="${REPEAT:-3}"
big="${BIG:-100000}"
work="$(mktemp -d "${TMPDIR:-/tmp}/campaign_memory.XXXXXX")"
trap 'rm -rf "$work"' EXIT

[ -x "$bin" ] || { echo "no vtolkit binary at $bin" >&2; exit 1; }

# run_measured LOG CMD...: runs CMD with its stderr to LOG, prints the peak RSS in kB
run_measured() {
  local log="$1"; shift
  if [ -x /usr/bin/time ]; then
    /usr/bin/time -v "$@" >/dev/null 2>"$log"
    sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): *//p' "$log"
  else
    python3 - "$log" "$@" <<'EOF'
import resource, subprocess, sys
with open(sys.argv[1], "w") as log:
    rc = subprocess.call(sys.argv[2:], stdout=subprocess.DEVNULL, stderr=log)
if rc:
    sys.exit(rc)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
EOF
  fi
}

calc() { awk "BEGIN { print $1 }"; }

reported() {  # "X s (Y runs/s)" as printed by vtolkit mc on stderr -> Y
  sed -n 's/.* s (\([0-9.e+-]*\) runs\/s).*/\1/p' "$1" | tail -1
}

echo "vtolkit: $bin"
echo "machine: $(nproc) cores, $(uname -m), load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "1. Peak resident memory (Table 3.1 campaign, 2 controllers, horizon 2 s, 2 threads)"
printf '   %-8s %12s %12s %14s %12s\n' runs "peak RSS" "wall [s]" "runs.csv" "runs/s"
for n in 1000 "$big"; do
  out="$work/mem_$n"
  t0=$(date +%s.%N)
  rss=$(run_measured "$work/mem_$n.log" "$bin" mc "$campaign" --threads 2 --output-dir "$out" \
        --set "runs=$n" --set set.simulation.duration=2)
  t1=$(date +%s.%N)
  size=$(du -h "$out/runs.csv" | cut -f1)
  printf '   %-8s %9.1f MB %12.2f %14s %12s\n' "$n" "$(calc "$rss / 1024")" \
    "$(calc "$t1 - $t0")" "$size" "$(reported "$work/mem_$n.log")"
  rm -rf "$out"
done

echo
echo "2. Throughput: the full Table 3.1 campaign (1000 runs x 2 controllers, 40 s, rtol = atol = 1e-9)"
declare -A best
for threads in 1 2; do
  best[$threads]=0
  for ((k = 0; k < repeat; ++k)); do
    "$bin" mc "$campaign" --threads "$threads" --output-dir "$work/t$threads" >/dev/null \
      2>"$work/t$threads.log"
    rate=$(reported "$work/t$threads.log")
    if [ "$(calc "($rate > ${best[$threads]}) ? 1 : 0")" = 1 ]; then best[$threads]=$rate; fi
  done
  printf '   %d thread%s: %8.1f runs/s  (%.1f simulations/s; best of %d)\n' "$threads" \
    "$([ "$threads" = 1 ] && echo ' ' || echo s)" "${best[$threads]}" \
    "$(calc "2 * ${best[$threads]}")" "$repeat"
done
if cmp -s "$work/t1/runs.csv" "$work/t2/runs.csv" && cmp -s "$work/t1/summary.json" "$work/t2/summary.json"; then
  echo "   (runs.csv and summary.json byte-identical on 1 and 2 threads)"
else
  echo "   WARNING: runs.csv or summary.json differ between 1 and 2 threads"
fi
printf '   parallel efficiency on 2 threads: %.0f%%\n' \
  "$(calc "100 * ${best[2]} / (2 * ${best[1]})")"
