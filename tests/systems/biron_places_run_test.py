#!/usr/bin/env python3
"""System 4, configs/biron_places.yaml end to end on two short parts of the simulated tours.

1. The home tour of scenes/apartment.yaml from 60 to 84 s (the hallway, then the dining room;
   240 frames), perceptron rejection: every per-frame log has one record per camera frame,
   with the truth's timestamps; the rooms are room names or `unknown`, `unknown` exactly on the
   frames `decision.jsonl` says rejected; the single-frame room is the truth's on at least 0.75
   of the frames, and the room of the accepted frames (voted, not rejected) on at least 0.85
   (measured: 0.93 and 0.98 here; 0.82 and 0.87 over the whole tour, docs/systems.md: this part
   is a fair one, the floors leave room for small changes of the models).
2. apartment_person.yaml from 4 to 16 s (the resident 1.3 m in front of the robot in the living
   room, then ahead of it through the door), the threshold scheme (margin < 0): frames are
   rejected while she is in view, active_view sends pan commands, the pan-tilt state reaches
   the commanded pans, and the video shows it: its frames equal those of the same run with
   active vision off (`--set look.reject_threshold=2`: no command, pan 0 throughout) until the
   first command, and differ once the camera has turned. The video has every frame, 320x240.

usage: biron_places_run_test.py SACCADE CONFIG WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

import cv2
import numpy as np

ROOMS = {"living room", "hallway", "dining room", "kitchen"}
LOGS = ["frames", "rooms", "decision", "vote", "look", "camera", "truth"]
failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def read(folder, name):
    with open(os.path.join(folder, name + ".jsonl")) as f:
        return [json.loads(line) for line in f if line.strip()]


def run(saccade, config, folder, *sets):
    shutil.rmtree(folder, ignore_errors=True)
    command = [saccade, "run", config, "--out", folder]
    for s in sets:
        command += ["--set", s]
    p = subprocess.run(command, capture_output=True, text=True,
                       cwd=os.path.dirname(os.path.dirname(os.path.abspath(config))))
    if p.returncode != 0:
        print(p.stdout + p.stderr)
        sys.exit("saccade run failed: " + " ".join(command))
    logs = {name: read(folder, name) for name in LOGS + ["commands"]}
    truth = {r["timestamp_ns"]: json.loads(r["text"]) for r in logs["truth"]}
    return logs, truth


def video_frames(path):
    capture = cv2.VideoCapture(path)
    frames = []
    while True:
        ok, frame = capture.read()
        if not ok:
            return frames
        frames.append(frame.astype(np.float32))


def home_tour(saccade, config, workdir):
    folder = os.path.join(workdir, "home_tour")
    logs, truth = run(saccade, config, folder, "ptu.start=60", "ptu.end=84")
    times = sorted(truth)
    check(len(times) == 240, f"240 truth frames ({len(times)})")
    for name in LOGS:
        check([r["timestamp_ns"] for r in logs[name]] == times,
              f"{name}.jsonl: one record per frame, at the truth's timestamps")
    rooms = [r["text"] for r in logs["rooms"]]
    check(set(rooms) <= ROOMS | {"unknown"}, f"rooms are room names or unknown: {set(rooms)}")
    check(set(r["text"] for r in logs["frames"]) <= ROOMS, "frame rooms are room names")
    rejected = [r["vector"][0] for r in logs["decision"]]
    check(logs["decision"][0]["names"] == ["rejected", "c"], "decision: rejected, c")
    check(all((room == "unknown") == (flag == 1) for room, flag in zip(rooms, rejected)),
          "unknown exactly on the rejected frames")
    check(logs["vote"][0]["names"] == ["window5", "window10", "window20", "confidence"],
          "vote: the three windows' agreements and the confidence")
    truth_rooms = [truth[t]["room"] for t in times]
    scored = [i for i, room in enumerate(truth_rooms) if room]
    right = sum(logs["frames"][i]["text"] == truth_rooms[i] for i in scored)
    check(right >= 0.75 * len(scored), f"single frames: {right}/{len(scored)} right (>= 0.75)")
    accepted = [i for i in scored if rooms[i] != "unknown"]
    right = sum(rooms[i] == truth_rooms[i] for i in accepted)
    check(len(accepted) >= 0.5 * len(scored) and right >= 0.85 * len(accepted),
          f"accepted frames: {right}/{len(accepted)} right (>= 0.85), "
          f"{len(scored) - len(accepted)} rejected")


def person_in_front(saccade, config, workdir):
    sets = ["ptu.scene=configs/scenes/apartment_person.yaml", "ptu.start=4", "ptu.end=16",
            "reject.mode=threshold", "reject.model="]
    active = os.path.join(workdir, "person_active")
    logs, truth = run(saccade, config, active, *sets)
    passive = os.path.join(workdir, "person_passive")
    still, _ = run(saccade, config, passive, *sets, "look.reject_threshold=2")
    times = sorted(truth)
    visible = {t for t in times if any(p.get("visibility", 0) > 0.05 for p in truth[t]["people"])}
    rejected = {r["timestamp_ns"] for r in logs["decision"] if r["vector"][0] == 1}
    check(len(visible & rejected) >= 5, f"{len(visible & rejected)} frames rejected with the "
          f"person in view ({len(visible)} in view, {len(rejected)} rejected)")
    commands = logs["commands"]
    check(len(commands) >= 2, f"active_view sent {len(commands)} pan commands")
    if not commands:
        return
    first = commands[0]["timestamp_ns"]
    check(first in rejected or any(t < first for t in rejected),
          "the first command follows a rejected frame")
    pans = {r["timestamp_ns"]: r["vector"][0] for r in logs["camera"]}
    for c in commands[:-1]:
        later = [pans[t] for t in times if t > c["timestamp_ns"]]
        check(any(abs(p - c["vector"][0]) < 0.5 for p in later),
              f"the camera reaches the command {c['vector'][0]:.0f} deg")
    check(still["commands"] == [] and all(r["vector"][0] == 0 for r in still["camera"]),
          "active vision off: no command, pan 0")
    video = video_frames(os.path.join(active, "biron_places.avi"))
    still_video = video_frames(os.path.join(passive, "biron_places.avi"))
    check(len(video) == len(times) and video[0].shape == (240, 320, 3),
          f"the video has every frame ({len(video)} of {len(times)}), 320x240")
    index = {t: i for i, t in enumerate(times)}
    before = [i for t, i in index.items() if t <= first]
    turned = [index[t] for t in times if abs(pans[t]) >= 20]
    if len(video) == len(still_video) == len(times) and turned:
        same = max(float(np.abs(video[i] - still_video[i]).mean()) for i in before)
        moved = [float(np.abs(video[i] - still_video[i]).mean()) for i in turned]
        check(same < 1.0, f"same video until the first command (mean difference {same:.2f})")
        check(min(moved) > 2.0 and float(np.median(moved)) > 8.0,
              f"another view while the camera is turned >= 20 deg ({len(turned)} frames, mean "
              f"difference: least {min(moved):.1f}, median {float(np.median(moved)):.1f})")
    else:
        check(False, "videos of both runs with every frame and turned frames to compare")


def main(saccade, config, workdir):
    os.makedirs(workdir, exist_ok=True)
    home_tour(saccade, config, workdir)
    person_in_front(saccade, config, workdir)
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3]))
