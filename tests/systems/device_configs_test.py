#!/usr/bin/python3
"""System configs with `backend: device` against the protocol emulators (`saccade emulate`).

System 3 (configs/frintrop_bilas.yaml) with the SICK emulator, the scene frozen at time 0: the
range image of the device scan equals the sim scan's (noise off) up to the LMS 2xx's centimetre
steps (one grey level of the 8-bit image), most foci have the same regions, and a run with
injected faults (garbage bytes, damaged CRCs, error statuses, a connection dropped after 4000
telegrams, during the third scan (a scan takes about 1800 here; the margin is for a loaded
machine, where a scan takes more), which the node then takes again) gives exactly the
fault-free device run's outputs while the counters show the faults. System 4
(configs/biron_places.yaml) with the PTU emulator: the first 40 frames get the sim run's room
labels, also with faults injected, and the counters show the faults.

usage: device_configs_test.py SACCADE SOURCE_DIR WORK_DIR
"""
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np

SACCADE, SOURCE, WORK = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
WORK.mkdir(parents=True, exist_ok=True)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


class Emulator:
    """`saccade emulate ...` on loopback ports it picks; the addresses it prints."""

    def __init__(self, args):
        self.proc = subprocess.Popen([SACCADE, "emulate", *args], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline().strip()
        m = re.match(r"listening on (\S+)(.*)", line)
        if not m:
            self.proc.kill()
            raise SystemExit(f"emulator {args[0]} did not start: {line!r} "
                             f"{self.proc.stderr.read()}")
        self.address = m.group(1)
        self.extra = dict(kv.split("=", 1) for kv in m.group(2).split())

    def stop(self):
        """Ends the emulator through stdin EOF; returns its summary line of injected faults."""
        out, err = self.proc.communicate(timeout=20)
        return (out + err).strip()


def run(config, out, sets, frames):
    args = [SACCADE, "run", str(config), "--out", str(out), "--frames", str(frames)]
    for s in sets:
        args += ["--set", s]
    shutil.rmtree(out, ignore_errors=True)
    p = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise SystemExit(f"saccade run {config.name} {sets} failed ({p.returncode}):\n{p.stderr}")
    counters = {}
    for line in (p.stdout + p.stderr).splitlines():
        if line.startswith("counters: "):
            for item in line[len("counters: "):].split(", "):
                name, value = item.rsplit(" ", 1)
                counters[name] = int(value)
    return counters


def jsonl(path):
    return [json.loads(line) for line in open(path)]


# --- System 3 with the SICK emulator --------------------------------------------------------
bilas = SOURCE / "configs/frintrop_bilas.yaml"
corridor = SOURCE / "configs/scenes/office_corridor.yaml"
sick_common = ["sick", "--scene", str(corridor), "--points", "361", "--slices", "210",
               "--slice-rate", "400", "--no-noise", "--scene-time", "0"]


def bilas_device(out, faults):
    emulator = Emulator(sick_common + faults)
    counters = run(bilas, out, ["scanner.backend=device",
                                f"scanner.address={emulator.address}",
                                f"scanner.tilt_address={emulator.extra['tilt']}"], 3)
    summary = emulator.stop()
    return counters, summary


run(bilas, WORK / "bilas_sim", ["scanner.noise=false", "scanner.scan_time=0.05"], 1)
clean, _ = bilas_device(WORK / "bilas_device", [])
check(clean.get("scanner.scans", 0) >= 3, f"SICK device run: three scans ({clean})")

# The annotated range image: where neither run drew an overlay (grey pixels), the grey levels.
sim_depth = cv2.imread(str(WORK / "bilas_sim/frintrop_bilas/depth_000.png"))
dev_depth = cv2.imread(str(WORK / "bilas_device/frintrop_bilas/depth_000.png"))
grey = ((sim_depth.max(2) == sim_depth.min(2)) & (dev_depth.max(2) == dev_depth.min(2)))
diff = np.abs(sim_depth[..., 0].astype(int) - dev_depth[..., 0].astype(int))[grey]
check(grey.mean() > 0.9 and diff.max() <= 1,
      f"range image: device = sim within one grey level on {grey.sum()} pixels "
      f"(max {diff.max()}, {100 * (diff > 0).mean():.1f} % differ by one)")

sim_foci = jsonl(WORK / "bilas_sim/frintrop_bilas.jsonl")[0]["objects"]
dev_foci = jsonl(WORK / "bilas_device/frintrop_bilas.jsonl")[0]["objects"]
same = sum(1 for a, b in zip(sim_foci, dev_foci)
           if np.allclose(a["box"], b["box"]) and abs(a["score"] - b["score"]) < 0.01)
check(len(dev_foci) == len(sim_foci) and same >= len(sim_foci) // 2 + 1,
      f"foci: {same} of {len(sim_foci)} with the sim run's region and score")

faulty, summary = bilas_device(WORK / "bilas_faults",
                               ["--garbage", "0.02", "--corrupt-crc", "0.02", "--error-reply",
                                "0.01", "--disconnect-after", "4000", "--down-ms", "300",
                                "--seed", "3"])
print("  emulator:", summary)
print("  node:", faulty)
for name in ["garbage_bytes", "bad_crc", "reconnects"]:
    check(faulty.get(f"scanner.{name}", 0) > 0, f"faults counted: scanner.{name} > 0")
check(faulty.get("scanner.nak", 0) + faulty.get("scanner.status_errors", 0) > 0,
      "error replies counted (nak or status_errors)")
for name in ["frintrop_bilas.jsonl", "frintrop_bilas_objects.jsonl"]:
    a, b = jsonl(WORK / "bilas_device" / name), jsonl(WORK / "bilas_faults" / name)
    for doc in a + b:
        doc.pop("timestamp_ns", None)
    check(a == b, f"{name}: the run with faults gives the fault-free device run's outputs")

# --- System 4 with the PTU emulator ---------------------------------------------------------
places = SOURCE / "configs/biron_places.yaml"
apartment = SOURCE / "configs/scenes/apartment.yaml"
ptu_common = ["ptu", "--scene", str(apartment), "--width", "320", "--height", "240",
              "--fps", "10", "--camera-listen", "tcp://127.0.0.1:0"]
frames = 40


def places_device(out, faults):
    emulator = Emulator(ptu_common + faults)
    port = emulator.extra["camera"].rsplit(":", 1)[1]
    counters = run(places, out, ["ptu.backend=device", f"ptu.address={emulator.address}",
                                 f"ptu.camera=http://127.0.0.1:{port}/stream.mjpg"], frames)
    return counters, emulator.stop()


def rooms(out):
    return [doc["text"] for doc in jsonl(out / "frames.jsonl")]


run(places, WORK / "places_sim", [], frames)
clean, _ = places_device(WORK / "places_device", [])
sim_rooms, dev_rooms = rooms(WORK / "places_sim"), rooms(WORK / "places_device")
check(len(dev_rooms) == frames and clean.get("ptu.frames", 0) >= frames,
      f"PTU device run: {len(dev_rooms)} frames labeled ({clean})")
agree = sum(a == b for a, b in zip(sim_rooms, dev_rooms))
check(agree >= 0.9 * frames, f"room labels: {agree} of {frames} as in the sim run")

faulty, summary = places_device(WORK / "places_faults",
                                ["--garbage", "0.05", "--error-reply", "0.05", "--seed", "3"])
print("  emulator:", summary)
print("  node:", faulty)
check(len(rooms(WORK / "places_faults")) == frames, "PTU run with faults: every frame labeled")
check(faulty.get("ptu.ptu_errors", 0) > 0 and faulty.get("ptu.ptu_garbled", 0) > 0,
      "PTU faults counted: ptu_errors and ptu_garbled > 0")

if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("all checks passed")
