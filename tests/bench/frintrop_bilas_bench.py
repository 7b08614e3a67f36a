#!/usr/bin/env python3
"""System 3 (BILAS, Frintrop et al. 2005) benchmark: the attention graph of
configs/frintrop_bilas.yaml on one thread, on bimodal scans replayed from memory, at the paper's
361 x 211 and at 721 x 420.

1. Renders the simulated office and corridor once per size with saccade.drivers.sick3d (range
   and reflectance as 32-bit float TIFFs). The simulated SICK has 210 or 420 slices; for the
   paper's 211 rows the 361 x 210 scans get their last slice repeated once.
2. Writes copies of the system config in which the scanner is saccade.bench.scan_replay (the
   scans loaded into memory at create, each copied into a pool buffer per tick: no ray casting,
   no file reading during the runs) and every node the foci do not depend on (the output
   nodes saccade.io.* and the classifier stage of §6) is left out; a second
   copy has saccade.fusion.itti_normalize (Itti's N(), its default params) in place of every
   saccade.fusion.uniqueness (w() and n(0, m)).
3. Runs `saccade bench --threads 1` on each (the nodes size OpenCV's pool to the host's one thread: saccade.ext.threads/1),
   with the focus node set to 1 focus (time to the first focus) and to 5 foci, the variants
   interleaved in the same run and repeated; prints the medians of the per-scan time (the sum
   of the node medians without the replay source), the per-node breakdown at 5 foci, the ratio
   N() / w(), and the process's CPU time per scan with and without its start-up (a 2-scan run
   of the same config).

--smoke runs everything with a few scans and repetitions and checks only that the tools ran and
printed their figures (never how fast anything is); the ctest bench.frintrop_bilas.smoke runs it.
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ratajczak2016_bench import node_blocks  # noqa: E402  (the same config splitting)

REPLAY = "saccade.bench.scan_replay"
UNIQUENESS, ITTI = "saccade.fusion.uniqueness", "saccade.fusion.itti_normalize"
NUMBER = r"-?\d+(?:\.\d+)?"
TABLE_ROW = re.compile(
    rf"^(\S+)\s+(\S+)\s+(\d+)\s+({NUMBER})\s+({NUMBER})\s+({NUMBER})\s+\d+\s+\d+$", re.M)
FPS_LINE = re.compile(
    rf"^(\d+) frames x (\d+) repetitions \(after 1 warm-up\): median ({NUMBER}) fps", re.M)
# (label, points, slices of the simulator, rows replayed)
SIZES = [("361x211", 361, 210, 211), ("721x420", 721, 420, 420)]

RENDER = """saccade: 1
name: frintrop_bilas_bench_render
nodes:
  scanner:
    plugin: saccade.drivers.sick3d
    params: {{ backend: sim, scene: {scene}, points: "{points}", slices: "{slices}",
              scan_time: 2.0, end: {end} }}
  range:
    plugin: saccade.io.image_writer
    inputs: {{ image: scanner.range }}
    params: {{ path: "range/scan_{{index:03}}.tiff" }}
  reflectance:
    plugin: saccade.io.image_writer
    inputs: {{ image: scanner.reflectance }}
    params: {{ path: "reflectance/scan_{{index:03}}.tiff" }}
