#!/usr/bin/python3
"""Reference spectral residual saliency (Hou & Zhang 2007) in plain numpy, for the node's tests.

Usage: spectral_residual_reference.py IN.f32 SIZE OUT.f32 [MEAN_SIZE BLUR_SIZE [MAGNITUDE]]
IN.f32 holds SIZE*SIZE float32 gray values (row-major); OUT.f32 receives the map, min-max
normalized to [0, 1]. MAGNITUDE: power (|IFFT|², Hou & Zhang; default) or amplitude
(|IFFT|). Computed in float64 with numpy.fft; filters written out with numpy.pad
(box mean: replicated border; Gaussian: reflected border without repeating the edge).
"""
import sys

import numpy as np


def box_mean(a: np.ndarray, n: int) -> np.ndarray:
    r = n // 2
    p = np.pad(a, r, mode="edge")
    out = np.zeros_like(a)
    for dy in range(n):
        for dx in range(n):
            out += p[dy:dy + a.shape[0], dx:dx + a.shape[1]]
    return out / (n * n)


def gaussian(a: np.ndarray, n: int) -> np.ndarray:
    r = n // 2
    sigma = 0.3 * ((n - 1) * 0.5 - 1) + 0.8
    k = np.exp(-(np.arange(-r, r + 1) ** 2) / (2 * sigma * sigma))
    k /= k.sum()
    p = np.pad(a, r, mode="reflect")
    rows = sum(k[i] * p[:, i:i + a.shape[1]] for i in range(n))
    return sum(k[i] * rows[i:i + a.shape[0], :] for i in range(n))


def spectral_residual(gray: np.ndarray, mean_size: int = 3, blur_size: int = 7,
                      magnitude: str = "power") -> np.ndarray:
    spectrum = np.fft.fft2(gray)
    amplitude = np.abs(spectrum)
    amplitude = np.maximum(amplitude, amplitude.max() * 1e-4)
    log_amplitude = np.log(amplitude)
    residual = log_amplitude - box_mean(log_amplitude, mean_size)
    phase = np.angle(spectrum)
    back = np.fft.ifft2(np.exp(residual + 1j * phase))
    saliency = np.abs(back) ** (2 if magnitude == "power" else 1)
    if blur_size > 1:
        saliency = gaussian(saliency, blur_size)
    return (saliency - saliency.min()) / (saliency.max() - saliency.min())


def main() -> None:
    size = int(sys.argv[2])
    gray = np.fromfile(sys.argv[1], dtype=np.float32).astype(np.float64).reshape(size, size)
    mean_size = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    blur_size = int(sys.argv[5]) if len(sys.argv) > 5 else 7
    magnitude = sys.argv[6] if len(sys.argv) > 6 else "power"
    spectral_residual(gray, mean_size, blur_size, magnitude).astype(np.float32).tofile(sys.argv[3])


if __name__ == "__main__":
    main()
