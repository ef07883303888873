#!/usr/bin/env bash
# Runs one libFuzzer target as a CTest test: first every committed regression input of the target
# (each once), then a bounded fuzzing run from a seed corpus gathered from the project's data.
#   run_fuzzer.sh TARGET REGRESSION_DIR RUNS EXTENSION SEED_DIR...
# EXTENSION picks the seed files (e.g. off; '*' takes all files). The corpus is built in a fresh
# temporary folder, so the run never writes into the source tree; new crashes are written to
# the current directory as crash-* files by libFuzzer (commit them under REGRESSION_DIR).
set -euo pipefail
target=$1 regressions=$2 runs=$3 ext=$4
shift 4
corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
for dir in "$@"; do
  [[ -d $dir ]] || continue
  find "$dir" -maxdepth 2 -type f -name "*.$ext" -size -64k -exec cp -t "$corpus" {} + 2>/dev/null || true
done
seeds=$(ls "$corpus" | wc -l)
if [[ -d $regressions ]] && compgen -G "$regressions/*" >/dev/null; then
  echo "fuzz: $(basename "$target"): replaying $(ls "$regressions" | wc -l) regression inputs"
  "$target" -rss_limit_mb=4096 -timeout=20 "$regressions"/*
fi
echo "fuzz: $(basename "$target"): $runs inputs from $seeds seeds"
"$target" -runs="$runs" -max_len=65536 -timeout=20 -rss_limit_mb=4096 -seed=1 -print_final_stats=1 "$corpus"
