#!/usr/bin/env bash
# Regenerates the paper's Table 1 and figures into paper_repro/out/ (or $PAPER_REPRO_OUT):
# table1.csv/.md, figN.png (POV-Ray), figures.json, index.html and index.md.
# Usage: paper_repro/run.sh [--quick] [BUILD_DIR]   (--quick: low resolution, for the tests)
# Everything is made in OUT.partial and moved to OUT only when complete.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=()
build=build
for arg in "$@"; do
  case $arg in
    --quick) quick=(--quick) ;;
    -*) echo "paper_repro/run.sh: unknown option $arg (usage: run.sh [--quick] [BUILD_DIR])" >&2; exit 2 ;;
    *) build=$arg ;;
  esac
done
command -v povray > /dev/null || { echo "paper_repro: POV-Ray renders the figures and is not installed: apt-get install povray" >&2; exit 1; }
/usr/bin/python3 -c "import numpy" 2> /dev/null || { echo "paper_repro: numpy for /usr/bin/python3 is missing: apt-get install python3-numpy" >&2; exit 1; }
[[ -x $build/topomap ]] || { echo "paper_repro: $build/topomap is not built: bash setup.sh" >&2; exit 1; }
out=${PAPER_REPRO_OUT:-paper_repro/out}
work=$out.partial
rm -rf "$work"
mkdir -p "$work"
start=$SECONDS
if ((${#quick[@]})); then raw=0; else raw=1; fi
TABLE1_RAW=$raw TABLE1_REFINE=$raw paper_repro/table1.sh "$build" "$work"
/usr/bin/python3 paper_repro/figures.py --topomap "$build/topomap" --out "$work" "${quick[@]}"
/usr/bin/python3 paper_repro/index.py "$work"
rm -rf "$out"
mv "$work" "$out"
echo "paper_repro: wrote $out/index.html and $out/index.md in $((SECONDS - start)) s"
