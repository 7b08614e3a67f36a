#!/usr/bin/python3
"""System 2 (Aguirre et al. §2): precision and recall of the people detection of
configs/aguirre_interest.yaml on simulated scenes, against the simulator's truth.

The config runs with `saccade run` on each scene (its camera's scene replaced, the video
nodes left out, the camera's truth and the tracker's tracks logged beside its outputs by
jsonl_writers added to a copy in WORKDIR). Each frame, aguirre_candidates.jsonl holds the
human-like objects of the plan view (saccade.people.candidates) with their face test
(saccade.detect.cascade, attribute face); the truth holds each visible person's floor
position, body box, head box, visibility and head-pose class (docs/drivers.md, "Truth").

Matching rule (one frame at a time): a detection's position (x forward, y left on the floor
from the robot's centre) is put into the world with the scene's robot pose, and detections
and truth people are paired one to one by scipy.optimize.linear_sum_assignment on their floor
distance; a pair counts when that distance is at most 0.5 m. Why 0.5 m: a candidate's position
is the occupancy centroid of the person's visible front, about 0.15 m before the floor centre,
and 0.25 px of disparity moves a point 0.2 m at 5 m (docs/nodes/people.md); the pairing is one
to one, so where two people pass 0.6 m apart a detection still counts for one only. The head
boxes are not part of the rule (the candidate's box is a head region of fixed metric size,
0.2 x 0.25 m, not the head's outline); their IoU with the truth head box is reported for the
matched pairs.

Figures, for the candidates of the plan view and for the face-confirmed ones (face = 1):
- precision = matched detections / detections (a detection matched to any visible person,
  however occluded, is a true one);
- recall = matched people / people, over the people "in full view": visibility >= 0.8, the head
  box wholly inside the image, 1-5 m from the camera (the plan view's range at 320 x 240; the
  cascade finds faces from 1 m to about 4 m, docs/nodes/detect.md); recall of the confirmed
  people is also given by head-pose class (A frontal, B slightly turned, C away);
- per person: frames in full view, found as a candidate, confirmed by a face.

Scenes: configs/scenes/approach.yaml (four people approaching, 30 s),
configs/scenes/eval/aguirre/crossing.yaml (three people, two crossing in front of the robot,
14 s) and crossing_close.yaml (two people in alike clothes crossing 0.6 m behind one another,
12 s).

--quick (ctest systems.aguirre_detection) runs 1.5-5.5 s of the crossing scene (measured:
candidates precision 1.00, recall 0.91; confirmed precision 1.00, recall of the frontal people
0.72) and fails when the candidates' precision < 0.9 or recall < 0.7 (docs/nodes/people.md
measures 1.0 and 0.90 on the approach scene), the confirmed ones' precision < 0.9, or the recall
of the confirmed frontal (A) people in full view < 0.4: a face test that never fires scores 0,
and with the node's default min_region of 64 px instead of the config's 96 the window measures
0.21 (a track is born from one confirmed detection, saccade.track.people, so this recall sets
how soon people are tracked). --full runs the whole scenes, adds OpenCV's cascade (Python) on
the left images as a cross-check, and writes the figures of docs/systems.md to REPORT.

usage: aguirre_detection_eval.py SACCADE WORKDIR (--quick | --full) [REPORT]
                                 [--set NODE.PARAM=VALUE ...]
"""
import json
import math
import os
import shutil
import subprocess
import sys

import cv2
import numpy as np
import yaml
from scipy.optimize import linear_sum_assignment

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CONFIG = os.path.join(ROOT, "configs", "aguirre_interest.yaml")
APPROACH = os.path.join(ROOT, "configs", "scenes", "approach.yaml")
CROSSING = os.path.join(ROOT, "configs", "scenes", "eval", "aguirre", "crossing.yaml")
CROSSING_CLOSE = os.path.join(ROOT, "configs", "scenes", "eval", "aguirre", "crossing_close.yaml")
FPS = 30
CASCADE = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml"
MATCH_M = 0.5
IMAGE_W, IMAGE_H = 320, 240
FULL_VIEW = 0.8
RANGE_M = (1.0, 5.0)


