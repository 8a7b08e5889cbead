#!/usr/bin/env bash
# The paper's experiments from nothing: installs what is missing, builds the
# experiment runner, runs config/experiments/paper_table.yaml (every
# scenario x method x seed, and the variants beyond the paper, on all cores),
# and regenerates docs/experiments.md's generated part: its tables (between
# the markers "experiments:begin" and "experiments:end") and its two figures
# (docs/experiments_trajectories.png, docs/experiments_trackers.png).
# Everything else lands in report/experiments/paper_table/: runs.csv,
# summary.md (every table), tables.md (what is spliced), the figures.
# Its encounter block (the encounter scenarios with the true map and with the
# network's, one run after the other: about 70 min on 2 cores) regenerates
# docs/encounters.md's tables (between "encounters:begin" and
# "encounters:end") and docs/encounters.png; `--block encounters` runs only
# that block, `--block comparison` all but it.
# Usage (as root on Debian 12):
#   bash scripts/run_experiments.sh [--experiment FILE] [--no-docs] [run_experiments options]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
experiment=config/experiments/paper_table.yaml
update_docs=1
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --experiment) experiment=$2; shift 2 ;;
    --no-docs) update_docs=0; shift ;;
    *) extra+=("$1"); shift ;;
  esac
done
name=$(sed -n 's/^name: *\([A-Za-z0-9_-]*\).*/\1/p' "$experiment" | head -1)
out=report/experiments/$name

bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j2 --target run_experiments
build/tools/run_experiments --experiment "$experiment" --out "$out" "${extra[@]}"

# splice PAGE TABLES MARKER: TABLES in place of what lies between PAGE's
# "<!-- MARKER:begin" and "<!-- MARKER:end" lines (PAGE left alone without them).
splice() {
  awk -v tables="$2" -v begin="<!-- $3:begin" -v end="<!-- $3:end" '
    index($0, begin) == 1 { print; while ((getline line < tables) > 0) print line; skip = 1; next }
    index($0, end) == 1 { skip = 0 }
    !skip { print }
  ' "$1" > "$1.new"
  if grep -q "<!-- $3:begin" "$1.new"; then
    mv "$1.new" "$1"
    echo "$1: regenerated from $2"
  else
    rm -f "$1.new"
    echo "$1 has no $3:begin marker: tables left in $2" >&2
  fi
}

if [ "$update_docs" = 1 ] && [ "$experiment" = config/experiments/paper_table.yaml ] &&
   [ -f "$out/encounters_truth.md" ] && [ "$out/encounters_truth.md" -nt "$experiment" ]; then
  # The encounter tables, each under its heading, and the figure.
  {
    for map in truth camera; do
      [ -f "$out/encounters_$map.md" ] || continue
      echo "UAV map: $map."
      echo
      cat "$out/encounters_$map.md"
      echo
    done
  } > "$out/encounter_tables.md"
  if [ -f "$out/encounters.png" ]; then cp "$out/encounters.png" docs/encounters.png; fi
  splice docs/encounters.md "$out/encounter_tables.md" encounters
fi

if [ "$update_docs" = 1 ] && [ "$experiment" = config/experiments/paper_table.yaml ] && [ -f "$out/tables.md" ] &&
   [ "$out/tables.md" -nt "$experiment" ]; then
  # The figures next to docs/experiments.md, and the tables spliced between its markers.
  cp "$out/trajectories.png" docs/experiments_trajectories.png
  cp "$out/trackers.png" docs/experiments_trackers.png
  splice docs/experiments.md "$out/tables.md" experiments
fi
