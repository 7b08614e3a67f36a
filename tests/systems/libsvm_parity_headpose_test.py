#!/usr/bin/env python3
"""System 2 (Aguirre et al., §3.1): PCA + SVM head pose trained by `saccade train` from a folder
of labeled head images (A/, B/, C/) with a split by person, against scikit-learn.

Synthetic 40x48 gray heads (generated here, seeded: 8 people of their own skin and hair gray,
head size and eye size; A frontal, B features turned 2-4.5 px aside, C turned 5-10 px or the back
of the head; noise) go through the two commands docs/cli.md gives:

  saccade train --config head_pose.yaml --node pca  --images heads --group-delimiter _ ...
  saccade train --config head_pose.yaml --node head_pose --set pca.model=pca.yml --images heads ...

Checked: the PCA run reports no accuracy (unsupervised) and its model holds the training
people's images only; the SVM run's held-out people are the PCA run's; scikit-learn's
PCA(50) + SVC (libsvm inside) with the same parameters, fitted on the same people, predicts the
held-out images as `saccade train` reports them (its per-sample report), so the accuracy and
the confusion matrix printed are sklearn's; and the accuracy is high (>= 0.9; the paper reports
93.14 % on its real database).

usage: libsvm_parity_headpose_test.py SACCADE WORKDIR
"""
import json
import os
import re
import shutil
import subprocess
import sys

import cv2
import numpy as np
from sklearn.decomposition import PCA
from sklearn.metrics import confusion_matrix
from sklearn.svm import SVC

W, H, PEOPLE, PER_CLASS = 40, 48, 8, 20
GAMMA, C = 1e-6, 1.0
CONFIG = f"""saccade: 1
name: head_pose_training
nodes:
  heads:
    plugin: saccade.io.image_sequence_source
    params: {{ path: heads/A, format: gray8 }}
  pca:
    plugin: saccade.classify.pca
    inputs: {{ image: heads.image }}
    params: {{ components: 50 }}
  head_pose:
    plugin: saccade.classify.svm
    inputs: {{ features: pca.projection }}
    params: {{ kernel: rbf, c: {C}, gamma: {GAMMA} }}
"""
failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def run(args, cwd):
    p = subprocess.run(args, capture_output=True, text=True, cwd=cwd)
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} failed (exit {p.returncode}):\n{p.stdout}{p.stderr}")
    return p.stdout


def head(rng, person, pose):
    skin, hair, scale, eye = person
    img = np.full((H, W), 90.0)
    cx, cy = W / 2 + rng.uniform(-2, 2), H / 2 + rng.uniform(-2, 2)
    if pose == "A":
        shift, tilt = 0.0, 0.0
    elif pose == "B":
        shift, tilt = rng.choice([-1, 1]) * rng.uniform(2, 4.5), rng.uniform(-2, 2)
    else:
        shift, tilt = rng.choice([-1, 1]) * rng.uniform(5, 10), rng.uniform(-3, 3)
    axes = (int(14 * scale), int(19 * scale))
    cv2.ellipse(img, (int(cx), int(cy)), axes, 0, 0, 360, skin, -1)
    cv2.ellipse(img, (int(cx), int(cy - 12 * scale)), (int(15 * scale), int(9 * scale)), 0, 180,
                360, hair, -1)
    if pose == "C" and rng.uniform() < 0.5:  # the back of the head
        cv2.ellipse(img, (int(cx), int(cy)), axes, 0, 0, 360, hair, -1)
    else:
        ex = cx + shift
        for side in (-1, 1):
            x = ex + side * 6 * scale
            if abs(x - cx) < 13 * scale:
                cv2.circle(img, (int(round(x)), int(round(cy - 2 + tilt))), eye, 30, -1)
        cv2.line(img, (int(ex - 4), int(cy + 9 + tilt)), (int(ex + 4), int(cy + 9 + tilt)), 50, 2)
        cv2.line(img, (int(ex), int(cy + 1 + tilt)),
                 (int(ex + np.sign(shift) * 2), int(cy + 5 + tilt)), 60, 1)
    img += rng.normal(0, 30, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8)


