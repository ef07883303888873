#!/usr/bin/env bash
# Regenerates the paper's Table 1 for the mesh pairs available here: the paper's own meshes are
# not redistributable, so each row names the stand-in pair of the same kind (genus, features,
# boundaries). Every row is a real `topomap map` run: the meta-mesh size, g' and the certificate
# are read back from its report.json, never typed in.
# Usage: paper_repro/table1.sh [BUILD_DIR]   (writes paper_repro/table1.csv; maps under out/table1/)
set -euo pipefail
cd "$(dirname "$0")/.."
topomap=${1:-build}/topomap
ext=data/external
feat=data/features
# paper row | source mesh | target mesh | feature file (or -)
rows=(
  "Lizard-Horse (8 features)|$ext/cow.off|$ext/bull.off|$feat/cow_bull.json"
  "Face1-Face2 (4 features)|$ext/mannequin-devil.off|$ext/nefertiti.off|$feat/devil_nefertiti.json"
  "2H-Torus-Vase|data/double_torus.off|$ext/eight.off|-"
  "Teapot-Torus|$ext/knot1.off|data/torus.off|-"
  "Lock-Torus|$ext/elk.off|data/torus.off|-"
  "(genus 1, 2 features)|data/torus.off|$ext/elk.off|$feat/torus_elk.json"
)
# A top-level number or boolean of a report.json (written one key per line).
top() { sed -n "s/^ \"$1\": \\([-0-9a-z.e]*\\),\\{0,1\\}$/\\1/p" "$2"; }
# A key inside a top-level object.
inner() { sed -n "/^ \"$1\": {/,/^ }/p" "$3" | sed -n "s/^  \"$2\": \\([-0-9a-z.e]*\\),\\{0,1\\}$/\\1/p"; }
out=paper_repro/table1.csv
echo "row,M1,M2,V1,V2,metamesh_V,g,g_prime,features,boundaries,certified,seconds" > "$out"
printf '%-26s %-20s %-14s %7s %7s %9s %3s %3s %5s %4s %10s %7s\n' row M1 M2 V1 V2 "M^ V" g "g'" feat bnd certified s
for row in "${rows[@]}"; do
  IFS='|' read -r name m1 m2 ff <<< "$row"
  dir="out/table1/$(basename "$m1" .off)_$(basename "$m2" .off)"
  args=("$m1" "$m2" -o "$dir" --morph 0.5)
  [[ $ff == - ]] || args+=(--features "$ff")
  "$topomap" map "${args[@]}" > /dev/null
  r=$dir/report.json
  v1=$(inner source vertices "$r") v2=$(inner target vertices "$r")
  mv=$(inner metamesh vertices "$r") g=$(top genus "$r")
  n=$(top features "$r") b=$(top boundary_loops "$r")
  gp=$(top genus_after_features "$r")
  [[ -n $gp ]] || gp=$g  # no features: the genus is unchanged
  ok=$(inner certificate valid "$r") secs=$(inner timings_s total "$r")
  printf '%-26s %-20s %-14s %7s %7s %9s %3s %3s %5s %4s %10s %7.2f\n' "$name" "$(basename "$m1")" "$(basename "$m2")" "$v1" "$v2" \
    "$mv" "$g" "$gp" "${n:-0}" "${b:-0}" "$ok" "$secs"
  echo "$name,$(basename "$m1"),$(basename "$m2"),$v1,$v2,$mv,$g,$gp,${n:-0},${b:-0},$ok,$secs" >> "$out"
done
echo "wrote $out"
