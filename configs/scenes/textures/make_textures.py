#!/usr/bin/python3
"""Draws the image textures of the scenes in configs/scenes: posters and signs.

Drawn with OpenCV primitives so the repository ships no third-party image; small (a few KB
each) and deterministic: the same files every run.
Usage: /usr/bin/python3 configs/scenes/textures/make_textures.py [OUTPUT_DIR]
"""
import os
import sys

import cv2
import numpy as np

FONT = cv2.FONT_HERSHEY_SIMPLEX


def centered_text(img, text, y, scale, color, thickness):
    (w, _), _ = cv2.getTextSize(text, FONT, scale, thickness)
    cv2.putText(img, text, ((img.shape[1] - w) // 2, y), FONT, scale, color, thickness, cv2.LINE_AA)


def poster_mountains():
    """A landscape poster (portrait, 0.6 x 0.8 m): sky, sun, mountains, a lake, a title."""
    h, w = 240, 180
    img = np.zeros((h, w, 3), np.uint8)
    img[:] = (215, 170, 120)  # sky (BGR)
    cv2.circle(img, (130, 60), 22, (90, 210, 250), -1)
    cv2.fillPoly(img, [np.array([[0, 160], [55, 80], [100, 150], [140, 95], [180, 150], [180, 170],
                                 [0, 170]])], (90, 110, 80))
    cv2.fillPoly(img, [np.array([[55, 80], [68, 98], [42, 98]])], (245, 245, 245))
    img[170:205] = (150, 110, 60)  # lake
    for y in range(176, 205, 7):
        cv2.line(img, (20 + y % 13, y), (160 - y % 11, y), (190, 150, 100), 1)
    img[205:] = (40, 40, 40)
    centered_text(img, "ALPS", 230, 0.7, (255, 255, 255), 2)
    cv2.rectangle(img, (0, 0), (w - 1, h - 1), (30, 30, 30), 3)
    return img


def poster_abstract():
    """An abstract poster (landscape, 0.9 x 0.6 m): colored blocks and circles, strong edges."""
    h, w = 160, 240
    img = np.full((h, w, 3), (235, 235, 230), np.uint8)
    cv2.rectangle(img, (15, 15), (110, 100), (40, 40, 200), -1)
    cv2.rectangle(img, (125, 15), (225, 60), (200, 120, 30), -1)
    cv2.circle(img, (175, 110), 35, (40, 180, 230), -1)
    cv2.circle(img, (60, 125), 22, (30, 30, 30), -1)
    cv2.line(img, (0, 145), (w, 70), (20, 20, 20), 4)
    cv2.rectangle(img, (0, 0), (w - 1, h - 1), (20, 20, 20), 3)
    return img


def sign_exit():
    """An emergency-exit sign (0.4 x 0.2 m): white running figure and arrow on green."""
    h, w = 100, 200
    img = np.full((h, w, 3), (60, 150, 20), np.uint8)
    cv2.rectangle(img, (4, 4), (w - 5, h - 5), (255, 255, 255), 3)
    centered_text(img, "EXIT", 62, 1.2, (255, 255, 255), 3)
    cv2.arrowedLine(img, (150, 80), (185, 80), (255, 255, 255), 3, tipLength=0.4)
    return img


def sign_room():
    """A room number plate (0.3 x 0.15 m): dark text on white."""
    h, w = 80, 160
    img = np.full((h, w, 3), (245, 245, 245), np.uint8)
    cv2.rectangle(img, (3, 3), (w - 4, h - 4), (60, 60, 60), 2)
    centered_text(img, "B 104", 52, 1.0, (40, 40, 40), 2)
    return img


def sign_warning():
    """A warning triangle (0.3 x 0.3 m): black on yellow."""
    s = 120
    img = np.full((s, s, 3), (20, 200, 250), np.uint8)
    triangle = np.array([[60, 12], [110, 105], [10, 105]])
    cv2.polylines(img, [triangle], True, (20, 20, 20), 6, cv2.LINE_AA)
    cv2.line(img, (60, 45), (60, 80), (20, 20, 20), 7)
    cv2.circle(img, (60, 93), 5, (20, 20, 20), -1)
    return img


def main() -> None:
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    images = {
        "poster_mountains.png": poster_mountains(),
        "poster_abstract.png": poster_abstract(),
        "sign_exit.png": sign_exit(),
        "sign_room.png": sign_room(),
        "sign_warning.png": sign_warning(),
    }
    for name, img in images.items():
        cv2.imwrite(os.path.join(out, name), img, [cv2.IMWRITE_PNG_COMPRESSION, 9])


if __name__ == "__main__":
    main()
