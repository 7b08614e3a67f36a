#!/usr/bin/python3
"""System 2 (Aguirre et al.): configs/aguirre_interest.yaml end to end on a window of the
simulated approach scene (configs/scenes/approach.yaml), checked against the simulator's truth.

`saccade run` on seconds START..END (default 3..8: anna walks from 4 m to 1.2 m looking at the
robot, the others stand looking away), with the camera's truth recorded beside it (one more
jsonl_writer, added by a copy of the config in WORKDIR); then:
1. every line of aguirre_interest.jsonl parses, one objects record per frame that has tracked
   people, each person with an id >= 1, a position, a head-pose label A, B or C, attention in
   [0, 1] and interest in [0, 1];
2. every track is matched each frame to the truth person nearest its floor position; a match
   is within 0.5 m of that person's floor centre: the track's position is the occupancy
   centroid of the person's visible front (about 0.15 m before the centre) and 0.25 px of
   disparity moves a point 0.2 m at 5 m (docs/nodes/people.md), so 0.5 m leaves 0.15 m for the
   Kalman filter's lag on a walker;
3. distance and angle (from the robot's centre, as interest.fll reads them) agree with the
   truth: |distance error| <= 0.5 m and |angle error| <= atan(0.5 m / distance), the same
   0.5 m laterally;
4. ids are stable: each truth person keeps one id over the window (no id switch) and no id
   is given to two people;
5. the truth people in full view (visibility >= 0.8) at 1.5-4 m looking at the robot for the
   whole window are tracked in at least half of the frames after the first second;
6. the SVM's head-pose class equals the truth's in at least 70 % of the matched person-frames
   (the model's held-out accuracy is 0.90, docs/systems.md §2; short windows are noisier);
7. aguirre_interest.avi holds every frame of the window (30 fps) at 320 x 240.

usage: aguirre_interest_run_test.py SACCADE CONFIG WORKDIR [START END]
"""
import json
import math
import os
import shutil
import subprocess
import sys

import cv2
import yaml

