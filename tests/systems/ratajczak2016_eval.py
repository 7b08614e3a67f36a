#!/usr/bin/python3
"""Table II of Ratajczak et al. 2016 (VISUAL 2016, §IV) on simulated scenes with truth.

For every scene of configs/scenes/eval/ratajczak2016/ and two seeds, runs the system config
configs/ratajczak2016.yaml with stages switched off by `--set` overrides (one row of the
paper's Table II each) and scores the boxes per frame with saccade.eval.box_overlap against the
camera's truth people, once with the decision rule (boxes kept only when a fine motion or a
sound was detected, "decision: yes") and once without. Writes the table as markdown, prints it,
and exits with status 1 when the full model with the decision misses the paper's figures
(precision 0.77, F-measure 0.66).

    /usr/bin/python3 tests/systems/ratajczak2016_eval.py build/bin/saccade table.md
    /usr/bin/python3 tests/systems/ratajczak2016_eval.py build/bin/saccade table.md --quick

The config format has no include, so the evaluation graph is generated here from the parsed
system config: the output nodes (overlay, writers) are dropped, each row's `--set` overrides
are applied to a copy of the processing nodes, nodes that come out identical in several rows
are kept once (the camera renders each frame once for all rows), and each row gets a second
presence node with `keep: present`, two box_overlap nodes and JSON-lines writers. Before the
evaluation, each row's overrides are checked with `saccade check` on the system config itself,
and one row is run on the system config with `--set` on a short window: its boxes must equal
the generated graph's boxes for that row, frame by frame.
"""

import argparse
import concurrent.futures
import copy
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
SYSTEM_CONFIG = ROOT / "configs" / "ratajczak2016.yaml"
SCENE_DIR = ROOT / "configs" / "scenes" / "eval" / "ratajczak2016"

# The scenes of the evaluation set (the room files they start from are not scenes of their
# own). `sound`: the scene has speech, so it counts for the paper's two sound rows.
SCENES = [
    ("walk_close", False),
    ("walk_far", False),
    ("sit_talk", True),
    ("offscreen_enter", True),
    ("empty_dim", False),
    ("two_people", True),
    ("stand_still", False),
    ("approach_talk", True),
]
SECOND_SEED_OFFSET = 1000   # seed 2 of a scene = its file's seed + this

# "Sound off": the energy gate never opens (a mean square above 1 is beyond full scale), so the
# sound bias is never drawn and the decision sees no sound: the microphones are switched off.
SOUND_OFF = ["gate.threshold=10"]
# Table II's stages, as overrides of the system config.
VARIANTS = {
    # Saliency alone: no depth bias (every depth beyond 1 mm maps to 0, an all-zero bias that
    # the product skips) and no dynamic bias.
    "saliency": ["depth_bias.max_depth=0.001", "fused.weights=[0,0,0]"] + SOUND_OFF,
    "depth": ["fused.weights=[0,0,0]"] + SOUND_OFF,
    "fine": ["fused.weights=[0.6,0,0]"] + SOUND_OFF,
    "coarse": ["fused.weights=[0.6,0.6,0]"] + SOUND_OFF,
    "full": [],                 # the system config as it is
}
# Rows of the table: (label, variant, only the scenes with sound?, paper's P, R, F as
# (decision yes, decision no) in %).
ROWS = [
    ("Saliency", "saliency", False, (28, 22), (35, 29), (32, 26)),
    ("+ Depth", "depth", False, (44, 35), (42, 35), (43, 35)),
    ("+ Fine motion", "fine", False, (72, 56), (60, 50), (66, 53)),
    ("+ Coarse motion", "coarse", False, (77, 60), (55, 46), (66, 53)),
    ("w/- Sound (scenes with sound)", "coarse", True, (79, 73), (44, 39), (57, 51)),
    ("w/+ Sound (scenes with sound)", "full", True, (76, 70), (49, 44), (59, 54)),
    ("Full model, all scenes", "full", False, None, None, None),
]
PAPER_PRECISION = 0.77
PAPER_F = 0.66
# How the paper's F column is read: each of its twelve cells is within 1 point of the harmonic
# mean of the precision and recall beside it but one, "+ Coarse motion" with the decision (66
# against 64.2), which is above it. A mean of per-frame (or per-video)
# F-measures is never above the harmonic mean of the mean precision and recall (F is concave in
# (P, R)), and on our set it is 3-6 points below. So the paper's F is the F of its mean
# precision and recall, and so is ours; the mean of the per-frame F is printed beside it.
# The row checked against the paper's figures: the system config unchanged, every scene.
ACCEPTANCE_ROW = "Full model, all scenes"

