#!/usr/bin/env bash
# The default demo: runs two first-party nodes on the bundled synthetic scene with `saccade node`
#   configs/data/scene.png → saccade.image.temporal_blend → reference (GRAY32F, TIFF)
#                          → saccade.image.threshold      → mask of the bright regions (PNG)
# and prints where the outputs are. A later release replaces it with a full perception system.
# Usage: scripts/demo.sh [OUTPUT_DIR]   (default out/demo; SACCADE_BUILD_DIR picks the build tree,
# default build/release)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SACCADE_BUILD_DIR:-$root/build/release}
saccade=$build/bin/saccade
out=${1:-$root/out/demo}
scene=$root/configs/data/scene.png

if [ ! -x "$saccade" ]; then
  echo "demo: $saccade not found; build first: cmake --preset release && cmake --build --preset release" >&2
  exit 1
fi
mkdir -p "$out"

echo "demo: temporal_blend on $scene"
"$saccade" node saccade.image.temporal_blend --param alpha=0.8 --param grayscale=true \
  --input "image=$scene" --output "reference=$out/reference.tiff"

echo "demo: threshold (relative, 0.6 of the maximum) on the reference"
"$saccade" node saccade.image.threshold --param mode=relative --param fraction=0.6 \
  --param output=binary --input "image=$out/reference.tiff" --output "thresholded=$out/mask.png"

echo "demo: outputs"
echo "  reference image (GRAY32F): $out/reference.tiff"
echo "  bright-region mask (GRAY8): $out/mask.png"
