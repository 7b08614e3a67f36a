#!/usr/bin/env python3
"""System 3 (BILAS, Frintrop et al. §6): the training set of the focus-region classifier, made
from simulated laser scans with truth.

configs/frintrop_bilas.yaml runs (through `saccade run`) on the training scan sets of
scan_sets() below, with its writers replaced by writers of the plain depth and reflectance
images, the scanner's truth and the foci. Every scan gives labelled patches, cut from the depth
and from the reflectance image with the same box, grown by the `margin` of the config's haar
node as that node grows a region:
  - every truth object (a solid or a person) at least MIN_TRUTH_SIDE px wide and high and at
    least half visible, in its truth box (range-image pixels);
  - every focus region, in its box, labelled with the truth object its peak lies in (the
    smallest box holding the peak), or `background` when the peak hits no object: the regions
    the classifier sees at run time;
  - random boxes of focus-region sizes that overlap no truth object: `background`.
Classes (§6 trains "office chairs" and the robot Kurt3D; the simulated scenes have chairs and
people): chair, person, other (every other truth object: desks, tables, doors, signs, bins,
sofas, shelves, ...) and background.

The patches are written as a folder per class, for `saccade train --images`:
    OUT/patches/depth/<class>/<set>_<scan>_<source><n>.png, the same under OUT/patches/reflectance/
(source t: a truth box, f: a focus region, r: a random background box)
The file name's group (up to the first '_') is the scan set, so `--group-delimiter _` holds
out whole scan sets (one pose or one stretch of a tour), never a neighbour of a training scan.

The training scans: the simulated apartment's home tour with and without its resident (in 20 s
stretches), and the office and corridor from 16 robot poses other than the configuration's
default one (OFFICE_TRAIN_POSES), most with a visitor standing in the room. The evaluation
sets (the default office scans, the poses of OFFICE_EVAL_POSES and the rearranged apartment)
are disjoint from them and are what frintrop_bilas_classify_eval.py measures on.

usage: frintrop_bilas_dataset.py SACCADE OUT [--quick] [--margin M]
  --quick: the first three training sets only (a smoke run)
  --margin: the context margin of the patches (default: the config's haar `margin`)
"""
import argparse
import json
import math
import os
import random
import shutil
import subprocess
import sys

import cv2
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CONFIG = os.path.join(ROOT, "configs", "frintrop_bilas.yaml")
SCENES = os.path.join(ROOT, "configs", "scenes")

CLASSES = ["background", "chair", "other", "person"]
MIN_TRUTH_SIDE = 6          # px: smaller truth boxes (signs far away) are not cut
MIN_VISIBILITY = 0.5
RANDOM_BACKGROUND = 4       # random background boxes per scan
SCAN_TIME = 2.0             # s, the config's

# A visitor standing still in the office (for the person class), facing the robot.
def _visitor(at, yaw):
    return {"id": "visitor", "height": 1.75, "hair": "#2b1d14",
            "shirt": {"color": "#3d6fb5"}, "trousers": "#303030",
            "path": [{"t": 0, "at": at, "yaw_deg": yaw}]}


# Office poses: (name, robot position, yaw in degrees, visitor position or None).
OFFICE_TRAIN_POSES = [
    ("offA", [0.6, 1.2], 20, [2.2, 1.9]),
    ("offB", [0.8, 3.2], -25, [2.0, 2.2]),
    ("offC", [2.0, 2.0], 0, [3.0, 2.4]),
    ("offD", [1.5, 0.6], 45, None),
    ("offE", [4.4, 2.2], 180, [2.5, 1.6]),
    ("offF", [1.8, 3.0], -60, [3.0, 1.0]),
    ("offG", [4.0, 0.5], 120, [3.0, 2.0]),
    ("offH", [6.1, 0.0], 100, None),
    ("offI", [0.5, 0.9], 10, [1.8, 1.5]),
    ("offJ", [1.0, 0.8], 70, [1.5, 2.8]),
    ("offK", [2.2, 1.2], 30, None),
    ("offL", [3.8, 2.2], -120, [2.0, 2.8]),
    ("offM", [1.4, 3.3], -80, None),
    ("offN", [6.1, 4.5], -100, None),
    ("offO", [6.3, 2.3], 180, [5.8, 3.6]),
    ("offP", [0.7, 0.5], 35, [2.0, 1.3]),
]
OFFICE_EVAL_POSES = [
    ("evalOffP", [1.2, 1.5], 15, [2.9, 2.2]),
    ("evalOffQ", [2.4, 2.8], -40, [2.2, 1.2]),
    ("evalOffR", [4.6, 2.4], -150, None),
]