CROSS_CHECK_VARIANT = "fine"
CROSS_CHECK_SCENE = "walk_close"
CROSS_CHECK_SECONDS = 2.0


def fail(message):
    print(f"ratajczak2016_eval: error: {message}", file=sys.stderr)
    sys.exit(2)


def parse_override(text):
    """'node.param=value' -> (node, param, YAML value), as `saccade --set` reads it."""
    key, sep, value = text.partition("=")
    node, dot, param = key.partition(".")
    if not sep or not dot or not node or not param:
        fail(f"override '{text}' is not node.param=value")
    return node, param, yaml.safe_load(value)


def producer_of(edge):
    return edge if isinstance(edge, str) else edge["from"]


def with_producer(edge, producer):
    if isinstance(edge, str):
        return producer
    edge = dict(edge)
    edge["from"] = producer
    return edge


def find_node(nodes, plugin):
    names = [n for n, spec in nodes.items() if spec.get("plugin") == plugin]
    if len(names) != 1:
        fail(f"{SYSTEM_CONFIG}: expected one node of plugin {plugin}, found {names or 'none'}")
    return names[0]


def build_eval_graph(system, variants):
    """The evaluation graph: every variant's processing nodes, deduplicated, plus scoring."""
    nodes = {n: spec for n, spec in system["nodes"].items()
             if not spec.get("plugin", "").startswith("saccade.io.")}
    camera = find_node(nodes, "saccade.drivers.xtion")
    presence = find_node(nodes, "saccade.attention.presence")
    scene = pathlib.Path(nodes[camera].get("params", {}).get("scene", ""))
    if str(scene) and not scene.is_absolute():   # the graph is written elsewhere
        nodes[camera].setdefault("params", {})["scene"] = str(SYSTEM_CONFIG.parent / scene)

    per_variant = {}
    for variant, overrides in variants.items():
        copy_nodes = copy.deepcopy(nodes)
        for text in overrides:
            node, param, value = parse_override(text)
            if node not in copy_nodes:
                fail(f"override '{text}' of variant '{variant}': no node '{node}' in the "
                     f"system's processing nodes")
            copy_nodes[node].setdefault("params", {})[param] = value
        per_variant[variant] = copy_nodes

    # Signature of a node in a variant: its plugin, params, trigger and the signatures of its
    # producers; nodes with the same signature compute the same packets.
    def signature(variant, name, memo):
        if name in memo:
            return memo[name]
        spec = per_variant[variant][name]
        inputs = {}
        for port, edge in sorted(spec.get("inputs", {}).items()):
            src, _, out_port = producer_of(edge).partition(".")
            options = {} if isinstance(edge, str) else {k: v for k, v in edge.items()
                                                         if k != "from"}
            inputs[port] = [signature(variant, src, memo), out_port, options]
        memo[name] = json.dumps([spec["plugin"], spec.get("params", {}), spec.get("trigger"),
                                 inputs], sort_keys=True)
        return memo[name]

    signatures = {v: {} for v in variants}
    for v in variants:
        for name in nodes:
            signature(v, name, signatures[v])
    shared = {name for name in nodes
              if len({signatures[v][name] for v in variants}) == 1}

    def instance(variant, name):
        return name if name in shared else f"{name}__{variant}"

    graph = {"saccade": 1, "name": "ratajczak2016_eval", "mode": "replay", "threads": 1,
             "nodes": {}}
    out = graph["nodes"]
    for v in variants:
        for name, spec in per_variant[v].items():
            inst = instance(v, name)
            if inst in out:
                continue
            spec = copy.deepcopy(spec)
            for port, edge in spec.get("inputs", {}).items():
                src, _, out_port = producer_of(edge).partition(".")
                spec["inputs"][port] = with_producer(edge, f"{instance(v, src)}.{out_port}")
            out[inst] = spec
        decision = instance(v, presence)
        decision_yes = f"{presence}_present__{v}"
        spec = copy.deepcopy(out[decision])
        spec.setdefault("params", {})["keep"] = "present"
        out[decision_yes] = spec
        out[decision] = copy.deepcopy(out[decision])
        out[decision].setdefault("params", {})["keep"] = "all"
        for kind, boxes in (("no", decision), ("yes", decision_yes)):
            out[f"score_{kind}__{v}"] = {
                "plugin": "saccade.eval.box_overlap",
                "inputs": {"detected": f"{boxes}.objects",
                           "truth": {"from": f"{camera}.truth_objects", "sync": "exact"},
                           "image": {"from": f"{camera}.color", "sync": "exact"}},
                "params": {"truth_label": "person"}}
            out[f"score_{kind}_log__{v}"] = {
                "plugin": "saccade.io.jsonl_writer",
                "inputs": {"vector": f"score_{kind}__{v}.scores"},
                "params": {"path": f"scores_{kind}_{v}.jsonl"}}
        out[f"boxes_log__{v}"] = {
            "plugin": "saccade.io.jsonl_writer",
            "trigger": "objects",
            "inputs": {"objects": f"{decision}.objects",
                       "vector": {"from": f"{decision}.present", "sync": "exact"}},
            "params": {"path": f"boxes_{v}.jsonl"}}
    return graph, camera, shared


