#!/usr/bin/env bash
# Reproduces the COLMAP-map figures of docs/inputs.md for one preset, side by side with the
# simulated map: generates the site, maps its keyframes with COLMAP (plumbline map), registers both
# maps with the site's clicks (register --map: errors against the truth, the keyframe check), fits
# the planes and inspects every window against the truth.
#   scripts/measure-colmap.sh tiny|sample|paper [MATCHER] [extra plumbline map options...]
set -euo pipefail
PRESET=${1:?preset: tiny, sample or paper}
MATCHER=${2:-exhaustive}
shift $(( $# > 1 ? 2 : 1 ))
BUILD=${BUILD:-build}
OUT=${OUT:-$BUILD/colmap-figures}
BIN="$BUILD/src/cli/plumbline"
SITE="$OUT/$PRESET"
MAP="$OUT/$PRESET-colmap-$MATCHER"
mkdir -p "$OUT"
[ -f "$SITE/site.json" ] || "$BIN" synth --preset "$PRESET" --out "$SITE" --force --quiet > /dev/null
if [ ! -f "$MAP/map.json" ]; then
  start=$(date +%s)
  "$BIN" map --images "$SITE/images" --out "$MAP" --matcher "$MATCHER" "$@" > "$MAP.json"
  echo "COLMAP: $(( $(date +%s) - start )) s"
fi
for which in simulated colmap; do
  project="$OUT/$PRESET-$which.plumbline"
  map_args=(); [ "$which" = colmap ] && map_args=(--map "$MAP")
  "$BIN" register "$SITE" --out "$project" "${map_args[@]}" > "$project.register.json"
  "$BIN" planes "$project" > /dev/null
  "$BIN" inspect "$project" --truth "$SITE" --out "$project.inspect" > "$project.inspect.json"
  python3 - "$which" "$project.register.json" "$project.inspect.json" "$MAP.json" <<'PY'
import json, sys, os
which, reg, ins = sys.argv[1], json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
g, k, t = reg.get("ground_truth", {}), reg.get("keyframe_check", {}), ins["truth"]
print(f"## {which} map")
if which == "colmap" and os.path.exists(sys.argv[4]):
    m = json.load(open(sys.argv[4]))
    print("COLMAP stages (s):", {s: round(v, 1) for s, v in m["stage_seconds"].items()},
          "models:", [x["images"] for x in m["models"]], "left out:", len(m["images_left_out"]))
for name in ("map_best_fit", "paper", "refined"):
    e = g.get(name)
    if e: print(f"{name}: rotation {e['rotation_error_deg']:.3f} deg, centre {e['center_error_m']*100:.1f} cm, scale {e['scale_error_rel']*100:.2f} %")
if "kept_keyframes" in g:
    e = g["kept_keyframes"]
    print(f"kept keyframes ({e['keyframes']}): rotation {e['rotation_error_deg']:.3f} deg, centre {e['center_error_m']*100:.1f} cm")
print("keyframe check:", {s: k.get(s) for s in ("agrees", "undecided", "excluded", "relocalised")})
for run in k.get("relocalised_runs", []): print("  run of", run["keyframes"], ":", run["reason"])
print(f"inspect: {ins['measured']} measured; seen whole {t['seen_whole']}, of them measured {t['seen_whole_measured']}; "
      f"width error rms {t['rms_width_error_m']*1000:.1f} mm max {t['max_abs_width_error_m']*1000:.1f} mm; "
      f"height error rms {t['rms_height_error_m']*1000:.1f} mm max {t['max_abs_height_error_m']*1000:.1f} mm; "
      f"flags correct {t['correct_flags']}, false {t['false_flags']}, missed {t['missed_flags']}")
PY
done
