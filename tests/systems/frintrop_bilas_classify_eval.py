#!/usr/bin/env python3
"""System 3 (BILAS, Frintrop et al. §6): classification of the focus regions on held-out
simulated scans, against the simulator's truth.

configs/frintrop_bilas.yaml (with its trained model, or --model FILE) runs through `saccade run`
on the evaluation scan sets of frintrop_bilas_dataset.py (scan_sets("eval"): the
configuration's default office scans, three office poses never trained on, and the rearranged
apartment),
which no training scan comes from. Each focus region's true class is that of the truth object
its peak lies in (the smallest box holding it), `background` when it hits none; its predicted
class is the classifier's label (frintrop_bilas_objects.jsonl's records, i.e. the node's
`labeled` output). Printed and written to REPORT (markdown):
  - accuracy over all focus regions, the confusion matrix, per class precision and recall;
  - the share of the scan the classifier looked at: the union of the focus boxes grown by the
    haar node's `margin` (the regions it reads) over the image area, mean over scans (the paper: about 30 %).
The run fails (exit 1) when the accuracy is below --min-accuracy (default MIN_ACCURACY).

usage: frintrop_bilas_classify_eval.py SACCADE REPORT [--quick] [--model FILE]
                                       [--min-accuracy A] [--work DIR]
  --quick: three short scan sets (the ctest systems.frintrop_bilas_classify)
"""
import argparse
import math
import os
import shutil
import sys
import tempfile

import cv2
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import frintrop_bilas_dataset as ds  # noqa: E402

# docs/systems.md documents 0.65 on the full evaluation set and 0.63 on the --quick sets, where
# always answering the most frequent class gives 0.52 and 0.48; below this the model (or the
# graph in front of it) has clearly regressed.
MIN_ACCURACY = 0.50


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    p.add_argument("saccade")
    p.add_argument("report")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--model", help="a model file instead of the config's")
    p.add_argument("--margin", type=float, help="the haar node's margin, with --model")
    p.add_argument("--min-accuracy", type=float, default=MIN_ACCURACY)
    p.add_argument("--work", help="keep the runs in this folder (default: a temporary one)")
    return p.parse_args()


def evaluate(runs, margin):
    classes = ds.CLASSES
    index = {c: i for i, c in enumerate(classes)}
    confusion = np.zeros((len(classes), len(classes)), dtype=int)
    shares, region_shares, foci_count, scans = [], [], 0, 0
    for _group, folder in runs:
        truths = ds.read_jsonl(os.path.join(folder, "truth.jsonl"), "text")
        recognized = ds.read_jsonl(os.path.join(folder, "recognized.jsonl"), "objects")
        if len(truths) != len(recognized):
            sys.exit(f"{folder}: {len(truths)} truth records but {len(recognized)} "
                     "recognized-object records")
        height, width = cv2.imread(os.path.join(folder, "scans", "depth_000.png"),
                                   cv2.IMREAD_GRAYSCALE).shape
        for truth, objects in zip(truths, recognized):
            scans += 1
            truth_objects = ds.truth_objects(truth)
            looked = np.zeros((height, width), dtype=bool)
            regions = np.zeros((height, width), dtype=bool)
            for o in objects:
                true = ds.focus_class(o, truth_objects)
                if o["label"] not in index:
                    sys.exit(f"{folder}: label '{o['label']}' is not one of {classes}")
                confusion[index[true], index[o["label"]]] += 1
                foci_count += 1
                x, y, w, h = o["box"]
                x0, y0 = max(0, math.floor(x - margin * w)), max(0, math.floor(y - margin * h))
                x1 = min(width, math.ceil(x + w + margin * w))
                y1 = min(height, math.ceil(y + h + margin * h))
                looked[y0:y1, x0:x1] = True
                regions[max(0, math.floor(y)):min(height, math.ceil(y + h)),
                        max(0, math.floor(x)):min(width, math.ceil(x + w))] = True
            shares.append(looked.mean())
            region_shares.append(regions.mean())
    return confusion, (shares, region_shares), foci_count, scans


def report_lines(confusion, shares, foci_count, scans, sets, model, margin):
    shares, region_shares = shares
    majority = confusion.sum(axis=1).max() / max(1, confusion.sum())
    classes = ds.CLASSES
    correct = int(np.trace(confusion))
    accuracy = correct / max(1, confusion.sum())
    lines = [f"BILAS focus-region classification, model {model}",
             f"scan sets: {', '.join(g for g, *_ in sets)} ({scans} scans, {foci_count} focus "
             "regions)", "",
             f"accuracy: {accuracy:.3f} ({correct} of {confusion.sum()}; always the most "
             f"frequent true class: {majority:.3f})",
             "share of the scan the classifier read (the paper: about 30 %), mean over scans: "
             f"the focus boxes {100 * np.mean(region_shares):.1f} % (min "
             f"{100 * np.min(region_shares):.1f}, max {100 * np.max(region_shares):.1f}); with the "
             f"haar margin {margin:g} {100 * np.mean(shares):.1f} % (min "
             f"{100 * np.min(shares):.1f}, max {100 * np.max(shares):.1f})", "",
             "| true \\ predicted | " + " | ".join(classes) + " | recall |",
             "| --- | " + " | ".join("---:" for _ in classes) + " | ---: |"]
    for i, c in enumerate(classes):
        n = confusion[i].sum()
        recall = f"{confusion[i, i] / n:.2f}" if n else "–"
        lines.append(f"| {c} | " + " | ".join(str(v) for v in confusion[i]) + f" | {recall} |")
    lines.append("| precision | " + " | ".join(
        f"{confusion[i, i] / confusion[:, i].sum():.2f}" if confusion[:, i].sum() else "–"
        for i in range(len(classes))) + " | |")
    return lines, accuracy


def main():
    args = parse_args()
    work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(prefix="bilas_eval_")
    model = os.path.abspath(args.model) if args.model else None
    try:
        sets = ds.scan_sets("eval", os.path.join(work, "scenes"))
        if args.quick:
            quick = {"evalOffice": 6.0, "evalOffP": 4.0, "evalRearr0": 6.0}
            sets = [(g, scene, start, start + quick[g], seed)
                    for g, scene, start, _end, seed in sets if g in quick]
        runs = ds.record(args.saccade, sets, os.path.join(work, "runs"), keep_classifier=True,
                         model=model, margin=args.margin)
        margin = ds.config_margin() if args.margin is None else args.margin
        confusion, shares, foci_count, scans = evaluate(runs, margin)
        lines, accuracy = report_lines(confusion, shares, foci_count, scans, sets,
                                       args.model or "configs/models/bilas_objects.txt", margin)
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)
    text = "\n".join(lines) + "\n"
    print(text)
    with open(args.report, "w") as f:
        f.write(text)
    if accuracy < args.min_accuracy:
        print(f"FAIL: accuracy {accuracy:.3f} below {args.min_accuracy:.2f}")
        return 1
    print(f"ok: accuracy {accuracy:.3f} >= {args.min_accuracy:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
