#!/usr/bin/env bash
# The paper's experiments from nothing: installs what is missing, builds the
# experiment runner, runs config/experiments/paper_table.yaml (every
# scenario x method x seed, and the variants beyond the paper, on all cores),
# and regenerates the README's experiment section: its tables (between the
# markers "experiments:begin" and "experiments:end") and its two figures
# (docs/experiments_trajectories.png, docs/experiments_trackers.png).
# Everything else lands in report/experiments/paper_table/: runs.csv,
# summary.md (every table), readme.md, the figures.
# Usage (as root on Debian 12):
#   bash scripts/run_experiments.sh [--experiment FILE] [--no-readme] [run_experiments options]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
experiment=config/experiments/paper_table.yaml
update_readme=1
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --experiment) experiment=$2; shift 2 ;;
    --no-readme) update_readme=0; shift ;;
    *) extra+=("$1"); shift ;;
  esac
done
name=$(sed -n 's/^name: *\([A-Za-z0-9_-]*\).*/\1/p' "$experiment" | head -1)
out=report/experiments/$name

bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j2 --target run_experiments
build/tools/run_experiments --experiment "$experiment" --out "$out" "${extra[@]}"

if [ "$update_readme" = 1 ] && [ "$experiment" = config/experiments/paper_table.yaml ]; then
  # The figures next to the README, and the tables spliced between its markers.
  cp "$out/trajectories.png" docs/experiments_trajectories.png
  cp "$out/trackers.png" docs/experiments_trackers.png
  awk -v tables="$out/readme.md" '
    /<!-- experiments:begin/ { print; while ((getline line < tables) > 0) print line; skip = 1; next }
    /<!-- experiments:end/ { skip = 0 }
    !skip { print }
  ' README.md > README.md.new
  grep -q "experiments:begin" README.md.new && mv README.md.new README.md
  echo "README.md's experiment tables and docs/experiments_*.png regenerated from $out/"
fi
