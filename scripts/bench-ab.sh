#!/usr/bin/env bash
# A/B timing of one plumbline command (issue 16): the baseline binary and the new one run in turn,
# RUNS times each on the same machine in the same run, so that a shared or slower machine moves
# both alike. Prints each run's wall time and peak RSS, the medians and new/base ratios.
#   scripts/bench-ab.sh BASE_BIN NEW_BIN RUNS ARGS...
# In ARGS, {OUT} becomes a scratch folder of each binary's own (OUT_ROOT/base, OUT_ROOT/new),
# kept after the run so the outputs can be compared (scripts/compare-sites.py for synth).
# OUT_ROOT defaults to /dev/shm/plumbline-bench-ab.
set -euo pipefail
BASE=${1:?baseline binary}
NEW=${2:?new binary}
RUNS=${3:?runs}
shift 3
OUT_ROOT=${OUT_ROOT:-/dev/shm/plumbline-bench-ab}
mkdir -p "$OUT_ROOT"
declare -A wall rss
for ((r = 1; r <= RUNS; ++r)); do
  for which in base new; do
    bin=$BASE
    [ "$which" = new ] && bin=$NEW
    args=()
    for a in "$@"; do args+=("${a//\{OUT\}/$OUT_ROOT/$which}"); done
    stats=$(mktemp)
    /usr/bin/time -f "%e %M" -o "$stats" "$bin" "${args[@]}" > "$OUT_ROOT/$which.stdout" 2> "$OUT_ROOT/$which.stderr" || {
      echo "bench-ab: $which run $r failed ($bin ${args[*]}); its stderr:" >&2
      tail -n 5 "$OUT_ROOT/$which.stderr" >&2
      exit 1
    }
    read -r w m < <(tail -n 1 "$stats")
    rm -f "$stats"
    wall[$which]+="$w "
    rss[$which]+="$m "
    echo "run $r $which: ${w} s, peak RSS $((m / 1024)) MiB" >&2
  done
done
python3 - "${wall[base]}" "${wall[new]}" "${rss[base]}" "${rss[new]}" <<'PY'
import statistics, sys
wb, wn, mb, mn = ([float(x) for x in a.split()] for a in sys.argv[1:5])
b, n = statistics.median(wb), statistics.median(wn)
print(f"| | base | new | new/base |")
print(f"| --- | ---: | ---: | ---: |")
print(f"| wall s (median of {len(wb)}) | {b:.2f} | {n:.2f} | {n / b:.3f} (x{b / n:.2f} faster) |")
rb, rn = statistics.median(mb) / 1024, statistics.median(mn) / 1024
print(f"| peak RSS MiB (median) | {rb:.0f} | {rn:.0f} | {rn / rb:.3f} |")
PY
