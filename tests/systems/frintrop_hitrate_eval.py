#!/usr/bin/python3
"""The comparison of the two laser modes of Frintrop et al. 2005 (§5.2) on simulated scans with
truth: the fraction of truth objects hit within the first k foci (k = 1, 3, 5) for depth only,
reflectance only and both modes combined, with BILAS's w() and with Itti's N() in its place.

    /usr/bin/python3 tests/systems/frintrop_hitrate_eval.py build/bin/saccade table.md
    /usr/bin/python3 tests/systems/frintrop_hitrate_eval.py build/bin/saccade table.md --quick
    /usr/bin/python3 tests/systems/frintrop_hitrate_eval.py build/bin/saccade table.md \\
        --images docs/images

1. Records one 361 x 210 scan per viewpoint (configs/scenes/eval/frintrop/*.yaml, every file
   but the base) and seed with saccade.drivers.sick3d (organized PCD and the truth port as JSON
   lines), and joins them into one recording (scan k at k * 2 s).
2. Runs the system config configs/frintrop_bilas.yaml unchanged on that recording with the file
   backend, once per mode, the modes switched by `--set` only:
     depth only        reflectance_image.full_scale=1e9 (every reflectance renders as 0: the
                       reflectance maps are all zero, which every fusion skips, so S = S_depth)
     reflectance only  depth_image.max_range=0.01 (nothing within 1 cm of the scanner: the
                       depth image is all 0, so S = S_reflectance)
     both              the config as it is.
   The N() rows run a copy of the config generated here (written next to the results) with
   saccade.fusion.itti_normalize, with its own default params, in place of every
   saccade.fusion.uniqueness — --set cannot exchange a plugin.
3. Scores the foci (the JSON lines of the config's focus log) against the truth boxes.

Truth objects: the solids of the scan's truth (boxes in scan pixels) that are at least 30 %
visible (VISIBILITY_MIN); walls, floor and ceiling are no objects. A focus *hits* an object when
the centre of its ellipse lies inside the object's truth box grown by 4 px on every side (one
pixel of the scale-2 saliency map the foci are found on): the "centre" criterion of the tables.
The looser "overlap" criterion (the focus's bounding box intersects the truth box) is given in
parentheses. An object is found within k foci when one of the first k hits it.

Writes the tables as markdown (and prints them). Exits with status 1 when the combined mode's
k = 5 centre hit rate with w() is below ACCEPT_COMBINED_K5 (full run) or ACCEPT_COMBINED_K5_QUICK
(--quick), a margin below the figures documented in docs/systems.md.
"""

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
SYSTEM_CONFIG = ROOT / "configs" / "frintrop_bilas.yaml"
SCENE_DIR = ROOT / "configs" / "scenes" / "eval" / "frintrop"
BASES = {"office_base"}            # scene files that are bases of others, not viewpoints
QUICK_SCENES = ["office_door", "office_south", "corridor_north", "apartment_living"]
SECOND_SEED_OFFSET = 1000          # seed 2 of a viewpoint = its file's seed + this
SCAN_TIME = 2.0
VISIBILITY_MIN = 0.3
CENTRE_MARGIN_PX = 4.0
KS = (1, 3, 5)

UNIQUENESS, ITTI = "saccade.fusion.uniqueness", "saccade.fusion.itti_normalize"
MODES = {
    "depth": ["reflectance_image.full_scale=1e9"],
    "reflectance": ["depth_image.max_range=0.01"],
    "both": [],
}
MODE_TITLES = {"depth": "depth only", "reflectance": "reflectance only", "both": "both modes"}
FUSION_TITLES = {"w": "w() (BILAS)", "N": "N() (Itti)"}

# Documented in docs/systems.md ("Hit rates of the foci (§5.2)"); the checks leave a margin of
# 0.1 below the measured figures (0.37 full, 0.35 quick: 150 and 34 objects), so that a change
# of float rounding passes and a broken mode or fusion does not.
ACCEPT_COMBINED_K5 = 0.27
ACCEPT_COMBINED_K5_QUICK = 0.25

RECORD = """saccade: 1
name: frintrop_hitrate_record
nodes:
  laser:
    plugin: saccade.drivers.sick3d
    params: {{ backend: sim, scene: {scene}, seed: {seed}, points: "361", slices: "210",
              scan_time: {scan_time}, end: {scan_time} }}
  scans:
    plugin: saccade.io.pcd_writer
    inputs: {{ points: laser.points }}
    params: {{ path: "scan_{{index:06}}.pcd", encoding: binary }}
  truth:
    plugin: saccade.io.jsonl_writer
    inputs: {{ text: laser.truth }}
    params: {{ path: truth.jsonl }}
"""


