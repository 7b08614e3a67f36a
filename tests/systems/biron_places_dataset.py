#!/usr/bin/env python3
"""System 4 (gist place recognition, §3 and §5 of the paper): the training images of the place
classifier and of its rejection perceptron, rendered from the training tour, and the two
trainings.

1. Render: configs/scenes/apartment_train.yaml through the simulated pan-tilt camera
   (saccade.drivers.pantilt, 320x240 as configs/biron_places.yaml, FPS frames/s), each frame
   written by saccade.io.image_writer (PNG, named by its timestamp) and its truth by
   saccade.io.jsonl_writer.
2. Sort: a viewpoint is a pair of consecutive keys of the scene's robot path at the same
   position (the robot turning on the spot); frames between two viewpoints (the jumps) are
   dropped. Each kept frame goes to OUT/train/<room>/ (viewpoints 0-31) or OUT/heldout/<room>/
   (32-39), named vpKK_<timestamp>.png (the group of `--group-delimiter _` is the viewpoint).
   The truth's `room` of every kept frame must be the viewpoint's room.
3. Train (unless --no-train), printing each command and its output:
   a. `saccade train` of configs/models/biron_places_train.yaml (gist -> adaboost, 50 rounds,
      one-vs-all) on three quarters of the training viewpoints, measured on the fourth
      (whole viewpoints held out, --group-delimiter _): how well new viewpoints are recognized.
   b. The same on every training viewpoint (--holdout 0) -> MODELS/biron_places.txt.
   c. That model on the held-out viewpoints (`saccade run` of a small graph: images -> gist
      with the model -> adaboost -> JSON lines of label and confidence): accuracy, confusion,
      and OUT/reject.csv: each frame's confidence row labelled `accept` when the label was
      right, `reject` when not (docs/nodes/classify.md, saccade.classify.reject).
   d. `saccade train saccade.classify.reject --features OUT/reject.csv` (perceptron, 20 % of
      the rows held out) -> MODELS/biron_reject.txt.

usage: biron_places_dataset.py SACCADE OUT [--models DIR] [--fps N] [--no-train]
"""
import argparse
import collections
import csv
import json
import os
import shutil
import subprocess
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENE = os.path.join(ROOT, "configs", "scenes", "apartment_train.yaml")
TRAIN_CONFIG = os.path.join(ROOT, "configs", "models", "biron_places_train.yaml")
HELD_OUT_VIEWPOINTS = range(32, 40)   # the scene's last eight viewpoints, two per room
ROOMS = ["dining room", "hallway", "kitchen", "living room"]   # the folder (class) order


def run(command, cwd=None):
    print("$ " + " ".join(f"'{c}'" if " " in c else c for c in command), flush=True)
    p = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
    print(p.stdout, end="", flush=True)
    if p.returncode != 0:
        print(p.stderr)
        sys.exit(f"failed: {command[0]} {command[1]}")
    return p.stdout


def write_config(path, nodes):
    with open(path, "w") as f:
        yaml.safe_dump({"saccade": 1, "name": os.path.splitext(os.path.basename(path))[0],
                        "nodes": nodes}, f, sort_keys=False)


def viewpoints(scene):
    """(index, start s, end s, position) of every pair of consecutive keys at one position."""
    with open(scene) as f:
        path = yaml.safe_load(f)["robot"]["path"]
    spans = []
    for a, b in zip(path, path[1:]):
        if "at" in a and a.get("at") == b.get("at"):
            spans.append((len(spans), float(a["t"]), float(b["t"]), a["at"]))
    return spans


def render(saccade, folder, fps):
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    config = os.path.join(folder, "render.yaml")
    write_config(config, {
        "camera": {"plugin": "saccade.drivers.pantilt",
                   "params": {"backend": "sim", "scene": SCENE, "fps": fps,
                              "width": 320, "height": 240}},
        "frames": {"plugin": "saccade.io.image_writer", "inputs": {"image": "camera.image"},
                   "params": {"path": "frames/{timestamp_ns:13}.png"}},
        "truth": {"plugin": "saccade.io.jsonl_writer", "inputs": {"text": "camera.truth"},
                  "params": {"path": "truth.jsonl"}}})
    run([saccade, "run", config, "--out", folder])


