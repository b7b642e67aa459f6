#!/usr/bin/env bash
# make demo: generate the bundled sample site if absent, then run the main job on it. Until the
# workstation window lands this is the headless pipeline; it writes its results and pictures to
# the folder it names at the end.
set -euo pipefail
BUILD=${1:-build}
SAMPLE=${2:-$BUILD/sites/sample}
OUT=${3:-$BUILD/demo}
# PART: results (the headless pipeline), window (open the workstation on them) or all.
PART=${4:-all}
BIN="$BUILD/src/cli/plumbline"
APP="$BUILD/src/app/plumbline-app"
# The workstation window on the registered sample (docs/workstation.md).
open_window() {
  if [ ! -x "$APP" ]; then
    echo "demo: $APP is not built; run make build"
  elif [ -n "${DISPLAY:-}" ]; then
    echo "demo: opening the workstation on $OUT/sample.plumbline (close the window to finish)"
    "$APP" "$OUT/sample.plumbline"
  else
    echo "demo: no display (\$DISPLAY unset). Open the workstation on a desktop with"
    echo "  $APP $OUT/sample.plumbline"
    echo "or headless, as a picture:"
    echo "  xvfb-run -a -s '-screen 0 1600x1000x24' $APP $OUT/sample.plumbline --screenshot $OUT/workstation.png"
  fi
}
if [ "$PART" = window ]; then
  if [ ! -f "$OUT/sample.plumbline" ]; then echo "demo: no $OUT/sample.plumbline (run the results first)"; exit 1; fi
  open_window
  exit 0
fi

if [ ! -f "$SAMPLE/site.json" ]; then
  echo "demo: generating the sample site into $SAMPLE (under a minute on 2 cores)"
  "$BIN" synth --preset sample --out "$SAMPLE" --force
fi
mkdir -p "$OUT"
# The main job so far: align the SLAM map to the CAD model and save the project.
echo "demo: registering the map to the CAD model"
"$BIN" register "$SAMPLE" --out "$OUT/sample.plumbline" > "$OUT/registration.json"
python3 - "$OUT/registration.json" <<'PY' || true
import json, sys
r = json.load(open(sys.argv[1]))
g = r.get("ground_truth", {})
for m in ("paper", "refined"):
    if m in g:
        e = g[m]
        print(f"demo: {m:7s}: rotation {e['rotation_error_deg']:.4f} deg, camera centre "
              f"{100*e['center_error_m']:.2f} cm, scale {100*e['scale_error_rel']:.3f} %")
print(f"demo: registration took {r['timings_ms']['total']:.0f} ms")
PY
"$BIN" info "$SAMPLE" > "$OUT/site_info.json"
"$BIN" info "$SAMPLE/cad/model.glb" > "$OUT/cad_info.json"
"$BIN" info "$SAMPLE/map/colmap" > "$OUT/map_info.json"
# Pictures: the first keyframes, as the drone saw them.
for k in 0000 0001 0010; do
  [ -f "$SAMPLE/images/kf_$k.jpg" ] && cp "$SAMPLE/images/kf_$k.jpg" "$OUT/"
done
echo "demo: sample site at $SAMPLE"
echo "demo: results and pictures in $OUT:"
ls -1 "$OUT" | sed 's/^/  /'

# The workstation window on the registered sample (docs/workstation.md): click a window on the
# model, measure it on the image. Planes first, so that measurements use the as-built facade.
"$BIN" planes "$OUT/sample.plumbline" > "$OUT/planes.json"
# Every window inspected against the design (docs/metric.md), checked against the site's truth.
"$BIN" inspect "$OUT/sample.plumbline" --out "$OUT/inspection" --truth "$SAMPLE" --quiet > "$OUT/inspection_summary.json"
python3 - "$OUT/inspection_summary.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
t = j["truth"]
print(f"demo: inspect: {j['measured']} of {j['windows']} windows measured ({j['not_measured']} not seen whole), "
      f"{j['flagged']} flagged; built {100*j['mean_deviation_width_m']:+.1f} cm wider on average; "
      f"width error vs truth at most {100*t['max_abs_width_error_m']:.2f} cm")
PY
if [ "$PART" = results ]; then
  echo "demo: results done; building the workstation window next"
else
  open_window
fi
