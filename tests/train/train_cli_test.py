#!/usr/bin/python3
"""`saccade train` end to end with the test nearest-centroid node: a hand-computed case, then a
libsvm file, a CSV with a header and a folder of images per class (through a config's chain
source -> image_stats -> classifier, split by person), each compared with scikit-learn's
NearestCentroid fitted on the same training split and measured on the same held-out samples;
finally the error messages.

Usage: train_cli_test.py SACCADE_EXE PLUGIN_DIR
"""
import json
import os
import subprocess
import sys
import tempfile

try:
    import cv2
    import numpy as np
    from sklearn.metrics import confusion_matrix
    from sklearn.neighbors import NearestCentroid
except ImportError as e:  # scripts/install-deps.sh installs python3-sklearn, python3-opencv
    print(f"skipped: {e} (install python3-sklearn and python3-opencv)")
    sys.exit(77)

SACCADE, PLUGIN_DIR = sys.argv[1], sys.argv[2]
NODE = "test.train.nearest_centroid"
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def train(*args, cwd):
    env = dict(os.environ, SACCADE_PLUGIN_PATH=PLUGIN_DIR)
    return subprocess.run([SACCADE, "train", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=60)


def fails_with(p, text, what):
    ok = p.returncode != 0 and text in p.stderr
    check(ok, f"{what}: error names it")
    if not ok:
        print(f"     exit {p.returncode}, stderr: {p.stderr.strip()}")


def compare_with_sklearn(report, train_x, train_y, test_x, test_y, what):
    """Fits NearestCentroid on the same training samples and compares every held-out
    prediction, the accuracy and the confusion matrix (class order from the report)."""
    classes = report["classes"]
    reference = NearestCentroid().fit(np.asarray(train_x, np.float64), train_y)
    predicted = list(reference.predict(np.asarray(test_x, np.float64)))
    ours = [r["predicted"] for r in report["results"]]
    check(ours == predicted, f"{what}: every held-out prediction equals scikit-learn's")
    expected_accuracy = float(np.mean(np.asarray(predicted) == np.asarray(test_y)))
    check(abs(report["accuracy"] - expected_accuracy) < 1e-12,
          f"{what}: accuracy {report['accuracy']:.4f} = scikit-learn's {expected_accuracy:.4f}")
    expected = confusion_matrix(test_y, predicted, labels=classes).tolist()
    check(report["confusion"] == expected, f"{what}: confusion matrix = scikit-learn's {expected}")
    check(0.5 < expected_accuracy < 1.0, f"{what}: the data is neither trivial nor hopeless")


with tempfile.TemporaryDirectory() as tmp:
    rng = np.random.default_rng(7)

    # --- Hand-computed: a = (0,0) (2,0) (8,0) -> centroid (10/3, 0); b = (10,0) (12,0) -> (11,0).
    # Nothing held out: measured on the training set, (8,0) is 4.67 from a and 3 from b -> b.
    with open(os.path.join(tmp, "hand.csv"), "w") as f:
        f.write("label,x,y\na,0,0\na,2,0\na,8,0\nb,10,0\nb,12,0\n")
    p = train(NODE, "--features", "hand.csv", "--holdout", "0", "--model", "hand.model",
              "--report", "hand.json", cwd=tmp)
    check(p.returncode == 0, f"hand case runs ({p.stderr.strip()})")
    if p.returncode == 0:
        r = json.load(open(os.path.join(tmp, "hand.json")))
        check(r["evaluated_on"] == "training", "hand case: measured on the training set")
        check(abs(r["accuracy"] - 0.8) < 1e-12, f"hand case: accuracy 0.8 ({r['accuracy']})")
        check(r["confusion"] == [[2, 1], [0, 2]], f"hand case: confusion {r['confusion']}")
        check("training-set accuracy (nothing held out): 0.8000 (4 of 5)" in p.stdout,
              "hand case: accuracy printed")
        lines = p.stdout.splitlines()
        at = lines.index("confusion matrix (rows: true class, columns: predicted class):")
        check(lines[at + 1].split() == ["a", "b"] and lines[at + 2].split() == ["a", "2", "1"]
              and lines[at + 3].split() == ["b", "0", "2"],
              "hand case: matrix printed with class names as row and column labels")
        model = open(os.path.join(tmp, "hand.model")).read().split()
        check(abs(float(model[5]) - 10 / 3) < 1e-6 and float(model[8]) == 11,
              f"hand case: centroids in the saved model ({model})")

    # --- libsvm: three overlapping 4-d blobs, labels 1, 2, 10 (sorted as numbers), sparse.
    centers = {1: [0, 0, 0, 0], 2: [2, 0, 1, 0], 10: [0, 2, 0, 1]}
    rows = []
    for label, c in centers.items():
        for _ in range(40):
            rows.append((label, np.round(rng.normal(c, 1.0), 3)))
    order = rng.permutation(len(rows))
    rows = [rows[i] for i in order]
    with open(os.path.join(tmp, "blobs.libsvm"), "w") as f:
        f.write("# three blobs\n")
        for label, x in rows:
            f.write(" ".join([str(label)] + [f"{j + 1}:{v:g}" for j, v in enumerate(x) if v != 0])
                    + "\n")
    p = train(NODE, "--features", "blobs.libsvm", "--holdout", "0.25", "--seed", "3",
              "--model", "blobs.model", "--report", "blobs.json", cwd=tmp)
    check(p.returncode == 0, f"libsvm runs ({p.stderr.strip()})")
    if p.returncode == 0:
        r = json.load(open(os.path.join(tmp, "blobs.json")))
        check(r["classes"] == ["1", "2", "10"], f"libsvm: numeric labels in numeric order {r['classes']}")
        check(r["heldout_samples"] == 30 and r["train_samples"] == 90,
              "libsvm: a quarter of each class held out (10 of 40)")
        held = {int(s["sample"].rsplit(":", 1)[1]) - 2 for s in r["results"]}  # line 1 = comment
        train_x = [x for i, (_, x) in enumerate(rows) if i not in held]
        train_y = [str(l) for i, (l, _) in enumerate(rows) if i not in held]
        test_idx = [int(s["sample"].rsplit(":", 1)[1]) - 2 for s in r["results"]]
        compare_with_sklearn(r, train_x, train_y, [rows[i][1] for i in test_idx],
                             [str(rows[i][0]) for i in test_idx], "libsvm")

    # --- CSV with a header naming the label column (second), string labels.
    with open(os.path.join(tmp, "pairs.csv"), "w") as f:
        f.write("x1,label,x2,x3\n")
        samples = []
        for label, c in (("cat", [0, 0, 0]), ("dog", [1.5, 1, 0])):
            for _ in range(30):
                x = np.round(rng.normal(c, 1.0), 4)
                samples.append((label, x))
        for label, x in samples:
            f.write(f"{x[0]:g},{label},{x[1]:g},{x[2]:g}\n")
    p = train(NODE, "--features", "pairs.csv", "--holdout", "0.3", "--model", "pairs.model",
              "--report", "pairs.json", cwd=tmp)
    check(p.returncode == 0, f"CSV runs ({p.stderr.strip()})")
    if p.returncode == 0:
        r = json.load(open(os.path.join(tmp, "pairs.json")))
        test_idx = [int(s["sample"].rsplit(":", 1)[1]) - 2 for s in r["results"]]  # line 1: header
        train_idx = [i for i in range(len(samples)) if i not in set(test_idx)]
        compare_with_sklearn(r, [samples[i][1] for i in train_idx], [samples[i][0] for i in train_idx],
                             [samples[i][1] for i in test_idx], [samples[i][0] for i in test_idx], "CSV")

    # --- Images, a folder per class, through source -> image_stats -> classifier, by person.
    images = os.path.join(tmp, "faces")
    features = {}
    for cls, (mean, std) in {"dim": (88, 12), "bright": (100, 12), "busy": (94, 22)}.items():
        os.makedirs(os.path.join(images, cls))
        for person in range(6):
            for k in range(5):
                img = np.clip(rng.normal(mean + 8 * (person - 2.5), std, (24, 32)), 0, 255)
                img = img.astype(np.uint8)
                path = os.path.join(images, cls, f"person{person}_{k}.png")
                cv2.imwrite(path, img)
                v = img.astype(np.float64)
                features[path] = (cls, [v.mean(), v.std()])  # population std, like the node
    with open(os.path.join(tmp, "graph.yaml"), "w") as f:
        f.write("saccade: 1\nname: faces\nnodes:\n"
                "  camera:\n    plugin: test.train.frames\n"
                "  stats:\n    plugin: test.train.image_stats\n    inputs: { image: camera.image }\n"
                "  classifier:\n    plugin: test.train.nearest_centroid\n"
                "    inputs: { features: stats.features }\n"
                "    params: { model: models/faces.model }\n")
    os.makedirs(os.path.join(tmp, "models"))
    p = train("--config", "graph.yaml", "--node", "classifier", "--images", "faces",
              "--group-delimiter", "_", "--holdout", "0.34", "--model", "models/faces.model",
              "--report", "faces.json", cwd=tmp)
    check(p.returncode == 0, f"image folders run ({p.stderr.strip()})")
    if p.returncode == 0:
        r = json.load(open(os.path.join(tmp, "faces.json")))
        check(r["classes"] == ["bright", "busy", "dim"], f"images: classes = folders {r['classes']}")
        held = {os.path.join(tmp, s["sample"]) for s in r["results"]}
        held_people = {os.path.basename(h).split("_")[0] for h in held}
        train_people = {os.path.basename(h).split("_")[0] for h in features if h not in held}
        check(len(held_people) == 2 and not held_people & train_people,
              f"images: 2 of 6 people held out entirely ({sorted(held_people)})")
        check("--set classifier.model=models/faces.model" in p.stdout,
              "images: says how the config uses the model")
        train_paths = [h for h in features if h not in held]
        test_paths = [os.path.join(tmp, s["sample"]) for s in r["results"]]
        compare_with_sklearn(r, [features[h][1] for h in train_paths],
                             [features[h][0] for h in train_paths],
                             [features[h][1] for h in test_paths],
                             [features[h][0] for h in test_paths], "images")

    # --- Errors.
    fails_with(train(NODE, "--images", "nowhere", "--model", "m", cwd=tmp),
               "--images nowhere: no such directory", "missing folder")
    os.makedirs(os.path.join(tmp, "sparse", "full"))
    os.makedirs(os.path.join(tmp, "sparse", "empty"))
    cv2.imwrite(os.path.join(tmp, "sparse", "full", "a.png"), np.zeros((4, 4), np.uint8))
    fails_with(train("--config", "graph.yaml", "--node", "classifier", "--images", "sparse",
                     "--model", "m", cwd=tmp),
               "class 'empty': sparse/empty holds no images", "empty class")
    os.makedirs(os.path.join(tmp, "broken", "x"))
    os.makedirs(os.path.join(tmp, "broken", "y"))
    cv2.imwrite(os.path.join(tmp, "broken", "x", "a.png"), np.zeros((4, 4), np.uint8))
    cv2.imwrite(os.path.join(tmp, "broken", "x", "b.png"), np.zeros((4, 4), np.uint8))
    with open(os.path.join(tmp, "broken", "y", "bad.png"), "w") as f:
        f.write("not a png")
    cv2.imwrite(os.path.join(tmp, "broken", "y", "c.png"), np.zeros((4, 4), np.uint8))
    fails_with(train("--config", "graph.yaml", "--node", "classifier", "--images", "broken",
                     "--holdout", "0", "--model", "m", cwd=tmp),
               "class 'y': broken/y/bad.png", "unreadable image")
    with open(os.path.join(tmp, "short.csv"), "w") as f:
        f.write("a,1,2\nb,3,4\nb,5\n")
    fails_with(train(NODE, "--features", "short.csv", "--model", "m", cwd=tmp),
               "short.csv:3: 2 fields, expected 3 (as on line 1)", "wrong vector length (CSV)")
    with open(os.path.join(tmp, "bad.libsvm"), "w") as f:
        f.write("1 1:0.5 2:1\n2 2:1 1:3\n")
    fails_with(train(NODE, "--features", "bad.libsvm", "--model", "m", cwd=tmp),
               "bad.libsvm:2: '1:3': indices must be strictly ascending", "libsvm index order")
    with open(os.path.join(tmp, "word.csv"), "w") as f:
        f.write("label,x\na,1\nb,two\n")
    fails_with(train(NODE, "--features", "word.csv", "--model", "m", cwd=tmp),
               "word.csv:3: column 2 ('x'): 'two' is not a finite number", "non-numeric feature")
    fails_with(train("test.train.image_stats", "--features", "hand.csv", "--model", "m", cwd=tmp),
               "test.train.image_stats is not trainable: it does not offer the "
               "saccade.ext.train/1 extension", "node without the extension")
    fails_with(train(NODE, "--features", "hand.csv", "--classes", "a", "--model", "m", cwd=tmp),
               "hand.csv:5: label 'b' is not one of --classes", "label outside --classes")
    fails_with(train(NODE, "--features", "hand.csv", "--model", "no/dir/m", cwd=tmp),
               "--model no/dir/m: directory no/dir does not exist", "model directory")
    fails_with(train("--config", "graph.yaml", "--node", "clasifier", "--images", "faces",
                     "--model", "m", cwd=tmp),
               "--node clasifier: graph.yaml has no node of that name; its nodes: camera, "
               "stats, classifier", "unknown node name")

if failures:
    print(f"{len(failures)} failed")
    sys.exit(1)
print("all passed")