def robot_pose(scene_path):
    """The robot's (x, y, yaw) of a scene whose robot stands still (one waypoint)."""
    with open(scene_path) as f:
        scene = yaml.safe_load(f)
    path = scene["robot"]["path"]
    if len(path) != 1:
        sys.exit(f"{scene_path}: the evaluation needs a robot standing still (one waypoint in "
                 f"robot.path, got {len(path)})")
    x, y = path[0]["at"]
    return x, y, math.radians(path[0].get("yaw_deg", 0.0))


def to_world(pose, position):
    """A robot-frame floor position (x forward, y left) in world coordinates."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    return x + c * position[0] - s * position[1], y + s * position[0] + c * position[1]


def read_jsonl(path):
    records = []
    if os.path.exists(path):
        with open(path) as f:
            for n, line in enumerate(f, 1):
                try:
                    records.append(json.loads(line))
                except json.JSONDecodeError as e:
                    sys.exit(f"{path}:{n}: not JSON ({e})")
    return records


def run_pipeline(saccade, scene, work, start=None, end=None, images=False, sets=()):
    """Runs the config on SCENE (seconds START..END) into WORK; returns the frames as a list of
    (timestamp_ns, truth people, candidates, tracks) in time order. With IMAGES the left
    images are written too, as WORK/left/NNNNNN.png in frame order. SETS: NODE.PARAM=VALUE
    overrides given to `saccade run --set` (to compare the detection nodes' params)."""
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with open(CONFIG) as f:
        graph = yaml.safe_load(f)
    nodes = graph["nodes"]
    base = os.path.dirname(CONFIG)
    for node, param in (("pca", "model"), ("head_pose", "model"), ("interest", "rules")):
        nodes[node]["params"][param] = os.path.join(base, nodes[node]["params"][param])
    nodes["camera"]["params"]["scene"] = os.path.abspath(scene)
    # the annotated video is not evaluated: leave out the writer and the overlays feeding it
    for name in [n for n, v in nodes.items() if v["plugin"] == "saccade.io.video_writer"]:
        del nodes[name]
    while True:
        used = {str(i if isinstance(i, str) else i["from"]).split(".")[0]
                for v in nodes.values() for i in (v.get("inputs") or {}).values()}
        unused = [n for n, v in nodes.items()
                  if v["plugin"] == "saccade.io.overlay" and n not in used]
        if not unused:
            break
        for name in unused:
            del nodes[name]
    nodes["truth_log"] = {"plugin": "saccade.io.jsonl_writer",
                          "inputs": {"text": "camera.truth"}, "params": {"path": "truth.jsonl"}}
    nodes["tracks_log"] = {"plugin": "saccade.io.jsonl_writer",
                           "inputs": {"objects": "tracker.tracks"},
                           "params": {"path": "tracks.jsonl"}}
    if images:
        nodes["left_log"] = {"plugin": "saccade.io.image_writer",
                             "inputs": {"image": "camera.left"},
                             "params": {"path": "left/{index:06}.png"}}
    copy = os.path.join(work, "aguirre_interest.yaml")
    with open(copy, "w") as f:
        yaml.safe_dump(graph, f, sort_keys=False)
    command = [saccade, "run", copy, "--out", work]
    if start is not None:
        command += ["--set", f"camera.start={start}"]
    if end is not None:
        command += ["--set", f"camera.end={end}"]
    for value in sets:
        command += ["--set", value]
    p = subprocess.run(command, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"saccade run {os.path.basename(scene)} failed ({p.returncode}):\n"
                 f"{p.stderr[-3000:]}")
    truth = {r["timestamp_ns"]: json.loads(r["text"])["people"]
             for r in read_jsonl(os.path.join(work, "truth.jsonl"))}
    if not truth:
        sys.exit(f"{work}/truth.jsonl: no truth frames")
    candidates = {r["timestamp_ns"]: r.get("objects", [])
                  for r in read_jsonl(os.path.join(work, "aguirre_candidates.jsonl"))}
    tracks = {r["timestamp_ns"]: r.get("objects", [])
              for r in read_jsonl(os.path.join(work, "tracks.jsonl"))}
    for name, records in (("aguirre_candidates.jsonl", candidates), ("tracks.jsonl", tracks)):
        stray = set(records) - set(truth)
        if stray:
            sys.exit(f"{work}/{name}: {len(stray)} record(s) at timestamps of no frame")
    return [(t, truth[t], candidates.get(t, []), tracks.get(t, [])) for t in sorted(truth)]


def in_full_view(person):
    x0, y0, w, h = person["head_box"]
    return (person["visibility"] >= FULL_VIEW and RANGE_M[0] <= person["distance"] <= RANGE_M[1]
            and x0 >= 0 and y0 >= 0 and x0 + w <= IMAGE_W and y0 + h <= IMAGE_H)


def match(pose, detections, people, gate=MATCH_M):
    """One-to-one pairs (detection index, person index, floor distance) within GATE."""
    if not detections or not people:
        return []
    cost = np.zeros((len(detections), len(people)))
    for i, d in enumerate(detections):
        wx, wy = to_world(pose, d["position"])
        for j, p in enumerate(people):
            cost[i, j] = math.hypot(p["position_world"][0] - wx, p["position_world"][1] - wy)
    rows, cols = linear_sum_assignment(cost)
    return [(i, j, cost[i, j]) for i, j in zip(rows, cols) if cost[i, j] <= gate]


def iou(a, b):
    ax0, ay0, aw, ah = a
    bx0, by0, bw, bh = b
    w = max(0.0, min(ax0 + aw, bx0 + bw) - max(ax0, bx0))
    h = max(0.0, min(ay0 + ah, by0 + bh) - max(ay0, by0))
    union = aw * ah + bw * bh - w * h
    return w * h / union if union > 0 else 0.0


def evaluate(pose, frames):
    """Counts of the candidates and of the confirmed ones, overall, per class and per person."""
    stats = {}
    for kind in ("candidates", "confirmed"):
        stats[kind] = {"detections": 0, "true": 0, "people": 0, "found": 0, "errors": [],
                       "ious": [], "by_class": {c: [0, 0] for c in "ABC"}}
    persons = {}
    for _, people, candidates, _ in frames:
        located = [c for c in candidates if "position" in c]
        for kind, detections in (("candidates", located),
                                 ("confirmed", [c for c in located
                                                if c.get("attributes", {}).get("face", 0) >= 0.5])):
            s = stats[kind]
            pairs = match(pose, detections, people)
            s["detections"] += len(detections)
            s["true"] += len(pairs)
            matched = {j: (i, e) for i, j, e in pairs}
            for j, p in enumerate(people):
                row = persons.setdefault(p["id"], {"full": 0, "candidates": 0, "confirmed": 0,
                                                   "classes": {c: 0 for c in "ABC"}})
                if not in_full_view(p):
                    continue
                if kind == "candidates":
                    row["full"] += 1
                    row["classes"][p["head_pose"]] += 1
                s["people"] += 1
                s["by_class"][p["head_pose"]][1] += 1
                if j in matched:
                    i, e = matched[j]
                    s["found"] += 1
                    s["by_class"][p["head_pose"]][0] += 1
                    s["errors"].append(e)
                    if "box" in detections[i]:
                        s["ious"].append(iou(detections[i]["box"], p["head_box"]))
                    row[kind] += 1
    return stats, persons


def cascade_on(gray, box, cascade, margin=0.2, min_region=64, face_size=(0.0, 1.0)):
    """OpenCV's cascade on BOX widened and scaled up as saccade.detect.cascade does (margin,
    min_region and face_size of the config's faces node, the node's scale 1.1 and 3
    neighbours): True when a face is found."""
    x, y, w, h = box
    x0 = int(np.clip(math.floor(x - margin * w), 0, gray.shape[1]))
    y0 = int(np.clip(math.floor(y - margin * h), 0, gray.shape[0]))
    x1 = int(np.clip(math.ceil(x + (1 + margin) * w), 0, gray.shape[1]))
    y1 = int(np.clip(math.ceil(y + (1 + margin) * h), 0, gray.shape[0]))
    if x1 <= x0 or y1 <= y0:
        return False
    roi = gray[y0:y1, x0:x1]
    side = min(roi.shape)
    if side < min_region:
        scale = min_region / side
        size = (math.floor(roi.shape[1] * scale + 0.5), math.floor(roi.shape[0] * scale + 0.5))
        roi = cv2.resize(roi, size, interpolation=cv2.INTER_LINEAR)   # lround, as the node
    lo = math.ceil(face_size[0] * roi.shape[1])
    hi = max(1, math.floor(face_size[1] * roi.shape[1])) if face_size[1] < 1 else 0
    return len(cascade.detectMultiScale(roi, 1.1, 3, 0, (lo, lo), (hi, hi))) > 0


def cascade_check(pose, frames, work, model=CASCADE, margin=0.2, min_region=64,
                  face_size=(0.0, 1.0)):
    """Per person in full view: frames where OpenCV's cascade finds a face in the truth head
    box (so the face is findable at all), and in the matched candidate's head region; and the
    share of candidates whose face attribute equals OpenCV's result on their region."""
    cascade = cv2.CascadeClassifier(model)
    if cascade.empty():
        sys.exit(f"{model}: cannot load the cascade")
    rows, same, total = {}, 0, 0
    for n, (_, people, candidates, _) in enumerate(frames):
        image = cv2.imread(os.path.join(work, "left", f"{n:06}.png"))
        if image is None:
            sys.exit(f"{work}/left/{n:06}.png: missing (frame {n})")
        image = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)   # as the node converts
        located = [c for c in candidates if "position" in c]
        for c in located:
            if "box" in c:
                total += 1
                same += (cascade_on(image, c["box"], cascade, margin, min_region,
                                    face_size)
                         == (c["attributes"]["face"] >= 0.5))
        matched = {j: i for i, j, _ in match(pose, located, people)}
        for j, p in enumerate(people):
            if not in_full_view(p):
                continue
            row = rows.setdefault(p["id"], [0, 0, 0])
            row[0] += cascade_on(image, p["head_box"], cascade, margin, min_region,
                                 face_size)
            if j in matched and "box" in located[matched[j]]:
                row[1] += 1
                row[2] += cascade_on(image, located[matched[j]]["box"], cascade, margin,
                                     min_region, face_size)
    return rows, same, total


