# Reference for saccade.features.gist (gist_test.cpp runs it with /usr/bin/python3): the same
# 1196 features computed the plain way, each filter an explicit kernel applied with
# cv2.filter2D (border replicated), each patch moment a numpy mean over the patch's pixels; no
# integral image, no shared code with the node.
#
#   gist_reference.py IMAGE ROWS COLS FORMAT WIDTH HEIGHT OUT
# IMAGE: raw pixels, FORMAT gray32f (float32, [0, 1]), gray8 or bgr8 (uint8); the image is
# converted to gray in [0, 1] and resized to WIDTH x HEIGHT (cv2.INTER_AREA) when its size
# differs. OUT: the 1196 features as float32.
import sys

import cv2
import numpy as np


def edge_kernel(size, degrees):
    """cos(theta) * (box above - box below) + sin(theta) * (box left - box right), box means."""
    h = (size - 1) // 2
    dy = np.zeros((size, size))
    dy[:h, :] = 1.0 / (size * h)
    dy[h + 1:, :] = -1.0 / (size * h)
    dx = dy.T
    t = np.radians(degrees)
    return np.cos(t) * dy + np.sin(t) * dx


def corner_kernel():
    k = np.zeros((5, 5))
    k[:2, :2] = k[3:, 3:] = 1.0 / 8  # top-left, bottom-right quadrant means, halved
    k[:2, 3:] = k[3:, :2] = -1.0 / 8
    return k


KERNELS = [np.ones((1, 1))]  # intensity
KERNELS += [edge_kernel(s, d) for s, d in [(3, 0), (3, 90), (5, 0), (5, 45), (5, 90), (5, 135),
                                           (7, 0), (7, 45), (7, 90), (7, 135), (9, 0)]]
KERNELS += [corner_kernel()]


def patches(width, height):
    """(x0, x1, y0, y1) of the 46 patches in index order."""
    out = []
    for n in (1, 2, 3, 4):
        for r in range(n):
            for c in range(n):
                out.append((c * width // n, (c + 1) * width // n, r * height // n,
                            (r + 1) * height // n))
    for r in range(8):
        out.append((0, width, r * height // 8, (r + 1) * height // 8))
    for c in range(8):
        out.append((c * width // 8, (c + 1) * width // 8, 0, height))
    return out


def gist(gray):
    height, width = gray.shape
    features = []
    for kernel in KERNELS:
        r = cv2.filter2D(gray, cv2.CV_64F, kernel, borderType=cv2.BORDER_REPLICATE)
        for x0, x1, y0, y1 in patches(width, height):
            p = r[y0:y1, x0:x1]
            features += [np.mean(p ** 2), np.mean(p ** 4)]
    assert len(features) == 1196
    return np.array(features)


def main():
    path, rows, cols, fmt, width, height, out = sys.argv[1:8]
    rows, cols, width, height = int(rows), int(cols), int(width), int(height)
    if fmt == "gray32f":
        gray = np.fromfile(path, dtype=np.float32).reshape(rows, cols)
    elif fmt == "gray8":
        gray = np.fromfile(path, dtype=np.uint8).reshape(rows, cols).astype(np.float32) / 255
    elif fmt == "bgr8":
        bgr = np.fromfile(path, dtype=np.uint8).reshape(rows, cols, 3)
        gray = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY).astype(np.float32) / 255
    else:
        raise SystemExit("unknown format " + fmt)
    if (cols, rows) != (width, height):
        gray = cv2.resize(gray, (width, height), interpolation=cv2.INTER_AREA)
    gist(gray.astype(np.float64)).astype(np.float32).tofile(out)


if __name__ == "__main__":
    main()
