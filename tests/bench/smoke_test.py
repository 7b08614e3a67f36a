#!/usr/bin/env python3
"""Smoke test of the dispatch benchmark: with tiny run lengths it must exit 0 and print the
saccade figure, the GStreamer figure (or that GStreamer is not installed) and the ratio. It checks
that the benchmark runs and reports, never how fast anything is. Also checks that a missing
gst-launch-1.0 is reported, and that a bad argument is refused with a message."""
import re
import shutil
import subprocess
import sys

bench = sys.argv[1]
failures = []


def run(*args):
    return subprocess.run([bench, "--frames", "200", "--gst-buffers", "200", "--repetitions", "2",
                           *args], capture_output=True, text=True, timeout=100)


def expect(cond, what, proc):
    if not cond:
        failures.append(f"{what}\n--- stdout:\n{proc.stdout}--- stderr:\n{proc.stderr}")


NUMBER = r"-?\d+(\.\d+)?"
SACCADE = re.compile(rf"^saccade dispatch: {NUMBER} ns/node/frame \(median of 2\b", re.M)
GST = re.compile(rf"^gstreamer identity: {NUMBER} ns/element/buffer \(median of 2\b", re.M)
MISSING = re.compile(r"^gstreamer: not installed \(install gstreamer1\.0-tools\)$", re.M)
RATIO = re.compile(rf"^ratio: ({NUMBER}|n/a)", re.M)

# Default gst-launch-1.0 (from PATH).
p = run()
expect(p.returncode == 0, f"exit status {p.returncode}", p)
expect(SACCADE.search(p.stdout), "no 'saccade dispatch: X ns/node/frame' line", p)
if shutil.which("gst-launch-1.0"):
    expect(GST.search(p.stdout), "no 'gstreamer identity: Y ns/element/buffer' line", p)
    expect(re.search(rf"^ratio: {NUMBER}|^ratio: n/a \(gstreamer figure", p.stdout, re.M),
           "no numeric 'ratio:' line", p)
else:
    expect(MISSING.search(p.stdout), "missing gst-launch-1.0 not reported", p)
expect(RATIO.search(p.stdout), "no 'ratio:' line", p)

# gst-launch-1.0 absent: reported, and the saccade figure still printed.
p = run("--gst-launch", "/nonexistent/gst-launch-1.0")
expect(p.returncode == 0, f"exit status {p.returncode} without gstreamer", p)
expect(SACCADE.search(p.stdout), "no saccade line without gstreamer", p)
expect(MISSING.search(p.stdout), "missing gst-launch-1.0 not reported", p)
expect(re.search(r"^ratio: n/a \(gstreamer not installed\)$", p.stdout, re.M),
       "no 'ratio: n/a' without gstreamer", p)

# Bad arguments are refused with a message naming them.
p = run("--repetitions", "zero")
expect(p.returncode != 0 and "--repetitions expects a positive integer, got 'zero'" in p.stderr,
       "bad --repetitions not refused with a message", p)
p = run("--bogus")
expect(p.returncode != 0 and "unknown argument '--bogus'" in p.stderr,
       "unknown argument not refused with a message", p)

if failures:
    print("\n\n".join(failures))
    sys.exit(1)
print("bench.dispatch.smoke: ok")
