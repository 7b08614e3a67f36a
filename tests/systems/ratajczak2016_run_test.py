#!/usr/bin/python3
"""End-to-end run of configs/ratajczak2016.yaml (System 1, Ratajczak et al. 2016) on short
windows of the simulated living room, checking its outputs against the simulator's truth:

* the JSON lines parse; every frame has one objects record and one [present, motion, sound]
  vector record with the same timestamp; boxes lie inside the 640 x 480 image, are ranked by
  score and carry the frame's decision as attributes;
* the truth (truth.jsonl, the camera's truth_objects, written by the config) gives, per frame,
  the visible people (visibility >= 0.3), who moves (head moved > 1 cm since the previous
  frame) and who speaks. Presence must be 1 on every frame where a visible person moves (and
  the top-ranked box must lie on a moving person on most of them), on most frames where a
  visible person speaks (speech has pauses between words, the truth marks whole sentences),
  and 0 where nobody moves and the scene has no speech at all;
* the annotated video opens with OpenCV, is 640 x 480 and has one frame per frame.

Usage: ratajczak2016_run_test.py SACCADE CONFIG SCENE WORKDIR
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys

import cv2

WIDTH, HEIGHT, FPS = 640, 480, 30
VISIBLE = 0.3      # visibility above which a person counts as visible
MOVED_M = 0.01     # head displacement between frames that counts as moving (walking: 3 cm)

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def read_jsonl(path):
    records = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError as e:
                failures.append(f"{path}:{number}: not JSON: {e}")
    return records


def overlap(a, b):
    return (min(a[0] + a[2], b[0] + b[2]) > max(a[0], b[0]) and
            min(a[1] + a[3], b[1] + b[3]) > max(a[1], b[1]))


def speech_intervals(scene_path):
    """The scene's utterances, {start: S, end: E, text: ...} (read with a pattern: python3-yaml
    is not among the project's dependencies)."""
    with open(scene_path) as f:
        text = f.read()
    found = [(float(a), float(b)) for a, b in
             re.findall(r"\{\s*start:\s*([0-9.]+),\s*end:\s*([0-9.]+),\s*text:", text)]
    if not found:
        sys.exit(f"{scene_path}: no speech entries found")
    return found