def face_size_of(value):
    """The faces node's face_size, from the config (a list) or a --set value ("[lo, hi]")."""
    if isinstance(value, str):
        value = yaml.safe_load(value)
    return float(value[0]), float(value[1])


def ratio(a, b):
    return a / b if b else float("nan")


def summary(name, frames, stats, persons):
    lines = [f"### {name}: {len(frames)} frames", "",
             "| detections | precision | recall (in full view) | recall A / B / C | "
             "median position error | median head-box IoU |",
             "| --- | --- | --- | --- | --- | --- |"]
    for kind in ("candidates", "confirmed"):
        s = stats[kind]
        by_class = " / ".join(f"{ratio(*s['by_class'][c]):.2f} ({s['by_class'][c][1]})"
                              for c in "ABC")
        lines.append(
            f"| {kind} | {ratio(s['true'], s['detections']):.3f} ({s['true']}/{s['detections']})"
            f" | {ratio(s['found'], s['people']):.3f} ({s['found']}/{s['people']}) | {by_class}"
            f" | {np.median(s['errors']) if s['errors'] else float('nan'):.2f} m"
            f" | {np.median(s['ious']) if s['ious'] else float('nan'):.2f} |")
    lines += ["", "| person | frames in full view (A/B/C) | found as candidate | confirmed by a face |",
              "| --- | --- | --- | --- |"]
    for pid in sorted(persons):
        r = persons[pid]
        classes = "/".join(str(r["classes"][c]) for c in "ABC")
        lines.append(f"| {pid} | {r['full']} ({classes}) | {r['candidates']} | {r['confirmed']} |")
    return "\n".join(lines) + "\n"


