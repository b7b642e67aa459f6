#!/usr/bin/env bash
# Which files of two generated site folders are byte-identical (issue 16: the generator's output
# per seed must stay byte-identical across a speed change, or the change be stated).
#   scripts/compare-sites.sh SITE_A SITE_B
set -uo pipefail
A=${1:?site folder}
B=${2:?site folder}
same=0
differ=0
while IFS= read -r -d '' f; do
  rel=${f#"$A"/}
  if cmp -s "$f" "$B/$rel"; then
    same=$((same + 1))
  else
    differ=$((differ + 1))
    [ "$differ" -le 20 ] && echo "differs: $rel"
  fi
done < <(find "$A" -type f -print0 | sort -z)
echo "compare-sites: $same files identical, $differ differ ($A vs $B)"
[ "$differ" -eq 0 ]