def fail(message):
    print(f"frintrop_hitrate_eval: error: {message}", file=sys.stderr)
    sys.exit(2)


def run(cmd, what):
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"{what} failed (exit {p.returncode}): {' '.join(map(str, cmd))}\n"
             f"{p.stdout}{p.stderr}")
    return p.stdout


def viewpoints(names):
    files = sorted(p for p in SCENE_DIR.glob("*.yaml") if p.stem not in BASES)
    if names:
        known = {p.stem: p for p in files}
        missing = [n for n in names if n not in known]
        if missing:
            fail(f"no scene {missing} in {SCENE_DIR}; there are {sorted(known)}")
        files = [known[n] for n in names]
    if not files:
        fail(f"no scene files in {SCENE_DIR}")
    return files


def record(saccade, scenes, seeds, work):
    """One scan per scene and seed, joined into work/scans (scan k at k * SCAN_TIME). Returns
    the recording's folder, its truth file and the list of (scene, seed) per scan."""
    joined = work / "scans"
    joined.mkdir()
    truth_lines, index = [], []
    for scene in scenes:
        base_seed = yaml.safe_load(scene.read_text()).get("seed", 1)
        for s in range(seeds):
            seed = base_seed + s * SECOND_SEED_OFFSET
            folder = work / "record" / f"{scene.stem}_{seed}"
            folder.mkdir(parents=True)
            config = folder / "record.yaml"
            config.write_text(RECORD.format(scene=scene, seed=seed, scan_time=SCAN_TIME))
            run([saccade, "run", config, "--out", folder, "-q"], f"recording {scene.name}")
            lines = (folder / "truth.jsonl").read_text().splitlines()
            records = [json.loads(line) for line in lines]
            pcds = sorted(folder.glob("scan_*.pcd"))
            if len(records) != 1 or len(pcds) != 1:
                fail(f"{scene.name}: expected one scan and one truth record, got {len(pcds)} "
                     f"and {len(records)} in {folder}")
            k = len(index)
            shutil.move(str(pcds[0]), joined / f"scan_{k:06d}.pcd")
            rec = records[0]
            rec["timestamp_ns"], rec["seq"] = int(round(k * SCAN_TIME * 1e9)), k
            truth_lines.append(json.dumps(rec))
            index.append((scene.stem, seed, json.loads(rec["text"])))
    truth = work / "truth.jsonl"
    truth.write_text("\n".join(truth_lines) + "\n")
    return joined, truth, index


def itti_config(work):
    """The system config with Itti's N() (its default params) in place of every w() fusion."""
    config = yaml.safe_load(SYSTEM_CONFIG.read_text())
    swapped = 0
    for spec in config["nodes"].values():
        if spec.get("plugin") == UNIQUENESS:
            spec["plugin"] = ITTI
            spec.pop("params", None)
            swapped += 1
        for key, value in (spec.get("params") or {}).items():
            # relative paths of the config resolve against its own folder
            if key in ("scene", "model") and isinstance(value, str) and not os.path.isabs(value):
                spec["params"][key] = str((SYSTEM_CONFIG.parent / value).resolve())
    if swapped == 0:
        fail(f"{SYSTEM_CONFIG}: no {UNIQUENESS} node to exchange")
    path = work / "frintrop_bilas_itti.yaml"
    path.write_text(f"# Generated by tests/systems/frintrop_hitrate_eval.py from "
                    f"configs/frintrop_bilas.yaml: {ITTI} in place of {UNIQUENESS}\n"
                    + yaml.safe_dump(config, sort_keys=False))
    return path


def focus_log(config_path):
    """Output path of the JSON-lines writer of the foci (relative to --out), and the focus node."""
    nodes = yaml.safe_load(pathlib.Path(config_path).read_text())["nodes"]
    foa = [n for n, s in nodes.items() if s.get("plugin") == "saccade.attention.foa"]
    if len(foa) != 1:
        fail(f"{config_path}: expected one saccade.attention.foa node, found {foa}")
    for spec in nodes.values():
        if spec.get("plugin") != "saccade.io.jsonl_writer":
            continue
        for edge in (spec.get("inputs") or {}).values():
            source = edge if isinstance(edge, str) else edge.get("from", "")
            if source.split(".")[0] == foa[0]:
                return spec["params"]["path"], foa[0]
    fail(f"{config_path}: no saccade.io.jsonl_writer logs the foci of '{foa[0]}'")