def run(command, log):
    with open(log, "w") as f:
        result = subprocess.run(command, stdout=f, stderr=subprocess.STDOUT, cwd=ROOT)
    if result.returncode != 0:
        tail = pathlib.Path(log).read_text()[-2000:]
        raise RuntimeError(f"{' '.join(map(str, command))} failed ({result.returncode}):\n{tail}")


def read_jsonl(path, port):
    records = {}
    for line in pathlib.Path(path).read_text().splitlines():
        record = json.loads(line)
        if record["port"] == port:
            records[record["timestamp_ns"]] = record
    return records


def scene_seed(scene):
    """The scene file's seed, else its base's (the simulator's rule for scalars)."""
    path = SCENE_DIR / f"{scene}.yaml"
    for _ in range(16):
        data = yaml.safe_load(path.read_text()) or {}
        if "seed" in data:
            return int(data["seed"])
        if "base" not in data:
            break
        path = (path.parent / data["base"]).resolve()
    fail(f"{SCENE_DIR / scene}.yaml: give the scene (or its base) a seed of its own")


def f_of(p, r):
    """The F-measure of a precision and a recall: their harmonic mean (0 when both are 0)."""
    if math.isnan(p) or math.isnan(r):
        return float("nan")
    return 2 * p * r / (p + r) if p + r > 0 else 0.0


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else float("nan")


