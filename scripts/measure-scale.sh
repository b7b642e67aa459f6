#!/usr/bin/env bash
# The pipeline at a site's scale (issue 16, docs/scale.md): every step of plumbline on one preset,
# one after another, each with its wall time and peak RSS (/usr/bin/time), as a Markdown table.
#   scripts/measure-scale.sh PRESET [WORK_DIR] [STEPS...]
# STEPS default to all of: synth register planes query inspect eval-paper texture. A step
# whose inputs are missing (a site, a project) fails with the message of the plumbline command.
# BIN picks the binary (default build/src/cli/plumbline); the site and project stay in WORK_DIR
# (default build/scale/PRESET), so later steps can be rerun alone.
set -uo pipefail
PRESET=${1:?preset (tiny, sample, paper, large)}
WORK=${2:-build/scale/$PRESET}
shift 2 || shift $#
steps=("$@")
[ ${#steps[@]} -eq 0 ] && steps=(synth register planes query inspect eval-paper texture)
BIN=${BIN:-build/src/cli/plumbline}
SITE=$WORK/site
PROJECT=$WORK/$PRESET.plumbline
mkdir -p "$WORK"
log=$WORK/steps.log
: > "$log"
echo "| step | wall s | peak RSS MiB | command |"
echo "| --- | ---: | ---: | --- |"
for step in "${steps[@]}"; do
  case $step in
    synth) cmd=("$BIN" synth --preset "$PRESET" --out "$SITE" --force --quiet) ;;
    register) cmd=("$BIN" register "$SITE" --out "$PROJECT") ;;
    planes) cmd=("$BIN" planes "$PROJECT") ;;
    # One query per window of the model, by name: the click-to-query path end to end.
    query) cmd=("$BIN" query "$PROJECT" --element "$(python3 -c "
import json,sys; t=json.load(open('$SITE/ground_truth.json')); print(t['windows'][len(t['windows'])//2]['element'])
" 2>/dev/null)" --top 5) ;;
    inspect) cmd=("$BIN" inspect "$PROJECT" --out "$WORK/inspection" --truth "$SITE" --quiet) ;;
    eval-paper) cmd=("$BIN" eval paper "$SITE" --json --out "$WORK/eval-paper") ;;
    texture) cmd=("$BIN" texture "$PROJECT" --out "$WORK/textured.glb") ;;
    *) echo "measure-scale: unknown step $step" >&2; exit 2 ;;
  esac
  stats=$(mktemp)
  /usr/bin/time -f "%e %M" -o "$stats" "${cmd[@]}" > "$WORK/$step.out" 2> "$WORK/$step.err"
  rc=$?
  read -r wall rss < <(tail -n 1 "$stats")
  rm -f "$stats"
  shown="plumbline ${cmd[*]:1}"
  if [ "$rc" -ne 0 ]; then
    echo "| $step | failed ($rc) after ${wall:-?} | $(( ${rss:-0} / 1024 )) | \`$shown\`: $(tail -n 1 "$WORK/$step.err") |"
  else
    echo "| $step | $wall | $(( rss / 1024 )) | \`$shown\` |"
  fi
  echo "$step rc=$rc wall=$wall rss_kb=$rss" >> "$log"
done