def run_mode(saccade, config, scans, truth, mode, out):
    log, foa = focus_log(config)
    cmd = [saccade, "run", config, "--out", out, "-q",
           "--set", "scanner.backend=file", "--set", f"scanner.pcd={scans}",
           "--set", f"scanner.truth={truth}"]
    for s in MODES[mode]:
        cmd += ["--set", s]
    run(cmd, f"the {mode} run")
    foci = []
    for line in (pathlib.Path(out) / log).read_text().splitlines():
        record = json.loads(line)
        if "objects" in record:
            foci.append(sorted(record["objects"], key=lambda o: o["attributes"]["rank"]))
    return foci


def truth_objects(truth):
    return [s for s in truth.get("solids", []) if s.get("visibility", 0) >= VISIBILITY_MIN]


def hits(focus, box):
    fx, fy, fw, fh = focus["box"]
    x, y, w, h = box
    cx, cy = fx + fw / 2, fy + fh / 2
    m = CENTRE_MARGIN_PX
    centre = x - m <= cx <= x + w + m and y - m <= cy <= y + h + m
    overlap = fx < x + w and x < fx + fw and fy < y + h and y < fy + fh
    return centre, overlap


def first_hits(foci, index):
    """{(scan, object id): (rank of the first centre hit or None, same for overlap, label)}."""
    found = {}
    if len(foci) != len(index):
        fail(f"{len(foci)} scans of foci for {len(index)} scans recorded")
    for k, (scan_foci, (_, _, truth)) in enumerate(zip(foci, index)):
        for obj in truth_objects(truth):
            centre = overlap = None
            for rank, focus in enumerate(scan_foci):
                c, o = hits(focus, obj["box"])
                if c and centre is None:
                    centre = rank
                if o and overlap is None:
                    overlap = rank
            found[(k, obj["id"])] = (centre, overlap, obj["label"])
    return found


def rate(found, k, which):
    n = len(found)
    return sum(1 for v in found.values() if v[which] is not None and v[which] < k) / n if n else 0.0


def markdown(results, index, seeds, scenes):
    n_objects = len(next(iter(results.values())))
    labels = sorted({v[2] for v in next(iter(results.values())).values()})
    out = [f"{len(index)} scans ({len(scenes)} viewpoints x {seeds} seed"
           f"{'s' if seeds > 1 else ''}), {n_objects} truth objects (at least "
           f"{int(VISIBILITY_MIN * 100)} % visible). Fraction of the objects hit within the first "
           f"k foci: focus centre in the truth box grown by {CENTRE_MARGIN_PX:g} px (in "
           f"parentheses: focus box overlapping the truth box).", ""]
    out.append("| fusion | mode | k = 1 | k = 3 | k = 5 |")
    out.append("|---|---|---|---|---|")
    for (fusion, mode), found in results.items():
        cells = [f"{rate(found, k, 0):.2f} ({rate(found, k, 1):.2f})" for k in KS]
        out.append(f"| {FUSION_TITLES[fusion]} | {MODE_TITLES[mode]} | " + " | ".join(cells) + " |")
    out.append("")
    out.append("Per class, w(), k = 5, centre criterion (objects found / objects):")
    out.append("")
    out.append("| class | objects | depth only | reflectance only | both modes |")
    out.append("|---|---|---|---|---|")
    for label in labels:
        row = [label]
        for mode in MODES:
            found = results[("w", mode)]
            of = [v for v in found.values() if v[2] == label]
            if len(row) == 1:
                row.append(str(len(of)))
            row.append(str(sum(1 for v in of if v[0] is not None and v[0] < 5)))
        out.append("| " + " | ".join(row) + " |")
    out.append("")
    def hit(found, key):  # found within 5 foci, centre criterion
        return found[key][0] is not None and found[key][0] < 5

    for fusion in sorted({f for f, _ in results}, key=lambda f: f != "w"):
        d, r, b = (results[(fusion, m)] for m in ("depth", "reflectance", "both"))
        only_d = [key for key in d if hit(d, key) and not hit(r, key)]
        only_r = [key for key in d if hit(r, key) and not hit(d, key)]
        union = [key for key in d if hit(d, key) or hit(r, key)]
        in_both = sum(1 for key in union if hit(b, key))
        extra = sum(1 for key in d if hit(b, key) and not (hit(d, key) or hit(r, key)))

        def names(keys):
            counts = {}
            for key in keys:
                scene = index[key[0]][0]
                counts.setdefault(f"{key[1]} ({scene})", 0)
                counts[f"{key[1]} ({scene})"] += 1
            return ", ".join(f"{n}{' x' + str(c) if c > 1 else ''}"
                             for n, c in sorted(counts.items())) or "none"
        out.append(f"{FUSION_TITLES[fusion]}, within 5 foci: {len(only_d)} objects found by the "
                   f"depth mode and missed by the reflectance mode: {names(only_d)}.")
        out.append("")
        out.append(f"{FUSION_TITLES[fusion]}, within 5 foci: {len(only_r)} found by the "
                   f"reflectance mode and missed by the depth mode: {names(only_r)}.")
        out.append("")
        out.append(f"{FUSION_TITLES[fusion]}, within 5 foci: of the {len(union)} objects either "
                   f"mode finds alone, both modes combined find {in_both}; combined they find "
                   f"{extra} that neither finds alone.")
        out.append("")
    return "\n".join(out)


