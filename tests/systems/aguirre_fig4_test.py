#!/usr/bin/python3
"""System 2 (Aguirre et al.), the behaviour of the paper's Fig. 4 (§4): interest of one person
at three distances, each with three head poses, on the scripted scene
configs/scenes/eval/aguirre/fig4.yaml, through configs/aguirre_interest.yaml end to end.

`saccade run CONFIG --set camera.scene=SCENE --out WORKDIR` on a copy of the config in WORKDIR
(its relative paths made absolute) with one more node, a jsonl_writer of the camera's truth.
Each of the 9 pose holds of the scene (distance near 1.5 m, medium 2.5 m, far 4.0 m from the
robot's centre; head away = class C, slightly turned = B, frontal = A) is cut to its settled
part, from SETTLE_S after the hold starts to its end: the head turn is over when the hold
starts, Eq. 1 (alpha 0.3) leaves 0.3^10 < 1e-5 of the old pose after 10 frames, and the
tracker's Kalman filter has caught up with the end of a walk within the same second.

1. the truth matches the script: in every settled frame the person is in view, the truth's
   head-pose class is the segment's and the floor distance from the robot's centre is the
   segment's within 0.05 m, the angle within 2 degrees;
2. in each settled part the person is tracked (a track within MATCH_M of the truth person) in at
   least half of the frames, so that every segment has a median;
3. over the per-segment medians of the tracks' interest:
   - interest(near, frontal) is the highest of the 9 (no segment above it),
   - interest(far, away) the lowest (no segment below it),
   - for each pose, interest does not rise with distance by more than RISE_TOL: 0.01, the
     rule base's own largest rise between the cores of two Distance sets (about 0.009, from
     maximum aggregation: docs/nodes/fuzzy.md),
   - at each distance, interest(frontal) >= interest(away).
The 3 x 3 table of interest and attention medians (and the SVM's class shares per segment) is
printed and written to WORKDIR/fig4_table.md.

usage: aguirre_fig4_test.py SACCADE CONFIG SCENE WORKDIR [--set node.param=value]...
(the --set options are passed to `saccade run`, e.g. --set camera.seed=5 for other sensor noise)
"""
import json
import math
import os
import shutil
import statistics
import subprocess
import sys

import yaml

ROBOT = (2.0, 5.0)   # the scene's robot position, facing +x
PERSON = "eli"
FPS = 30
MATCH_M = 0.5        # as systems.aguirre_interest_run: the front-surface centroid and stereo noise
SETTLE_S = 1.0
RISE_TOL = 0.01
DISTANCES = [("near", 1.5), ("medium", 2.5), ("far", 4.0)]
POSES = [("away", "C"), ("turned", "B"), ("frontal", "A")]
# (distance, pose): the pose hold of the scene, seconds (configs/scenes/eval/aguirre/fig4.yaml)
HOLDS = {
    ("near", "away"): (1.9, 4.9), ("near", "turned"): (5.3, 8.3), ("near", "frontal"): (8.7, 11.7),
    ("medium", "away"): (15.1, 18.1), ("medium", "turned"): (18.5, 21.5),
    ("medium", "frontal"): (21.9, 24.9),
    ("far", "away"): (29.0, 32.0), ("far", "turned"): (32.4, 35.4), ("far", "frontal"): (35.8, 38.8),
}
failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def run(saccade, config, scene, work, extra):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with open(config) as f:
        graph = yaml.safe_load(f)
    graph["nodes"]["truth_log"] = {"plugin": "saccade.io.jsonl_writer",
                                   "inputs": {"text": "camera.truth"},
                                   "params": {"path": "truth.jsonl"}}
    base = os.path.dirname(os.path.abspath(config))
    for node, param in (("camera", "scene"), ("pca", "model"), ("head_pose", "model"),
                        ("interest", "rules")):
        params = graph["nodes"][node]["params"]
        params[param] = os.path.join(base, params[param])
    copy = os.path.join(work, "aguirre_interest.yaml")
    with open(copy, "w") as f:
        yaml.safe_dump(graph, f, sort_keys=False)
    command = [saccade, "run", copy, "--set", f"camera.scene={os.path.abspath(scene)}",
               "--out", work] + extra
    print("$ " + " ".join(command))
    p = subprocess.run(command, capture_output=True, text=True)
    check(p.returncode == 0, f"saccade run exits 0 (got {p.returncode}) {p.stderr[-2000:]}")
    if p.returncode != 0:
        sys.exit(1)


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def median_or_none(values):
    return statistics.median(values) if values else None


def fmt(value):
    return "—" if value is None else f"{value:.3f}"


