#!/usr/bin/env python3
"""System 3 (BILAS, Frintrop et al. 2005): the pop-out cases of Fig. 5 and §4.2, run end to end
through `saccade run` on small graphs of the nodes configs/frintrop_bilas.yaml uses, on images
generated here.

1. One white object among five black ones of the same contrast on gray (§4.1, Fig. 5 top).
   BILAS (center_surround on_off: the on-off and off-on maps apart, fused by uniqueness): the
   on-off map has 1 peak, the off-on map 5, so w() divides them by 1 and sqrt(5); the white
   square is the first focus, and the black ones follow with 1/sqrt(5) of its saliency.
   The NVT's |c - s| (center_surround abs): one map with 6 equally strong peaks; the white
   square is no more salient than the black ones (within 1 %): no pop-out, whichever of the
   six comes first does so by rounding.
2. Two equally strong peaks (the "eyes of a wolf in the dark", §4.2) in one map next to a map
   with one peak: under w() the two keep 1/sqrt(2) of the single peak's weight and are the
   2nd and 3rd foci; under Itti's N() their map's weight (M - mean of the other maxima)^2 is 0
   and no focus lands on them (the later foci go to the single peak's flanks).

usage: frintrop_popout_test.py SACCADE WORKDIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

import cv2
import numpy as np

GRAY, CONTRAST, SIDE = 128, 64, 17
failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def square_image(path, size, squares):
    """A gray image with SIDE x SIDE squares centred at (x, y) of the given gray levels."""
    w, h = size
    img = np.full((h, w), GRAY, np.uint8)
    for (x, y), level in squares:
        img[y - SIDE // 2:y + SIDE // 2 + 1, x - SIDE // 2:x + SIDE // 2 + 1] = level
    cv2.imwrite(path, img)


def run(saccade, config_text, folder, name):
    config = os.path.join(folder, name + ".yaml")
    with open(config, "w") as f:
        f.write(config_text)
    out = os.path.join(folder, name)
    p = subprocess.run([saccade, "run", config, "--out", out, "-q"], capture_output=True,
                       text=True)
    if p.returncode != 0:
        sys.exit(f"saccade run {config} failed (exit {p.returncode}):\n{p.stdout}{p.stderr}")
    return out


def records(path, port):
    with open(path) as f:
        rows = [json.loads(line) for line in f if line.strip()]
    rows = [r for r in rows if r["port"] == port]
    if len(rows) != 1:
        sys.exit(f"{path}: expected one {port} record, found {len(rows)}")
    return rows[0]


def nearest(obj, centres):
    """Index of the square whose centre is nearest to the focus's peak."""
    px, py = obj["attributes"]["peak_x"], obj["attributes"]["peak_y"]
    return min(range(len(centres)),
               key=lambda i: (centres[i][0] - px) ** 2 + (centres[i][1] - py) ** 2)


POPOUT = """saccade: 1
name: {name}
mode: replay
threads: 1
nodes:
  source:
    plugin: saccade.io.image_sequence_source
    params: {{ path: {image}, format: gray8 }}
  intensity:
    plugin: saccade.saliency.center_surround
    inputs: {{ image: source.image }}
    params: {{ centers: [2, 3, 4], radii: [3, 7], mode: {mode} }}
  intensity_map:
    plugin: saccade.fusion.uniqueness
    inputs:
      in0: intensity.on_off
      in1: {{ from: intensity.off_on, sync: exact }}
    params: {{ peak_fraction: 0.5, scale: inputs_max }}
  foci:
    plugin: saccade.attention.foa
    inputs:
      map: intensity_map.fused
      image: {{ from: source.image, sync: exact }}
    params: {{ max_foci: 10, stop_fraction: 0 }}
  foci_log:
    plugin: saccade.io.jsonl_writer
    inputs: {{ objects: foci.objects }}
    params: {{ path: foci.jsonl }}
  peaks_log:
    plugin: saccade.io.jsonl_writer
    inputs: {{ vector: intensity_map.peaks }}
    params: {{ path: peaks.jsonl }}
"""