def main():
    saccade, work = os.path.abspath(sys.argv[1]), sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    rng = np.random.default_rng(3)
    images = {}
    for c in "ABC":
        os.makedirs(os.path.join(work, "heads", c))
    for p in range(PEOPLE):
        person = (rng.uniform(150, 210), rng.uniform(20, 70), rng.uniform(0.85, 1.0),
                  int(rng.integers(2, 4)))
        for c in "ABC":
            for i in range(PER_CLASS):
                name = f"person{p:02d}_{c}_{i:03d}.png"
                img = head(rng, person, c)
                cv2.imwrite(os.path.join(work, "heads", c, name), img)
                images[os.path.join("heads", c, name)] = (img, c, f"person{p:02d}")
    with open(os.path.join(work, "head_pose.yaml"), "w") as f:
        f.write(CONFIG)

    split = ["--images", "heads", "--group-delimiter", "_", "--holdout", "0.34", "--seed", "2"]
    pca_out = run([saccade, "train", "--config", "head_pose.yaml", "--node", "pca"] + split +
                  ["--model", "pca.yml", "-q"], work)
    print(pca_out)
    svm_out = run([saccade, "train", "--config", "head_pose.yaml", "--node", "head_pose",
                   "--set", "pca.model=pca.yml"] + split +
                  ["--model", "head_pose.model", "--report", "report.json", "-q"], work)
    print(svm_out)

    check("no accuracy" in pca_out and "unsupervised" in pca_out,
          "the PCA run reports no accuracy (unsupervised)")
    held = lambda text: re.search(r"groups held out \(([^)]*)\)", text).group(1).split(", ")
    held_out = held(svm_out)
    check(held(pca_out) == held_out and len(held_out) == 3,
          f"both runs hold out the same 3 of {PEOPLE} people: {', '.join(held_out)}")
    fs = cv2.FileStorage(os.path.join(work, "pca.yml"), cv2.FILE_STORAGE_READ)
    train_keys = sorted(k for k, v in images.items() if v[2] not in held_out)
    check(int(fs.getNode("samples").real()) == len(train_keys),
          f"the PCA model was fitted on the {len(train_keys)} training images only")
    check(os.path.exists(os.path.join(work, "head_pose.model.classes")),
          "the SVM model names its classes beside it (head_pose.model.classes)")

    # scikit-learn on the same people.
    x_train = np.array([images[k][0].ravel() for k in train_keys], dtype=np.float64)
    y_train = [images[k][1] for k in train_keys]
    pca = PCA(n_components=50, svd_solver="full").fit(x_train)
    # The node's projections are float32 (the saccade vector); libsvm sees them as doubles.
    project = lambda x: pca.transform(x).astype(np.float32).astype(np.float64)
    svc = SVC(C=C, kernel="rbf", gamma=GAMMA).fit(project(x_train), y_train)
    with open(os.path.join(work, "report.json")) as f:
        report = json.load(f)
    ours, theirs, truth = [], [], []
    for r in report["results"]:
        key = os.path.relpath(r["sample"], work) if os.path.isabs(r["sample"]) else r["sample"]
        img, c, person = images[os.path.normpath(key)]
        check_person = person in held_out
        if not check_person:
            failures.append(f"{key} was measured but is not a held-out person")
        ours.append(r["predicted"])
        theirs.append(svc.predict(project(img.ravel()[None, :].astype(np.float64)))[0])
        truth.append(c)
    same = sum(a == b for a, b in zip(ours, theirs))
    check(len(ours) == 3 * PER_CLASS * 3 and same >= len(ours) - 1,
          f"scikit-learn's PCA + SVC predicts {same} of {len(ours)} held-out images as saccade")
    accuracy = sum(a == t for a, t in zip(ours, truth)) / len(ours)
    reference = sum(a == t for a, t in zip(theirs, truth)) / len(theirs)
    check(abs(report["accuracy"] - accuracy) < 1e-12 and accuracy >= 0.9,
          f"held-out accuracy {accuracy:.4f} (scikit-learn {reference:.4f}; the paper 0.9314)")
    expected = confusion_matrix(truth, ours, labels=["A", "B", "C"]).tolist()
    check(report["confusion"] == expected, f"confusion matrix {report['confusion']}")

    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("head-pose training checks passed")


if __name__ == "__main__":
    main()