def main():
    extra = sys.argv[5:]
    if len(sys.argv) < 5 or len(extra) % 2 or any(a != "--set" for a in extra[::2]):
        sys.exit(__doc__)
    saccade, config, scene, work = sys.argv[1:5]
    run(saccade, config, scene, work, extra)

    truth = {}
    for rec in read_jsonl(os.path.join(work, "truth.jsonl")):
        doc = json.loads(rec["text"])
        truth[rec["timestamp_ns"]] = (doc["t"], next((p for p in doc["people"]
                                                      if p["id"] == PERSON), None))
    tracks = {r["timestamp_ns"]: r["objects"]
              for r in read_jsonl(os.path.join(work, "aguirre_interest.jsonl"))}

    rows = {}
    for (dist_name, pose_name), (start, end) in HOLDS.items():
        nominal = dict(DISTANCES)[dist_name]
        cls = dict(POSES)[pose_name]
        frames = [ts for ts, (t, _) in truth.items() if start + SETTLE_S <= t < end]
        truth_ok, interest, attention, labels, distance = True, [], [], [], []
        for ts in frames:
            person = truth[ts][1]
            if person is None:
                truth_ok = False
                continue
            tx = person["position_world"][0] - ROBOT[0]
            ty = person["position_world"][1] - ROBOT[1]
            if (person["head_pose"] != cls or abs(math.hypot(tx, ty) - nominal) > 0.05
                    or abs(math.degrees(math.atan2(ty, tx))) > 2.0):
                truth_ok = False
            near = [o for o in tracks.get(ts, [])
                    if math.hypot(o["position"][0] - tx, o["position"][1] - ty) <= MATCH_M]
            if near:
                o = min(near, key=lambda o: math.hypot(o["position"][0] - tx,
                                                       o["position"][1] - ty))
                a = o["attributes"]
                interest.append(a["interest"])
                attention.append(a["attention"])
                distance.append(a["distance"])
                labels.append(o["label"])
        check(truth_ok and len(frames) >= (end - start - SETTLE_S) * FPS - 1,
              f"{dist_name}/{pose_name}: truth in {len(frames)} settled frames is {PERSON} in "
              f"view at {nominal} m, angle 0, head pose {cls}")
        check(len(interest) >= len(frames) / 2,
              f"{dist_name}/{pose_name}: tracked in {len(interest)} of {len(frames)} frames")
        rows[(dist_name, pose_name)] = {
            "interest": median_or_none(interest), "attention": median_or_none(attention),
            "distance": median_or_none(distance), "frames": len(frames),
            "tracked": len(interest),
            "shares": {c: labels.count(c) / len(labels) if labels else 0.0 for c in "ABC"}}

    lines = ["| distance (tracked, m) | " + " | ".join(
                 f"{p} ({c}): interest / attention" for p, c in POSES) + " |",
             "|---|" + "---|" * len(POSES)]
    for d, nominal in DISTANCES:
        tracked = [rows[(d, p)]["distance"] for p, _ in POSES if rows[(d, p)]["distance"]]
        cells = [f"{fmt(rows[(d, p)]['interest'])} / {fmt(rows[(d, p)]['attention'])}"
                 for p, _ in POSES]
        lines.append(f"| {d} {nominal} m ({fmt(median_or_none(tracked))}) | "
                     + " | ".join(cells) + " |")
    lines += ["", "SVM head-pose class shares (A/B/C) and tracked frames of the settled part:", "",
              "| distance | " + " | ".join(f"{p} ({c})" for p, c in POSES) + " |",
              "|---|" + "---|" * len(POSES)]
    for d, _ in DISTANCES:
        cells = []
        for p, _ in POSES:
            r = rows[(d, p)]
            s = r["shares"]
            cells.append(f"{s['A']:.2f}/{s['B']:.2f}/{s['C']:.2f}, {r['tracked']} of "
                         f"{r['frames']}")
        lines.append(f"| {d} | " + " | ".join(cells) + " |")
    table = "\n".join(lines)
    print(table)
    with open(os.path.join(work, "fig4_table.md"), "w") as f:
        f.write(table + "\n")

    interest = {k: r["interest"] for k, r in rows.items()}
    if any(v is None for v in interest.values()):
        sys.exit(f"{len(failures)} check(s) failed; segments without a track have no median")
    top, bottom = interest[("near", "frontal")], interest[("far", "away")]
    check(all(top >= v for v in interest.values()),
          f"interest(near, frontal) = {top:.3f} is the highest of the 9 "
          f"(max of the others {max(v for k, v in interest.items() if k != ('near', 'frontal')):.3f})")
    check(all(bottom <= v for v in interest.values()),
          f"interest(far, away) = {bottom:.3f} is the lowest of the 9 "
          f"(min of the others {min(v for k, v in interest.items() if k != ('far', 'away')):.3f})")
    for p, _ in POSES:
        series = [interest[(d, p)] for d, _ in DISTANCES]
        check(all(b <= a + RISE_TOL for a, b in zip(series, series[1:])),
              f"{p}: interest does not rise with distance by more than {RISE_TOL} "
              f"(near, medium, far: {', '.join(f'{v:.3f}' for v in series)})")
    for d, _ in DISTANCES:
        check(interest[(d, "frontal")] >= interest[(d, "away")],
              f"{d}: interest(frontal) {interest[(d, 'frontal')]:.3f} >= interest(away) "
              f"{interest[(d, 'away')]:.3f}")

    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("all checks passed")


if __name__ == "__main__":
    main()
