#!/usr/bin/env python3
"""System 2 (Aguirre et al.) benchmark: per-frame latency of configs/aguirre_interest.yaml on one
thread with 1, 3 and 5 people in front of the robot, with stereo matching (SGBM at 320x240) and
without it (the disparity replayed), on frames replayed from memory.

1. Records each scene (configs/scenes/eval/aguirre/bench_{1,3,5}.yaml, 3 s = 90 frames by
   default) once with the config's own camera and disparity nodes: the left and right images as
   PNGs, the disparity as 32-bit float TIFFs, into a temporary folder.
2. Checks that the people are there: runs the config on the recording (camera replaced by
   saccade.bench.stereo_replay, the JSON lines writers kept) and counts the tracked people per
   frame in its output (the median over the second half of the recording, after the tracks
   are confirmed, must be the scene's number of people).
3. Writes two copies of the config without the output nodes (saccade.io.*), the camera
   replaced by saccade.bench.stereo_replay (the recording decoded into memory at create, each
   frame copied into a pool buffer per tick: no rendering, no file reading while timed):
     stereo     the replay gives left and right; SGBM and everything after it are timed
     no-stereo  the replay gives left and the recorded disparity; the disparity node is left
                out, so reprojection, plan view, ..., the fuzzy engine are timed
   and runs `saccade bench --threads 1` on each (the nodes size OpenCV's pool to the host's one
   thread: saccade.ext.threads/1, docs/abi.md), and once more with one repetition: the difference of the two
   processes' CPU times over the extra frames is the CPU time per frame.
4. Prints per scene and mode the median latency (the sum of the node medians without the replay
   source: on one thread the nodes run one after the other), its rate, the CPU time per frame,
   the median frame rate of `saccade bench` (wall time, replay included) and the per-node table.

--smoke records a few frames, runs one repetition and checks only that the tools ran, printed
their figures and a table with every node of the graph, and that the people are tracked (never
how fast anything is); the ctest bench.aguirre.smoke runs it.
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

import yaml

REPLAY = "saccade.bench.stereo_replay"
CAMERA_PLUGIN = "saccade.drivers.bumblebee"
DISPARITY_PLUGIN = "saccade.stereo.disparity"
NUMBER = r"-?\d+(?:\.\d+)?"
TABLE_ROW = re.compile(
    rf"^(\S+)\s+(\S+)\s+(\d+)\s+({NUMBER})\s+({NUMBER})\s+({NUMBER})\s+\d+\s+\d+$", re.M)
FPS_LINE = re.compile(
    rf"^(\d+) frames x (\d+) repetitions \(after 1 warm-up\): median ({NUMBER}) fps", re.M)
PEOPLE = (1, 3, 5)
TARGETS = {"no-stereo": 200.0, "stereo": 30.0}  # Hz on one core (the issue's)


def parse_args():
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("--saccade", required=True, help="the saccade CLI")
    a.add_argument("--bench-plugins", required=True,
                   help="folder holding the saccade_bench_nodes library")
    a.add_argument("--config", required=True, help="configs/aguirre_interest.yaml")
    a.add_argument("--scenes", required=True,
                   help="folder of the scenes bench_1.yaml, bench_3.yaml, bench_5.yaml")
    a.add_argument("--seconds", type=float, default=3.0, help="seconds to record (30 FPS)")
    a.add_argument("--frames", type=int, default=300,
                   help="frames per repetition; more than recorded loops the recording")
    a.add_argument("--repeat", type=int, default=5, help="timed repetitions (medians)")
    a.add_argument("--people", default="1,3,5", help="which scenes (numbers of people)")
    a.add_argument("--recording", help="use (or make, if absent) the recordings in this folder "
                                       "instead of a temporary one")
    a.add_argument("--smoke", action="store_true",
                   help="few frames of the 3-person scene (unless --people is given); check that the figures are printed (no timing checks)")
    args = a.parse_args()
    if args.smoke:
        args.seconds, args.frames, args.repeat = 0.7, 21, 1
        if args.people == "1,3,5":  # one scene shows the tools run; three only cost time
            args.people = "3"
    try:
        args.people = [int(n) for n in args.people.split(",")]
    except ValueError:
        a.error(f"--people {args.people!r}: expected numbers of people, e.g. 1,3,5")
    for n in args.people:
        if n not in PEOPLE:
            a.error(f"--people: no scene with {n} people (there are {PEOPLE})")
    if args.frames < 1 or args.seconds <= 0 or args.repeat < 1:
        a.error("--frames, --seconds and --repeat must be positive")
    return args


def run(cmd, what):
    """Runs cmd on one thread; returns (stdout, CPU seconds of the child). Exits on failure."""
    t0 = os.times()
    p = subprocess.run(cmd, capture_output=True, text=True)
    t1 = os.times()
    if p.returncode != 0:
        sys.exit(f"{what} failed (exit {p.returncode}): {' '.join(cmd)}\n{p.stdout}{p.stderr}")
    return p.stdout, (t1.children_user - t0.children_user) + (t1.children_system - t0.children_system)


def load_config(path):
    """The config as a dict, with every relative path param that names an existing file or
    folder next to the config made absolute (the copies are written elsewhere)."""
    with open(path) as f:
        config = yaml.safe_load(f)
    if config.get("plugin_path"):
        sys.exit(f"{path}: plugin_path is not supported by this benchmark")
    base = os.path.dirname(os.path.abspath(path))
    for node in config["nodes"].values():
        for key, value in (node.get("params") or {}).items():
            if isinstance(value, str) and value and not os.path.isabs(value) and \
                    os.path.exists(os.path.join(base, value)):
                node["params"][key] = os.path.join(base, value)
    return config


def the_node(config, plugin, path):
    names = [n for n, node in config["nodes"].items() if node["plugin"] == plugin]
    if len(names) != 1:
        sys.exit(f"{path}: expected one {plugin} node, found {names}")
    return names[0]


def sources(node):
    """(input port, producer node, producer port) of each of the node's inputs."""
    for port, value in (node.get("inputs") or {}).items():
        ref = value["from"] if isinstance(value, dict) else value
        producer, _, out = ref.partition(".")
        yield port, producer, out


