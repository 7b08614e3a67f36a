#!/usr/bin/env python3
"""System 2 (Aguirre et al.): libsvm parity of saccade.classify.svm.

A libsvm-format data set generated here (3 classes, 20 dimensions, 300 training and 100
held-out rows, seeded; values are multiples of 1/1024, so that the text is exact both as the
float32 of a saccade vector and as svm-train's double) is learned by Debian's `svm-train` and by
`saccade train` on the SVM node with the same parameters, for the four kernels and with
probability estimates. Checked for each:

1. the model file `saccade train` writes is byte for byte svm-train's;
2. the training-set accuracy `saccade train` prints is svm-predict's on the training file;
3. the saccade model, run by `saccade node` on the held-out rows, predicts exactly the labels
   `svm-predict` predicts with svm-train's model (and, with -b 1, its probabilities to the 6
   digits svm-predict prints);
4. svm-train's model, loaded unchanged by the node, predicts the same labels, also as one call
   with the 100 rows and their objects (`labeled` carries the labels).

usage: libsvm_parity_test.py SACCADE WORKDIR
"""
import glob
import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np

CLASSES, DIM, TRAIN, HELDOUT = 3, 20, 300, 100
# (name, svm-train options, saccade params). svm-train keeps -g in single precision (-g 0.05
# gives "gamma 0.05000000074505806" in its model), so the gammas given here are exact in float.
CASES = [
    ("rbf", ["-t", "2", "-c", "2", "-g", "0.0625"], ["kernel=rbf", "c=2", "gamma=0.0625"]),
    ("linear", ["-t", "0", "-c", "0.5"], ["kernel=linear", "c=0.5"]),
    ("poly", ["-t", "1", "-d", "2", "-g", "0.125", "-r", "1"],
     ["kernel=poly", "degree=2", "gamma=0.125", "coef0=1"]),
    ("sigmoid", ["-t", "3", "-g", "0.015625", "-r", "-0.5", "-c", "4"],
     ["kernel=sigmoid", "gamma=0.015625", "coef0=-0.5", "c=4"]),
    ("rbf-default-probability", ["-b", "1"], ["probability=true"]),
]
failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def run(args, **kw):
    p = subprocess.run(args, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} failed (exit {p.returncode}):\n{p.stdout}{p.stderr}")
    return p.stdout


def make_data(rng, n):
    """n rows: class c in {1, 2, 3} shifts 5 of the 20 dimensions; exact in float32."""
    labels = rng.integers(1, CLASSES + 1, size=n)
    x = rng.normal(0.0, 1.0, size=(n, DIM))
    for c in range(1, CLASSES + 1):
        x[labels == c, (c - 1) * 5:(c - 1) * 5 + 5] += 0.8
    x = np.round(x * 1024) / 1024
    assert np.all(x.astype(np.float32).astype(np.float64) == x)
    return labels, x


def write_libsvm(path, labels, x):
    with open(path, "w") as f:
        for label, row in zip(labels, x):
            # Zeros left out, as sparse libsvm files do (and as the node gives libsvm its rows).
            f.write(str(label) + "".join(f" {j + 1}:{v!r}" for j, v in enumerate(row) if v != 0)
                    + "\n")


def svm_predict(data, model, out, probability=False):
    args = ["svm-predict"] + (["-b", "1"] if probability else []) + [data, model, out]
    text = run(args)
    accuracy = re.search(r"Accuracy = ([0-9.]+)% \((\d+)/(\d+)\)", text)
    with open(out) as f:
        lines = f.read().split("\n")
    order, probs = None, []
    if probability:
        order = [int(v) for v in lines[0].split()[1:]]
        lines = lines[1:]
    labels = []
    for line in lines:
        if not line.strip():
            continue
        parts = line.split()
        labels.append(parts[0])
        if probability:
            probs.append([float(v) for v in parts[1:]])
    return labels, int(accuracy.group(2)), order, probs


def saccade_node_predict(saccade, model, rows_dir, out_dir, params):
    """The node on each held-out row (one file per frame): labels (and probabilities)."""
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    args = [saccade, "node", "saccade.classify.svm", "--param", "model=" + model]
    for p in params:
        args += ["--param", p]
    args += ["--input", "features=" + os.path.join(rows_dir, "row_*.json"),
             "--output", "label=" + os.path.join(out_dir, "label.txt"),
             "--output", "probabilities=" + os.path.join(out_dir, "p.json"), "--quiet"]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} failed:\n{p.stdout}{p.stderr}")
    labels = []
    for f in sorted(glob.glob(os.path.join(out_dir, "label_*.txt"))):
        with open(f) as h:
            labels.append(h.read().strip())
    probs = []
    for f in sorted(glob.glob(os.path.join(out_dir, "p_*.json"))):
        with open(f) as h:
            probs.append(json.load(h))
    return labels, probs


