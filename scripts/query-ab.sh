#!/usr/bin/env bash
# A/B of the site-scale query benchmark (issue 16, item 3): two builds of
# tests/spatial/query_benchmark.cpp -- the same benchmark source compiled against the baseline's
# library and against today's -- run in turn ROUNDS times on the same project, so that a shared
# machine moves both alike. Prints each round's open time and query p50/p99, then the medians and
# the ratios baseline / new.
#   scripts/query-ab.sh BASE_BENCH NEW_BENCH ROUNDS [SCRATCH]
# SCRATCH (default /dev/shm/qbench) holds the generated project; the first run builds it (~15 s),
# the others reuse it.
set -euo pipefail
BASE=${1:?baseline query_benchmark}
NEW=${2:?new query_benchmark}
ROUNDS=${3:?rounds}
SCRATCH=${4:-/dev/shm/qbench}
[ -e "$SCRATCH/big.plumbline" ] || "$NEW" --scratch "$SCRATCH" --benchmark_filter=NONE >/dev/null 2>&1
declare -A open p50 p99
for ((r = 1; r <= ROUNDS; ++r)); do
  for which in base new; do
    bin=$BASE
    [ "$which" = new ] && bin=$NEW
    out=$("$bin" --scratch "$SCRATCH" --reuse --benchmark_filter='BM_OpenProject|BM_QueryRay' 2>&1)
    o=$(grep -o 'BM_OpenProject/iterations:1/real_time *[0-9.]* ms' <<<"$out" | awk '{print $2}')
    q50=$(grep -o 'p50_ms=[0-9.]*' <<<"$out" | cut -d= -f2)
    q99=$(grep -o 'p99_ms=[0-9.]*' <<<"$out" | cut -d= -f2)
    [ -n "$o" ] && [ -n "$q99" ] || { echo "query-ab: $which round $r failed:" >&2; tail -5 <<<"$out" >&2; exit 1; }
    open[$which]+="$o "
    p50[$which]+="$q50 "
    p99[$which]+="$q99 "
    echo "round $r $which: open $o ms, query p50 $q50 ms, p99 $q99 ms"
  done
done
median() { tr ' ' '\n' <<<"$1" | grep . | sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
echo "| measure | baseline (median) | new (median) | baseline / new |"
echo "| --- | ---: | ---: | ---: |"
for m in open p50 p99; do
  declare -n v=$m
  b=$(median "${v[base]}")
  n=$(median "${v[new]}")
  echo "| $m | $b | $n | $(awk -v b="$b" -v n="$n" 'BEGIN {printf "%.2f", b / n}') |"
done