def office_pose_scene(folder, name, at, yaw, visitor):
    """A variant of office_corridor.yaml seen from another pose (docs/scenes.md, `base:`)."""
    scene = {"base": os.path.join(SCENES, "office_corridor.yaml"), "name": name,
             "robot": {"path": [{"t": 0, "at": at, "yaw_deg": yaw}]}}
    if visitor:
        scene["people"] = [_visitor(visitor, 0)]
    path = os.path.join(folder, f"{name}.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(scene, f, sort_keys=False)
    return path


def scan_sets(kind, folder):
    """The scan sets: (group name, scene file, start s, end s, seed)."""
    os.makedirs(folder, exist_ok=True)
    sets = []
    if kind == "train":
        # The apartment tour (120 s), in 20 s stretches (rooms), with and without the resident.
        for scene, tag, seed in (("apartment.yaml", "apt", 11), ("apartment_person.yaml", "res", 12)):
            for k in range(6):
                sets.append((f"{tag}{k}", os.path.join(SCENES, scene), 20.0 * k,
                             20.0 * (k + 1), seed + k))
        for i, (name, at, yaw, visitor) in enumerate(OFFICE_TRAIN_POSES):
            sets.append((name, office_pose_scene(folder, name, at, yaw, visitor), 0.0, 6.0,
                         21 + i))
    else:
        # The configuration's default input (the office from its own pose, seed of the scene).
        sets.append(("evalOffice", os.path.join(SCENES, "office_corridor.yaml"), 0.0, 30.0, 3))
        for i, (name, at, yaw, visitor) in enumerate(OFFICE_EVAL_POSES):
            sets.append((name, office_pose_scene(folder, name, at, yaw, visitor), 0.0, 6.0,
                         41 + i))
        # The apartment with its furniture moved and turned: a tour never trained on.
        for k in range(3):
            sets.append((f"evalRearr{k}", os.path.join(SCENES, "apartment_rearranged.yaml"),
                         40.0 * k, 40.0 * k + 12.0, 51 + k))
    return sets


def recording_config(out_path, keep_classifier, model=None, margin=None):
    """configs/frintrop_bilas.yaml with its writers replaced by the plain images, the truth,
    the foci (and, with keep_classifier, the recognized objects) as files."""
    with open(CONFIG) as f:
        cfg = yaml.safe_load(f)
    nodes = cfg["nodes"]
    for name in list(nodes):
        plugin = nodes[name]["plugin"]
        if plugin in ("saccade.io.image_writer", "saccade.io.overlay", "saccade.io.jsonl_writer"):
            del nodes[name]
        elif plugin in ("saccade.features.haar", "saccade.classify.adaboost"):
            if not keep_classifier:
                del nodes[name]
            elif plugin == "saccade.features.haar" and margin is not None:
                nodes[name].setdefault("params", {})["margin"] = margin
            if name in nodes and nodes[name].get("params", {}).get("model"):
                params = nodes[name]["params"]
                params["model"] = model or os.path.join(os.path.dirname(CONFIG), params["model"])
    base = os.path.dirname(CONFIG)
    scene = nodes["scanner"]["params"].get("scene")
    if scene and not os.path.isabs(scene):
        nodes["scanner"]["params"]["scene"] = os.path.join(base, scene)
    nodes["depth_png"] = {"plugin": "saccade.io.image_writer",
                          "inputs": {"image": "depth_image.image"},
                          "params": {"path": "scans/depth_{index:03}.png"}}
    nodes["reflectance_png"] = {"plugin": "saccade.io.image_writer",
                                "inputs": {"image": "reflectance_image.image"},
                                "params": {"path": "scans/reflectance_{index:03}.png"}}
    nodes["truth_log"] = {"plugin": "saccade.io.jsonl_writer",
                          "inputs": {"text": "scanner.truth"}, "params": {"path": "truth.jsonl"}}
    nodes["foci_log"] = {"plugin": "saccade.io.jsonl_writer",
                         "inputs": {"objects": "foci.objects"}, "params": {"path": "foci.jsonl"}}
    if keep_classifier:
        nodes["recognized_log"] = {"plugin": "saccade.io.jsonl_writer",
                                   "inputs": {"objects": "classifier.labeled"},
                                   "params": {"path": "recognized.jsonl"}}
    with open(out_path, "w") as f:
        yaml.safe_dump(cfg, f, sort_keys=False)
    return out_path


def run_set(saccade, config, out, scene, start, end, seed):
    cmd = [saccade, "run", config, "--out", out, "-q", "--set", f"scanner.scene={scene}",
           "--set", f"scanner.start={start}", "--set", f"scanner.end={end}",
           "--set", f"scanner.seed={seed}"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"failed (exit {p.returncode}): {' '.join(cmd)}\n{p.stdout}{p.stderr}")


def read_jsonl(path, key):
    with open(path) as f:
        return [json.loads(line)[key] for line in f if line.strip()]


def truth_objects(truth_text):
    """[(class, box)] of a truth record: people and solids, boxes in scan pixels."""
    t = json.loads(truth_text)
    objects = []
    for p in t.get("people", []):
        if p["box"][2] > 0 and p["box"][3] > 0:
            objects.append(("person", p["box"], p.get("visibility", 1.0)))
    for s in t.get("solids", []):
        if s["box"][2] > 0 and s["box"][3] > 0:
            objects.append(("chair" if s["label"] == "chair" else "other", s["box"],
                            s.get("visibility", 1.0)))
    return objects


def inside(box, x, y):
    return box[0] <= x < box[0] + box[2] and box[1] <= y < box[1] + box[3]


def focus_class(focus, objects):
    """The class of the truth object the focus's peak lies in (the smallest such box), or
    background."""
    x, y = focus["attributes"]["peak_x"], focus["attributes"]["peak_y"]
    hits = [(b[2] * b[3], cls) for cls, b, _ in objects if inside(b, x, y)]
    return min(hits)[1] if hits else "background"


def overlaps(a, b):
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def record(saccade, sets, folder, keep_classifier=False, model=None, margin=None):
    """Runs the config on every set; returns [(group, scan index, folder of the run)]."""
    os.makedirs(folder, exist_ok=True)
    config = recording_config(os.path.join(folder, "record.yaml"), keep_classifier, model, margin)
    runs = []
    for group, scene, start, end, seed in sets:
        out = os.path.join(folder, group)
        shutil.rmtree(out, ignore_errors=True)
        run_set(saccade, config, out, scene, start, end, seed)
        runs.append((group, out))
        print(f"recorded {group}: {len(read_jsonl(os.path.join(out, 'truth.jsonl'), 'text'))} "
              f"scans", flush=True)
    return runs


def config_margin():
    """The `margin` of the config's saccade.features.haar node: the patches are cut with it."""
    with open(CONFIG) as f:
        nodes = yaml.safe_load(f)["nodes"]
    haar = [n for n in nodes.values() if n["plugin"] == "saccade.features.haar"]
    return float(haar[0].get("params", {}).get("margin", 0.0)) if haar else 0.0


def crop(image, box, margin):
    """The box grown by margin and clipped, as saccade.features.haar cuts a region."""
    h, w = image.shape[:2]
    dx, dy = margin * box[2], margin * box[3]
    x0, y0 = max(0, math.floor(box[0] - dx)), max(0, math.floor(box[1] - dy))
    x1 = min(w, math.ceil(box[0] + box[2] + dx))
    y1 = min(h, math.ceil(box[1] + box[3] + dy))
    return image[y0:y1, x0:x1] if x1 > x0 and y1 > y0 else None


def write_patches(runs, out, rng, margin):
    counts = {c: 0 for c in CLASSES}
    for mode in ("depth", "reflectance"):
        for c in CLASSES:
            os.makedirs(os.path.join(out, mode, c), exist_ok=True)
    for group, folder in runs:
        truths = read_jsonl(os.path.join(folder, "truth.jsonl"), "text")
        foci = read_jsonl(os.path.join(folder, "foci.jsonl"), "objects")
        for k, (truth, scan_foci) in enumerate(zip(truths, foci)):
            images = {m: cv2.imread(os.path.join(folder, "scans", f"{m}_{k:03}.png"),
                                    cv2.IMREAD_GRAYSCALE) for m in ("depth", "reflectance")}
            h, w = images["depth"].shape
            objects = truth_objects(truth)
            samples = [(cls, box, "t") for cls, box, vis in objects
                       if box[2] >= MIN_TRUTH_SIDE and box[3] >= MIN_TRUTH_SIDE
                       and vis >= MIN_VISIBILITY]
            samples += [(focus_class(f, objects), f["box"], "f") for f in scan_foci]
            sizes = [(f["box"][2], f["box"][3]) for f in scan_foci] or [(20.0, 20.0)]
            for _ in range(RANDOM_BACKGROUND):
                for _attempt in range(50):
                    bw, bh = rng.choice(sizes)
                    bw, bh = max(bw, 8.0), max(bh, 8.0)
                    box = [rng.uniform(0, w - bw), rng.uniform(0, h - bh), bw, bh]
                    if not any(overlaps(box, b) for _, b, _ in objects):
                        samples.append(("background", box, "r"))
                        break
            for n, (cls, box, source) in enumerate(samples):
                patches = {m: crop(img, box, margin) for m, img in images.items()}
                if any(p is None for p in patches.values()):
                    continue
                for m, p in patches.items():
                    cv2.imwrite(os.path.join(out, m, cls, f"{group}_{k:03}_{source}{n:02}.png"), p)
                counts[cls] += 1
    return counts


def main():
    p = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    p.add_argument("saccade")
    p.add_argument("out")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--margin", type=float, help="instead of the config's haar margin")
    args = p.parse_args()
    saccade, out = args.saccade, os.path.abspath(args.out)
    margin = config_margin() if args.margin is None else args.margin
    shutil.rmtree(out, ignore_errors=True)
    sets = scan_sets("train", os.path.join(out, "scenes"))
    if args.quick:
        sets = sets[:3]
    runs = record(saccade, sets, os.path.join(out, "runs"))
    counts = write_patches(runs, os.path.join(out, "patches"), random.Random(6), margin)
    print("patches per class: " + ", ".join(f"{c} {n}" for c, n in counts.items()))
    print(f"written to {os.path.join(out, 'patches')}/depth and .../reflectance")
    return 0


if __name__ == "__main__":
    sys.exit(main())
