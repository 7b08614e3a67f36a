#!/usr/bin/python3
"""References for the AdaBoost tests: a plain numpy discrete AdaBoost, and scikit-learn's.

Usage:
  adaboost_reference.py numpy DIR ROUNDS
      reads DIR/X.f32 (float32, n x f), DIR/y.u32 (uint32 labels), DIR/shape.txt ("n f k");
      one-vs-all over k classes (k = 2: one classifier, class 1 against class 0); writes
      DIR/numpy_stumps.txt ("class feature threshold polarity alpha error" per round) and
      DIR/numpy_scores.f64 (n x k margins sum(alpha (2h - 1)) / sum(alpha); for k = 2 the
      margins are [-m, m]).
  adaboost_reference.py sklearn DIR ROUNDS SEED
      makes binary data (n 400, 8 binary features, each a noisy copy of the label or of its
      negation), writes DIR/X.f32, DIR/y.u32, DIR/shape.txt, fits
      AdaBoostClassifier(DecisionTreeClassifier(max_depth=1), algorithm="SAMME") and writes
      DIR/sklearn_stumps.txt ("1 feature threshold polarity alpha") and
      DIR/sklearn_scores.f64 (n decision_function values).
The stumps vote for their class when polarity * x < polarity * threshold.
"""
import sys

import numpy as np


def numpy_adaboost(X, y, rounds):
    """One binary strong classifier (y in {0, 1}): each round the stump of least weighted
    error over every feature, threshold midway between consecutive distinct values, polarity."""
    n, f = X.shape
    w = np.full(n, 1.0 / n)
    out = []
    for _ in range(rounds):
        best = None
        for j in range(f):
            order = np.argsort(X[:, j], kind="stable")
            xs, ys, ws = X[order, j], y[order], w[order]
            below_pos = np.cumsum(ws * ys)[:-1]
            below_neg = np.cumsum(ws * (1 - ys))[:-1]
            total_pos, total_neg = (ws * ys).sum(), (ws * (1 - ys)).sum()
            theta = (0.5 * xs[:-1].astype(np.float64) + 0.5 * xs[1:]).astype(np.float32)
            valid = (xs[:-1] < theta) & (theta < xs[1:])
            for err, p in ((below_neg + total_pos - below_pos, 1),
                           (below_pos + total_neg - below_neg, -1)):
                err = np.where(valid, err, np.inf)
                k = int(np.argmax(err <= err.min() + 1e-12))  # ties: the lowest threshold
                if best is None or err[k] < best[0] - 1e-12:
                    best = (err[k], j, theta[k], p)
        err, j, theta, p = best
        if not err < 0.5:
            break
        e = max(err, 1e-10)
        alpha = np.log((1 - e) / e)
        out.append((j, float(theta), p, alpha, err))
        if err <= 0:
            break
        h = (p * X[:, j] < p * theta).astype(int)
        w = w * np.exp(alpha * (h != y))
        w /= w.sum()
    return out


def margins(X, stumps):
    total = sum(a for _, _, _, a, *_ in stumps)
    s = np.zeros(X.shape[0])
    for j, theta, p, a, *_ in stumps:
        s += a * np.where(p * X[:, j] < p * np.float32(theta), 1.0, -1.0)
    return s / total


def run_numpy(d, rounds):
    n, f, k = (int(v) for v in open(f"{d}/shape.txt").read().split())
    X = np.fromfile(f"{d}/X.f32", dtype=np.float32).reshape(n, f)
    y = np.fromfile(f"{d}/y.u32", dtype=np.uint32).astype(int)
    classes = [1] if k == 2 else list(range(k))
    scores = np.zeros((n, k))
    with open(f"{d}/numpy_stumps.txt", "w") as out:
        for u in classes:
            stumps = numpy_adaboost(X, (y == u).astype(int), rounds)
            for j, theta, p, a, e in stumps:
                out.write(f"{u} {j} {theta!r} {p} {a!r} {e!r}\n")
            scores[:, u] = margins(X, stumps)
    if k == 2:
        scores[:, 0] = -scores[:, 1]
    scores.tofile(f"{d}/numpy_scores.f64")


def run_sklearn(d, rounds, seed):
    from sklearn.ensemble import AdaBoostClassifier
    from sklearn.tree import DecisionTreeClassifier
    rng = np.random.default_rng(seed)
    n, f = 400, 8
    y = (rng.random(n) < 0.5).astype(int)
    X = np.empty((n, f), np.float32)
    for j in range(f):
        flip = rng.random(n) < (0.1 + 0.04 * j)
        X[:, j] = np.where(flip, 1 - y, y) if j % 2 == 0 else np.where(flip, y, 1 - y)
    X.tofile(f"{d}/X.f32")
    y.astype(np.uint32).tofile(f"{d}/y.u32")
    open(f"{d}/shape.txt", "w").write(f"{n} {f} 2\n")
    model = AdaBoostClassifier(DecisionTreeClassifier(max_depth=1), n_estimators=rounds,
                               algorithm="SAMME", random_state=0).fit(X, y)
    with open(f"{d}/sklearn_stumps.txt", "w") as out:
        for est, alpha in zip(model.estimators_, model.estimator_weights_):
            t = est.tree_
            left_class = est.classes_[int(np.argmax(t.value[1][0]))]
            p = 1 if left_class == 1 else -1
            out.write(f"1 {int(t.feature[0])} {float(t.threshold[0])!r} {p} {float(alpha)!r}\n")
    model.decision_function(X).astype(np.float64).tofile(f"{d}/sklearn_scores.f64")


if __name__ == "__main__":
    if sys.argv[1] == "numpy":
        run_numpy(sys.argv[2], int(sys.argv[3]))
    else:
        run_sklearn(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
