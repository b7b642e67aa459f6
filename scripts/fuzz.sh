#!/usr/bin/env bash
# Runs every libFuzzer harness of a PLUMBLINE_FUZZ build for SECONDS each (`make fuzz`), starting
# from the checked-in seeds (tests/fuzz/corpus/NAME, copied; the growing corpus stays in the build
# folder), and writes BUILD/fuzz-report.md: executions, time, coverage and findings per harness.
#   scripts/fuzz.sh BUILD_DIR SECONDS [NAME...]
set -uo pipefail
BUILD=${1:?build folder}
SECONDS_EACH=${2:-60}
shift 2 || true
ROOT=$(cd "$(dirname "$0")/.." && pwd)
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for f in "$ROOT"/tests/fuzz/fuzz_*.cpp; do n=$(basename "$f" .cpp); names+=("${n#fuzz_}"); done
fi
report="$BUILD/fuzz-report.md"
# Leaks inside third-party libraries (assimp) are suppressed, listed in tests/fuzz/lsan.supp.
export LSAN_OPTIONS="suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=0"
{
  echo "| harness | executions | seconds | exec/s | coverage (edges) | corpus | findings |"
  echo "| --- | ---: | ---: | ---: | ---: | ---: | --- |"
} > "$report"
for name in "${names[@]}"; do
  bin="$BUILD/tests/fuzz/fuzz_$name"
  [ -x "$bin" ] || { echo "fuzz: $bin is not built" >&2; exit 2; }
  work="$BUILD/fuzz/$name"
  mkdir -p "$work/corpus" "$work/findings"
  cp -n "$ROOT/tests/fuzz/corpus/$name"/* "$work/corpus/" 2>/dev/null || true
  echo "fuzz: $name for $SECONDS_EACH s" >&2
  "$bin" "$work/corpus" -max_total_time="$SECONDS_EACH" -timeout=20 -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$work/findings/" > "$work/log.txt" 2>&1
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log.txt" | grep -o '[0-9]*$' | tail -1)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$work/log.txt" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$work/log.txt" | tail -1 | grep -o '[0-9]*')
  units=$(ls "$work/corpus" | wc -l)
  found=$(ls "$work/findings" 2>/dev/null | tr '\n' ' ')
  echo "| $name | ${execs:-0} | $SECONDS_EACH | ${rate:-0} | ${cov:-?} | $units | ${found:-none} |" >> "$report"
done
cat "$report"
