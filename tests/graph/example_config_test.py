"""Runs configs/examples/blend_threshold.yaml end to end and checks its masks against OpenCV.

Usage: example_config_test.py SACCADE SOURCE_DIR
The scene is replayed as a stream of identical frames, so every reference equals the scene's
gray image and every mask is gray > 0.75 * max(gray), as 0/255.
"""
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np

saccade, source = sys.argv[1], sys.argv[2]
config = os.path.join(source, "configs", "examples", "blend_threshold.yaml")

check = subprocess.run([saccade, "check", config], capture_output=True, text=True)
assert check.returncode == 0, check.stderr

with tempfile.TemporaryDirectory() as out:
    run = subprocess.run([saccade, "run", config, "--frames", "5", "--out", out, "--quiet"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    masks = sorted(f for f in os.listdir(out) if f.startswith("mask_"))
    assert masks == [f"mask_{i:04}.png" for i in range(5)], masks

    scene = cv2.imread(os.path.join(source, "configs", "data", "scene.png"), cv2.IMREAD_COLOR)
    gray = cv2.cvtColor(scene, cv2.COLOR_BGR2GRAY).astype(np.float32)
    expected = np.where(gray > 0.75 * gray.max(), 255, 0).astype(np.uint8)
    for name in masks:
        mask = cv2.imread(os.path.join(out, name), cv2.IMREAD_UNCHANGED)
        assert mask.shape == expected.shape, (name, mask.shape)
        differing = int(np.count_nonzero(mask != expected))
        assert differing == 0, f"{name}: {differing} pixels differ from OpenCV's threshold"
print("example config: 5 masks equal to OpenCV's")
