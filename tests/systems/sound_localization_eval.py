#!/usr/bin/python3
"""Sound localization accuracy of system 1 (Ratajczak et al. 2016, §III.D.5).

Renders the simulated Xtion microphones on configs/scenes/eval/sound_localization/
sound_localization.yaml (speech from 2.5 m at azimuths -60 ... +60 degrees in 15-degree steps,
at five voice levels, each source alone in its own slot) twice: with the sensor noise (the
robot's ego noise and the room noise) and without it. The noisy recording goes through the
sound path of configs/ratajczak2016.yaml (its butterworth, energy_gate and itd_localizer nodes
with their params) in 33 ms buffers; each buffer's azimuth is compared with the source's true
azimuth. The SNR of each voice level is computed from the two renderings: speech power (the
noise-free rendering) over noise power (the difference of the two), over the samples where the
level's sources speak. Writes a markdown table, prints it, and exits with status 1 when the
median error at 10 dB SNR exceeds 5 degrees (issue 5's criterion).

    /usr/bin/python3 tests/systems/sound_localization_eval.py build/bin/saccade table.md
"""

import argparse
import copy
import json
import math
import pathlib
import shutil
import statistics
import subprocess
import sys
import tempfile
import warnings

import numpy as np
import scipy.io.wavfile
import scipy.signal
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
SYSTEM_CONFIG = ROOT / "configs" / "ratajczak2016.yaml"
SCENE = ROOT / "configs" / "scenes" / "eval" / "sound_localization" / "sound_localization.yaml"
BUFFER = 1470            # samples: one 30 FPS frame at 44.1 kHz, the system's audio block
TARGET_SNR_DB = 10.0
SNR_TOLERANCE_DB = 1.5   # the scene's level nearest to 10 dB must lie this close to it
MAX_MEDIAN_ERROR_DEG = 5.0


def fail(message):
    print(f"sound_localization_eval: error: {message}", file=sys.stderr)
    sys.exit(2)


def run(command, log):
    with open(log, "w") as f:
        result = subprocess.run(command, stdout=f, stderr=subprocess.STDOUT, cwd=ROOT)
    if result.returncode != 0:
        fail(f"{' '.join(map(str, command))} failed ({result.returncode}):\n"
             f"{pathlib.Path(log).read_text()[-2000:]}")


def find_node(nodes, plugin):
    names = [n for n, spec in nodes.items() if spec.get("plugin") == plugin]
    if len(names) != 1:
        fail(f"{SYSTEM_CONFIG}: expected one node of plugin {plugin}, found {names or 'none'}")
    return names[0]


def record_graph(camera_spec, noise):
    """The system's camera on the localization scene, its audio and truth written to files.
    One frame a second: the audio blocks concatenate seamlessly whatever the frame rate."""
    camera = copy.deepcopy(camera_spec)
    camera.setdefault("params", {}).update(
        {"backend": "sim", "scene": str(SCENE), "fps": 1, "noise": noise})
    return {"saccade": 1, "name": "sound_localization_record", "nodes": {
        "camera": camera,
        "audio": {"plugin": "saccade.io.wav_writer", "inputs": {"audio": "camera.audio"},
                  "params": {"path": "audio.wav", "format": "float"}},
        "truth": {"plugin": "saccade.io.jsonl_writer", "inputs": {"text": "camera.truth"},
                  "params": {"path": "truth.jsonl"}}}}


