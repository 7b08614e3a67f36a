#!/usr/bin/python3
"""`saccade node` end to end: threshold and temporal_blend run on generated images, outputs
compared with what OpenCV and numpy compute for the same inputs; error exits checked.

Usage: cli_node_test.py SACCADE_EXE PLUGIN_DIR
"""
import os
import subprocess
import sys
import tempfile

try:
    import cv2
    import numpy as np
except ImportError as e:  # scripts/install-deps.sh installs python3-opencv
    print(f"skipped: {e} (install python3-opencv)")
    sys.exit(77)

SACCADE, PLUGIN_DIR = sys.argv[1], sys.argv[2]
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def run(*args, cwd):
    env = dict(os.environ, SACCADE_PLUGIN_PATH=PLUGIN_DIR)
    return subprocess.run([SACCADE, "node", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=60)


def read(path):
    image = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    assert image is not None, f"{path} not written or unreadable"
    return image


def one_error_line(result, starts_with, contains=()):
    lines = result.stderr.strip().splitlines()
    return (result.returncode != 0 and len(lines) == 1 and lines[0].startswith(starts_with)
            and all(c in lines[0] for c in contains))


rng = np.random.default_rng(7)
with tempfile.TemporaryDirectory() as d:
    join = lambda name: os.path.join(d, name)

    # Fixed threshold on an 8-bit gray PNG: OpenCV's THRESH_BINARY (strict >) is the reference.
    gray = rng.integers(0, 256, size=(37, 53), dtype=np.uint8)
    cv2.imwrite(join("gray.png"), gray)
    r = run("saccade.image.threshold", "--param", "mode=fixed", "--param", "value=100",
            "--input", "image=gray.png", "--output", "thresholded=mask.png", cwd=d)
    check(r.returncode == 0, f"threshold on gray.png exits 0 ({r.stderr.strip()})")
    if r.returncode == 0:
        expected = cv2.threshold(gray, 100, 255, cv2.THRESH_BINARY)[1]
        out = read(join("mask.png"))
        check(out.dtype == np.uint8 and out.shape == gray.shape, "mask.png is 8-bit, same size")
        check(np.array_equal(out, expected), "mask.png equals cv2.threshold(THRESH_BINARY, 100)")

    # A color PNG fed to a gray-only port is converted with OpenCV's BGR -> gray.
    color = rng.integers(0, 256, size=(20, 31, 3), dtype=np.uint8)
    cv2.imwrite(join("color.png"), color)
    r = run("saccade.image.threshold", "--param", "mode=fixed", "--param", "value=127.5",
            "--input", "image=color.png", "--output", "thresholded=color_mask.png", cwd=d)
    check(r.returncode == 0, f"threshold on color.png exits 0 ({r.stderr.strip()})")
    if r.returncode == 0:
        expected = np.where(cv2.cvtColor(color, cv2.COLOR_BGR2GRAY) > 127.5, 255, 0)
        check(np.array_equal(read(join("color_mask.png")), expected.astype(np.uint8)),
              "color input is thresholded after cv2.cvtColor(BGR2GRAY)")

    # Relative threshold on a float TIFF, keeping values: THRESH_TOZERO at 0.6 * max.
    fmap = rng.uniform(0.0, 5.0, size=(16, 24)).astype(np.float32)
    cv2.imwrite(join("map.tiff"), fmap)
    r = run("saccade.image.threshold", "--param", "mode=relative", "--param", "fraction=0.6",
            "--param", "output=keep", "--input", "image=map.tiff", "--output",
            "thresholded=kept.tiff", cwd=d)
    check(r.returncode == 0, f"threshold on map.tiff exits 0 ({r.stderr.strip()})")
    if r.returncode == 0:
        t = np.float64(fmap.max()) * 0.6
        expected = np.where(fmap.astype(np.float64) > t, fmap, np.float32(0))
        out = read(join("kept.tiff"))
        check(out.dtype == np.float32, "kept.tiff is float32")
        check(np.array_equal(out, expected), "kept.tiff equals x where x > 0.6 max, else 0")

    # A sequence: temporal_blend ref = a x + (1 - a) ref_prev, ref_0 = x_0, one file per frame.
    frames = [rng.integers(0, 256, size=(12, 18), dtype=np.uint8) for _ in range(3)]
    for k, f in enumerate(frames):
        cv2.imwrite(join(f"frame{k}.png"), f)
    r = run("saccade.image.temporal_blend", "--param", "alpha=0.25", "--input",
            "image=frame*.png", "--output", "reference=ref.tiff", cwd=d)
    check(r.returncode == 0, f"temporal_blend on 3 frames exits 0 ({r.stderr.strip()})")
    if r.returncode == 0:
        written = sorted(n for n in os.listdir(d) if n.startswith("ref"))
        check(written == ["ref_0000.tiff", "ref_0001.tiff", "ref_0002.tiff"],
              f"one output per frame with a frame index ({written})")
        ref = frames[0].astype(np.float64)
        for k, f in enumerate(frames):
            if k:
                ref = 0.25 * f + 0.75 * ref
            out = read(join(f"ref_{k:04d}.tiff"))
            check(np.allclose(out, ref, atol=1e-3), f"ref_{k:04d}.tiff follows the recursion")

    # Errors: one "saccade: error:" line and a non-zero exit, nothing written.
    r = run("saccade.image.threshold", "--input", "imgae=gray.png", "--output",
            "thresholded=x.png", cwd=d)
    check(one_error_line(r, "saccade: error: unknown input port 'imgae'",
                         ["did you mean 'image'", "its inputs: image"]),
          f"unknown input port: did you mean ({r.stderr.strip()})")
    r = run("saccade.image.threshold", "--output", "thresholded=x.png", cwd=d)
    check(one_error_line(r, "saccade: error:", ["missing required input 'image'"]),
          f"missing required input ({r.stderr.strip()})")
    r = run("saccade.image.threshold", "--input", "image=gray.png", "--output", "mask=x.png",
            cwd=d)
    check(one_error_line(r, "saccade: error: unknown output port 'mask'", ["thresholded"]),
          f"unknown output port ({r.stderr.strip()})")
    r = run("saccade.image.normalize", "--input", "image=gray.png", "--output",
            "normalized=x.png", cwd=d)
    check(one_error_line(r, "saccade: error:", ["x.png", "write .tiff or .exr"]),
          f"float output to .png refused ({r.stderr.strip()})")
    r = run("saccade.image.threshold", "--input", "image=missing.png", cwd=d)
    check(one_error_line(r, "saccade: error: missing.png: no such file"),
          f"missing input file ({r.stderr.strip()})")
    with open(join("junk.png"), "w") as junk:
        junk.write("not an image")
    r = run("saccade.image.threshold", "--input", "image=junk.png", "--output",
            "thresholded=x.png", cwd=d)
    check(r.returncode != 0 and "junk.png: not an image OpenCV can read" in r.stderr,
          f"unreadable image ({r.stderr.strip()})")
    check(not os.path.exists(join("x.png")), "no output written by the failed runs")

print(f"cli_node: {len(failures)} check(s) failed" if failures else "cli_node: all checks passed")
sys.exit(1 if failures else 0)
