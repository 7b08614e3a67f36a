#!/usr/bin/python3
"""System 2 (Aguirre et al. §2): CLEAR-MOT figures (Bernardin and Stiefelhagen 2008) of the
people tracker of configs/aguirre_interest.yaml (saccade.track.people) on the simulated
crossing scenes, against the simulator's truth: configs/scenes/eval/aguirre/crossing.yaml
(amy and bo, dressed differently and 0.9 m apart in depth, cross in front of the robot twice,
amy hiding bo; cai stands behind them) and crossing_close.yaml (eva and fin, in the same grey
shirt and 0.6 m apart in depth, cross twice).

The run is that of aguirre_detection_eval.py (same config copy, the tracker's tracks logged by
a jsonl_writer). Each frame:
- the people to track are the truth people in view: visibility >= 0.5 and 1-5 m from the
  camera (a person hidden by more than half is not counted as missed; one the tracker still
  follows through the occlusion is not a false positive either);
- tracks (their filtered floor position in the world, by the scene's robot pose) and truth
  people are matched within 0.5 m on the floor (the detection evaluation's gate): a pair
  matched in the previous frame is kept while it stays within the gate, the others are
  assigned by scipy.optimize.linear_sum_assignment on the floor distance (independent of the
  tracker's own Hungarian solver, plugins/track/hungarian.cpp);
- a match to a person not to be tracked (visibility < 0.5) is neither a hit nor a false
  positive; an unmatched track is a false positive, an unmatched person to track a miss; an id
  switch is a person matched to another track id than the one it was last matched to; it is a
  swap when that track followed another person before (else the tracker deleted the person's
  track, after max_misses frames without a detection, and started a new one). Tracks that
  followed two people are listed too (a person's first track may be another's old one, which
  CLEAR-MOT does not count as a switch).
MOTA = 1 - (misses + false positives + id switches) / people to track, summed over the frames;
MOTP = mean floor distance of the hits.

--quick (ctest systems.aguirre_tracking): 1.5-5.5 s (the first crossing; measured MOTA 0.91,
3 id switches, all new tracks after an occlusion, no swap) and 5-8 s (everyone standing apart;
MOTA 0.97, no id switch). Fails when MOTA <= 0.5 on the crossing (a tracker that outputs
nothing scores 0; with the node's min_region of 64 px in the face test the window measures
0.57), when an id passes from one person to another there, when any id switches on the
standing window or a person there is tracked with two ids. --full: the whole scenes, figures
written to REPORT.

usage: aguirre_tracking_eval.py SACCADE WORKDIR (--quick | --full) [REPORT]
                                [--set NODE.PARAM=VALUE ...]
"""
import math
import os
import sys

import numpy as np
from scipy.optimize import linear_sum_assignment

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import aguirre_detection_eval as detection  # noqa: E402

TRACK_VISIBILITY = 0.5


def to_track(person):
    return (person["visibility"] >= TRACK_VISIBILITY
            and detection.RANGE_M[0] <= person["distance"] <= detection.RANGE_M[1])


