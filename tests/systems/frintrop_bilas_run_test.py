#!/usr/bin/env python3
"""System 3 (BILAS): configs/frintrop_bilas.yaml end to end, on the simulated office and
corridor and on a PCD recording of the same scan.

1. `saccade run` on the first two scans of the simulation: per scan three PNG images of the
   scan's size (361 x 210) and one objects record of 5 foci, in decreasing saliency, their
   boxes inside the scan.
2. configs/examples/sim_record_sick3d.yaml records the first scan as an organized PCD file;
   the config run on it with `--set scanner.backend=file --set scanner.pcd=...` gives the same
   foci as the simulation's first scan (the PCD holds the same points; range = |x, y, z| to
   float precision): same order, peaks within 1 scan pixel, saliency within 1e-3.
In both, the recognized objects (frintrop_bilas_objects.jsonl, the classifier stage of §6): per
scan one record holding the foci in the same order and with the same boxes, each labelled with
one of the model's classes (configs/models/bilas_objects.txt) and scored with a margin in
[-1, 1], and the labelled reflectance image recognized_k.png.

usage: frintrop_bilas_run_test.py SACCADE CONFIG RECORDER WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

import cv2

CLASSES = {"background", "chair", "other", "person"}  # the classes of bilas_objects.txt

failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"failed (exit {p.returncode}): {' '.join(cmd)}\n{p.stdout}{p.stderr}")


def foci_records(out):
    with open(os.path.join(out, "frintrop_bilas.jsonl")) as f:
        return [json.loads(line)["objects"] for line in f if line.strip()]


def check_outputs(out, scans, what):
    records = foci_records(out)
    check(len(records) == scans, f"{what}: {scans} foci records (got {len(records)})")
    for k, foci in enumerate(records):
        check(len(foci) == 5, f"{what}, scan {k}: 5 foci (got {len(foci)})")
        scores = [f["score"] for f in foci]
        check(scores == sorted(scores, reverse=True) and scores[0] > 0,
              f"{what}, scan {k}: saliency decreasing and positive {[round(s, 3) for s in scores]}")
        inside = all(f["box"][0] >= 0 and f["box"][1] >= 0 and f["box"][0] + f["box"][2] <= 361.01
                     and f["box"][1] + f["box"][3] <= 210.01 for f in foci)
        check(inside, f"{what}, scan {k}: every box inside the 361 x 210 scan")
        for view in ("depth", "reflectance", "saliency", "recognized"):
            path = os.path.join(out, "frintrop_bilas", f"{view}_{k:03}.png")
            img = cv2.imread(path)
            check(img is not None and img.shape == (210, 361, 3),
                  f"{what}, scan {k}: {view}_{k:03}.png is a 361 x 210 color image")
    with open(os.path.join(out, "frintrop_bilas_objects.jsonl")) as f:
        recognized = [json.loads(line)["objects"] for line in f if line.strip()]
    check(len(recognized) == scans, f"{what}: {scans} recognized-object records (got "
          f"{len(recognized)})")
    for k, (foci, objects) in enumerate(zip(records, recognized)):
        check([o["box"] for o in objects] == [f["box"] for f in foci],
              f"{what}, scan {k}: the recognized objects are the foci, in order")
        labels = [o["label"] for o in objects]
        check(all(label in CLASSES for label in labels),
              f"{what}, scan {k}: every focus labelled with a class of the model {labels}")
        check(all(-1.0 <= o["score"] <= 1.0 for o in objects),
              f"{what}, scan {k}: every score a margin in [-1, 1]")
    return records


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__.strip().splitlines()[-1])
    saccade, config, recorder, folder = sys.argv[1:4] + [os.path.abspath(sys.argv[4])]
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)

    sim = os.path.join(folder, "sim")
    run([saccade, "run", config, "--out", sim, "-q", "--set", "scanner.end=4"])
    sim_foci = check_outputs(sim, 2, "simulation")

    rec = os.path.join(folder, "rec")
    run([saccade, "run", recorder, "--out", rec, "-q", "--set", "laser.end=2"])
    pcd = os.path.join(rec, "recording", "sick3d", "scan_000000.pcd")
    check(os.path.isfile(pcd), f"the recorder wrote {os.path.basename(pcd)}")
    replay = os.path.join(folder, "replay")
    run([saccade, "run", config, "--out", replay, "-q", "--set", "scanner.backend=file",
         "--set", f"scanner.pcd={pcd}"])
    pcd_foci = check_outputs(replay, 1, "PCD")
    if sim_foci and pcd_foci:
        a, b = sim_foci[0], pcd_foci[0]
        same = len(a) == len(b) and all(
            abs(x["attributes"]["peak_x"] - y["attributes"]["peak_x"]) <= 1
            and abs(x["attributes"]["peak_y"] - y["attributes"]["peak_y"]) <= 1
            and abs(x["score"] - y["score"]) <= 1e-3 for x, y in zip(a, b))
        check(same, "the PCD of the first scan gives the simulation's foci")
        with open(os.path.join(sim, "frintrop_bilas_objects.jsonl")) as f:
            sim_labels = [o["label"] for o in json.loads(f.readline())["objects"]]
        with open(os.path.join(replay, "frintrop_bilas_objects.jsonl")) as f:
            pcd_labels = [o["label"] for o in json.loads(f.readline())["objects"]]
        check(sim_labels == pcd_labels,
              f"the PCD of the first scan gives the simulation's classes {sim_labels}")
    if failures:
        print(f"\n{len(failures)} check(s) failed")
        return 1
    print("\nfrintrop_bilas_run: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
