#!/usr/bin/python3
"""The averaging of tests/systems/ratajczak2016_eval.py on hand-computed frames.

Each frame is box_overlap's score vector [precision, recall, f, tp, det, truth, counted]. The
four frames below are a hit with P 1, R 1/2, a hit with P 1/2, R 1, a miss and a false alarm,
plus a frame with neither (not counted); the expected means are worked out by hand in the
comments. Also checks the claim the table's F rests on: that the paper's F cells are within a
point of the harmonic mean of their P and R, or above it, which no mean of per-frame F can be.
"""
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from ratajczak2016_eval import ROWS, aggregate, f_of  # noqa: E402

failures = []


def near(a, b, what):
    if not math.isclose(a, b, abs_tol=1e-9):
        failures.append(f"{what}: {a} != {b}")


hit_a = [1.0, 0.5, 2 / 3, 100, 100, 200, 1]    # boxes inside a truth box twice their size
hit_b = [0.5, 1.0, 2 / 3, 100, 200, 100, 1]    # boxes twice the size of the truth box
miss = [0.0, 0.0, 0.0, 0, 0, 300, 1]           # a person, no box
false_alarm = [0.0, 0.0, 0.0, 0, 50, 0, 1]     # boxes, nobody
empty = [1.0, 1.0, 1.0, 0, 0, 0, 0]            # neither: left out of the means
r = aggregate([hit_a, hit_b, miss, false_alarm, empty])

# Macro: P = (1 + 1/2 + 0 + 0) / 4 = 3/8, R = 3/8; F of the means 3/8; mean of per-frame F
# (2/3 + 2/3) / 4 = 1/3.
near(r["macro"][0], 3 / 8, "macro precision")
near(r["macro"][1], 3 / 8, "macro recall")
near(r["macro"][2], 3 / 8, "macro F (of the means)")
near(r["frame_f"], 1 / 3, "mean of the per-frame F")
if (r["counted"], r["frames"]) != (4, 5):
    failures.append(f"counted {r['counted']} of {r['frames']} frames, expected 4 of 5")
# Micro: tp 200, det 350, truth 600.
near(r["micro"][0], 200 / 350, "micro precision")
near(r["micro"][1], 200 / 600, "micro recall")
near(r["micro"][2], f_of(200 / 350, 200 / 600), "micro F")
# Precision over the 3 frames with boxes (1, 1/2, 0), recall over the 3 with a person (1/2, 1, 0).
near(r["defined"][0], 1 / 2, "precision over frames with a detection")
near(r["defined"][1], 1 / 2, "recall over frames with a person")
# The hits: P (1 + 1/2) / 2 = 3/4, R 3/4.
c = r["composition"]
if (c["hits"], c["misses"], c["false_alarms"]) != (2, 1, 1):
    failures.append(f"composition {c}")
near(c["on_hits"][0], 3 / 4, "precision on hits")
near(c["on_hits"][2], 3 / 4, "F on hits")
near(f_of(0.0, 0.0), 0.0, "F of nothing")

# The paper's Table II: every F within 1 point of the harmonic mean of its P and R, except one
# cell that is above it (so not a mean of per-frame F, which concavity keeps at or below).
above = []
for label, _, _, *paper in ROWS:
    if not paper[0]:
        continue
    for j in range(2):
        p, rr, f = paper[0][j], paper[1][j], paper[2][j]
        h = 100 * f_of(p / 100, rr / 100)
        if abs(f - h) > 1.0:
            above.append((label, j, f, round(h, 1)))
            if f < h:
                failures.append(f"paper's {label}: F {f} below the F of P {p}, R {rr} ({h:.1f})")
if [(a[0], a[1]) for a in above] != [("+ Coarse motion", 0)]:
    failures.append(f"paper's cells more than 1 point from the F of their P and R: {above}")

for f in failures:
    print("FAIL:", f)
print("ok" if not failures else f"{len(failures)} failures")
sys.exit(1 if failures else 0)
