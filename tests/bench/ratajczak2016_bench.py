#!/usr/bin/env python3
"""System 1 (Ratajczak 2016) benchmark: the full pipeline of configs/ratajczak2016.yaml at 640x480
on one thread, on frames replayed from memory.

1. Records the simulated living room once (configs/examples/sim_record_xtion.yaml, 2 s = 60
   frames by default) into a temporary folder.
2. Writes a copy of the system config in which the camera is saccade.bench.replay (the
   recording decoded into memory at create, each frame copied into a fresh buffer per tick: no
   rendering, no file reading or decoding during the runs) and the output nodes (saccade.io.*:
   overlay, video and JSON writers) are left out, with every node that then misses an input.
3. Runs `saccade bench` on it (median frame rate and per-node table over the repetitions), once
   more with one repetition to get the CPU time per frame as the slope between the two runs
   (the figure that does not depend on the machine's load), and prints the figures.
4. Runs saccade_bench_spectral_residual on the recorded frames (gray): time ratio and map
   correlation against OpenCV contrib's StaticSaliencySpectralResidual.

--smoke runs everything with a few frames and checks only that the tools ran and printed their
figures (never how fast anything is); the ctest bench.ratajczak2016.smoke runs it.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile


REPLAY = "saccade.bench.replay"
NUMBER = r"-?\d+(?:\.\d+)?"


def parse_args():
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("--saccade", required=True, help="the saccade CLI")
    a.add_argument("--bench-plugins", required=True,
                   help="folder holding the saccade_bench_nodes library")
    a.add_argument("--config", required=True, help="configs/ratajczak2016.yaml")
    a.add_argument("--recorder", required=True, help="configs/examples/sim_record_xtion.yaml")
    a.add_argument("--spectral-residual-bench", help="saccade_bench_spectral_residual")
    a.add_argument("--seconds", type=float, default=2.0, help="seconds to record (30 FPS)")
    a.add_argument("--frames", type=int, default=600,
                   help="frames per repetition; more than recorded loops the recording")
    a.add_argument("--repeat", type=int, default=7, help="timed repetitions (medians)")
    a.add_argument("--sr-repetitions", type=int, default=10,
                   help="passes over the frames of the spectral residual comparison")
    a.add_argument("--recording", help="use (or make, if absent) the recording in this folder "
                                       "instead of a temporary one")
    a.add_argument("--smoke", action="store_true",
                   help="few frames; check that the figures are printed (no timing checks)")
    args = a.parse_args()
    if args.smoke:
        args.seconds, args.frames, args.repeat, args.sr_repetitions = 0.2, 12, 2, 1
    if args.repeat < 2:
        a.error("--repeat must be at least 2 (the CPU figure is a slope between two runs)")
    if args.frames < 1 or args.seconds <= 0:
        a.error("--frames and --seconds must be positive")
    return args


def run(cmd, what):
    """Runs cmd; returns (stdout, CPU seconds of the child). Exits with its stderr on failure."""
    t0 = os.times()
    p = subprocess.run(cmd, capture_output=True, text=True)
    t1 = os.times()
    if p.returncode != 0:
        sys.exit(f"{what} failed (exit {p.returncode}): {' '.join(cmd)}\n{p.stdout}{p.stderr}")
    return p.stdout, (t1.children_user - t0.children_user) + (t1.children_system - t0.children_system)


def record(args, folder):
    xtion = os.path.join(folder, "recording", "xtion")
    if not os.path.isdir(os.path.join(xtion, "color")):
        run([args.saccade, "run", args.recorder, "--out", folder, "-q",
             "--set", f"xtion.end={args.seconds}"], "recording the living room")
    return {"color": os.path.join(xtion, "color"), "depth": os.path.join(xtion, "depth"),
            "audio": os.path.join(xtion, "audio.wav")}


NODE_LINE = re.compile(r"^  ([A-Za-z_][\w-]*):\s*(?:#.*)?$")
PLUGIN = re.compile(r"\bplugin:\s*([\w.-]+)")
REFERENCE = re.compile(r"\b([A-Za-z_][\w-]*)\.([A-Za-z_]\w*)\b")


def node_blocks(path):
    """Splits a graph config into (lines before the nodes, {node name: its lines}) by
    indentation (block-style nodes two spaces in, as the project's configs are written), so that
    no YAML library is needed."""
    with open(path) as f:
        lines = f.read().splitlines()
    head, blocks, current, in_nodes = [], {}, None, False
    for line in lines:
        if re.match(r"^nodes:\s*(?:#.*)?$", line):
            in_nodes = True
            continue
        if in_nodes and re.match(r"^\S", line) and not line.startswith("#"):
            sys.exit(f"{path}: top-level key after 'nodes:' ({line!r}): not supported here")
        m = NODE_LINE.match(line) if in_nodes else None
        if m:
            current = m[1]
            blocks[current] = []
        elif in_nodes and current:
            blocks[current].append(line)
        elif not in_nodes:
            if line.startswith("plugin_path:"):
                sys.exit(f"{path}: plugin_path is not supported by this benchmark")
            head.append(line)
    if not blocks:
        sys.exit(f"{path}: no nodes found (expected block-style nodes two spaces in)")
    return head, blocks


def bench_config(args, recording, folder):
    """The system config with the camera replaced by the replay source and no output nodes.
    Returns (path, the camera's name, names of the nodes left out, names of the nodes kept)."""
    head, blocks = node_blocks(args.config)

    def plugin(name):
        m = PLUGIN.search("\n".join(blocks[name]))
        return m[1] if m else ""

    cameras = [n for n in blocks if plugin(n) == "saccade.drivers.xtion"]
    if len(cameras) != 1:
        sys.exit(f"{args.config}: expected one saccade.drivers.xtion node, found {cameras}")
    camera = cameras[0]
    params = ", ".join(f"{k}: {json.dumps(v)}" for k, v in recording.items())
    blocks[camera] = [f"    plugin: {REPLAY}",
                      f"    params: {{ {params}, fps: 30, frames: {args.frames} }}"]
    dropped = [n for n in blocks if plugin(n).startswith("saccade.io.")]
    for n in dropped:
        del blocks[n]
    replay_ports = {"color", "depth", "audio"}
    changed = True
    while changed:  # leave out every node fed by a node (or camera port) that is gone
        changed = False
        for name, lines in list(blocks.items()):
            text = "\n".join(line.split("#", 1)[0] for line in lines)
            for source, port in REFERENCE.findall(text):
                if source == camera and port not in replay_ports or (
                        source in dropped and source not in blocks):
                    del blocks[name]
                    dropped.append(name)
                    changed = True
                    break
    path = os.path.join(folder, "ratajczak2016_bench.yaml")
    with open(path, "w") as f:
        f.write("# Generated by tests/bench/ratajczak2016_bench.py from " + args.config + "\n")
        f.write("\n".join(head + ["nodes:"]) + "\n")
        for name, lines in blocks.items():
            f.write("\n".join([f"  {name}:"] + lines) + "\n")
    return path, camera, dropped, list(blocks)


TABLE_ROW = re.compile(rf"^(\S+)\s+(\S+)\s+(\d+)\s+({NUMBER})\s+({NUMBER})\s+({NUMBER})\s+\d+\s+\d+$",
                       re.M)
FPS_LINE = re.compile(rf"^(\d+) frames x (\d+) repetitions \(after 1 warm-up\): median ({NUMBER}) fps",
                      re.M)


def main():
    args = parse_args()
    temporary = args.recording is None
    folder = tempfile.mkdtemp(prefix="saccade_sys1_") if temporary else os.path.abspath(args.recording)
    os.makedirs(folder, exist_ok=True)
    failures = []
    try:
        recording = record(args, folder)
        recorded = len([f for f in os.listdir(recording["color"]) if f.endswith(".png")])
        config, camera, dropped, kept = bench_config(args, recording, folder)
        common = [args.saccade, "--plugin-path", os.path.abspath(args.bench_plugins), "bench", config, "--frames", str(args.frames), "--threads", "1"]
        out, cpu_full = run(common + ["--repeat", str(args.repeat)], "saccade bench")
        _, cpu_one = run(common + ["--repeat", "1"], "saccade bench (one repetition)")
        frames_cpu = (args.repeat - 1) * args.frames  # the runs run B has more than run A
        # os.times counts in 10 ms ticks: with few frames the slope means nothing.
        precise = frames_cpu >= 300 and cpu_full > cpu_one
        cpu_ms = (cpu_full - cpu_one) * 1e3 / frames_cpu if precise else float("nan")

        rows = [(m[1], m[2], int(m[3]), float(m[4]), float(m[5]), float(m[6]))
                for m in TABLE_ROW.finditer(out)]
        fps = FPS_LINE.search(out)
        print(f"System 1 (Ratajczak 2016) benchmark: {args.config}")
        print(f"  camera '{camera}' -> {REPLAY}: {recorded} recorded frames of the living room "
              f"held in memory, {args.frames} frames per repetition (looped), 1 thread")
        print(f"  left out (outputs, not the model): {', '.join(dropped) if dropped else 'none'}")
        print(f"  load: {' '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min), "
              f"{os.cpu_count()} cores")
        print()
        print(out.rstrip())
        print()
        if cpu_ms == cpu_ms:
            # Wall time per call counts the time other processes held the core; spreading the
            # CPU time per frame over the nodes by their share of the wall time removes most of it.
            print(f"per node, CPU time estimated as share x {cpu_ms:.4f} ms per frame:")
            width = max(len(r[0]) for r in rows)
            print(f"  {'node':{width}}  {'plugin':36}  {'wall ms':>9}  {'share':>6}  {'CPU ms':>8}")
            share_total = sum(r[5] for r in rows) or 1.0
            for r in rows:
                print(f"  {r[0]:{width}}  {r[1]:36}  {r[3]:9.4f}  {r[5]:5.1f}%  "
                      f"{cpu_ms * r[5] / share_total:8.4f}")
            print()
        total = sum(r[3] for r in rows)
        source = sum(r[3] for r in rows if r[1] == REPLAY)
        if fps:
            print(f"system 1 fps: {float(fps[3]):.1f} (median of {fps[2]}, wall time, saccade bench)")
        print(f"system 1 per frame: {total:.4f} ms in the nodes (sum of the node medians), "
              f"{total - source:.4f} ms without the replay source")
        if cpu_ms == cpu_ms:
            print(f"system 1 CPU: {cpu_ms:.4f} ms per frame = {1e3 / cpu_ms:.1f} fps (CPU time of "
                  f"saccade bench, slope between {args.repeat} and 1 repetitions)")
        else:
            print(f"system 1 CPU: n/a ({frames_cpu} frames between the two runs: too few to time "
                  f"with the 10 ms resolution of CPU time)")
        ranked = sorted((r for r in rows if r[1] != REPLAY), key=lambda r: -r[3])
        print("system 1 heaviest nodes: " + ", ".join(
            f"{r[0]} {r[3]:.4f} ms ({100 * r[3] / total:.0f}%)" for r in ranked[:4]))
        best = max(float(fps[3]) if fps else 0, 1e3 / cpu_ms if cpu_ms == cpu_ms else 0)
        print(f"target >= 1000 fps: {'met' if best >= 1000 else 'not met'} "
              f"(paper: 70 fps on an Intel i3-2120T)")

        # Checks of the smoke test: the tools ran and printed what the figures come from.
        if not fps:
            failures.append("saccade bench printed no 'median N fps' line")
        expected = set(kept)
        if {r[0] for r in rows} != expected:
            failures.append(f"the table's nodes {sorted(r[0] for r in rows)} are not the "
                            f"config's {sorted(expected)}")
        for r in rows:
            if r[2] != args.frames and r[1] in (REPLAY, "saccade.saliency.spectral_residual"):
                failures.append(f"node {r[0]} ran {r[2]} times, expected {args.frames}")

        if args.spectral_residual_bench:
            print()
            sr_cmd = [args.spectral_residual_bench, "--frames-dir", recording["color"],
                      "--repetitions", str(args.sr_repetitions)]
            sr, _ = run(sr_cmd, "saccade_bench_spectral_residual")
            print(sr.rstrip())
            ratio = re.search(rf"^spectral residual ratio: ({NUMBER}) \(saccade / opencv\)", sr, re.M)
            corr = re.search(rf"^spectral residual correlation: median ({NUMBER}), min ({NUMBER})",
                             sr, re.M)
            if not ratio:
                failures.append("no 'spectral residual ratio:' line")
            if not corr:
                failures.append("no 'spectral residual correlation:' line")
            elif float(corr[2]) < 0.9:
                failures.append(f"map correlation with OpenCV's {corr[2]} is below 0.9")
            else:
                print("correlation >= 0.9 on every frame: yes")
        else:
            print("\nspectral residual comparison: not built (OpenCV contrib's saliency module "
                  "was not found)")
    finally:
        if temporary:
            shutil.rmtree(folder, ignore_errors=True)
    if failures:
        print("\n".join(["", "FAILED:"] + failures))
        return 1
    if args.smoke:
        print("bench.ratajczak2016.smoke: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
