#!/usr/bin/env bash
# Regenerates the paper's Table 1 for the mesh pairs available here (the paper's own meshes are
# not redistributable; each row names the stand-in pair of the same genus). Columns the current
# pipeline cannot compute yet are printed as "-" and filled in as the map and feature stages land.
# Usage: paper_repro/table1.sh [BUILD_DIR]   (writes paper_repro/table1.csv)
set -euo pipefail
cd "$(dirname "$0")/.."
topomap=${1:-build}/topomap
ext=data/external
# paper row | source mesh | target mesh
rows=(
  "Lizard-Horse|$ext/camel.off|$ext/cow.off"
  "Bunny-Gargoyle|$ext/bunny00.off|$ext/armadillo.off"
  "2H-Torus-Vase|data/double_torus.off|$ext/eight.off"
  "Teapot-Torus|$ext/knot1.off|data/torus.off"
  "Lock-Torus|$ext/elk.off|data/torus.off"
)
field() { sed -n "s/^  \"$1\": \\([-0-9a-z]*\\).*/\\1/p"; }
out=paper_repro/table1.csv
echo "row,M1,M2,V1,V2,metamesh_V,g,g_prime" > "$out"
printf '%-16s %-22s %-22s %8s %8s %10s %3s %3s\n' row M1 M2 V1 V2 "M^ V" g "g'"
for row in "${rows[@]}"; do
  IFS='|' read -r name m1 m2 <<< "$row"
  j1=$("$topomap" info --json "$m1") j2=$("$topomap" info --json "$m2")
  v1=$(field vertices <<< "$j1") v2=$(field vertices <<< "$j2")
  g1=$(field genus <<< "$j1") g2=$(field genus <<< "$j2")
  [[ $g1 == "$g2" ]] || { echo "table1: $m1 (genus $g1) and $m2 (genus $g2) differ" >&2; exit 1; }
  printf '%-16s %-22s %-22s %8s %8s %10s %3s %3s\n' "$name" "$(basename "$m1")" "$(basename "$m2")" "$v1" "$v2" - "$g1" -
  echo "$name,$(basename "$m1"),$(basename "$m2"),$v1,$v2,,$g1," >> "$out"
done
echo "wrote $out"