"""


def parse_args():
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("--saccade", required=True, help="the saccade CLI")
    a.add_argument("--bench-plugins", required=True,
                   help="folder holding the saccade_bench_laser library")
    a.add_argument("--config", required=True, help="configs/frintrop_bilas.yaml")
    a.add_argument("--scene", required=True, help="configs/scenes/office_corridor.yaml")
    a.add_argument("--scans", type=int, default=5, help="scans to render per size (2 s apart)")
    a.add_argument("--frames", type=int, default=200,
                   help="scans per bench repetition; more than rendered loops them")
    a.add_argument("--repeat", type=int, default=5, help="saccade bench repetitions per run")
    a.add_argument("--runs", type=int, default=3,
                   help="interleaved runs of every variant (medians over them)")
    a.add_argument("--smoke", action="store_true",
                   help="few scans; check that the figures are printed (no timing checks)")
    args = a.parse_args()
    if args.smoke:
        # Two scans, so that the replay alternates as in the real run. (With a single scan the
        # sanitizer build's LeakSanitizer crashed in its own tracer at exit: see the notes.)
        args.scans, args.frames, args.repeat, args.runs = 2, 4, 1, 1
    if min(args.scans, args.frames, args.repeat, args.runs) < 1:
        a.error("--scans, --frames, --repeat and --runs must be positive")
    return args




def run(cmd, what):
    """Runs cmd; returns (stdout, CPU seconds of the child)."""
    t0 = os.times()
    p = subprocess.run(cmd, capture_output=True, text=True)
    t1 = os.times()
    if p.returncode != 0:
        sys.exit(f"{what} failed (exit {p.returncode}): {' '.join(cmd)}\n{p.stdout}{p.stderr}")
    return p.stdout, (t1.children_user - t0.children_user) + (t1.children_system - t0.children_system)


def render(args, folder, points, slices, rows):
    """Renders args.scans scans; returns the folders of range and reflectance TIFFs."""
    config = os.path.join(folder, "render.yaml")
    with open(config, "w") as f:
        f.write(RENDER.format(scene=os.path.abspath(args.scene), points=points, slices=slices,
                              end=2.0 * args.scans))
    run([args.saccade, "run", config, "--out", folder, "-q"], f"rendering {points}x{slices}")
    paths = {k: os.path.join(folder, k) for k in ("range", "reflectance")}
    if rows != slices:
        import cv2  # only for the 211-row case
        for d in paths.values():
            for name in os.listdir(d):
                p = os.path.join(d, name)
                m = cv2.imread(p, cv2.IMREAD_UNCHANGED)
                m = cv2.copyMakeBorder(m, 0, rows - slices, 0, 0, cv2.BORDER_REPLICATE)
                cv2.imwrite(p, m)
    return paths


def bench_configs(args, scans, folder):
    """The system config with the scanner replaced by the replay source and no output nodes,
    with w() and with N(). Returns ({variant: path}, scanner name, nodes left out, kept)."""
    head, blocks = node_blocks(args.config)

    def plugin(name):
        m = re.search(r"\bplugin:\s*([\w.-]+)", "\n".join(blocks[name]))
        return m[1] if m else ""

    scanners = [n for n in blocks if plugin(n) == "saccade.drivers.sick3d"]
    if len(scanners) != 1:
        sys.exit(f"{args.config}: expected one saccade.drivers.sick3d node, found {scanners}")
    scanner = scanners[0]
    blocks[scanner] = [f"    plugin: {REPLAY}",
                       f"    params: {{ range: {scans['range']}, "
                       f"reflectance: {scans['reflectance']}, frames: {args.frames} }}"]
    if "foci" not in blocks or plugin("foci") != "saccade.attention.foa":
        sys.exit(f"{args.config}: expected the focus node 'foci' (saccade.attention.foa)")
    # Only the nodes the foci depend on: the time to the foci, without the outputs (saccade.io.*)
    # and the classifier stage of §6 behind them.
    producers = {}
    for name, spec in yaml.safe_load(open(args.config))["nodes"].items():
        edges = (spec.get("inputs") or {}).values()
        producers[name] = {(e if isinstance(e, str) else e["from"]).split(".")[0] for e in edges}
    needed, todo = set(), ["foci"]
    while todo:
        n = todo.pop()
        if n not in needed:
            needed.add(n)
            todo.extend(producers.get(n, ()))
    dropped = [n for n in blocks if n not in needed]
    for n in dropped:
        del blocks[n]
    paths = {}
    for variant in ("w", "N"):
        path = os.path.join(folder, f"bench_{variant}.yaml")
        with open(path, "w") as f:
            f.write("# Generated by tests/bench/frintrop_bilas_bench.py from " + args.config + "\n")
            f.write("\n".join(head + ["nodes:"]) + "\n")
            for name, lines in blocks.items():
                if variant == "N" and plugin(name) == UNIQUENESS:
                    # Itti's N() with its own defaults: w()'s params are not N()'s.
                    lines = [line.replace(UNIQUENESS, ITTI) for line in lines
                             if not line.lstrip().startswith("params:")]
                f.write("\n".join([f"  {name}:"] + lines) + "\n")
        paths[variant] = path
    return paths, scanner, dropped, list(blocks)


def bench(args, config, foci):
    """Returns (output, {node: (plugin, calls, median ms)}, CPU ms per scan of the process,
    the same without the start-up)."""
    def bench_run(frames, repeat):
        return run([args.saccade, "--plugin-path", os.path.abspath(args.bench_plugins), "bench",
                    config, "--frames", str(frames), "--repeat", str(repeat),
                    "--threads", "1", "--set", f"foci.max_foci={foci}"], "saccade bench")
    out, cpu = bench_run(args.frames, args.repeat)
    rows = {m[1]: (m[2], int(m[3]), float(m[4])) for m in TABLE_ROW.finditer(out)}
    scans = (args.repeat + 1) * args.frames  # the warm-up run counts too
    # Start-up (plugin loading, creating the nodes, reading the scans: about 0.5 s of CPU here,
    # as much as 500 scans at 1 ms) is the CPU of a run of 2 scans; the net figure leaves it out.
    _, start = bench_run(1, 1)
    net = (cpu - start) * 1e3 / (scans - 2) if scans > 2 else float("nan")
    return out, rows, cpu * 1e3 / scans, net


def main():
    args = parse_args()
    folder = tempfile.mkdtemp(prefix="saccade_sys3_")
    failures = []
    print(f"System 3 (BILAS) benchmark: {args.config}, 1 thread, scans replayed from memory")
    print(f"  {args.frames} scans per repetition, {args.repeat} repetitions per saccade bench "
          f"(node medians), {args.runs} interleaved runs per variant (medians over them)")
    print(f"  load: {' '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min), "
          f"{os.cpu_count()} cores")
    summary = []
    try:
        for label, points, slices, rows_out in SIZES:
            sub = os.path.join(folder, label)
            os.makedirs(sub)
            scans = render(args, sub, points, slices, rows_out)
            configs, scanner, dropped, kept = bench_configs(args, scans, sub)
            totals = {(v, k): [] for v in configs for k in (1, 5)}
            cpus = {(v, k): [] for v in configs for k in (1, 5)}
            nets = {(v, k): [] for v in configs for k in (1, 5)}
            node_ms = {}  # node -> list of medians (w, 5 foci)
            last = {}
            for _ in range(args.runs):
                for variant, config in configs.items():
                    for foci in (1, 5):
                        out, rows, cpu, net = bench(args, config, foci)
                        last[(variant, foci)] = (out, rows)
                        cpus[(variant, foci)].append(cpu)
                        nets[(variant, foci)].append(net)
                        totals[(variant, foci)].append(
                            sum(ms for plug, _, ms in rows.values() if plug != REPLAY))
                        if variant == "w" and foci == 5:
                            for name, (_, _, ms) in rows.items():
                                node_ms.setdefault(name, []).append(ms)
                        if set(rows) != set(kept):
                            failures.append(f"{label} {variant} {foci}: the table's nodes "
                                            f"{sorted(rows)} are not the config's {sorted(kept)}")
                        for name, (plug, calls, _) in rows.items():
                            if calls != args.frames:
                                failures.append(f"{label} {variant}: node {name} ran {calls} "
                                                f"times, expected {args.frames}")
                        if not FPS_LINE.search(out):
                            failures.append("saccade bench printed no 'median N fps' line")
            med = {key: statistics.median(v) for key, v in totals.items()}
            med_cpu = {key: statistics.median(v) for key, v in cpus.items()}
            med_net = {key: statistics.median(v) for key, v in nets.items()}
            print()
            print(f"{label}: scanner '{scanner}' -> {REPLAY}; left out: {', '.join(dropped)}")
            print(f"  per node, w(), 5 foci (median ms per scan, wall time):")
            plugins = {n: r[0] for n, r in last[("w", 5)][1].items()}
            width = max(len(n) for n in node_ms)
            total5 = med[("w", 5)] or 1.0
            for name in sorted(node_ms, key=lambda n: -statistics.median(node_ms[n])):
                ms = statistics.median(node_ms[name])
                share = "" if plugins[name] == REPLAY else f"{100 * ms / total5:5.1f}%"
                print(f"    {name:{width}}  {plugins[name]:34}  {ms:8.4f}  {share}")
            for foci in (1, 5):
                w, n = med[("w", foci)], med[("N", foci)]
                ratio = n / w if w > 0 else float("nan")
                summary.append((label, foci, w, n, ratio, med_cpu[("w", foci)],
                                med_cpu[("N", foci)], med_net[("w", foci)],
                                med_net[("N", foci)]))
    finally:
        shutil.rmtree(folder, ignore_errors=True)

    print()
    print("BILAS per scan (median ms): wall = sum of the node medians without the replay source;")
    print("CPU = the saccade bench process's CPU time / scans run (replay, start-up included);")
    print("net = the same without the start-up (the CPU of a 2-scan run subtracted)")
    print(f"  {'scan':8}  {'foci':>4}  {'w() wall':>8}  {'N() wall':>8}  {'N()/w()':>7}  "
          f"{'w() CPU':>8}  {'N() CPU':>8}  {'N()/w()':>7}  {'w() net':>8}  {'N() net':>8}")
    for label, foci, w, n, ratio, wc, nc, wn, nn in summary:
        print(f"  {label:8}  {foci:>4}  {w:8.4f}  {n:8.4f}  {ratio:7.3f}  {wc:8.4f}  {nc:8.4f}  "
              f"{nc / wc if wc > 0 else float('nan'):7.3f}  {wn:8.4f}  {nn:8.4f}")
    first = [s for s in summary if s[0] == "361x211" and s[1] == 1]
    if first:
        best = min(first[0][2], first[0][5], first[0][7])
        print(f"first focus at 361x211: {first[0][2]:.4f} ms wall, {first[0][5]:.4f} ms CPU, "
              f"{first[0][7]:.4f} ms CPU net of start-up (target <= 2 ms: "
              f"{'met' if best <= 2 else 'not met'}; paper: 230 ms on a 2.4 GHz Pentium IV)")
    if len(summary) != 2 * len(SIZES):
        failures.append("not every size and focus count was timed")
    if failures:
        print("\n".join(["", "FAILED:"] + sorted(set(failures))))
        return 1
    if args.smoke:
        print("bench.frintrop_bilas.smoke: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
