#!/usr/bin/env bash
# Regenerates the paper's Table 1 for the mesh pairs available here: the paper's own meshes are
# not redistributable, so each row names the stand-in pair of the same kind (genus, features,
# boundaries). Every row is a real `topomap map` run: the meta-mesh size, g' and the certificate
# are read back from its report.json, never typed in.
# Usage: paper_repro/table1.sh [BUILD_DIR [OUT_DIR]]   (writes OUT_DIR/table1.csv and table1.md;
# maps under OUT_DIR/runs/SOURCE_TARGET/, which figures.py reuses; OUT_DIR defaults to paper_repro/out)
set -euo pipefail
cd "$(dirname "$0")/.."
topomap=${1:-build}/topomap
ext=data/external
feat=data/features
outdir=${2:-paper_repro/out}
mkdir -p "$outdir"
# paper row | source mesh | target mesh | feature file (or -) | the paper's V1 V2 M^ g g' | midpoint
# subdivisions of the source and target (paper_repro/refine.py; the surface unchanged) that bring a
# stand-in smaller than the paper's mesh near its size, with TABLE1_REFINE=1 (run.sh's full run;
# the refined file is named MESH_rK.off)
rows=(
  "Lizard-Horse (8 features)|$ext/cow.off|$ext/bull.off|$feat/cow_bull.json|25002 19859 216821 0 7|1 1"
  "Bunny-Gargoyle (8 features)|$ext/bear.off|$ext/camel.off|$feat/bear_camel.json|12502 10002 109825 0 7|0 0"
  "Dirk-Skull (6 features)|$ext/homer.off|$ext/dino.off|$feat/homer_dino.json|4322 5002 40458 0 5|0 0"
  "Face1-Face2 (4 features)|$ext/mannequin-devil.off|$ext/nefertiti.off|$feat/devil_nefertiti_curves.json|76365 59700 N/A 0 4|1 3"
  "2H-Torus-Vase|data/double_torus_coarse.off|$ext/eight.off|-|770 1476 10955 2 2|0 1"
  "Teapot-Torus|$ext/knot1.off|data/torus.off|-|4256 2500 37569 1 1|0 0"
  "Lock-Torus|$ext/elk.off|data/torus.off|-|1120 2500 16999 1 1|0 0"
  "(genus 1, 2 features)|data/torus.off|$ext/elk.off|$feat/torus_elk.json|- - - - -|0 0"
)
# MESH refined K times into OUT_DIR/meshes/ (once), or MESH itself.
refined() {
  local mesh=$1 k=$2
  if [[ $k == 0 || ${TABLE1_REFINE:-0} != 1 ]]; then echo "$mesh"; return; fi
  local out="$outdir/meshes/$(basename "$mesh" .off)_r$k.off"
  mkdir -p "$outdir/meshes"
  [[ -f $out ]] || /usr/bin/python3 paper_repro/refine.py "$mesh" "$out" "$k"
  echo "$out"
}
# TABLE1_RAW=1 also maps each pair with --no-relax for the raw map's distortion (run.sh's full run).
# A top-level number or boolean of a report.json (written one key per line).
top() { sed -n "s/^ \"$1\": \\([-0-9a-z.e]*\\),\\{0,1\\}$/\\1/p" "$2"; }
# A key inside a top-level object.
inner() { sed -n "/^ \"$1\": {/,/^ }/p" "$3" | sed -n "s/^  \"$2\": \\([-0-9a-z.e]*\\),\\{0,1\\}$/\\1/p"; }
out=$outdir/table1.csv
md=$outdir/table1.md
echo "row,M1,M2,V1,V2,metamesh_V,ratio,g,g_prime,features,boundaries,certified,seconds,features_s,bases_s,embeddings_s,relax_s,overlay_s,metamesh_s,homology_s,peak_MB,sd_mean_raw,sd_mean,paper_V1,paper_V2,paper_metamesh_V,paper_g,paper_g_prime" > "$out"
{
  echo "| row | M1 | M2 | V1 (paper) | V2 (paper) | M̂ V (paper) | M̂ ratio | g (paper) | g' (paper) | features | boundaries | certified | s | peak MB | SD mean: raw (--no-relax) → ours |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
} > "$md"
printf '%-26s %-20s %-14s %7s %7s %9s %3s %3s %5s %4s %10s %7s\n' row M1 M2 V1 V2 "M^ V" g "g'" feat bnd certified s
for row in "${rows[@]}"; do
  IFS='|' read -r name m1 m2 ff paper levels <<< "$row"
  read -r p1 p2 pm pg pgp <<< "$paper"
  read -r k1 k2 <<< "$levels"
  m1=$(refined "$m1" "$k1")
  m2=$(refined "$m2" "$k2")
  dir="$outdir/runs/$(basename "$m1" .off)_$(basename "$m2" .off)"
  args=("$m1" "$m2" -o "$dir" --morph 0.25,0.5,0.75,0.9)
  [[ $ff == - ]] || args+=(--features "$ff")
  /usr/bin/time -f %M -o "$outdir/peak_kb" "$topomap" map "${args[@]}" > /dev/null
  peak=$(( $(tail -1 "$outdir/peak_kb") / 1024 ))
  if [[ $ff == - ]]; then echo "map $m1 $m2"; else echo "map $m1 $m2 --features $ff"; fi > "$dir/.done"  # figures.py reuses the run
  r=$dir/report.json
  v1=$(inner source vertices "$r") v2=$(inner target vertices "$r")
  mv=$(inner metamesh vertices "$r") g=$(top genus "$r")
  n=$(top features "$r") b=$(top boundary_loops "$r")
  gp=$(top genus_after_features "$r")
  [[ -n $gp ]] || gp=$g  # no features: the genus is unchanged
  ok=$(inner certificate valid "$r") secs=$(inner timings_s total "$r")
  printf '%-26s %-20s %-14s %7s %7s %9s %3s %3s %5s %4s %10s %7.2f\n' "$name" "$(basename "$m1")" "$(basename "$m2")" "$v1" "$v2" \
    "$mv" "$g" "$gp" "${n:-0}" "${b:-0}" "$ok" "$secs"
  sd=$(sed -n '/"symmetric_dirichlet": {/,/}/p' "$r" | sed -n 's/^ *"mean": \([-0-9.e]*\),\{0,1\}$/\1/p' | head -1)
  raw=-
  if [[ ${TABLE1_RAW:-0} == 1 ]]; then  # the paper's construction (--no-relax) measured the same way
    raw_args=("$m1" "$m2" -o "$dir/raw" --morph 0.5 --no-relax)
    [[ $ff == - ]] || raw_args+=(--features "$ff")
    "$topomap" map "${raw_args[@]}" > /dev/null
    raw=$(sed -n '/"symmetric_dirichlet": {/,/}/p' "$dir/raw/report.json" | sed -n 's/^ *"mean": \([-0-9.e]*\),\{0,1\}$/\1/p' | head -1)
    raw=$(printf '%.3g' "$raw")
  fi
  ratio=$(awk -v m="$mv" -v a="$v1" -v b="$v2" 'BEGIN { printf "%.2f", m / (a + b) }')
  stages=""
  for s in features bases embeddings relax overlay metamesh homology; do stages+="$(inner timings_s $s "$r"),"; done
  echo "\"$name\",$(basename "$m1"),$(basename "$m2"),$v1,$v2,$mv,$ratio,$g,$gp,${n:-0},${b:-0},$ok,$secs,$stages$peak,$raw,$sd,$p1,$p2,$pm,$pg,$pgp" >> "$out"
  printf '| %s | %s | %s | %s (%s) | %s (%s) | %s (%s) | %s | %s (%s) | %s (%s) | %s | %s | %s | %.1f | %s | %s → %.3g |\n' "$name" "$(basename "$m1")" "$(basename "$m2")" \
    "$v1" "$p1" "$v2" "$p2" "$mv" "$pm" "$ratio" "$g" "$pg" "$gp" "$pgp" "${n:-0}" "${b:-0}" "$ok" "$secs" "$peak" "$raw" "$sd" >> "$md"
done
rm -f "$outdir/peak_kb"
echo "wrote $out and $md"