def rewire(node, old, new):
    """Feeds the node's inputs from `new` (node.port) where they came from `old`."""
    for port, value in (node.get("inputs") or {}).items():
        if isinstance(value, dict) and value.get("from") == old:
            value["from"] = new
        elif value == old:
            node["inputs"][port] = new


def write(config, path):
    with open(path, "w") as f:
        f.write("# Generated by tests/bench/aguirre_bench.py\n")
        yaml.safe_dump(config, f, sort_keys=False)
    return path


def record(args, config, scene, folder):
    """Records the scene with the config's camera and disparity nodes; returns the folders."""
    camera = the_node(config, CAMERA_PLUGIN, args.config)
    disparity = the_node(config, DISPARITY_PLUGIN, args.config)
    out = {k: os.path.join(folder, k) for k in ("left", "right", "disparity")}
    if all(os.path.isdir(d) and os.listdir(d) for d in out.values()):
        return out
    cam = dict(config["nodes"][camera])
    cam["params"] = dict(cam.get("params") or {}, backend="sim", scene=os.path.abspath(scene),
                         end=args.seconds)
    nodes = {camera: cam, disparity: config["nodes"][disparity]}
    for port, producer in (("left", camera), ("right", camera), ("disparity", disparity)):
        nodes[f"write_{port}"] = {
            "plugin": "saccade.io.image_writer",
            "inputs": {"image": f"{producer}.{port}"},
            "params": {"path": f"{port}/{port}_{{index:06}}." + ("tiff" if port == "disparity"
                                                                   else "png"),
                       **({} if port == "disparity" else {"png_compression": 1})}}
    rec = write({"saccade": 1, "name": "aguirre_bench_record", "mode": "replay", "threads": 1,
                 "nodes": nodes}, os.path.join(folder, "record.yaml"))
    run([args.saccade, "run", rec, "--out", folder, "-q"], f"recording {scene}")
    return out