def localize_graph(system, wav):
    """The system's sound path (low-pass, energy gate, ITD localizer) fed from a WAV file in
    the system's blocks; the localizer's azimuth and the gate's decision are written."""
    nodes = system["nodes"]
    camera = find_node(nodes, "saccade.drivers.xtion")
    chain = [find_node(nodes, p) for p in ("saccade.audio.butterworth",
                                           "saccade.audio.energy_gate",
                                           "saccade.audio.itd_localizer")]
    graph = {"saccade": 1, "name": "sound_localization_localize", "nodes": {
        "source": {"plugin": "saccade.io.wav_source",
                   "params": {"path": str(wav), "block": BUFFER}}}}
    for name in chain:
        spec = copy.deepcopy(nodes[name])
        for port, edge in spec.get("inputs", {}).items():
            producer = edge if isinstance(edge, str) else edge["from"]
            node = producer.partition(".")[0]
            if node == camera:
                producer = "source.audio"
            elif node not in chain:
                fail(f"{SYSTEM_CONFIG}: node '{name}' input '{port}' comes from '{producer}', "
                     f"outside the sound path")
            spec["inputs"][port] = producer if isinstance(edge, str) else {**edge,
                                                                           "from": producer}
        graph["nodes"][name] = spec
    gate, localizer = chain[1], chain[2]
    graph["nodes"]["azimuth_log"] = {"plugin": "saccade.io.jsonl_writer",
                                     "inputs": {"vector": f"{localizer}.azimuth"},
                                     "params": {"path": "azimuth.jsonl"}}
    graph["nodes"]["gate_log"] = {"plugin": "saccade.io.jsonl_writer",
                                  "inputs": {"vector": f"{gate}.detected"},
                                  "params": {"path": "gate.jsonl"}}
    return graph


def vectors(path):
    out = {}
    for line in pathlib.Path(path).read_text().splitlines():
        record = json.loads(line)
        out[record["timestamp_ns"]] = record["vector"]
    return out


