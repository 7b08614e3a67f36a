#!/usr/bin/python3
"""System 2 (Aguirre et al., §3.1): a labelled head-pose data set from the simulator, for
`saccade train` (PCA + SVM, configs/models/aguirre_pca.yml and aguirre_headpose.svm).

The crops are the pipeline's own: each variant of the approach scene
(configs/scenes/approach.yaml) runs through `saccade run` with the nodes of
configs/aguirre_interest.yaml up to saccade.people.head_crop, read from that file with their
params (stereo, plan view, candidates, face confirmation, tracking, 48x40 head crops), so the
model learns the crops it will see. The label of
a crop is the simulator's truth head-pose class of the person whose projected head box overlaps
the crop's head ellipse best (intersection over union >= 0.3; the truth port's `head_pose`, A
below 15 degrees between the face direction and the direction to the camera, B below 40, C
otherwise: plugins/sim/include/saccade/sim/truth.hpp).

The variants keep the four people's paths of the approach scene (they are where the plan-view
detector is known to work) and change their looks (hair, shirt, height) and their head turns:
every `period` seconds the head turns, relative to the direction to the robot, through offsets
that give the three classes (0, +-25, +-60 degrees of yaw, some with pitch), in a phase of its own
per person and variant. Person names are `v<variant><name>` so that `--group-delimiter _` splits
by person. Files: OUT/heads/<class>/<person>_<class>_<timestamp_ns>_<k>.png.

Usage:
  /usr/bin/python3 tests/systems/aguirre_heads_dataset.py SACCADE OUT [--variants N] [--end S]
then (the commands docs/systems.md §2 gives):
  saccade train --config OUT/head_pose.yaml --node pca --images OUT/heads \
      --group-delimiter _ --holdout 0.34 --seed 2 --model configs/models/aguirre_pca.yml
  saccade train --config OUT/head_pose.yaml --node head_pose \
      --set pca.model=configs/models/aguirre_pca.yml --images OUT/heads \
      --group-delimiter _ --holdout 0.34 --seed 2 --model configs/models/aguirre_headpose.svm
"""
import argparse
import json
import os
import random
import subprocess
import sys

import cv2
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENE = os.path.join(ROOT, "configs", "scenes", "approach.yaml")
CROP_W, CROP_H = 48, 40
MIN_IOU = 0.3
HAIR = ["#2a1a10", "#c9a66b", "#0e0e10", "#8a3a1a", "#5a4030", "#b0b0b0", "#e0c890", "#402010"]
SHIRT = ["#d0413c", "#2e7d4f", "#f2c230", "#6a4c93", "#3060c0", "#e07020", "#20a0a0", "#a03070"]
# Head offsets from the direction to the robot (yaw, pitch) in degrees: two per class.
POSES = [(0, 0), (5, 8), (25, 0), (-28, 5), (60, 0), (-70, 10)]

SYSTEM_CONFIG = os.path.join(ROOT, "configs", "aguirre_interest.yaml")
# The nodes of the system config that make the crops, taken from it with their params, so the
# data set follows the config (a copy of them here drifted from it once).
CROP_NODES = ["camera", "disparity", "points", "plan", "candidates", "faces", "tracker", "heads"]


def pipeline(scene_path, fps, end, seed):
    """The system config's nodes up to `heads`, on a variant scene, with the crop and truth
    writers."""
    with open(SYSTEM_CONFIG) as f:
        system = yaml.safe_load(f)
    missing = [n for n in CROP_NODES if n not in system["nodes"]]
    if missing:
        sys.exit(f"{SYSTEM_CONFIG}: no node {', '.join(missing)} (the data set needs "
                 f"{', '.join(CROP_NODES)})")
    nodes = {name: system["nodes"][name] for name in CROP_NODES}
    camera = nodes["camera"].setdefault("params", {})
    camera.update({"backend": "sim", "scene": scene_path, "fps": fps, "end": end, "seed": seed})
    heads = nodes["heads"].setdefault("params", {})
    if (heads.get("width"), heads.get("height")) != (CROP_W, CROP_H):
        sys.exit(f"{SYSTEM_CONFIG}: heads crops are {heads.get('width')}x{heads.get('height')}, "
                 f"the data set expects {CROP_W}x{CROP_H}")
    nodes["crops"] = {"plugin": "saccade.io.image_writer", "inputs": {"image": "heads.crops"},
                      "params": {"path": "crops/{timestamp_ns}.png"}}
    nodes["heads_log"] = {"plugin": "saccade.io.jsonl_writer",
                          "inputs": {"objects": "heads.objects"},
                          "params": {"path": "heads.jsonl"}}
    nodes["truth_log"] = {"plugin": "saccade.io.jsonl_writer", "inputs": {"text": "camera.truth"},
                          "params": {"path": "truth.jsonl"}}
    return {"saccade": 1, "name": "aguirre_heads_dataset", "mode": "replay", "threads": 1,
            "nodes": nodes}


TRAIN_CONFIG = f"""saccade: 1
name: aguirre_head_pose_training
nodes:
  heads:
    plugin: saccade.io.image_sequence_source
    params: {{ path: heads/A, format: gray8 }}
  pca:
    plugin: saccade.classify.pca
    inputs: {{ image: heads.image }}
    params: {{ components: 50 }}
  head_pose:
    plugin: saccade.classify.svm
    inputs: {{ features: pca.projection }}
    params: {{ kernel: rbf, c: 4, gamma: 1e-6 }}
"""