def bench_config(args, config, recording, stereo, keep_logs, frames, path):
    """The config with the camera replaced by the replay source; without stereo the disparity
    node too. Without keep_logs every saccade.io.* node is left out (and whatever then misses
    an input), else the JSON lines writers stay. Returns (path, nodes kept, nodes left out)."""
    config = yaml.safe_load(yaml.safe_dump(config))  # a deep copy
    nodes = config["nodes"]
    camera = the_node(config, CAMERA_PLUGIN, args.config)
    disparity = the_node(config, DISPARITY_PLUGIN, args.config)
    params = {"left": recording["left"], "frames": frames}
    if stereo:
        params["right"] = recording["right"]
    else:
        params["disparity"] = recording["disparity"]
        for node in nodes.values():
            rewire(node, f"{disparity}.disparity", f"{camera}.disparity")
        del nodes[disparity]
    nodes[camera] = {"plugin": REPLAY, "params": params}
    dropped = [n for n, node in nodes.items() if node["plugin"].startswith("saccade.io.")
               and not (keep_logs and node["plugin"] == "saccade.io.jsonl_writer")]
    for n in dropped:
        del nodes[n]
    changed = True
    while changed:  # leave out every node fed by a node that is gone
        changed = False
        for name, node in list(nodes.items()):
            if any(producer not in nodes for _, producer, _ in sources(node)):
                del nodes[name]
                dropped.append(name)
                changed = True
    if not stereo:
        dropped.append(disparity)
    return write(config, path), list(nodes), dropped


def tracked_people(folder, config):
    """Per frame, the number of tracked people the people log wrote (the JSON lines writer fed
    by the fuzzy engine's output)."""
    engine = the_node(config, "saccade.fuzzy.engine", "the config")
    logs = [node["params"]["path"] for node in config["nodes"].values()
            if node["plugin"] == "saccade.io.jsonl_writer"
            and any(producer == engine for _, producer, _ in sources(node))]
    if len(logs) != 1:
        sys.exit(f"expected one JSON lines writer fed by '{engine}', found {len(logs)}")
    import json
    counts = []
    with open(os.path.join(folder, logs[0])) as f:
        for line in f:
            record = json.loads(line)
            counts.append((record.get("timestamp_ns", 0), len(record.get("objects", []))))
    return counts