def main():
    saccade, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    rng = np.random.default_rng(7)
    train_y, train_x = make_data(rng, TRAIN)
    test_y, test_x = make_data(rng, HELDOUT)
    train_file = os.path.join(work, "train.libsvm")
    test_file = os.path.join(work, "heldout.libsvm")
    write_libsvm(train_file, train_y, train_x)
    write_libsvm(test_file, test_y, test_x)
    rows = os.path.join(work, "rows")
    os.makedirs(rows)
    for i, row in enumerate(test_x):
        with open(os.path.join(rows, f"row_{i:04d}.json"), "w") as f:
            json.dump({"values": [float(v) for v in row]}, f)
    # All held-out rows in one call, with one object each.
    with open(os.path.join(work, "all_rows.json"), "w") as f:
        json.dump({"values": [float(v) for v in test_x.ravel()]}, f)
    with open(os.path.join(work, "objects.json"), "w") as f:
        json.dump({"objects": [{"id": i, "label": "person"} for i in range(HELDOUT)]}, f)

    for name, svm_args, params in CASES:
        probability = "-b" in svm_args
        folder = os.path.join(work, name)
        os.makedirs(folder)
        reference = os.path.join(folder, "svm-train.model")
        ours = os.path.join(folder, "saccade.model")
        run(["svm-train", "-q"] + svm_args + [train_file, reference])
        expected, _, order, expected_p = svm_predict(
            test_file, reference, os.path.join(folder, "svm-predict.txt"), probability)
        _, train_correct, _, _ = svm_predict(train_file, reference,
                                             os.path.join(folder, "svm-predict-train.txt"))
        args = [saccade, "train", "saccade.classify.svm", "--features", train_file,
                "--holdout", "0", "--model", ours, "-q"]
        for p in params:
            args += ["--param", p]
        printed = run(args)
        with open(reference, "rb") as a, open(ours, "rb") as b:
            check(a.read() == b.read(),
                  f"{name}: saccade train's model file is svm-train's, byte for byte")
        m = re.search(r"accuracy \(nothing held out\): [0-9.]+ \((\d+) of (\d+)\)", printed)
        check(m is not None and int(m.group(1)) == train_correct and int(m.group(2)) == TRAIN,
              f"{name}: training-set accuracy {m.group(1) if m else '?'}/{TRAIN} "
              f"= svm-predict's {train_correct}/{TRAIN}")

        node_params = ["probability=true"] if probability else []
        got, got_p = saccade_node_predict(saccade, ours, rows, os.path.join(folder, "ours"),
                                          node_params)
        same = sum(a == b for a, b in zip(got, expected))
        check(len(got) == HELDOUT and same == HELDOUT,
              f"{name}: the saccade-trained node predicts svm-predict's label on {same} of "
              f"{HELDOUT} held-out rows (accuracy {sum(int(a) == t for a, t in zip(expected, test_y))}"
              f"/{HELDOUT})")
        got_ref, _ = saccade_node_predict(saccade, reference, rows, os.path.join(folder, "ref"),
                                          node_params)
        check(got_ref == expected,
              f"{name}: svm-train's model, loaded unchanged, predicts svm-predict's labels")
        if probability:
            worst = 0.0
            for packet, p in zip(got_p, expected_p):
                names = packet["names"]
                for label, value in zip(order, p):
                    worst = max(worst, abs(packet["values"][names.index(str(label))] - value))
            check(len(got_p) == HELDOUT and worst < 1e-6,
                  f"{name}: probabilities = svm-predict -b 1's within {worst:.2g} "
                  "(it prints 6 digits)")

        # One call with every row and its object.
        out_dir = os.path.join(folder, "objects")
        os.makedirs(out_dir)
        labeled = os.path.join(out_dir, "labeled.json")
        run([saccade, "node", "saccade.classify.svm", "--param", "model=" + reference]
            + sum((["--param", p] for p in node_params), [])
            + ["--input", "features=" + os.path.join(work, "all_rows.json"),
               "--input", "objects=" + os.path.join(work, "objects.json"),
               "--output", "labeled=" + labeled, "--quiet"])
        with open(labeled) as f:
            objects = json.load(f)
        objects = objects["objects"] if isinstance(objects, dict) else objects
        check([o["label"] for o in objects] == expected and
              [o["id"] for o in objects] == list(range(HELDOUT)),
              f"{name}: one call with {HELDOUT} rows and objects labels them as svm-predict does")

    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("all libsvm parity checks passed")


if __name__ == "__main__":
    main()
