#!/usr/bin/env bash
# Issue 17's figures (docs/flights.md): a construction sequence generated, its first flight
# registered by clicks, the later ones through the flights before them, and the windows' history,
# each against the sequence's truth.
#   BIN=build/src/cli/plumbline scripts/measure-flights.sh PRESET WORK_DIR
set -euo pipefail
PRESET=${1:-tiny-sequence}
WORK=${2:-/tmp/flights-$PRESET}
BIN=${BIN:-build/src/cli/plumbline}
mkdir -p "$WORK"
SEQ="$WORK/sequence"
if [ ! -f "$SEQ/sequence.json" ]; then
  /usr/bin/time -f "synth: %e s, %M KB" "$BIN" synth --preset "$PRESET" --out "$SEQ" --force --quiet > "$WORK/synth.json"
fi
mapfile -t DATES < <(python3 -c "import json,sys; [print(f['date']) for f in json.load(open(sys.argv[1]))['flights']]" "$SEQ/sequence.json")
P="$WORK/project.plumbline"
rm -f "$P"
/usr/bin/time -f "register ${DATES[0]}: %e s, %M KB" "$BIN" register "$SEQ/flights/${DATES[0]}" --out "$P" --date "${DATES[0]}" > "$WORK/flight-1.json" 2> "$WORK/flight-1.err" || { tail -3 "$WORK/flight-1.err"; exit 1; }
grep "register" "$WORK/flight-1.err" | tail -1
for i in $(seq 1 $((${#DATES[@]} - 1))); do
  d=${DATES[$i]}
  /usr/bin/time -f "add-flight $d: %e s, %M KB" "$BIN" add-flight "$P" --images "$SEQ/flights/$d/images" \
    --map "$SEQ/flights/$d/map/colmap" --date "$d" --truth "$SEQ/flights/$d" > "$WORK/flight-$((i + 1)).json" 2> "$WORK/flight-$((i + 1)).err" || { grep error "$WORK/flight-$((i + 1)).err"; exit 1; }
  grep "add-flight" "$WORK/flight-$((i + 1)).err" | tail -1
done
/usr/bin/time -f "history: %e s, %M KB" "$BIN" history "$P" --json --quiet --truth "$SEQ" > "$WORK/history.json" 2> "$WORK/history.err" || { tail -3 "$WORK/history.err"; exit 1; }
tail -1 "$WORK/history.err"
python3 - "$WORK" "${#DATES[@]}" <<'PY'
import json, sys
work, n = sys.argv[1], int(sys.argv[2])
first = json.load(open(f"{work}/flight-1.json"))
e = first["ground_truth"]["refined"]
print(f"flight 1 (clicks): rotation {e['rotation_error_deg']:.4f} deg, centre {100*e['center_error_m']:.2f} cm, scale {100*e['scale_error_rel']:.4f} %")
for i in range(2, n + 1):
    j = json.load(open(f"{work}/flight-{i}.json"))
    r = j["registration"]; m = r["matching"]; g = r["ground_truth"]; a = r["against_registered_flights"]
    print(f"flight {i} ({j['flight']['date']}, through flights): rotation {g['rotation_error_deg']:.4f} deg, "
          f"centre {100*g['center_error_m']:.2f} cm, scale {100*g['scale_error_rel']:.4f} %; "
          f"pairs {m['inliers']}/{m['point_pairs']} ({100*m['inlier_share']:.0f} %), keyframes {m['keyframes_agreeing']}/{m['keyframes_matched']}; "
          f"views with registered flights {a['agreeing']}/{a['view_pairs']} agree, {a['excluded']} excluded")
t = json.load(open(f"{work}/history.json"))["truth"]
print(f"states: {t['states_right']}/{t['pairs_seen_whole']} right ({100*t['state_accuracy']:.1f} %), confusion {t['confusion']}")
print(f"changes: {t['changes_found_at_their_flight']}/{t['true_changes']} found at their flight, not true {len(t['changes_not_true'])}, missed {t['changes_missed']}")
print(f"sizes: {t['sizes_measured']} measured, width max {100*t['max_abs_width_error_m']:.2f} cm rms {100*t['rms_width_error_m']:.2f} cm, "
      f"height max {100*t['max_abs_height_error_m']:.2f} cm rms {100*t['rms_height_error_m']:.2f} cm")
if t["wrong"]: print("wrong:", t["wrong"])
PY