def main():
    args = parse_args()
    temporary = args.recording is None
    root = tempfile.mkdtemp(prefix="saccade_sys2_") if temporary else os.path.abspath(args.recording)
    os.makedirs(root, exist_ok=True)
    config = load_config(args.config)
    failures, summary = [], []
    try:
        print(f"System 2 (Aguirre et al.) benchmark: {args.config}")
        print(f"  {args.frames} frames per repetition (the recording looped), {args.repeat} "
              f"repetitions after a warm-up, 1 thread")
        print(f"  load: {' '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min), "
              f"{os.cpu_count()} cores")
        for people in args.people:
            scene = os.path.join(args.scenes, f"bench_{people}.yaml")
            folder = os.path.join(root, f"bench_{people}")
            os.makedirs(folder, exist_ok=True)
            recording = record(args, config, scene, folder)
            recorded = len(os.listdir(recording["left"]))
            print(f"\n=== {people} {'person' if people == 1 else 'people'}: {scene}, "
                  f"{recorded} recorded frames (320x240 pair and SGBM disparity)")

            # The people are there: tracked in the second half of the recording.
            check, _, _ = bench_config(args, config, recording, True, True, recorded,
                                       os.path.join(folder, "check.yaml"))
            check_out = os.path.join(folder, "check")
            run([args.saccade, "--plugin-path", os.path.abspath(args.bench_plugins), "run",
                 check, "--out", check_out, "-q"], f"tracking check, {people} people")
            counts = tracked_people(check_out, config)
            later = [c for _, c in counts[len(counts) // 2:]] or [0]
            tracked = statistics.median(later)
            print(f"tracked people per frame (second half of the recording, from the people "
                  f"log): median {tracked:g}, min {min(later)}, max {max(later)} "
                  f"(the scene has {people})")
            if tracked != people:
                failures.append(f"{people} people: {tracked:g} tracked per frame (median)")

            for mode in ("stereo", "no-stereo"):
                path, kept, dropped = bench_config(
                    args, config, recording, mode == "stereo", False, args.frames,
                    os.path.join(folder, f"bench_{mode}.yaml"))
                common = [args.saccade, "--plugin-path", os.path.abspath(args.bench_plugins),
                          "bench", path, "--frames", str(args.frames), "--threads", "1"]
                out, cpu_full = run(common + ["--repeat", str(args.repeat)],
                                    f"saccade bench ({people} people, {mode})")
                rows = [(m[1], m[2], int(m[3]), float(m[4]), float(m[5]), float(m[6]))
                        for m in TABLE_ROW.finditer(out)]
                fps = FPS_LINE.search(out)
                cpu_ms = float("nan")
                if args.repeat > 1:
                    _, cpu_one = run(common + ["--repeat", "1"],
                                     f"saccade bench ({people} people, {mode}, one repetition)")
                    frames_cpu = (args.repeat - 1) * args.frames
                    # os.times counts in 10 ms ticks: with few frames the slope means nothing.
                    if frames_cpu >= 300 and cpu_full > cpu_one:
                        cpu_ms = (cpu_full - cpu_one) * 1e3 / frames_cpu
                nodes_ms = sum(r[3] for r in rows if r[1] != REPLAY)
                source_ms = sum(r[3] for r in rows if r[1] == REPLAY)
                print(f"\n--- {people} people, {mode}: "
                      + ("SGBM at 320x240 and everything after it" if mode == "stereo" else
                         "disparity replayed, reprojection to the fuzzy engine"))
                print(f"left out: {', '.join(dropped)}")
                print(out.rstrip())
                print(f"{people} people, {mode}: latency {nodes_ms:.3f} ms per frame "
                      f"(sum of the node medians without the replay source, {source_ms:.3f} ms) "
                      f"= {1e3 / nodes_ms if nodes_ms > 0 else float('inf'):.1f} Hz")
                if cpu_ms == cpu_ms:
                    print(f"{people} people, {mode}: CPU {cpu_ms:.3f} ms per frame = "
                          f"{1e3 / cpu_ms:.1f} Hz (saccade bench's CPU time, slope between "
                          f"{args.repeat} and 1 repetitions, replay included)")
                if fps:
                    print(f"{people} people, {mode}: saccade bench {float(fps[3]):.1f} fps "
                          f"(median of {fps[2]}, wall time, replay included)")
                if cpu_ms == cpu_ms:
                    # Wall time per call counts the time other processes held the core; the CPU
                    # time per frame spread by each node's share of the wall time removes most of it.
                    wall_total = sum(r[3] for r in rows) or 1.0
                    print(f"per node, CPU ms estimated as wall share x {cpu_ms:.3f} ms: " + ", ".join(
                        f"{r[0]} {cpu_ms * r[3] / wall_total:.3f}"
                        for r in sorted(rows, key=lambda r: -r[3])))
                ranked = sorted((r for r in rows if r[1] != REPLAY), key=lambda r: -r[3])
                print(f"{people} people, {mode}: heaviest nodes: " + ", ".join(
                    f"{r[0]} {r[3]:.3f} ms ({100 * r[3] / nodes_ms:.0f}%)"
                    for r in ranked[:4] if nodes_ms > 0))
                summary.append((people, mode, nodes_ms, cpu_ms, float(fps[3]) if fps else 0.0))

                # Checks of the smoke test: the tools ran and printed what the figures come from.
                if not fps:
                    failures.append(f"{people} people, {mode}: no 'median N fps' line")
                if {r[0] for r in rows} != set(kept):
                    failures.append(f"{people} people, {mode}: the table's nodes "
                                    f"{sorted(r[0] for r in rows)} are not the config's "
                                    f"{sorted(kept)}")
                for r in rows:
                    if r[1] == REPLAY and r[2] != args.frames:
                        failures.append(f"{people} people, {mode}: the replay ran {r[2]} "
                                        f"times, expected {args.frames}")

        print("\nsummary (latency = sum of the node medians, wall; CPU = slope, replay included)")
        print(f"  {'people':>6}  {'mode':9}  {'latency ms':>10}  {'Hz':>7}  {'CPU ms':>7}  "
              f"{'Hz':>7}  {'target':>7}")
        for people, mode, nodes_ms, cpu_ms, _ in summary:
            hz = 1e3 / nodes_ms if nodes_ms > 0 else float("inf")
            cpu_hz = 1e3 / cpu_ms if cpu_ms == cpu_ms else float("nan")
            best = max(hz, cpu_hz if cpu_hz == cpu_hz else 0)
            met = "met" if best >= TARGETS[mode] else "not met"
            print(f"  {people:>6}  {mode:9}  {nodes_ms:10.3f}  {hz:7.1f}  {cpu_ms:7.3f}  "
                  f"{cpu_hz:7.1f}  {met:>7} (>= {TARGETS[mode]:g} Hz)")
        print("(paper: about 30 Hz without the stereo matching)")
    finally:
        if temporary:
            shutil.rmtree(root, ignore_errors=True)
    if failures:
        print("\n".join(["", "FAILED:"] + failures))
        return 1
    if args.smoke:
        print("bench.aguirre.smoke: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
