#!/usr/bin/python3
"""Reference BILAS feature maps (Frintrop et al. 2005, section 4.1) in numpy and scipy, for the
tests of saccade.saliency.center_surround and saccade.saliency.gabor_orientation.

Written from the paper and the nodes' documented conventions, not from their code: float64,
the pyramid's 5-tap binomial filter with numpy.pad, box means from an integral image (cumsum),
Gabor kernels from their formula correlated by scipy.ndimage, bilinear interpolation by hand.

Usage: bilas_reference.py center_surround IN.f32 ROWS COLS OUT_PREFIX CENTERS RADII MODE
       bilas_reference.py gabor IN.f32 ROWS COLS OUT_PREFIX SCALES WAVELENGTH SIGMA ASPECT SIZE
                          RESPONSE
CENTERS, RADII, SCALES are comma-separated whole numbers. Writes OUT_PREFIX<name>.f32 (float32,
row-major) for each output map: on_off, off_on; o0, o45, o90, o135.
"""
import sys

import numpy as np
from scipy import ndimage

BINOMIAL = np.array([1.0, 4.0, 6.0, 4.0, 1.0]) / 16.0


def pyr_down(a: np.ndarray) -> np.ndarray:
    """5x5 binomial low-pass, borders reflected without repeating the edge, even samples."""
    p = np.pad(a, 2, mode="reflect")
    rows = sum(BINOMIAL[i] * p[i:i + a.shape[0], :] for i in range(5))
    both = sum(BINOMIAL[i] * rows[:, i:i + a.shape[1]] for i in range(5))
    return both[::2, ::2]


def pyramid(a: np.ndarray, top: int) -> list:
    levels = [a]
    for _ in range(top):
        levels.append(pyr_down(levels[-1]))
    return levels


def box_mean_clipped(a: np.ndarray, r: int) -> np.ndarray:
    """Mean over the (2r+1)^2 box around each pixel, counting only pixels inside the image."""
    h, w = a.shape
    integral = np.zeros((h + 1, w + 1))
    integral[1:, 1:] = np.cumsum(np.cumsum(a, axis=0), axis=1)
    y0 = np.maximum(np.arange(h) - r, 0)
    y1 = np.minimum(np.arange(h) + r, h - 1) + 1
    x0 = np.maximum(np.arange(w) - r, 0)
    x1 = np.minimum(np.arange(w) + r, w - 1) + 1
    total = (integral[np.ix_(y1, x1)] - integral[np.ix_(y0, x1)] - integral[np.ix_(y1, x0)] +
             integral[np.ix_(y0, x0)])
    count = np.outer(y1 - y0, x1 - x0)
    return total / count


def upsample(a: np.ndarray, octaves: int, shape: tuple) -> np.ndarray:
    """Bilinear samples of `a` at (y, x) / 2^octaves for the pixels of `shape` (pixel x of a
    scale lies on pixel x * 2 of the next finer one), last row and column replicated."""
    if octaves == 0:
        return a

    def axis(n_src: int, n_dst: int):
        f = np.arange(n_dst) / float(2 ** octaves)
        i0 = np.minimum(np.floor(f).astype(int), n_src - 1)
        t = np.where(i0 >= n_src - 1, 0.0, f - i0)
        i1 = np.minimum(i0 + 1, n_src - 1)
        return i0, i1, t

    y0, y1, ty = axis(a.shape[0], shape[0])
    x0, x1, tx = axis(a.shape[1], shape[1])
    top = a[np.ix_(y0, x0)] * (1 - tx) + a[np.ix_(y0, x1)] * tx
    bottom = a[np.ix_(y1, x0)] * (1 - tx) + a[np.ix_(y1, x1)] * tx
    return top * (1 - ty)[:, None] + bottom * ty[:, None]


def center_surround(image: np.ndarray, centers, radii, mode: str) -> dict:
    levels = pyramid(image, max(centers))
    shape = levels[min(centers)].shape
    on = np.zeros(shape)
    off = np.zeros(shape)
    for c in centers:
        for r in radii:
            d = levels[c] - box_mean_clipped(levels[c], r)
            if mode == "abs":
                on += upsample(np.abs(d), c - min(centers), shape)
            else:
                on += upsample(np.maximum(d, 0), c - min(centers), shape)
                off += upsample(np.maximum(-d, 0), c - min(centers), shape)
    n = len(centers) * len(radii)
    return {"on_off": on / n, "off_on": off / n}


def gabor_kernels(angle_deg: float, wavelength: float, sigma: float, aspect: float, size: int):
    """Even and odd kernels for bars at `angle_deg` counter-clockwise from horizontal on screen
    (rows run down): u across the bars, v along them; even mean-free, both divided by the sum
    of the even kernel's positive taps."""
    r = size // 2
    dy, dx = np.mgrid[-r:r + 1, -r:r + 1].astype(float)
    a = np.deg2rad(angle_deg)
    u = dx * np.sin(a) + dy * np.cos(a)
    v = -dx * np.cos(a) + dy * np.sin(a)
    envelope = np.exp(-(u ** 2 + (aspect * v) ** 2) / (2 * sigma ** 2))
    even = envelope * np.cos(2 * np.pi * u / wavelength)
    odd = envelope * np.sin(2 * np.pi * u / wavelength)
    even -= even.mean()
    odd -= odd.mean()
    gain = 1.0 / even[even > 0].sum()
    return even * gain, odd * gain


def gabor(image: np.ndarray, scales, wavelength, sigma, aspect, size, response) -> dict:
    levels = pyramid(image, max(scales))
    shape = levels[min(scales)].shape
    out = {}
    for angle in (0, 45, 90, 135):
        even, odd = gabor_kernels(angle, wavelength, sigma, aspect, size)
        total = np.zeros(shape)
        for s in scales:
            e = ndimage.correlate(levels[s], even, mode="mirror")
            if response == "energy":
                o = ndimage.correlate(levels[s], odd, mode="mirror")
                m = np.hypot(e, o)
            else:
                m = np.abs(e)
            total += upsample(m, s - min(scales), shape)
        out["o%d" % angle] = total / len(scales)
    return out


def whole_numbers(text: str) -> list:
    return sorted(int(t) for t in text.split(","))


def main() -> None:
    kind, path, rows, cols, prefix = sys.argv[1:6]
    image = np.fromfile(path, dtype=np.float32).astype(np.float64).reshape(int(rows), int(cols))
    if kind == "center_surround":
        maps = center_surround(image, whole_numbers(sys.argv[6]), whole_numbers(sys.argv[7]),
                               sys.argv[8])
    else:
        maps = gabor(image, whole_numbers(sys.argv[6]), float(sys.argv[7]), float(sys.argv[8]),
                     float(sys.argv[9]), int(sys.argv[10]), sys.argv[11])
    for name, m in maps.items():
        m.astype(np.float32).tofile(prefix + name + ".f32")


if __name__ == "__main__":
    main()