def gate_decisions(system, gates, azimuths, rate):
    """Per localizer buffer, whether the gate let it through, as the runner pairs them: the
    localizer takes the gate's newest packet (`sync: latest`, at most max_age_ms old). The
    gate cuts buffer_ms buffers (1455 samples) out of the 1470-sample blocks, stamped with
    their first sample, and reports in the block where a buffer completes."""
    nodes = system["nodes"]
    gate = nodes[find_node(nodes, "saccade.audio.energy_gate")]
    localizer = nodes[find_node(nodes, "saccade.audio.itd_localizer")]
    buffer = round(rate * float(gate.get("params", {}).get("buffer_ms", 33)) / 1000)
    edge = localizer.get("inputs", {}).get("gate")
    if edge is None:
        return {t: True for t in azimuths}       # an ungated localizer uses every buffer
    max_age_ns = (edge.get("max_age_ms", math.inf) if isinstance(edge, dict) else math.inf) * 1e6
    produced = {}   # block index -> the gate packet it produced (the last one, if several)
    for t_ns, vector in sorted(gates.items()):
        first = round(t_ns * rate / 1e9)
        produced[(first + buffer - 1) // BUFFER] = (t_ns, vector)
    out, latest = {}, None
    for t_ns in sorted(azimuths):
        block = round(t_ns * rate / 1e9) // BUFFER
        latest = produced.get(block, latest)
        out[t_ns] = (latest is not None and t_ns - latest[0] <= max_age_ns and
                     latest[1][0] >= 0.5)
    return out


def read_wav(path):
    with warnings.catch_warnings():   # libsndfile's PEAK chunk, which scipy does not read
        warnings.simplefilter("ignore", scipy.io.wavfile.WavFileWarning)
        rate, samples = scipy.io.wavfile.read(path)
    if samples.ndim != 2 or samples.shape[1] != 2 or samples.dtype != np.float32:
        fail(f"{path}: expected a 2-channel float WAV, got {samples.dtype} {samples.shape}")
    return rate, samples.astype(np.float64)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("saccade", help="the saccade CLI (build/bin/saccade)")
    parser.add_argument("table", help="markdown file to write the table to")
    parser.add_argument("--work", help="keep the runs' files in this folder")
    args = parser.parse_args()
    saccade = pathlib.Path(args.saccade).resolve()
    work = pathlib.Path(args.work).resolve() if args.work else pathlib.Path(
        tempfile.mkdtemp(prefix="sound_localization_eval_"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        status = evaluate(saccade, work, args.table)
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)
    sys.exit(status)


def evaluate(saccade, work, table_path):
    system = yaml.safe_load(SYSTEM_CONFIG.read_text())
    camera_spec = system["nodes"][find_node(system["nodes"], "saccade.drivers.xtion")]
    scene = yaml.safe_load(SCENE.read_text())

    for label, noise in (("noisy", True), ("clean", False)):
        (work / label).mkdir(exist_ok=True)
        config = work / f"record_{label}.yaml"
        config.write_text(yaml.safe_dump(record_graph(camera_spec, noise), sort_keys=False))
        run([saccade, "run", config, "--quiet", "--out", work / label], work / f"{label}.log")
    config = work / "localize.yaml"
    config.write_text(yaml.safe_dump(localize_graph(system, work / "noisy" / "audio.wav"),
                                     sort_keys=False))
    run([saccade, "run", config, "--quiet", "--out", work / "localize"], work / "localize.log")

    rate, noisy = read_wav(work / "noisy" / "audio.wav")
    rate_clean, clean = read_wav(work / "clean" / "audio.wav")
    if rate != rate_clean or noisy.shape != clean.shape:
        fail("the noisy and the clean renderings differ in rate or length")
    noise = noisy - clean
    first = min(s["active"][0][0] for s in scene["sounds"])
    if np.any(clean[:int(first * rate)] != 0) or not np.any(noise[:int(first * rate)] != 0):
        fail("the rendering without sensor noise is not silent before the first source speaks, "
             "or the one with noise is: the SNR could not be computed from them")
    lowpass = scipy.signal.butter(6, 4000, fs=rate, output="sos")
    clean_lp = scipy.signal.sosfilt(lowpass, clean, axis=0)
    noise_lp = scipy.signal.sosfilt(lowpass, noise, axis=0)

    # True azimuths: the simulator's truth (radians, + = left), checked against the geometry
    # of the scene file computed here (the robot at its first waypoint, the microphones' mount).
    robot = scene["robot"]["path"][0]
    mount = scene["robot"]["mounts"]["microphones"]["position"]
    yaw = math.radians(robot.get("yaw_deg", 0))
    mic = (robot["at"][0] + mount[0] * math.cos(yaw) - mount[1] * math.sin(yaw),
           robot["at"][1] + mount[0] * math.sin(yaw) + mount[1] * math.cos(yaw))
    truth_az = {}
    for line in (work / "noisy" / "truth.jsonl").read_text().splitlines():
        for s in json.loads(json.loads(line)["text"])["sounds"]:
            truth_az.setdefault(s["id"], set()).add(round(math.degrees(s["azimuth"]), 6))
    sources = []
    for src in scene["sounds"]:
        x, y = src["position"][0] - mic[0], src["position"][1] - mic[1]
        geometric = math.degrees(math.atan2(y, x)) - math.degrees(yaw)
        seen = truth_az.get(src["id"])
        if not seen or max(abs(a - geometric) for a in seen) > 0.05:
            fail(f"source {src['id']}: the truth azimuth {seen} differs from the geometry "
                 f"{geometric:.3f} deg")
        (start, end), = src["active"]
        nominal = int(src["id"].split("_")[0][2:])
        sources.append({"id": src["id"], "level": src["level_db"], "azimuth": geometric,
                        "nominal": nominal, "start": start, "end": end})

    azimuths = vectors(work / "localize" / "azimuth.jsonl")
    gated = gate_decisions(system, vectors(work / "localize" / "gate.jsonl"), azimuths, rate)
    levels = sorted({s["level"] for s in sources}, reverse=True)
    nominals = sorted({s["nominal"] for s in sources})
    rows = []
    for level in levels:
        mine = [s for s in sources if s["level"] == level]
        mask = np.zeros(len(clean), bool)
        for s in mine:
            mask[int(math.ceil(s["start"] * rate)):int(s["end"] * rate)] = True
        snr = 10 * math.log10(np.mean(clean[mask] ** 2) / np.mean(noise[mask] ** 2))
        snr_lp = 10 * math.log10(np.mean(clean_lp[mask] ** 2) / np.mean(noise_lp[mask] ** 2))
        errors_gated, errors_all, per_azimuth = [], [], {}
        buffers = 0
        for s in mine:
            for t_ns, vector in azimuths.items():
                t0, t1 = t_ns / 1e9, t_ns / 1e9 + BUFFER / rate
                if not (t0 >= s["start"] and t1 <= s["end"]):
                    continue
                buffers += 1
                error = abs(vector[0] - s["azimuth"])
                errors_all.append(error)
                if gated[t_ns]:
                    errors_gated.append(error)
                    per_azimuth.setdefault(s["nominal"], []).append(error)
        rows.append({"level": level, "snr": snr, "snr_lp": snr_lp, "buffers": buffers,
                     "gated": len(errors_gated),
                     "median": statistics.median(errors_gated) if errors_gated else math.nan,
                     "median_all": statistics.median(errors_all) if errors_all else math.nan,
                     "per_azimuth": {a: statistics.median(e) for a, e in per_azimuth.items()}})

    speaking = [(s["start"], s["end"]) for s in sources]
    silent = [t for t in azimuths if not any(a - BUFFER / rate < t / 1e9 < b
                                             for a, b in speaking)]
    false_alarms = sum(gated[t] for t in silent)

    def deg(x):
        return "–" if x is None or math.isnan(x) else f"{x:.1f}"
    lines = [
        "Sound localization: median absolute azimuth error (degrees) of the system's sound "
        "path (6th-order Butterworth low-pass at 4 kHz, energy gate, ITD localizer) on 33 ms "
        "buffers of simulated speech from 2.5 m, over the buffers the energy gate passed. SNR: "
        "speech over robot and room noise at the microphones, broadband and after the 4 kHz "
        "low-pass, over the speaking intervals.",
        "",
        "| voice at 1 m | SNR | SNR < 4 kHz | buffers gated | median error | all buffers | " +
        " | ".join(f"{a:+d}°" for a in nominals) + " |",
        "| --- " * (6 + len(nominals)) + "|",
    ]
    for r in rows:
        lines.append(f"| {r['level']} dB | {r['snr']:.1f} dB | {r['snr_lp']:.1f} dB | "
                     f"{r['gated']} / {r['buffers']} | {deg(r['median'])} | "
                     f"{deg(r['median_all'])} | " +
                     " | ".join(deg(r["per_azimuth"].get(a)) for a in nominals) + " |")
    lines += ["", "\"all buffers\": the median over every buffer inside the speaking intervals, "
              "gated or not (pauses between words included). Gate false alarms: "
              f"{false_alarms} of the {len(silent)} buffers without speech passed the gate."]
    text = "\n".join(lines) + "\n"
    pathlib.Path(table_path).parent.mkdir(parents=True, exist_ok=True)
    pathlib.Path(table_path).write_text(text)
    print(text)

    nearest = min(rows, key=lambda r: abs(r["snr"] - TARGET_SNR_DB))
    if abs(nearest["snr"] - TARGET_SNR_DB) > SNR_TOLERANCE_DB:
        fail(f"no voice level of the scene gives {TARGET_SNR_DB} dB SNR within "
             f"{SNR_TOLERANCE_DB} dB (nearest: {nearest['snr']:.1f} dB)")
    ok = nearest["median"] <= MAX_MEDIAN_ERROR_DEG
    print(f"at {nearest['snr']:.1f} dB SNR (voice {nearest['level']} dB at 1 m): median error "
          f"{nearest['median']:.2f} deg over {nearest['gated']} buffers "
          f"({'<=' if ok else '>'} {MAX_MEDIAN_ERROR_DEG} deg)")
    return 0 if ok else 1


if __name__ == "__main__":
    main()