def aggregate(frames):
    """Macro (mean over counted frames) and micro (area sums) precision, recall, F.

    Every F is the harmonic mean of the precision and recall beside it, as in the paper's
    Table II (see "How the paper's F column is read" above); `frame_f` keeps the mean of the per-frame F-measures."""
    counted = [f for f in frames if f[6] >= 0.5]
    p, r = mean(f[0] for f in counted), mean(f[1] for f in counted)
    macro = (p, r, f_of(p, r))
    tp, det, truth = (sum(f[i] for f in frames) for i in (3, 4, 5))
    p = tp / det if det else float("nan")
    r = tp / truth if truth else float("nan")
    micro = (p, r, f_of(p, r))
    # Another reading of "mean precision": precision averaged over the frames with a detection
    # only, recall over the frames with a person in view only (a miss then costs recall, not
    # precision; a false alarm costs precision).
    p = mean(f[0] for f in frames if f[4] > 0)
    r = mean(f[1] for f in frames if f[5] > 0)
    defined = (p, r, f_of(p, r))
    # Where the means come from: counted frames with both boxes and a person (hits), with a
    # person and no box (misses), with boxes and nobody (false alarms); P, R, F over the hits.
    hits = [f for f in frames if f[4] > 0 and f[5] > 0]
    p, r = mean(f[0] for f in hits), mean(f[1] for f in hits)
    composition = {
        "hits": len(hits),
        "misses": sum(1 for f in frames if f[4] <= 0 and f[5] > 0),
        "false_alarms": sum(1 for f in frames if f[4] > 0 and f[5] <= 0),
        "on_hits": (p, r, f_of(p, r)),
    }
    return {"macro": macro, "frame_f": mean(f[2] for f in counted), "micro": micro,
            "defined": defined, "counted": len(counted), "frames": len(frames),
            "composition": composition}


def pct(x):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100 * x:.0f}"