def run_window(saccade, config, scene, workdir, start, end, expect):
    out = os.path.join(workdir, f"window_{start:g}_{end:g}")
    shutil.rmtree(out, ignore_errors=True)
    cmd = [saccade, "run", config, "--out", out, "--quiet",
           "--set", f"camera.start={start}", "--set", f"camera.end={end}"]
    print("running:", " ".join(cmd), flush=True)
    result = subprocess.run(cmd, capture_output=True, text=True)
    check(result.returncode == 0, f"saccade run exited with {result.returncode}: {result.stderr}")
    if result.returncode != 0:
        return
    frames = round(end * FPS) - round(start * FPS)
    label = f"[{start:g}, {end:g}) s"

    # Detections and decisions.
    objects, vectors = {}, {}
    for r in read_jsonl(os.path.join(out, "ratajczak2016.jsonl")):
        (objects if r["port"] == "objects" else vectors)[r["timestamp_ns"]] = r
    check(len(objects) == frames, f"{label}: {len(objects)} objects records, expected {frames}")
    check(sorted(objects) == sorted(vectors), f"{label}: objects and vector records differ in time")
    for t, r in objects.items():
        boxes = r["objects"]
        decision = vectors.get(t, {}).get("vector", [math.nan] * 3)
        check(vectors.get(t, {}).get("names") == ["present", "motion", "sound"],
              f"{label} t={t}: vector names {vectors.get(t, {}).get('names')}")
        check(decision[0] == float(decision[1] >= 0.5 or decision[2] >= 0.5),
              f"{label} t={t}: present {decision[0]} is not motion {decision[1]} or sound {decision[2]}")
        scores = [b["score"] for b in boxes]
        check(scores == sorted(scores, reverse=True), f"{label} t={t}: boxes not ranked: {scores}")
        check([b["id"] for b in boxes] == list(range(len(boxes))), f"{label} t={t}: ids not ranks")
        for b in boxes:
            x, y, w, h = b["box"]
            check(w > 0 and h > 0 and x >= 0 and y >= 0 and x + w <= WIDTH and y + h <= HEIGHT,
                  f"{label} t={t}: box {b['box']} outside the {WIDTH}x{HEIGHT} image")
            check(b["attributes"].get("present") == decision[0],
                  f"{label} t={t}: box attribute present {b['attributes'].get('present')} "
                  f"differs from the decision {decision[0]}")

    # Truth: who is visible, who moves, who speaks.
    truth = {r["timestamp_ns"]: r["objects"] for r in read_jsonl(os.path.join(out, "truth.jsonl"))}
    check(sorted(truth) == sorted(objects), f"{label}: truth and detection frames differ")
    speech = speech_intervals(scene)
    previous = {}
    moving_frames = top_on_mover = speaking_frames = speaking_present = still_frames = 0
    for t in sorted(objects):
        people = [o for o in truth.get(t, []) if o["label"] == "person"]
        visible = [p for p in people if p["attributes"]["visibility"] >= VISIBLE]
        movers = [p for p in visible if p["id"] in previous and
                  math.dist(p["position"], previous[p["id"]]) > MOVED_M]
        speakers = [p for p in visible if p["attributes"]["speaking"] >= 0.5]
        previous = {p["id"]: p["position"] for p in people}
        present = vectors[t]["vector"][0]
        boxes = objects[t]["objects"]
        seconds = t / 1e9
        if movers:
            moving_frames += 1
            check(present == 1.0, f"{label} t={seconds:.3f}: person {movers[0]['id']} moves "
                                  f"but present = {present}")
            if boxes and any(overlap(boxes[0]["box"], p["box"]) for p in movers):
                top_on_mover += 1
        elif speakers:
            speaking_frames += 1
            speaking_present += present == 1.0
        elif not any(a - 0.5 <= seconds <= b + 0.5 for a, b in speech):
            still_frames += 1
            check(present == 0.0, f"{label} t={seconds:.3f}: nobody moves or speaks but "
                                  f"present = {present} (motion {vectors[t]['vector'][1]}, "
                                  f"sound {vectors[t]['vector'][2]})")
    print(f"{label}: {frames} frames; a visible person moves on {moving_frames} (top box on a "
          f"mover: {top_on_mover}), only speaks on {speaking_frames} (present: "
          f"{speaking_present}), nobody moves and no speech on {still_frames}")
    check(moving_frames >= expect.get("moving", 0),
          f"{label}: {moving_frames} frames with a moving person, expected >= {expect.get('moving', 0)}")
    check(speaking_frames >= expect.get("speaking", 0),
          f"{label}: {speaking_frames} frames with a speaking person, expected >= {expect.get('speaking', 0)}")
    check(still_frames >= expect.get("still", 0),
          f"{label}: {still_frames} still frames, expected >= {expect.get('still', 0)}")
    if moving_frames:
        check(top_on_mover >= 0.8 * moving_frames,
              f"{label}: the top box lies on a moving person on {top_on_mover} of {moving_frames} frames")
    if speaking_frames:
        check(speaking_present >= 0.5 * speaking_frames,
              f"{label}: present on {speaking_present} of {speaking_frames} frames with a speaker")

    # The annotated video.
    video = os.path.join(out, "ratajczak2016.avi")
    capture = cv2.VideoCapture(video)
    check(capture.isOpened(), f"{label}: OpenCV cannot open {video}")
    decoded = 0
    while True:
        ok, image = capture.read()
        if not ok:
            break
        if decoded == 0:
            check(image.shape == (HEIGHT, WIDTH, 3), f"{label}: video frame shape {image.shape}")
        decoded += 1
    check(decoded == frames, f"{label}: the video has {decoded} frames, expected {frames}")


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    saccade, config, scene, workdir = sys.argv[1:]
    os.makedirs(workdir, exist_ok=True)
    # The walker enters from the right, walking and talking.
    run_window(saccade, config, scene, workdir, 2.5, 3.5, {"moving": 25})
    # The sitter speaks, nobody moves.
    run_window(saccade, config, scene, workdir, 14.0, 15.0, {"speaking": 25})
    # The walker stands still facing the robot, nobody speaks.
    run_window(saccade, config, scene, workdir, 6.5, 7.0, {"still": 12})
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
