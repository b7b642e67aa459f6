#!/usr/bin/env bash
# After scripts/measure-colmap.sh PRESET MATCHER: places the keyframes the check excluded on
# COLMAP's map by clicks of their own (plumbline place; the clicks an engineer would make in the
# middle excluded image, from the site's truth: plumbline eval clicks), then fits the planes and
# inspects every window against the truth — which windows get a top view that truly shows them.
#   scripts/measure-place.sh tiny|sample|paper [MATCHER]
set -euo pipefail
PRESET=${1:?preset: tiny, sample or paper}
MATCHER=${2:-exhaustive}
BUILD=${BUILD:-build}
OUT=${OUT:-$BUILD/colmap-figures}
BIN="$BUILD/src/cli/plumbline"
SITE="$OUT/$PRESET"
from="$OUT/$PRESET-colmap.plumbline"
project="$OUT/$PRESET-colmap-placed.plumbline"
[ -f "$from" ] || { echo "run scripts/measure-colmap.sh $PRESET $MATCHER first" >&2; exit 1; }
cp "$from" "$project"
for attempt in 1 2 3 4 5; do
  image=$("$BIN" info "$project" | python3 -c '
import json, sys
e = json.load(sys.stdin).get("keyframe_check", {}).get("excluded_keyframes", [])
print(e[len(e) // 2]["image"] if e else "")')
  [ -n "$image" ] || break
  "$BIN" eval clicks "$SITE" --image "$image" --out "$OUT/$PRESET-place-$attempt.json" > /dev/null
  "$BIN" place "$project" --clicks "$OUT/$PRESET-place-$attempt.json" --truth "$SITE" > "$project.place-$attempt.json"
  python3 - "$project.place-$attempt.json" "$image" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); p = j["placed"][0]; g = p["ground_truth"]
print(f"placed by clicks in {sys.argv[2]}: {len(p['keyframes'])} keyframes, centre {g['center_error_m']*100:.1f} cm "
      f"(max {g['max_center_error_m']*100:.1f}), rotation {g['rotation_error_deg']:.3f} deg; check {j['keyframe_check']}")
PY
done
"$BIN" planes "$project" > /dev/null
"$BIN" inspect "$project" --quiet --truth "$SITE" --out "$project.inspect" > "$project.inspect.json"
python3 - "$project.inspect.json" <<'PY'
import json, sys
ins = json.load(open(sys.argv[1])); t = ins["truth"]; v = t["views"]
print(f"inspect: {ins['measured']} measured; seen whole {t['seen_whole']}, of them measured {t['seen_whole_measured']}; "
      f"width error rms {t['rms_width_error_m']*1000:.1f} mm max {t['max_abs_width_error_m']*1000:.1f} mm; "
      f"height error rms {t['rms_height_error_m']*1000:.1f} mm max {t['max_abs_height_error_m']*1000:.1f} mm")
print(f"views: {v['top_view_truly_whole']} of {v['seen_whole']} windows seen whole have a top view that truly shows them "
      f"whole (without: {v['seen_whole_without_a_true_top_view']}); {v['views_measured_not_truly_showing_it_whole']} of "
      f"{v['views_measured']} measured views do not truly show their window whole")
PY
