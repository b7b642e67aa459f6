#!/usr/bin/env bash
# Writes the outputs that a refactoring must leave unchanged (issue 13) into OUT_DIR, with wall-clock
# fields ("seconds", "stage_seconds", "*_ms") removed so that two runs of the same code compare
# byte for byte:
#   register.json     plumbline register SITE --out P   (the paper preset's JSON report)
#   planes.json       plumbline planes P
#   eval-paper.json   plumbline eval paper SITE --json
#   inspect.json/.csv plumbline inspect P --truth SITE
#   eval-texture.json plumbline eval texture SITE P --views 10 --methods ortho,paper --json
#
#   scripts/behaviour-snapshot.sh BUILD_DIR SITE_DIR OUT_DIR
#   diff -r OUT_BEFORE OUT_AFTER
# SITE_DIR is generated with `synth --preset paper` when it has no site.json (takes minutes).
set -euo pipefail
BUILD=${1:?build folder}
SITE=${2:?site folder}
OUT=${3:?output folder}
BIN="$BUILD/src/cli/plumbline"
mkdir -p "$OUT"
if [ ! -f "$SITE/site.json" ]; then
  "$BIN" synth --preset paper --out "$SITE" --quiet > /dev/null
fi
clean() {  # drops timing fields from a JSON document on stdin
  python3 -c '
import json, sys
def drop(v):
    if isinstance(v, dict):
        return {k: drop(x) for k, x in v.items()
                if k not in ("seconds", "stage_seconds", "elapsed_s") and not k.endswith("_ms")}
    if isinstance(v, list):
        return [drop(x) for x in v]
    return v
print(json.dumps(drop(json.load(sys.stdin)), indent=1, sort_keys=True))'
}
P="$OUT/work/paper.plumbline"
rm -rf "$OUT/work" && mkdir -p "$OUT/work"
"$BIN" register "$SITE" --out "$P" | clean > "$OUT/register.json"
"$BIN" planes "$P" | clean > "$OUT/planes.json"
"$BIN" eval paper "$SITE" --json --out "$OUT/work/eval" | clean > "$OUT/eval-paper.json"
"$BIN" inspect "$P" --truth "$SITE" --out "$OUT/work/inspection" --quiet > /dev/null
for f in "$OUT"/work/inspection/*.json; do clean < "$f" > "$OUT/inspect-$(basename "$f")"; done
for f in "$OUT"/work/inspection/*.csv; do cp "$f" "$OUT/inspect-$(basename "$f")"; done
"$BIN" eval texture "$SITE" "$P" --views 10 --methods ortho,paper --json 2>/dev/null |
  clean > "$OUT/eval-texture.json"
rm -rf "$OUT/work"
echo "behaviour-snapshot: $(ls "$OUT" | wc -l) files in $OUT"
