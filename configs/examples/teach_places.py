#!/usr/bin/env python3
"""Scores the interactive training tour (teach_places.yaml): the label of every classified
frame against the simulator's truth `room`, per room and for the spans between retrains
(teach_places.txt: retrain at 46.2 s with three rooms known, at 84.2 s with all four).

    saccade run configs/examples/teach_places.yaml --out out/teach_places
    python3 configs/examples/teach_places.py out/teach_places

Frames of the dining room before the second retrain are left out (the room is not known yet),
as are frames outside every room. Prints the accuracy of each span and per room."""
import collections
import json
import sys

SPANS = [("after retrain 1 (46.2-72 s; living room, hallway, kitchen known)", 46.2, 72.0),
         ("after retrain 2 (84.2-120 s; all four rooms known)", 84.2, 1e9)]


def read(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def score(folder):
    """Per span (name, {room: [correct, frames]})."""
    truth = {r["timestamp_ns"]: json.loads(r["text"])["room"]
             for r in read(folder + "/truth.jsonl")}
    labels = {r["timestamp_ns"]: r["text"] for r in read(folder + "/labels.jsonl")}
    spans = []
    for name, begin, end in SPANS:
        per_room = collections.defaultdict(lambda: [0, 0])
        for t, label in sorted(labels.items()):
            s = t / 1e9
            room = truth.get(t, "")
            if not (begin <= s < end) or room == "" or (room == "dining room" and s < 84.2):
                continue
            per_room[room][0] += label == room
            per_room[room][1] += 1
        spans.append((name, dict(per_room)))
    return spans


def main(folder):
    for name, per_room in score(folder):
        right = sum(c for c, _ in per_room.values())
        total = sum(n for _, n in per_room.values())
        print(f"{name}: {right}/{total} = {right / max(total, 1):.3f}")
        for room, (c, n) in sorted(per_room.items()):
            print(f"  {room:12s} {c}/{n} = {c / n:.3f}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/teach_places")