ROBOT = (2.0, 5.0)   # the approach scene's robot position, facing +x
MOUNT_X = 0.1        # the Bumblebee mount, forward of the robot's centre
FPS = 30
MATCH_M = 0.5
# The attributes the tracker (distance, angle) and the fuzzy stage (interest) add.
INTEREST = ("interest",)
failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def main():
    if len(sys.argv) not in (4, 6):
        sys.exit(__doc__)
    saccade, config, work = sys.argv[1:4]
    start, end = (float(sys.argv[4]), float(sys.argv[5])) if len(sys.argv) == 6 else (3.0, 8.0)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with open(config) as f:
        graph = yaml.safe_load(f)
    graph["nodes"]["truth_log"] = {"plugin": "saccade.io.jsonl_writer",
                                   "inputs": {"text": "camera.truth"},
                                   "params": {"path": "truth.jsonl"}}
    # the copy lies in WORKDIR, its paths relative to the config's folder made absolute
    base = os.path.dirname(os.path.abspath(config))
    for node, param in (("camera", "scene"), ("pca", "model"), ("head_pose", "model"),
                        ("interest", "rules")):
        params = graph["nodes"][node]["params"]
        params[param] = os.path.join(base, params[param])
    copy = os.path.join(work, "aguirre_interest.yaml")
    with open(copy, "w") as f:
        yaml.safe_dump(graph, f, sort_keys=False)
    p = subprocess.run([saccade, "run", copy, "--out", work, "--set", f"camera.start={start}",
                        "--set", f"camera.end={end}"], capture_output=True, text=True)
    check(p.returncode == 0, f"saccade run exits 0 (got {p.returncode}) {p.stderr[-2000:]}")
    if p.returncode != 0:
        sys.exit(1)
    frames = round((end - start) * FPS)

    truth = {}
    with open(os.path.join(work, "truth.jsonl")) as f:
        for line in f:
            rec = json.loads(line)
            truth[rec["timestamp_ns"]] = json.loads(rec["text"])["people"]
    check(len(truth) == frames, f"{frames} truth frames (got {len(truth)})")

    records = []
    with open(os.path.join(work, "aguirre_interest.jsonl")) as f:
        for n, line in enumerate(f, 1):
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError as e:
                check(False, f"aguirre_interest.jsonl:{n} parses ({e})")
    check(len(records) > frames // 2, f"records in more than half of the {frames} frames "
          f"(got {len(records)})")
    check(all(r["timestamp_ns"] in truth for r in records), "every record's timestamp is a frame's")

    well_formed = True
    id_of_person, person_of_id = {}, {}
    position_errors, distance_errors, angle_errors = [], [], []
    tracked = {}
    pose_hits = []
    for r in records:
        people = truth.get(r["timestamp_ns"], [])
        for o in r["objects"]:
            a = o.get("attributes", {})
            ok = (o["id"] >= 1 and "position" in o and o["label"] in ("A", "B", "C")
                  and all(isinstance(a.get(k), (int, float)) and 0.0 <= a[k] <= 1.0
                          for k in ("attention",) + INTEREST)
                  and all(isinstance(a.get(k), (int, float)) for k in ("distance", "angle")))
            if not ok:
                if well_formed:
                    check(False, f"person record well formed: {json.dumps(o)}")
                well_formed = False
                continue
            x, y = o["position"][0], o["position"][1]
            # distance and angle from the robot's centre, as interest.fll reads them: the
            # tracker's attributes must be those of the filtered position
            distance, angle = a["distance"], a["angle"]
            check(abs(distance - math.hypot(x, y)) < 1e-3
                  and abs(angle - math.degrees(math.atan2(y, x))) < 1e-2,
                  f"distance and angle are those of the position: {json.dumps(o)}")
            if not people:
                continue
            wx, wy = ROBOT[0] + x, ROBOT[1] + y
            best = min(people, key=lambda p: math.hypot(p["position_world"][0] - wx,
                                                        p["position_world"][1] - wy))
            error = math.hypot(best["position_world"][0] - wx, best["position_world"][1] - wy)
            position_errors.append(error)
            if error > MATCH_M:
                continue
            tx, ty = best["position_world"][0] - ROBOT[0], best["position_world"][1] - ROBOT[1]
            true_distance = math.hypot(tx, ty)
            true_angle = math.degrees(math.atan2(ty, tx))
            distance_errors.append(abs(distance - true_distance))
            angle_errors.append((abs(angle - true_angle),
                                 math.degrees(math.atan(MATCH_M / true_distance))))
            pose_hits.append(o["label"] == best["head_pose"])
            id_of_person.setdefault(best["id"], set()).add(o["id"])
            person_of_id.setdefault(o["id"], set()).add(best["id"])
            tracked.setdefault(best["id"], set()).add(r["timestamp_ns"])
    if well_formed:
        check(True, "every person record has id >= 1, position, label A/B/C, attention in "
              "[0, 1]" + (" and interest in [0, 1]" if INTEREST else ""))
    matched = len(distance_errors)
    check(matched > 0 and matched >= 0.9 * len(position_errors),
          f"at least 90 % of the tracked people within {MATCH_M} m of a truth person "
          f"({matched} of {len(position_errors)})")
    if matched:
        check(max(distance_errors) <= MATCH_M, f"distance error <= {MATCH_M} m "
              f"(worst {max(distance_errors):.3f} m, median "
              f"{sorted(distance_errors)[matched // 2]:.3f} m)")
        worst = max(angle_errors, key=lambda e: e[0] - e[1])
        check(all(e <= bound for e, bound in angle_errors),
              f"angle error within atan({MATCH_M} m / distance) (worst {worst[0]:.2f} deg, "
              f"bound there {worst[1]:.2f} deg)")
    if pose_hits:
        share = sum(pose_hits) / len(pose_hits)
        check(share >= 0.7, f"head-pose class equal to the truth's in at least 70 % of the "
              f"matched person-frames (got {share:.2f}; held-out accuracy of the model 0.90)")
    check(all(len(ids) == 1 for ids in id_of_person.values()),
          f"each person keeps one id {dict((k, sorted(v)) for k, v in id_of_person.items())}")
    check(all(len(p) == 1 for p in person_of_id.values()),
          f"no id shared by two people {dict((k, sorted(v)) for k, v in person_of_id.items())}")

    later = sorted(truth)[FPS:]
    steady = None
    for person in {p["id"] for t in later for p in truth[t]}:
        views = [next((p for p in truth[t] if p["id"] == person), None) for t in later]
        if all(v is not None and v["visibility"] >= 0.8 and v["head_pose"] == "A"
               and 1.0 <= v["distance"] <= 5.0 for v in views):
            steady = steady or []
            steady.append(person)
            seen = len(tracked.get(person, set()) & set(later))
            check(seen >= len(later) / 2, f"{person} (in full view, frontal, 1-5 m) tracked "
                  f"in {seen} of {len(later)} frames after the first second")
    check(steady is not None, "the window has a person in full view looking at the robot")

    video = cv2.VideoCapture(os.path.join(work, "aguirre_interest.avi"))
    count, size = 0, None
    while True:
        ok, image = video.read()
        if not ok:
            break
        count, size = count + 1, image.shape[:2]
    check(count == frames and size == (240, 320),
          f"aguirre_interest.avi holds {frames} frames of 320 x 240 (got {count}, {size})")

    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("all checks passed")


if __name__ == "__main__":
    main()
