#!/usr/bin/python3
"""Where the boxes of System 1's "Saliency" and "+ Depth" rows fall (docs/systems.md §1).

Runs configs/ratajczak2016.yaml on the seven scenes of the Table II set that have a person
(their own seed, no decision: every box counts), once with the "Saliency" row's overrides and
once with the "+ Depth" row's, and splits the area of the boxes, frame by frame, into the part
inside a person's truth box, inside a piece of furniture's (and no person's), and elsewhere
(walls, floor). Prints, per row, the mean box area per frame and these shares.

    /usr/bin/python3 tests/systems/ratajczak2016_box_places.py build/bin/saccade [--work DIR]
"""

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

from ratajczak2016_eval import SCENE_DIR as SCENES, SYSTEM_CONFIG as CONFIG, VARIANTS

WIDTH, HEIGHT = 640, 480
# The two rows, with the evaluation's own overrides.
ROWS = {"Saliency": VARIANTS["saliency"], "+ Depth": VARIANTS["depth"]}
WITH_PEOPLE = ["walk_close", "walk_far", "sit_talk", "offscreen_enter", "two_people",
               "stand_still", "approach_talk"]
NOT_FURNITURE = {"wall", "door"}  # truth objects that are neither people nor furniture


def objects_by_time(path):
    records = {}
    with open(path) as f:
        for line in f:
            record = json.loads(line)
            if record["port"] == "objects":
                records[record["timestamp_ns"]] = record["objects"]
    return records


def fill(mask, box):
    x, y, w, h = box
    mask[int(max(0, y)):int(min(HEIGHT, y + h)), int(max(0, x)):int(min(WIDTH, x + w))] = True


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("saccade", help="the saccade executable")
    parser.add_argument("--work", help="keep the runs here (default: a temporary folder)")
    args = parser.parse_args()
    work = pathlib.Path(args.work or tempfile.mkdtemp(prefix="ratajczak2016_places_"))
    for row, overrides in ROWS.items():
        areas = np.zeros(3)  # on a person, on furniture only, elsewhere (pixels)
        frames = 0
        for scene in WITH_PEOPLE:
            out = work / f"{row.replace('+ ', '').lower()}_{scene}"
            command = [args.saccade, "run", str(CONFIG), "--out", str(out),
                       "--set", f"camera.scene={SCENES / scene}.yaml"]
            for o in overrides:
                command += ["--set", o]
            result = subprocess.run(command, capture_output=True, text=True)
            if result.returncode != 0:
                sys.exit(f"{' '.join(command)} failed:\n{result.stderr}")
            print(f"  ran {row} on {scene}", file=sys.stderr)
            boxes = objects_by_time(out / "ratajczak2016.jsonl")
            truth = objects_by_time(out / "truth.jsonl")
            for t, detected in boxes.items():
                frames += 1
                if not detected:
                    continue
                box = np.zeros((HEIGHT, WIDTH), bool)
                person, furniture = np.zeros_like(box), np.zeros_like(box)
                for b in detected:
                    fill(box, b["box"])
                for o in truth.get(t, []):
                    if "box" not in o:
                        continue
                    if o["label"] == "person":
                        fill(person, o["box"])
                    elif o["label"] not in NOT_FURNITURE:
                        fill(furniture, o["box"])
                furniture &= ~person
                areas += [(box & person).sum(), (box & furniture).sum(),
                          (box & ~person & ~furniture).sum()]
        image = WIDTH * HEIGHT * frames
        share = areas / areas.sum()
        print(f"{row}: boxes cover {100 * areas.sum() / image:.1f} % of the image per frame, "
              f"{100 * areas[0] / image:.1f} % on people; of the box area "
              f"{100 * share[0]:.0f} % on people, {100 * share[1]:.0f} % on furniture, "
              f"{100 * share[2]:.0f} % elsewhere ({frames} frames)")


if __name__ == "__main__":
    main()