def variant_scene(variant, period, rng):
    with open(SCENE) as f:
        scene = yaml.safe_load(f)
    scene["name"] = f"approach_heads_v{variant}"
    scene["seed"] = 100 + variant
    for item in scene.get("furniture", []):  # texture paths relative to the original folder
        tex = item.get("material", {}).get("texture", {})
        if "image" in tex:
            tex["image"] = os.path.join(os.path.dirname(SCENE), tex["image"])
    duration = scene["duration"]
    for k, person in enumerate(scene["people"]):
        person["id"] = f"v{variant}{person['id']}"
        person["hair"] = HAIR[(k + 3 * variant) % len(HAIR)]
        person["shirt"] = SHIRT[(k + 5 * variant) % len(SHIRT)]
        person["height"] = round(person.get("height", 1.7) + rng.uniform(-0.06, 0.06), 3)
        person.pop("speech", None)
        person.pop("voice", None)
        keys, t, i = [], 0.0, rng.randrange(len(POSES))
        while t < duration:
            yaw, pitch = POSES[i % len(POSES)]
            keys.append({"t": round(t, 2), "look_at": "robot", "yaw_deg": yaw, "pitch_deg": pitch})
            keys.append({"t": round(t + 0.6 * period, 2), "look_at": "robot", "yaw_deg": yaw,
                         "pitch_deg": pitch})
            i += rng.randrange(1, len(POSES))
            t += period
        person["head"] = keys
    return scene


def iou(a, b):
    x0, y0 = max(a[0], b[0]), max(a[1], b[1])
    x1, y1 = min(a[0] + a[2], b[0] + b[2]), min(a[1] + a[3], b[1] + b[3])
    inter = max(0.0, x1 - x0) * max(0.0, y1 - y0)
    union = a[2] * a[3] + b[2] * b[3] - inter
    return inter / union if union > 0 else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("saccade")
    ap.add_argument("out")
    ap.add_argument("--variants", type=int, default=8)
    ap.add_argument("--end", type=float, default=30.0, help="seconds of each variant")
    ap.add_argument("--fps", type=float, default=10.0)
    ap.add_argument("--period", type=float, default=2.0, help="seconds between head turns")
    args = ap.parse_args()
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "head_pose.yaml"), "w") as f:
        f.write(TRAIN_CONFIG)
    rng = random.Random(7)
    counts = {}
    for v in range(args.variants):
        run_dir = os.path.join(out, f"v{v}")
        os.makedirs(run_dir, exist_ok=True)
        scene_path = os.path.join(run_dir, "scene.yaml")
        with open(scene_path, "w") as f:
            yaml.safe_dump(variant_scene(v, args.period, rng), f, sort_keys=False)
        config = os.path.join(run_dir, "pipeline.yaml")
        with open(config, "w") as f:
            yaml.safe_dump(pipeline(scene_path, args.fps, args.end, 100 + v), f, sort_keys=False)
        p = subprocess.run([args.saccade, "run", config, "--out", run_dir],
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"variant {v}: saccade run {config} failed (exit {p.returncode}):\n"
                     f"{p.stdout}{p.stderr}")
        truth = {}
        with open(os.path.join(run_dir, "truth.jsonl")) as f:
            for line in f:
                rec = json.loads(line)
                truth[rec["timestamp_ns"]] = json.loads(rec["text"])["people"]
        with open(os.path.join(run_dir, "heads.jsonl")) as f:
            for line in f:
                rec = json.loads(line)
                t = rec["timestamp_ns"]
                if not rec["objects"]:
                    continue
                crops = cv2.imread(os.path.join(run_dir, "crops", f"{t}.png"),
                                   cv2.IMREAD_GRAYSCALE)
                if crops is None:
                    sys.exit(f"variant {v}: {run_dir}/crops/{t}.png missing for {t} ns")
                for k, obj in enumerate(rec["objects"]):
                    best = max(truth.get(t, []), key=lambda p: iou(obj["box"], p["head_box"]),
                               default=None)
                    if best is None or iou(obj["box"], best["head_box"]) < MIN_IOU:
                        continue
                    cls = best["head_pose"]
                    folder = os.path.join(out, "heads", cls)
                    os.makedirs(folder, exist_ok=True)
                    cv2.imwrite(os.path.join(folder, f"{best['id']}_{cls}_{t}_{k}.png"),
                                crops[k * CROP_H:(k + 1) * CROP_H])
                    counts[(best["id"], cls)] = counts.get((best["id"], cls), 0) + 1
    people = sorted({p for p, _ in counts})
    print("person      A     B     C")
    for person in people:
        print(f"{person:10s}" + "".join(f"{counts.get((person, c), 0):6d}" for c in "ABC"))
    print("total     " + "".join(f"{sum(n for (_, k), n in counts.items() if k == c):6d}"
                                 for c in "ABC"))
    if not all(any(k == c for _, k in counts) for c in "ABC"):
        sys.exit("a class has no crops: more variants or a longer --end")


if __name__ == "__main__":
    main()
