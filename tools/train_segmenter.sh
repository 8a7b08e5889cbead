#!/usr/bin/env bash
# Retrains the perception network from nothing: installs what is missing
# (Debian's python3-torch and friends), builds the data set renderer, renders
# the labelled training and held-out test sets, fits the classical baseline
# (models/classical_segmenter.yaml, which the build embeds as its built-in
# parameters), trains the network, and writes
# models/segmenter.onnx, models/segmenter.yaml and models/MODEL_CARD.md.
# Usage (as root on Debian 12): bash tools/train_segmenter.sh [data_dir]
# Environment: TRAIN_STEPS (default 4000), TRAIN_SCENES (default 150).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
data=${1:-build/segmenter_data}
steps=${TRAIN_STEPS:-4000}
scenes=${TRAIN_SCENES:-150}

bash scripts/install_deps.sh
need=()
for p in python3-torch python3-torchvision python3-onnx python3-pil python3-numpy; do
  dpkg -s "$p" >/dev/null 2>&1 || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  apt-get update
  apt-get install -y --no-install-recommends "${need[@]}"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j2 --target render_dataset fit_classical_segmenter

start=$(date +%s)
rm -rf "$data"
build/tools/render_dataset --out "$data/train" --split train --scenes "$scenes" --frames-per-scene 8 --seed 1
build/tools/render_dataset --out "$data/test" --split test --scenes 40 --frames-per-scene 8 --seed 1 \
  --scenarios config/scenarios
echo "rendered in $(( $(date +%s) - start )) s"
build/tools/fit_classical_segmenter --data "$data/train" --out models/classical_segmenter.yaml
# Debian's interpreter: the one on PATH may not see Debian's torch.
/usr/bin/python3 tools/train_segmenter.py --data "$data" --out models --steps "$steps"
echo "done in $(( $(date +%s) - start )) s"