def clear_mot(pose, frames, gate=detection.MATCH_M):
    counts = {"people": 0, "hits": 0, "misses": 0, "false_positives": 0, "id_switches": 0,
              "swaps": 0, "frames": len(frames)}
    distances = []
    previous = {}     # person id -> track id matched in the previous frame
    last = {}         # person id -> track id it was last matched to
    ids_of = {}       # person id -> track ids it was matched to, in order
    switches = []
    for t, people, _, tracks in frames:
        positions = [detection.to_world(pose, o["position"]) for o in tracks]
        distance = np.array([[math.hypot(p["position_world"][0] - x, p["position_world"][1] - y)
                              for p in people] for x, y in positions]).reshape(len(tracks),
                                                                                len(people))
        pairs = {}
        for j, p in enumerate(people):
            kept = previous.get(p["id"])
            for i, o in enumerate(tracks):
                if o["id"] == kept and distance[i, j] <= gate:
                    pairs[i] = j
        free_tracks = [i for i in range(len(tracks)) if i not in pairs]
        free_people = [j for j in range(len(people)) if j not in pairs.values()]
        if free_tracks and free_people:
            sub = distance[np.ix_(free_tracks, free_people)]
            for a, b in zip(*linear_sum_assignment(sub)):
                if sub[a, b] <= gate:
                    pairs[free_tracks[a]] = free_people[b]
        matched_people = set(pairs.values())
        previous = {}
        for i, j in pairs.items():
            person, track = people[j]["id"], tracks[i]["id"]
            previous[person] = track
            if not to_track(people[j]):
                continue
            counts["hits"] += 1
            distances.append(distance[i, j])
            if person in last and last[person] != track:
                counts["id_switches"] += 1
                # a swap: the new track followed someone else before (else it is a new track,
                # born after the old one was deleted)
                swap = any(track in ids for other, ids in ids_of.items() if other != person)
                counts["swaps"] += swap
                switches.append((t, person, last[person], track, swap))
            last[person] = track
            if not ids_of.setdefault(person, []) or ids_of[person][-1] != track:
                ids_of[person].append(track)
        counts["false_positives"] += len(tracks) - len(pairs)
        for j, p in enumerate(people):
            if to_track(p):
                counts["people"] += 1
                if j not in matched_people:
                    counts["misses"] += 1
    # a track that followed two people (a person's first track may be another's old one,
    # which CLEAR-MOT does not count as a switch)
    followed = {}
    for person, ids in ids_of.items():
        for track in ids:
            followed.setdefault(track, set()).add(person)
    counts["shared_tracks"] = sorted(track for track, people in followed.items()
                                     if len(people) > 1)
    errors = counts["misses"] + counts["false_positives"] + counts["id_switches"]
    counts["mota"] = 1.0 - errors / counts["people"] if counts["people"] else float("nan")
    counts["motp"] = float(np.mean(distances)) if distances else float("nan")
    return counts, ids_of, switches


def summary(name, counts, ids_of, switches, t0):
    lines = [f"### {name}: {counts['frames']} frames", "",
             "| people to track | hits | misses | false positives | id switches (swaps) | MOTA "
             "| MOTP |",
             "| --- | --- | --- | --- | --- | --- | --- |",
             f"| {counts['people']} | {counts['hits']} | {counts['misses']} | "
             f"{counts['false_positives']} | {counts['id_switches']} ({counts['swaps']}) | "
             f"{counts['mota']:.3f} | {counts['motp']:.2f} m |", ""]
    lines.append("Track ids per person, in order: " + "; ".join(
        f"{p} {ids}" for p, ids in sorted(ids_of.items())) + "; tracks that followed two "
        f"people: {counts['shared_tracks'] or 'none'}")
    for t, person, old, new, swap in switches:
        lines.append(f"- id switch at {(t - t0) / 1e9:.2f} s: {person} {old} -> {new}"
                     + (f" (swap: {new} followed someone else before)" if swap else " (new track)"))
    return "\n".join(lines) + "\n"


def main():
    args, flags, sets = detection.parse_args(__doc__)
    saccade, work = args[0], os.path.abspath(args[1])
    report = args[2] if len(args) == 3 else None
    if flags == ["--quick"]:
        runs = [("crossing 1.5-5.5 s", detection.CROSSING, 1.5, 5.5),
                ("standing 5-8 s", detection.CROSSING, 5.0, 8.0)]
    else:
        runs = [("crossing", detection.CROSSING, None, None),
                ("crossing_close", detection.CROSSING_CLOSE, None, None)]
    text = ["## Tracking (aguirre_tracking_eval.py " + " ".join(
        flags + [f"--set {v}" for v in sets]) + ")", ""]
    failures = []
    for name, scene, start, end in runs:
        pose = detection.robot_pose(scene)
        frames = detection.run_pipeline(saccade, scene, os.path.join(work, name.split()[0]),
                                        start, end, sets=sets)
        counts, ids_of, switches = clear_mot(pose, frames)
        # times from the scene's start: the first frame is at START
        t0 = frames[0][0] - round((start or 0.0) * 1e9)
        block = summary(name, counts, ids_of, switches, t0)
        print(block)
        text.append(block)
        if flags == ["--quick"]:
            if name.startswith("crossing"):
                checks = [(counts["mota"] > 0.5,
                           f"MOTA > 0.5 on the crossing (got {counts['mota']:.3f})"),
                          (counts["swaps"] == 0 and not counts["shared_tracks"],
                           "no id passes from one person to another")]
            else:
                checks = [(counts["id_switches"] == 0, "no id switch while everyone stands apart"),
                          (all(len(v) == 1 for v in ids_of.values()),
                           "each standing person tracked with one id"),
                          (counts["hits"] > 0, "someone tracked while standing")]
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