def popout(saccade, folder):
    print("Fig. 5 top: one white square among five black ones of equal contrast on gray")
    # 3 x 2 squares 256 px apart (beyond the largest surround, radius 7 at scale 4 = 112 px);
    # the white one last in scan order (bottom right), so that ties do not favour it.
    centres = [(128 + 256 * c, 128 + 256 * r) for r in range(2) for c in range(3)]
    white = len(centres) - 1
    levels = [GRAY - CONTRAST] * len(centres)
    levels[white] = GRAY + CONTRAST
    image = os.path.join(folder, "popout.png")
    square_image(image, (768, 512), list(zip(centres, levels)))

    for mode in ("on_off", "abs"):
        out = run(saccade, POPOUT.format(name="popout_" + mode, image=image, mode=mode), folder,
                  "popout_" + mode)
        foci = records(os.path.join(out, "foci.jsonl"), "objects")["objects"]
        peaks = records(os.path.join(out, "peaks.jsonl"), "vector")["vector"]
        squares = [nearest(f, centres) for f in foci]
        saliency = [f["attributes"]["saliency_peak"] for f in foci]
        print(f"  {mode}: peaks per input {peaks[:2]}, foci on squares {squares}, "
              f"saliency {[round(s, 4) for s in saliency]}")
        check(set(squares) == set(range(6)), f"{mode}: every square gets a focus")
        if set(squares) != set(range(6)):
            continue
        first_other = max(s for s, q in zip(saliency[1:], squares[1:]))
        # each square's saliency: its first (strongest) focus; later ones lie on its flanks
        best = {q: max(s for s, k in zip(saliency, squares) if k == q) for q in range(6)}
        of_white = best[white]
        of_black = [best[q] for q in range(6) if q != white]
        if mode == "on_off":
            # on-off: the white square only; off-on: the five black ones (and the white one's
            # darker surround), as strong, divided by sqrt(5).
            check(peaks[:2] == [1, 5], f"on_off: w() counts 1 and 5 maxima (got {peaks[:2]})")
            check(squares[0] == white, "on_off: the white square is the first focus")
            ratio = max(of_black) / of_white
            check(abs(ratio - 1 / math.sqrt(5)) < 0.03 and abs(min(of_black) / of_white - ratio)
                  < 0.01, f"on_off: each black square has {ratio:.4f} of the white one's "
                  f"saliency = 1/sqrt(5) = 0.4472 (+-0.03)")
            check(first_other <= 0.5 * saliency[0],
                  f"on_off: the white square pops out: every later focus has at most half its "
                  f"saliency ({first_other / saliency[0]:.4f})")
        else:
            # |c - s|: one map (off_on is all zero and skipped) with six equal peaks.
            check(peaks[:2] == [6, 0], f"abs: w() counts 6 maxima in one map (got {peaks[:2]})")
            check(of_white <= 1.01 * max(of_black) and min(of_black) >= 0.99 * of_white,
                  f"abs: the white square ({of_white:.4f}) is no more salient than the black "
                  f"ones ({min(of_black):.4f}-{max(of_black):.4f}, within 1 %): no pop-out, "
                  f"which of the six comes first is a matter of rounding")
            check(first_other >= 0.99 * saliency[0],
                  f"abs: the second focus has {first_other / saliency[0]:.4f} of the first's "
                  f"saliency (>= 0.99)")


TWO_PEAKS = """saccade: 1
name: two_peaks_{fusion}
mode: replay
threads: 1
nodes:
  eyes_source:
    plugin: saccade.io.image_sequence_source
    params: {{ path: {eyes}, format: gray8 }}
  single_source:
    plugin: saccade.io.image_sequence_source
    params: {{ path: {single}, format: gray8 }}
  eyes:
    plugin: saccade.saliency.center_surround
    inputs: {{ image: eyes_source.image }}
  single:
    plugin: saccade.saliency.center_surround
    inputs: {{ image: single_source.image }}
  fused:
    plugin: saccade.fusion.{fusion}
    inputs:
      in0: eyes.on_off
      in1: {{ from: single.on_off, sync: exact }}
  foci:
    plugin: saccade.attention.foa
    inputs:
      map: fused.fused
      image: {{ from: eyes_source.image, sync: exact }}
    params: {{ max_foci: 5, stop_fraction: 0.1 }}
  foci_log:
    plugin: saccade.io.jsonl_writer
    inputs: {{ objects: foci.objects }}
    params: {{ path: foci.jsonl }}
  weights_log:
    plugin: saccade.io.jsonl_writer
    inputs: {{ vector: fused.weights }}
    params: {{ path: weights.jsonl }}
"""


def two_peaks(saccade, folder):
    print("§4.2: two equally strong peaks in one map, one peak in the other")
    eyes_centres = [(128, 128), (384, 128)]
    single_centre = (256, 384)
    eyes = os.path.join(folder, "eyes.png")
    single = os.path.join(folder, "single.png")
    square_image(eyes, (512, 512), [(c, GRAY + CONTRAST) for c in eyes_centres])
    square_image(single, (512, 512), [(single_centre, GRAY + CONTRAST)])
    centres = eyes_centres + [single_centre]

    for fusion in ("uniqueness", "itti_normalize"):
        out = run(saccade, TWO_PEAKS.format(fusion=fusion, eyes=eyes, single=single), folder,
                  "two_peaks_" + fusion)
        foci = records(os.path.join(out, "foci.jsonl"), "objects")["objects"]
        weights = records(os.path.join(out, "weights.jsonl"), "vector")["vector"][:2]
        squares = [nearest(f, centres) for f in foci]
        saliency = [f["attributes"]["saliency_peak"] for f in foci]
        print(f"  {fusion}: weights {[round(w, 4) for w in weights]}, foci on {squares}, "
              f"saliency {[round(s, 4) for s in saliency]}")
        if fusion == "uniqueness":
            check(abs(weights[0] - 1 / math.sqrt(2)) < 1e-4 and abs(weights[1] - 1) < 1e-6,
                  f"w(): weights [1/sqrt(2), 1] (got {weights})")
            check(len(foci) >= 3 and squares[0] == 2 and sorted(squares[1:3]) == [0, 1],
                  "w(): the single peak first, then both eyes")
            if len(foci) >= 3:
                for k in (1, 2):
                    check(abs(saliency[k] / saliency[0] - 1 / math.sqrt(2)) < 0.01,
                          f"w(): eye {k} keeps {saliency[k] / saliency[0]:.4f} = 1/sqrt(2) "
                          f"of the single peak's saliency (+-0.01)")
        else:
            check(weights[0] < 1e-3 and abs(weights[1] - 1) < 1e-3,
                  f"N(): the eyes' map weighs (M - m)^2 = 0, the single peak's 1 (got {weights})")
            check(len(foci) >= 1 and set(squares) == {2},
                  "N(): only the single peak is attended, the eyes never (suppressed)")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-1])
    saccade, folder = sys.argv[1], os.path.abspath(sys.argv[2])
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    popout(saccade, folder)
    two_peaks(saccade, folder)
    if failures:
        print(f"\n{len(failures)} check(s) failed")
        return 1
    print("\nfrintrop_popout: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
