#!/usr/bin/env bash
# ctest fixture for cli_flights_test: the tiny sequence's first flight registered by clicks, the
# two later ones added through it, each command's stdout, stderr and exit code kept in OUT.
#   flights_setup.sh PLUMBLINE SEQUENCE_DIR OUT
set -uo pipefail
BIN=$1 SEQ=$2 OUT=$3
DATES=(2026-03-02 2026-04-06 2026-05-11)
rm -rf "$OUT" && mkdir -p "$OUT"
"$BIN" register "$SEQ/flights/${DATES[0]}" --out "$OUT/sequence.plumbline" --date "${DATES[0]}" \
  > "$OUT/flight-1.json" 2> "$OUT/flight-1.err"
echo $? > "$OUT/flight-1.rc"
for i in 1 2; do
  d=${DATES[$i]}
  "$BIN" add-flight "$OUT/sequence.plumbline" --images "$SEQ/flights/$d/images" \
    --map "$SEQ/flights/$d/map/colmap" --date "$d" --truth "$SEQ/flights/$d" \
    > "$OUT/flight-$((i + 1)).json" 2> "$OUT/flight-$((i + 1)).err"
  echo $? > "$OUT/flight-$((i + 1)).rc"
done
exit 0
