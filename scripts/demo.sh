#!/usr/bin/env bash
# The default demo: System 1, the audiovisual attention model for human localization of
# Ratajczak et al. 2016 (configs/ratajczak2016.yaml), end to end on the simulated living room
# (configs/scenes/living_room.yaml): a simulated Xtion with its two microphones renders color,
# depth and sound, the graph finds the salient, moving and speaking areas, draws them on the
# video and writes the boxes and the "human present" decision of every frame as JSON lines.
# Usage: scripts/demo.sh [OUTPUT_DIR]   (default out/demo)
#   SACCADE_BUILD_DIR  the build tree (default build/release)
#   DEMO_SECONDS       scene seconds to run (default 16.5 of the scene's 20: the walker
#                      crosses the room talking, stops, walks back; then the sitter speaks)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SACCADE_BUILD_DIR:-$root/build/release}
saccade=$build/bin/saccade
out=${1:-$root/out/demo}
seconds=${DEMO_SECONDS:-16.5}
config=$root/configs/ratajczak2016.yaml

if [ ! -x "$saccade" ]; then
  echo "demo: $saccade not found; build first: cmake --preset release && cmake --build --preset release" >&2
  exit 1
fi
mkdir -p "$out"

echo "demo: checking $config"
"$saccade" check "$config"

frames=$(awk -v s="$seconds" 'BEGIN { printf "%d", s * 30 + 0.999 }')
echo "demo: running System 1 (Ratajczak et al. 2016) on the simulated living room:" \
  "$seconds s, $frames frames at 30 FPS, rendered as it runs (well under a minute)"
"$saccade" run "$config" --out "$out" --set "camera.end=$seconds"

records=$(grep -c '"port":"vector"' "$out/ratajczak2016.jsonl" || true)
present=$(grep -c '"vector":\[1\.0' "$out/ratajczak2016.jsonl" || true)
echo "demo: a human was detected (fine motion or sound) on $present of $records frames"
echo "demo: outputs"
echo "  annotated video (fused map as a heat map, ranked boxes): $out/ratajczak2016.avi"
echo "  boxes and presence per frame (JSON lines):               $out/ratajczak2016.jsonl"
echo "  the simulator's truth per frame (JSON lines):            $out/truth.jsonl"