def parse_args(usage):
    """(positional arguments, [--quick or --full], --set values); exits with USAGE otherwise."""
    args, flags, sets = [], [], []
    argv = sys.argv[1:]
    while argv:
        a = argv.pop(0)
        if a == "--set" and argv:
            sets.append(argv.pop(0))
        elif a.startswith("--"):
            flags.append(a)
        else:
            args.append(a)
    if len(args) not in (2, 3) or flags not in (["--quick"], ["--full"]):
        sys.exit(usage)
    return args, flags, sets


def main():
    args, flags, sets = parse_args(__doc__)
    saccade, work = args[0], os.path.abspath(args[1])
    report = args[2] if len(args) == 3 else None
    if flags == ["--quick"]:
        runs = [("crossing 1.5-5.5 s", CROSSING, 1.5, 5.5)]
    else:
        runs = [("approach", APPROACH, None, None), ("crossing", CROSSING, None, None),
                ("crossing_close", CROSSING_CLOSE, None, None)]
    text = ["## Detection (aguirre_detection_eval.py " + " ".join(
        flags + [f"--set {v}" for v in sets]) + ")", ""]
    failures = []
    for name, scene, start, end in runs:
        folder = os.path.join(work, name.split()[0])
        full = flags == ["--full"]
        frames = run_pipeline(saccade, scene, folder, start, end, images=full, sets=sets)
        stats, persons = evaluate(robot_pose(scene), frames)
        block = summary(name, frames, stats, persons)
        if full:
            with open(CONFIG) as f:
                faces = yaml.safe_load(f)["nodes"]["faces"].get("params", {})
            faces.update(dict(v[len("faces."):].split("=", 1) for v in sets
                              if v.startswith("faces.")))
            rows, same, total = cascade_check(
                robot_pose(scene), frames, folder, faces.get("model", CASCADE),
                float(faces.get("margin", 0.2)), int(faces.get("min_region", 64)),
                face_size_of(faces.get("face_size", [0.0, 1.0])))
            block += ("\nOpenCV's cascade (Python, same model and params) on the left images: "
                      f"its result on the candidates' head regions equals the node's face "
                      f"attribute for {same} of {total} candidates.\n\n"
                      "| person | frames in full view | face in the truth head box | "
                      "candidate with a head region | face in that region |\n"
                      "| --- | --- | --- | --- | --- |\n")
            for pid in sorted(rows):
                block += (f"| {pid} | {persons[pid]['full']} | {rows[pid][0]} | {rows[pid][1]} |"
                          f" {rows[pid][2]} |\n")
        print(block)
        text.append(block)
        if flags == ["--quick"]:
            c, f = stats["candidates"], stats["confirmed"]
            checks = [(ratio(c["true"], c["detections"]) >= 0.9, "candidate precision >= 0.9"),
                      (ratio(c["found"], c["people"]) >= 0.7, "candidate recall >= 0.7"),
                      (ratio(f["true"], f["detections"]) >= 0.9, "confirmed precision >= 0.9"),
                      (ratio(*f["by_class"]["A"]) >= 0.4,
                       "recall of the confirmed frontal (A) people >= 0.4")]
            for ok, message in checks:
                print(("ok    " if ok else "FAIL  ") + message)
                if not ok:
                    failures.append(message)
    if report:
        with open(report, "w") as f:
            f.write("\n".join(text))
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")


if __name__ == "__main__":
    main()