def figure(out_dir, index, scan, path):
    """Depth image with the depth-only foci, reflectance image with the reflectance-only foci and
    the global map S with the combined foci, truth boxes in magenta, side by side."""
    import cv2
    import numpy as np
    panels = []
    for mode, name in (("depth", "depth"), ("reflectance", "reflectance"), ("both", "saliency")):
        image = cv2.imread(str(out_dir / f"w_{mode}" / "frintrop_bilas" / f"{name}_{scan:03d}.png"),
                           cv2.IMREAD_COLOR)
        if image is None:
            fail(f"no rendered image for scan {scan} of the {mode} run")
        for obj in truth_objects(index[scan][2]):
            x, y, w, h = (int(round(v)) for v in obj["box"])
            cv2.rectangle(image, (x, y), (x + w - 1, y + h - 1), (255, 0, 255), 1)  # magenta
        cv2.putText(image, MODE_TITLES[mode], (4, image.shape[0] - 6), cv2.FONT_HERSHEY_SIMPLEX,
                    0.4, (255, 255, 255), 1, cv2.LINE_AA)
        panels.append(image)
    cv2.imwrite(str(path), np.hstack(panels), [cv2.IMWRITE_PNG_COMPRESSION, 9])


def main():
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("saccade", help="the saccade CLI")
    a.add_argument("table", help="markdown file to write")
    a.add_argument("--quick", action="store_true",
                   help=f"the viewpoints {', '.join(QUICK_SCENES)}, one seed, w() only")
    a.add_argument("--seeds", type=int, default=2, help="seeds per viewpoint (default 2)")
    a.add_argument("--scenes", nargs="+", help="viewpoint names (default: all)")
    a.add_argument("--images", help="folder for docs figures frintrop-hitrate-<scene>.png")
    a.add_argument("--figure-scenes", nargs="+", default=["office_south", "corridor_north"],
                   help="viewpoints rendered with --images")
    a.add_argument("--work", help="keep the recording and the runs in this folder")
    args = a.parse_args()
    if args.seeds < 1:
        a.error("--seeds must be at least 1")
    if not SYSTEM_CONFIG.is_file():
        fail(f"{SYSTEM_CONFIG}: not found")
    scenes = viewpoints(QUICK_SCENES if args.quick and not args.scenes else args.scenes)
    seeds = 1 if args.quick else args.seeds
    fusions = ["w"] if args.quick else ["w", "N"]

    work = pathlib.Path(args.work or tempfile.mkdtemp(prefix="frintrop_hitrate_")).resolve()
    if args.work:
        if work.exists():
            shutil.rmtree(work)
        work.mkdir(parents=True)
    try:
        scans, truth, index = record(args.saccade, scenes, seeds, work)
        configs = {"w": SYSTEM_CONFIG}
        if "N" in fusions:
            configs["N"] = itti_config(work)
        results = {}
        for fusion in fusions:
            for mode in MODES:
                foci = run_mode(args.saccade, configs[fusion], scans, truth, mode,
                                work / f"{fusion}_{mode}")
                results[(fusion, mode)] = first_hits(foci, index)
        table = markdown(results, index, seeds, scenes)
        pathlib.Path(args.table).write_text(table + "\n")
        print(table)
        if args.images:
            pathlib.Path(args.images).mkdir(parents=True, exist_ok=True)
            for name in args.figure_scenes:
                scan = next((k for k, (s, _, _) in enumerate(index) if s == name), None)
                if scan is None:
                    fail(f"--figure-scenes: '{name}' was not evaluated")
                figure(work, index, scan,
                       pathlib.Path(args.images) / f"frintrop-hitrate-{name.replace('_', '-')}.png")
        combined = rate(results[("w", "both")], 5, 0)
        limit = ACCEPT_COMBINED_K5_QUICK if args.quick else ACCEPT_COMBINED_K5
        if combined < limit:
            print(f"FAILED: both modes, w(), k = 5: hit rate {combined:.2f} < {limit:.2f}")
            return 1
        print(f"both modes, w(), k = 5: hit rate {combined:.2f} >= {limit:.2f}: ok")
        return 0
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
