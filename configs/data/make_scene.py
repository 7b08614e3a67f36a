#!/usr/bin/python3
"""Draws configs/data/scene.png, the synthetic image the demo and some tests use.

A small indoor-looking scene (wall, floor, a table, a lamp, a person-like figure) drawn with
OpenCV primitives, so the repository ships no third-party image. Deterministic: the same file
every run. Usage: /usr/bin/python3 configs/data/make_scene.py [OUTPUT.png]
"""
import sys

import cv2
import numpy as np

W, H = 320, 240


def main() -> None:
    out = sys.argv[1] if len(sys.argv) > 1 else __file__.rsplit("/", 1)[0] + "/scene.png"
    img = np.zeros((H, W, 3), np.uint8)
    # Wall with a vertical light falloff, floor below the horizon (BGR colours).
    for y in range(H):
        t = y / H
        img[y, :] = (150 - 40 * t, 170 - 40 * t, 190 - 40 * t) if y < 150 else (60, 90, 120)
    cv2.rectangle(img, (20, 30), (110, 100), (200, 180, 120), -1)     # window
    cv2.rectangle(img, (20, 30), (110, 100), (90, 90, 90), 3)
    cv2.line(img, (65, 30), (65, 100), (90, 90, 90), 2)
    cv2.rectangle(img, (150, 120), (270, 135), (40, 60, 90), -1)      # table top
    cv2.rectangle(img, (158, 135), (166, 190), (40, 60, 90), -1)      # table legs
    cv2.rectangle(img, (254, 135), (262, 190), (40, 60, 90), -1)
    cv2.circle(img, (200, 108), 11, (30, 30, 200), -1)                # red cup: a salient blob
    cv2.rectangle(img, (283, 60), (289, 150), (50, 50, 50), -1)       # lamp
    cv2.ellipse(img, (286, 55), (18, 12), 0, 180, 360, (80, 230, 250), -1)
    cv2.circle(img, (120, 95), 14, (120, 150, 210), -1)               # person: head, body
    cv2.rectangle(img, (104, 112), (136, 185), (140, 70, 40), -1)
    cv2.rectangle(img, (108, 185), (132, 225), (60, 50, 40), -1)
    cv2.imwrite(out, img, [cv2.IMWRITE_PNG_COMPRESSION, 9])


if __name__ == "__main__":
    main()