def main():
    global SCENE_DIR
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("saccade", help="the saccade CLI (build/bin/saccade)")
    parser.add_argument("table", help="markdown file to write the table to")
    parser.add_argument("--quick", action="store_true",
                        help="one seed per scene (the ctest subset) instead of two")
    parser.add_argument("--jobs", type=int, default=2, help="runs in parallel (default 2)")
    parser.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                        help="an override applied to the system config before every row's own "
                        "(repeatable), to evaluate a variant of the config")
    parser.add_argument("--scenes", help="comma-separated subset of the scenes (default: all)")
    parser.add_argument("--scene-dir", help="read the scenes (same file names) from this folder "
                        f"instead of {SCENE_DIR.relative_to(ROOT)}, to evaluate a variant of the set")
    parser.add_argument("--work", help="keep the runs' files in this folder "
                        "(default: a temporary folder, removed at the end)")
    args = parser.parse_args()

    if args.scene_dir:
        SCENE_DIR = pathlib.Path(args.scene_dir).resolve()
        missing = [s for s, _ in SCENES if not (SCENE_DIR / f"{s}.yaml").is_file()]
        if missing:
            fail(f"--scene-dir {SCENE_DIR}: no {', '.join(m + '.yaml' for m in missing)} there")
    saccade = pathlib.Path(args.saccade).resolve()
    if not os.access(saccade, os.X_OK):
        fail(f"'{args.saccade}' is not an executable saccade CLI")
    system = yaml.safe_load(SYSTEM_CONFIG.read_text())
    for text in args.set:
        node, param, value = parse_override(text)
        if node not in system["nodes"]:
            fail(f"--set '{text}': no node '{node}' in {SYSTEM_CONFIG}")
        system["nodes"][node].setdefault("params", {})[param] = value
    if args.scenes:
        chosen = args.scenes.split(",")
        unknown = [s for s in chosen if s not in dict(SCENES)]
        if unknown:
            fail(f"--scenes: unknown scene(s) {', '.join(unknown)}; the scenes are "
                 f"{', '.join(s for s, _ in SCENES)}")
        SCENES[:] = [(s, sound) for s, sound in SCENES if s in chosen]

    work = pathlib.Path(args.work).resolve() if args.work else pathlib.Path(
        tempfile.mkdtemp(prefix="ratajczak2016_eval_"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        status = evaluate(saccade, system, work, args)
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)
    sys.exit(status)


def evaluate(saccade, system, work, args):
    # 1. Each row's overrides are valid on the system config itself.
    for variant, overrides in VARIANTS.items():
        command = [saccade, "check", SYSTEM_CONFIG] + sum((["--set", o] for o in
                                                            args.set + overrides), [])
        result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
        if result.returncode != 0:
            fail(f"variant '{variant}': saccade check rejects its overrides:\n{result.stderr}")

    graph, camera, shared = build_eval_graph(system, VARIANTS)
    graph_path = work / "ratajczak2016_eval.yaml"
    graph_path.write_text("# Generated by tests/systems/ratajczak2016_eval.py from "
                          "configs/ratajczak2016.yaml\n" + yaml.safe_dump(graph, sort_keys=False))
    result = subprocess.run([saccade, "check", graph_path], capture_output=True, text=True)
    if result.returncode != 0:
        fail(f"the generated evaluation graph {graph_path} is invalid:\n{result.stderr}")
    print(f"evaluation graph: {len(graph['nodes'])} nodes; shared by all rows: "
          f"{', '.join(sorted(shared))}")

    seeds_of = {s: [scene_seed(s)] if args.quick else
                [scene_seed(s), scene_seed(s) + SECOND_SEED_OFFSET] for s, _ in SCENES}
    jobs = [(s, seed) for s, _ in SCENES for seed in seeds_of[s]]

    def run_one(job):
        scene, seed = job
        out = work / f"{scene}_seed{seed}"
        run([saccade, "run", graph_path, "--quiet", "--out", out,
             "--set", f"{camera}.scene={SCENE_DIR / scene}.yaml", "--set", f"{camera}.seed={seed}"],
            work / f"{scene}_seed{seed}.log")
        return job, out

    def cross_check():
        # The system config itself with one row's --set, on a short window: the same boxes.
        out = work / "cross_check"
        seed = scene_seed(CROSS_CHECK_SCENE)
        sets = [f"{camera}.scene={SCENE_DIR / CROSS_CHECK_SCENE}.yaml", f"{camera}.seed={seed}",
                f"{camera}.end={CROSS_CHECK_SECONDS}"] + args.set + VARIANTS[CROSS_CHECK_VARIANT]
        run([saccade, "run", SYSTEM_CONFIG, "--quiet", "--out", out] +
            sum((["--set", s] for s in sets), []), work / "cross_check.log")
        return out

    outputs = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        cross_checked = CROSS_CHECK_SCENE in dict(SCENES)
        check_future = pool.submit(cross_check) if cross_checked else None
        for job, out in pool.map(run_one, jobs):
            outputs[job] = out
            print(f"  ran {job[0]} seed {job[1]}", flush=True)
        check_out = check_future.result() if check_future else None

    # 2. The cross-check: boxes of the system config = boxes of the generated graph's row.
    if check_out:
        cross_check_boxes(check_out, outputs)
    else:
        print(f"cross-check skipped: its scene {CROSS_CHECK_SCENE} is not among --scenes")
    report = score(outputs, args, seeds_of)
    return report


def cross_check_boxes(check_out, outputs):
    system_boxes = read_jsonl(check_out / "ratajczak2016.jsonl", "objects")
    graph_boxes = read_jsonl(
        outputs[(CROSS_CHECK_SCENE, scene_seed(CROSS_CHECK_SCENE))] /
        f"boxes_{CROSS_CHECK_VARIANT}.jsonl", "objects")
    if not system_boxes:
        fail("cross-check: the system config wrote no boxes")
    for t, record in system_boxes.items():
        if t not in graph_boxes or graph_boxes[t]["objects"] != record["objects"]:
            fail(f"cross-check: at {t} ns the system config with the '{CROSS_CHECK_VARIANT}' "
                 f"overrides gives other boxes than the evaluation graph")
    print(f"cross-check: {len(system_boxes)} frames of configs/ratajczak2016.yaml with the "
          f"'{CROSS_CHECK_VARIANT}' overrides give the evaluation graph's boxes")


def score(outputs, args, seeds_of):
    # 3. Per-frame scores and detections.
    frames = {}      # (variant, decision, scene) -> list of score vectors
    detections = {}  # scene -> counts of fine motion / sound / present vs truth presence
    for (scene, seed), out in outputs.items():
        for v in VARIANTS:
            for kind in ("yes", "no"):
                records = read_jsonl(out / f"scores_{kind}_{v}.jsonl", "vector")
                frames.setdefault((v, kind, scene), []).extend(r["vector"] for r in records.values())
        truth = read_jsonl(out / "scores_no_full.jsonl", "vector")
        present = read_jsonl(out / "boxes_full.jsonl", "vector")
        d = detections.setdefault(scene, {"frames": 0, "person": 0, "motion": [0, 0],
                                          "sound": [0, 0], "present": [0, 0]})
        for t, score in truth.items():
            person = score["vector"][5] > 0
            flags = present[t]["vector"] if t in present else [0, 0, 0]
            d["frames"] += 1
            d["person"] += person
            for i, key in enumerate(("present", "motion", "sound")):
                if flags[i] >= 0.5:
                    d[key][0 if person else 1] += 1   # [with a person in view, without]

    sound_scenes = {s for s, has_sound in SCENES if has_sound}
    results = {}
    for label, v, sound_only, *_ in ROWS:
        for kind in ("yes", "no"):
            chosen = [f for (vv, k, s), fs in frames.items() if vv == v and k == kind
                      and (not sound_only or s in sound_scenes) for f in fs]
            results[(label, kind)] = aggregate(chosen)

    lines = table_markdown(results, detections, frames, seeds_of, args.quick)
    text = "\n".join(lines) + "\n"
    pathlib.Path(args.table).parent.mkdir(parents=True, exist_ok=True)
    pathlib.Path(args.table).write_text(text)
    print(text)

    accepted = results[(ACCEPTANCE_ROW, "yes")]
    precision, _, f_measure = accepted["macro"]
    ok = precision >= PAPER_PRECISION and f_measure >= PAPER_F
    print(f"{ACCEPTANCE_ROW}, decision yes: precision {precision:.3f} (paper {PAPER_PRECISION}), "
          f"F-measure {f_measure:.3f} (paper {PAPER_F}; the mean of the per-frame F-measures: "
          f"{accepted['frame_f']:.3f}): {'reaches' if ok else 'MISSES'} the paper's figures")
    # What no boxes can change: a frame with a person in which the decision kept no box scores
    # 0, so perfect boxes in the others give at most hits / (hits + misses) for P, R and F.
    c = results[(ACCEPTANCE_ROW, "yes")]["composition"]
    if c["hits"] + c["misses"]:
        print(f"{ACCEPTANCE_ROW}, decision yes, with perfect boxes: at most "
              f"{c['hits'] / (c['hits'] + c['misses']):.3f} for precision, recall and F "
              f"({c['misses']} of {c['hits'] + c['misses']} frames with a person in view have no "
              f"box, {results[(ACCEPTANCE_ROW, 'no')]['composition']['misses']} without the "
              f"decision)")
    return 0 if ok else 1


def table_markdown(results, detections, frames, seeds_of, quick):
    n_runs = sum(len(s) for s in seeds_of.values())
    n_frames = results[("Saliency", "yes")]["frames"]
    lines = [
        f"Table II on the simulated evaluation set: {len(seeds_of)} scenes × "
        f"{'1 seed' if quick else '2 seeds'} ({n_runs} runs, {n_frames} frames; the sound rows: "
        f"the {sum(1 for _, s in SCENES if s)} scenes with speech). Mean over frames of the "
        "per-frame pixel-area precision and recall, and the F-measure of the two means (%), "
        "ours (paper's Table II). "
        "Decision yes: boxes only in frames where a fine motion or a sound was detected.",
        "",
        "| Stage | Precision yes | Precision no | Recall yes | Recall no | F yes | F no |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for label, _, _, *paper in ROWS:
        cells = []
        for i in range(3):
            for j, kind in enumerate(("yes", "no")):
                ours = pct(results[(label, kind)]["macro"][i])
                cells.append(f"{ours} ({paper[i][j]})" if paper[i] else ours)
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines += ["", "The mean of the per-frame F-measures instead, decision yes / no: " +
              ", ".join(f"{label} {pct(results[(label, 'yes')]['frame_f'])} / "
                        f"{pct(results[(label, 'no')]['frame_f'])}" for label, *_ in ROWS) + "."]
    lines += ["", "Frames counted in the means (a frame with neither a detection nor a person "
              "in view is not counted), decision yes / no: " +
              ", ".join(f"{label} {results[(label, 'yes')]['counted']} / "
                        f"{results[(label, 'no')]['counted']}" for label, *_ in ROWS[:1]) + ".",
              "",
              "Micro averages (sums of areas over all frames), precision / recall / F (%):", "",
              "| Stage | decision yes | decision no |", "| --- | --- | --- |"]
    for label, *_ in ROWS:
        cells = [" / ".join(pct(x) for x in results[(label, kind)]["micro"])
                 for kind in ("yes", "no")]
        lines.append(f"| {label} | {cells[0]} | {cells[1]} |")

    lines += ["", "Precision averaged over the frames with a detection only, recall over the "
              "frames with a person in view only, F of the two (%):", "",
              "| Stage | decision yes | decision no |", "| --- | --- | --- |"]
    for label, *_ in ROWS:
        cells = [" / ".join(pct(x) for x in results[(label, kind)]["defined"])
                 for kind in ("yes", "no")]
        lines.append(f"| {label} | {cells[0]} | {cells[1]} |")
    lines += ["", "Where the means come from: counted frames with boxes on a person in view "
              "(hits), with a person and no box (misses: precision, recall and F 0), with boxes "
              "and nobody in view (false alarms: 0); precision / recall / F (%) over the hits "
              "alone:", "",
              "| Stage | hits yes | misses yes | false alarms yes | P / R / F on hits yes | "
              "hits no | misses no | false alarms no | P / R / F on hits no |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for label, *_ in ROWS:
        cells = []
        for kind in ("yes", "no"):
            c = results[(label, kind)]["composition"]
            cells += [str(c["hits"]), str(c["misses"]), str(c["false_alarms"]),
                      " / ".join(pct(x) for x in c["on_hits"])]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines += ["", "Per scene, full model (%), precision / recall / F, decision yes and no; "
              "frames with a person in view; detection rates of the decision's inputs in frames "
              "with / without a person in view:", "",
              "| Scene | decision yes | decision no | person in view | fine motion | sound | "
              "present |", "| --- | --- | --- | --- | --- | --- | --- |"]
    def detection_row(label, d, cells, motion_note=""):
        with_person, without = d["person"], d["frames"] - d["person"]

        def rate(pair):
            a = f"{100 * pair[0] / with_person:.0f}" if with_person else "–"
            b = f"{100 * pair[1] / without:.0f}" if without else "–"
            return f"{a} / {b}"
        return (f"| {label} | {cells[0]} | {cells[1]} | "
                f"{100 * with_person / d['frames']:.0f} % of {d['frames']} | "
                f"{rate(d['motion'])}{motion_note} | {rate(d['sound'])} | {rate(d['present'])} |")

    total = {"frames": 0, "person": 0, "motion": [0, 0], "sound": [0, 0], "present": [0, 0]}
    for scene, _ in SCENES:
        cells = []
        for kind in ("yes", "no"):
            r = aggregate(frames[("full", kind, scene)])
            cells.append(" / ".join(pct(x) for x in r["macro"]))
        d = detections[scene]
        lines.append(detection_row(scene, d, cells))
        for key in total:
            total[key] = ([a + b for a, b in zip(total[key], d[key])] if isinstance(d[key], list)
                          else total[key] + d[key])
    # The paper's Table I (34 videos): fine motion TP 80 %, FN 5.8 %, FP 2.7 %, TN 11.5 % of
    # all frames, i.e. detected in 93 % of the frames with a person and 19 % of those without.
    cells = [" / ".join(pct(x) for x in results[(ACCEPTANCE_ROW, kind)]["macro"])
             for kind in ("yes", "no")]
    lines.append(detection_row("all scenes", total, cells, " (paper's Table I: 93 / 19)"))
    return lines


if __name__ == "__main__":
    main()
