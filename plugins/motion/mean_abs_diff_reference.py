#!/usr/bin/python3
"""Reference fine motion for the node's tests: the N x N box mean of |a - b| in plain numpy.

Usage: mean_abs_diff_reference.py A.f32 B.f32 ROWS COLS N OUT.f32
A and B hold ROWS*COLS float32 values (row-major). The border reflects without repeating the
edge pixel (numpy.pad mode "reflect", OpenCV's BORDER_REFLECT_101).
"""
import sys

import numpy as np


def main() -> None:
    rows, cols, n = int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
    a = np.fromfile(sys.argv[1], dtype=np.float32).astype(np.float64).reshape(rows, cols)
    b = np.fromfile(sys.argv[2], dtype=np.float32).astype(np.float64).reshape(rows, cols)
    d = np.pad(np.abs(a - b), n // 2, mode="reflect")
    out = np.zeros((rows, cols))
    for dy in range(n):
        for dx in range(n):
            out += d[dy:dy + rows, dx:dx + cols]
    (out / (n * n)).astype(np.float32).tofile(sys.argv[6])


if __name__ == "__main__":
    main()