def sort_frames(folder, out):
    """Copies the frames of each viewpoint into out/train|heldout/<room>/; returns the counts
    {(part, room): frames} and each viewpoint's room."""
    spans = viewpoints(SCENE)
    counts = collections.Counter()
    rooms = {}
    for part in ("train", "heldout"):
        shutil.rmtree(os.path.join(out, part), ignore_errors=True)
    with open(os.path.join(folder, "truth.jsonl")) as f:
        for line in f:
            record = json.loads(line)
            ts = record["timestamp_ns"]
            t = ts / 1e9
            inside = [s for s in spans if s[1] - 1e-6 <= t <= s[2] + 1e-6]
            if not inside:
                continue
            k = inside[0][0]
            room = json.loads(record["text"])["room"]
            if rooms.setdefault(k, room) != room:
                sys.exit(f"viewpoint {k} at {inside[0][3]}: frame at {t:.2f} s is in "
                         f"'{room}', earlier frames in '{rooms[k]}'")
            part = "heldout" if k in HELD_OUT_VIEWPOINTS else "train"
            target = os.path.join(out, part, room)
            os.makedirs(target, exist_ok=True)
            shutil.copyfile(os.path.join(folder, "frames", f"{ts:013d}.png"),
                            os.path.join(target, f"vp{k:02d}_{ts:013d}.png"))
            counts[(part, room)] += 1
    if sorted(set(rooms.values())) != ROOMS:
        sys.exit(f"the viewpoints cover {sorted(set(rooms.values()))}, expected {ROOMS}")
    return counts, rooms


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def classify_held_out(saccade, out, model):
    """Runs the model on every held-out frame; returns [(true room, label, confidence
    vector, names)] in file order."""
    rows = []
    for room in ROOMS:
        folder = os.path.join(out, "classify", room.replace(" ", "_"))
        shutil.rmtree(folder, ignore_errors=True)
        os.makedirs(folder)
        config = os.path.join(folder, "classify.yaml")
        write_config(config, {
            "frame": {"plugin": "saccade.io.image_sequence_source",
                      "params": {"path": os.path.join(out, "heldout", room), "format": "bgr8"}},
            "gist": {"plugin": "saccade.features.gist", "inputs": {"image": "frame.image"},
                     "params": {"width": 160, "height": 120, "model": model}},
            "places": {"plugin": "saccade.classify.adaboost",
                       "inputs": {"features": "gist.features"}, "params": {"model": model}},
            "labels": {"plugin": "saccade.io.jsonl_writer", "inputs": {"text": "places.label"},
                       "params": {"path": "labels.jsonl"}},
            "confidence": {"plugin": "saccade.io.jsonl_writer",
                           "inputs": {"vector": "places.confidence"},
                           "params": {"path": "confidence.jsonl"}}})
        run([saccade, "run", config, "--out", folder])
        labels = read_jsonl(os.path.join(folder, "labels.jsonl"))
        vectors = read_jsonl(os.path.join(folder, "confidence.jsonl"))
        if len(labels) != len(vectors) or not labels:
            sys.exit(f"{folder}: {len(labels)} labels and {len(vectors)} confidence vectors")
        for l, v in zip(labels, vectors):
            rows.append((room, l["text"], v["vector"], v["names"]))
    return rows


def print_confusion(rows):
    classes = ROOMS
    right = sum(r[0] == r[1] for r in rows)
    print(f"held-out viewpoints: accuracy {right / len(rows):.4f} ({right} of {len(rows)})")
    print("confusion matrix (rows: true room, columns: predicted room):")
    width = max(len(c) for c in classes) + 1
    print(" " * width + "".join(c.rjust(width) for c in classes))
    for c in classes:
        print(c.rjust(width) + "".join(
            str(sum(1 for r in rows if r[0] == c and r[1] == p)).rjust(width) for p in classes))
    for c in classes:
        n = sum(1 for r in rows if r[0] == c)
        k = sum(1 for r in rows if r[0] == c and r[1] == c)
        print(f"  {c}: {k}/{n} = {k / n:.3f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("saccade")
    parser.add_argument("out")
    parser.add_argument("--models", default=os.path.join(ROOT, "configs", "models"))
    parser.add_argument("--fps", type=float, default=10)
    parser.add_argument("--no-train", action="store_true")
    args = parser.parse_args()
    saccade = os.path.abspath(args.saccade)
    out = os.path.abspath(args.out)
    render(saccade, os.path.join(out, "render"), args.fps)
    counts, rooms = sort_frames(os.path.join(out, "render"), out)
    for (part, room), n in sorted(counts.items()):
        print(f"{part:8s} {room:12s} {n} frames")
    print("viewpoints: " + ", ".join(f"{k} {r}" for k, r in sorted(rooms.items())))
    if args.no_train:
        return
    models = os.path.abspath(args.models)
    places_model = os.path.join(models, "biron_places.txt")
    # a. new viewpoints: a quarter of the training viewpoints held out whole.
    run([saccade, "train", "--config", TRAIN_CONFIG, "--node", "places",
         "--images", os.path.join(out, "train"), "--group-delimiter", "_", "--holdout", "0.25",
         "--seed", "1", "--model", os.path.join(out, "places_by_viewpoint.txt")])
    # b. the model of the configuration, on every training viewpoint.
    run([saccade, "train", "--config", TRAIN_CONFIG, "--node", "places",
         "--images", os.path.join(out, "train"), "--holdout", "0", "--model", places_model])
    # c. the model on the held-out viewpoints -> the perceptron's samples.
    rows = classify_held_out(saccade, out, places_model)
    print_confusion(rows)
    names = rows[0][3]
    csv_path = os.path.join(out, "reject.csv")
    with open(csv_path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["label"] + names)
        for room, label, vector, _ in rows:
            writer.writerow(["accept" if label == room else "reject"] +
                            [repr(float(x)) for x in vector])
    print(f"{csv_path}: {len(rows)} rows, "
          f"{sum(r[0] != r[1] for r in rows)} reject (the label was wrong)")
    # d. the rejection perceptron.
    run([saccade, "train", "saccade.classify.reject", "--features", csv_path,
         "--holdout", "0.2", "--seed", "1", "--model", os.path.join(models, "biron_reject.txt")])


if __name__ == "__main__":
    main()
