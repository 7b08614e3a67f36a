#!/usr/bin/env python3
"""System 4, interactive training: configs/examples/teach_places.yaml end to end (the home tour
of the simulated apartment, rooms named by the timed utterances of teach_places.txt).

1. `saccade run` saves the model at each of the two retrains: the file given by --set
   places.save_to exists, is an AdaBoost model of the four rooms in the order they were named,
   and no frame before the first retrain (46.2 s) has a label.
2. The labels after each retrain, scored against the simulator's truth `room` by
   configs/examples/teach_places.py: at least 0.6 of the frames right after the first retrain
   (three rooms known) and 0.7 after the second (all four); docs/nodes/classify.md gives the
   measured 0.68 and 0.81. Every room seen after the second retrain is recognized on at least
   half of its frames.

usage: teach_places_run_test.py SACCADE CONFIG WORKDIR
"""
import importlib.util
import json
import os
import shutil
import subprocess
import sys

failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def main(saccade, config, workdir):
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    model = os.path.join(workdir, "places_model.txt")
    p = subprocess.run([saccade, "run", config, "--out", workdir, "--set",
                        "places.save_to=" + model], capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout + p.stderr)
        sys.exit("saccade run failed")
    check((p.stdout + p.stderr).count("teach: saved the model") == 2,
          "two retrains saved the model")
    check(os.path.isfile(model), "the model file exists")
    with open(model) as f:
        text = f.read()
    check("\nsaccade_adaboost 1\n" in text, "the model is an AdaBoost model file")
    check("classes 4\nclass living room\nclass hallway\nclass kitchen\nclass dining room\n" in text,
          "its classes are the four rooms in the order they were named")
    with open(os.path.join(workdir, "labels.jsonl")) as f:
        first = min(json.loads(line)["timestamp_ns"] for line in f if line.strip())
    check(first == 46_200_000_000, f"the first label comes with the first retrain ({first} ns)")

    spec = importlib.util.spec_from_file_location(
        "teach_places", os.path.join(os.path.dirname(config), "teach_places.py"))
    teach_places = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(teach_places)
    spans = teach_places.score(workdir)
    for (name, per_room), floor in zip(spans, (0.6, 0.7)):
        right = sum(c for c, _ in per_room.values())
        total = sum(n for _, n in per_room.values())
        check(total > 50 and right / total >= floor,
              f"{name}: {right}/{total} right (at least {floor})")
    for room, (c, n) in sorted(spans[1][1].items()):
        check(c / n >= 0.5, f"after retrain 2, {room}: {c}/{n} right (at least half)")
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
