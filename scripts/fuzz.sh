#!/usr/bin/env bash
# Runs every libFuzzer harness of a PLUMBLINE_FUZZ build for SECONDS each (`make fuzz`), starting
# from the checked-in seeds (tests/fuzz/corpus/NAME, copied; the growing corpus stays in the build
# folder), and writes BUILD/fuzz-report.md: executions, time, coverage and findings per harness.
#   scripts/fuzz.sh BUILD_DIR SECONDS [NAME...]
# FUZZ_RUNS=N stops each harness after N executions instead (SECONDS is then the limit).
# FUZZ_MAX_LEN=B caps an input at B bytes (libFuzzer's -max_len; longer seeds are cut): a COLMAP
# text seed of 100 KB runs ~30x slower than one of 8 KB, and a parser's corners are reached as well
# in a short input as in a long one.
# FUZZ_JOBS=N runs the cad harness's fork mode with N jobs at once (default 1).
set -uo pipefail
BUILD=${1:?build folder}
SECONDS_EACH=${2:-60}
shift 2 || true
ROOT=$(cd "$(dirname "$0")/.." && pwd)
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for f in "$ROOT"/tests/fuzz/fuzz_*.cpp; do n=$(basename "$f" .cpp); names+=("${n#fuzz_}"); done
fi
report="${FUZZ_REPORT:-$BUILD/fuzz-report.md}"  # FUZZ_REPORT: another name, for runs side by side
# Leaks inside third-party libraries (assimp) are suppressed, listed in tests/fuzz/lsan.supp.
export LSAN_OPTIONS="suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=0"
# Each input is written to a scratch file and read back (tests/fuzz/fuzz_input.hpp): in memory
# (/dev/shm) rather than on disk, which the project harness's SQLite images feel most.
if [ -z "${TMPDIR:-}" ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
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
  # cad: assimp itself crashes on some damaged files (plumbline reads them in a child process,
  # docs/cad-model.md), and the harness reads in-process for coverage, so libFuzzer's fork mode
  # goes on past each crash, keeping its input in findings/. FUZZ_RUNS does not apply there.
  mode=()
  if [ "$name" = cad ]; then
    mode=(-fork=${FUZZ_JOBS:-1} -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  fi
  "$bin" "$work/corpus" -max_total_time="$SECONDS_EACH" ${FUZZ_RUNS:+-runs=$FUZZ_RUNS} \
    ${FUZZ_MAX_LEN:+-max_len=$FUZZ_MAX_LEN} \
    "${mode[@]}" -timeout=20 -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$work/findings/" > "$work/log.txt" 2>&1
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log.txt" | grep -o '[0-9]*$' | tail -1)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$work/log.txt" | grep -o '[0-9]*$' | tail -1)
  if [ ${#mode[@]} -gt 0 ]; then  # fork mode's status lines: "#N: cov: C ... exec/s R ..."
    execs=$(grep -o '^#[0-9]*:' "$work/log.txt" | tr -d '#:' | tail -1)
    took_s=$(grep -o 'exiting: [0-9]* time: [0-9]*s' "$work/log.txt" | grep -o '[0-9]*s$' | tr -d s)
    rate=$(( ${execs:-0} / ${took_s:-1} ))
  fi
  cov=$(grep -o 'cov: [0-9]*' "$work/log.txt" | tail -1 | grep -o '[0-9]*')
  units=$(ls "$work/corpus" | wc -l)
  found=$(ls "$work/findings" 2>/dev/null | tr '\n' ' ')
  took=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$work/log.txt" | grep -o 'in [0-9]*' | grep -o '[0-9]*' | tail -1)
  took=${took:-${took_s:-}}
  took_s=
  echo "| $name | ${execs:-0} | ${took:-$SECONDS_EACH} | ${rate:-0} | ${cov:-?} | $units | ${found:-none} |" >> "$report"
done
cat "$report"
