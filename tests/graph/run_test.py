#!/usr/bin/python3
"""`saccade run` and `saccade bench` end to end on graphs of the test nodes (libtest_graph.so).

Usage: run_test.py SACCADE PLUGIN_DIR

Checks, against expectations computed here from the nodes' documented behaviour:
replayed parallel branches write byte-identical JSON lines with --threads 1 and 4; a live graph
with a slow sink reports drops in the summary; a delay-1 feedback edge runs and gives the
expected values while the same loop without the delay is refused as a cycle; SIGINT ends a long
run with exit 0, the summary, and complete JSON lines; a node error names the node, exits 1 and
keeps what was written; --frames and --out; saccade bench prints the per-node medians; the
counters line of a node offering saccade.ext.counters/1, replay and live.
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

SACCADE, PLUGIN_DIR = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def run(args, **kw):
    return subprocess.run([SACCADE, "--plugin-path", PLUGIN_DIR] + args, capture_output=True,
                          text=True, timeout=120, **kw)


def lines(path):
    with open(path) as f:
        return [json.loads(line) for line in f]


def table_row(stdout, node):
    for line in stdout.splitlines():
        cols = line.split()
        if cols and cols[0] == node:
            return cols
    return None


tmp = tempfile.mkdtemp(prefix="saccade_graph_test_")

# --- parallel branches, threads 1 vs 4 ------------------------------------------------------
branches = """saccade: 1
name: branches
mode: replay
nodes:
  src:
    plugin: test.graph.counter
    params: {count: 300, rate_hz: 30}
  aux:
    plugin: test.graph.counter
    params: {count: 120, rate_hz: 12}
"""
for b in range(4):
    branches += f"""  b{b}:
    plugin: test.graph.passthrough
    params: {{gain: {b + 1}}}
    inputs: {{in: src.value}}
  mix{b}:
    plugin: test.graph.adder
    inputs:
      a: b{b}.out
      b: {{from: aux.value, {"sync: window, span_ms: 250" if b % 2 == 0 else "sync: latest"}}}
  rec{b}:
    plugin: test.graph.jsonl_sink
    params: {{path: rec{b}.jsonl}}
    inputs: {{in: mix{b}.sum}}
"""
write(os.path.join(tmp, "branches.yaml"), branches)
outputs = {}
for threads in (1, 4):
    out_dir = os.path.join(tmp, f"t{threads}")
    r = run(["run", os.path.join(tmp, "branches.yaml"), "--threads", str(threads), "--out", out_dir])
    check(r.returncode == 0, f"branches --threads {threads}: exit {r.returncode}: {r.stderr}")
    outputs[threads] = {}
    for b in range(4):
        path = os.path.join(out_dir, f"rec{b}.jsonl")
        check(os.path.exists(path), f"--out: {path} written")
        if os.path.exists(path):
            with open(path, "rb") as f:
                outputs[threads][b] = f.read()
    check(f"{threads} thread" in r.stdout, f"summary names the thread count: {r.stdout}")
for b in range(4):
    check(outputs[1].get(b) == outputs[4].get(b) and outputs[1].get(b),
          f"rec{b}.jsonl identical for 1 and 4 threads")
# Independent expectation for branch 0 (window of 250 ms over aux at 12 Hz) and 1 (latest).
period_src, period_aux = int(1e9 / 30), int(1e9 / 12)
rec0 = [json.loads(l) for l in outputs[1].get(0, b"").decode().splitlines()]
rec1 = [json.loads(l) for l in outputs[1].get(1, b"").decode().splitlines()]
check(len(rec0) == 300 and len(rec1) == 300, "one record per source frame")
ok0 = ok1 = len(rec0) == 300 and len(rec1) == 300
for i in range(300 if ok0 else 0):
    t = i * period_src
    aux = [j for j in range(120) if t - 250_000_000 < j * period_aux <= t]
    if rec0[i]["t"] != t or rec0[i]["v"] != [1 * i + sum(aux), len(aux)]:
        ok0 = False
    newest = max(j for j in range(120) if j * period_aux <= t)
    if rec1[i]["v"] != [2 * i + newest, 1]:
        ok1 = False
check(ok0, "window branch matches (t - 250 ms, t] over the 12 Hz source")
check(ok1, "latest branch matches the newest 12 Hz packet")

# --- live mode, slow sink ---------------------------------------------------------------------
write(os.path.join(tmp, "live.yaml"), """saccade: 1
mode: live
nodes:
  src:
    plugin: test.graph.counter
    params: {count: 100, rate_hz: 1000, realtime: true}
  slow:
    plugin: test.graph.slow_sink
    params: {sleep_ms: 20}
    inputs:
      in: {from: src.value, queue: 2}
""")
r = run(["run", os.path.join(tmp, "live.yaml")])
check(r.returncode == 0, f"live: exit {r.returncode}: {r.stderr}")
row = table_row(r.stdout, "slow")
check(row is not None and int(row[-2]) > 0, f"live: drops in the summary: {r.stdout}")
if row:
    check(int(row[2]) + int(row[-2]) == 100, f"live: calls + drops = 100 packets: {row}")
check("live mode" in r.stdout, "live: summary says live mode")

# --- feedback -----------------------------------------------------------------------------------
feedback = """saccade: 1
nodes:
  ptu:
    plugin: test.graph.feedback_source
    params: {count: 5}
    inputs:
      command: {from: ctl.out%s}
  ctl:
    plugin: test.graph.passthrough
    params: {offset: 1}
    inputs: {in: ptu.value}
  rec:
    plugin: test.graph.jsonl_sink
    params: {path: feedback.jsonl}
    inputs: {in: ptu.value}
"""
write(os.path.join(tmp, "feedback.yaml"), feedback % ", delay: 1")
r = run(["run", os.path.join(tmp, "feedback.yaml"), "--quiet"])
check(r.returncode == 0, f"feedback: exit {r.returncode}: {r.stderr}")
check(r.stdout == "", "--quiet prints no table")
values, previous = [], None
for i in range(5):  # value_i = 10 i + (value_{i-1} + 1), -1 without a command
    previous = 10 * i + (previous + 1 if previous is not None else -1)
    values.append(previous)
check([rec["v"][0] for rec in lines(os.path.join(tmp, "feedback.jsonl"))] == values,
      "feedback values follow the previous tick")
write(os.path.join(tmp, "cycle.yaml"), feedback % "")
r = run(["run", os.path.join(tmp, "cycle.yaml")])
check(r.returncode != 0 and "cycle" in r.stderr, f"cycle without delay refused: {r.stderr}")

# --- node error ---------------------------------------------------------------------------------
write(os.path.join(tmp, "error.yaml"), """saccade: 1
nodes:
  src:
    plugin: test.graph.counter
    params: {count: 10}
  boom:
    plugin: test.graph.fail_at
    params: {fail_at: 3}
    inputs: {in: src.value}
  rec:
    plugin: test.graph.jsonl_sink
    params: {path: error.jsonl}
    inputs: {in: boom.out}
""")
r = run(["run", os.path.join(tmp, "error.yaml")])
check(r.returncode == 1, f"node error: exit {r.returncode}")
check("saccade: error: node boom: process failed: planted failure on frame 3" in r.stderr,
      f"node error message: {r.stderr}")
recs = lines(os.path.join(tmp, "error.jsonl"))
check([rec["v"] for rec in recs] == [[0], [1], [2]], f"frames before the error kept: {recs}")

# --- --frames -----------------------------------------------------------------------------------
# Counts that are not whole numbers in range are refused, saying what is wanted (not the range
# of a double), before anything runs.
for value, says in (("0", "'0' is out of range: give a whole number ≥ 1"),
                    ("1.5", "'1.5' is not a whole number ≥ 1"),
                    ("99999999999999999999", "is out of range: give a whole number ≥ 1")):
    r = run(["run", os.path.join(tmp, "error.yaml"), "--frames", value])
    check(r.returncode != 0 and f"--frames: " in r.stderr and says in r.stderr,
          f"--frames {value}: exit {r.returncode}: {r.stderr}")
r = run(["bench", os.path.join(tmp, "error.yaml"), "--threads", "2000"])
check(r.returncode != 0 and "--threads: '2000' is out of range: give a whole number from 1 to 1024"
      in r.stderr, f"bench --threads 2000: exit {r.returncode}: {r.stderr}")
r = run(["run", os.path.join(tmp, "error.yaml"), "--frames", "2", "--set", "boom.fail_at=5"])
check(r.returncode == 0, f"--frames 2: exit {r.returncode}: {r.stderr}")
check(len(lines(os.path.join(tmp, "error.jsonl"))) == 2, "--frames 2 gives two records")
check("2 frames" in r.stdout, f"summary counts 2 frames: {r.stdout}")
r = run(["run", os.path.join(tmp, "error.yaml"), "--set", "boom.fail_at=-1"])
check(r.returncode != 0 and "fail_at" in r.stderr, f"--set checked like the file: {r.stderr}")

# --- SIGINT -------------------------------------------------------------------------------------
write(os.path.join(tmp, "long.yaml"), """saccade: 1
nodes:
  src:
    plugin: test.graph.counter
    params: {count: 0}
  pass:
    plugin: test.graph.passthrough
    inputs: {in: src.value}
  rec:
    plugin: test.graph.jsonl_sink
    params: {path: long.jsonl}
    inputs: {in: pass.out}
  slow:
    plugin: test.graph.slow_sink
    params: {sleep_ms: 1}
    inputs: {in: pass.out}
""")
long_file = os.path.join(tmp, "long.jsonl")
p = subprocess.Popen([SACCADE, "--plugin-path", PLUGIN_DIR, "run", os.path.join(tmp, "long.yaml")],
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
# The sink creates its file in start(), after the handler is installed: wait for it, then let
# frames flow for a moment.
deadline = time.time() + 60
while not os.path.exists(long_file) and time.time() < deadline and p.poll() is None:
    time.sleep(0.05)
time.sleep(0.5)
p.send_signal(signal.SIGINT)
out, err = p.communicate(timeout=60)
check(p.returncode == 0, f"SIGINT: exit {p.returncode}: {err}")
check("stopped by SIGINT" in out and table_row(out, "rec") is not None, f"SIGINT: summary: {out}")
with open(long_file) as f:
    text = f.read()
check(text.endswith("\n") and len(text) > 0, "SIGINT: the file ends with a complete line")
try:
    recs = [json.loads(line) for line in text.splitlines()]
    check([r["v"][0] for r in recs] == list(range(len(recs))), "SIGINT: no record lost or repeated")
    row = table_row(out, "rec")
    check(row is not None and int(row[2]) == len(recs), "SIGINT: every sink call is in the file")
except ValueError as e:
    check(False, f"SIGINT: incomplete JSON line: {e}")

# --- bench --------------------------------------------------------------------------------------
r = run(["bench", os.path.join(tmp, "branches.yaml"), "--frames", "50", "--repeat", "3",
         "--out", os.path.join(tmp, "bench")])
check(r.returncode == 0, f"bench: exit {r.returncode}: {r.stderr}")
check(re.search(r"50 frames x 3 repetitions \(after 1 warm-up\): median [0-9.]+ fps", r.stdout) is not None,
      f"bench: fps line: {r.stdout}")
# A tick releases the packets of the smallest timestamp; the first 50 ticks over both sources:
ticks = sorted(set([i * period_src for i in range(300)] + [j * period_aux for j in range(120)]))[:50]
src_ticks = sum(1 for t in ticks if t % period_src == 0 and t // period_src < 300)
row = table_row(r.stdout, "mix0")
check(row is not None and row[2] == str(src_ticks),
      f"bench: {src_ticks} calls per repetition for mix0: {row}")

# --- counters (saccade.ext.counters/1) ------------------------------------------------------------
# tally counts the packets it forwards (seen) and those whose value is a multiple of 3: frames
# 0..11 give seen 12, multiples 4 (0, 3, 6, 9); the counting source offers no counters.
for mode in ("replay", "live"):
    write(os.path.join(tmp, f"counters_{mode}.yaml"), f"""saccade: 1
mode: {mode}
nodes:
  src:
    plugin: test.graph.counter
    params: {{count: 12, rate_hz: 1000}}
  tally:
    plugin: test.graph.tally
    params: {{every: 3}}
    inputs: {{in: src.value}}
""")
    r = run(["run", os.path.join(tmp, f"counters_{mode}.yaml")])
    check(r.returncode == 0, f"counters {mode}: exit {r.returncode}: {r.stderr}")
    out_lines = r.stdout.splitlines()
    counter_lines = [line for line in out_lines if line.startswith("counters: ")]
    check(len(counter_lines) == 1 and out_lines and out_lines[-1] == (counter_lines or [""])[0],
          f"counters {mode}: one counters line, last: {r.stdout}")
    m = re.fullmatch(r"counters: tally\.seen (\d+), tally\.multiples (\d+)", (counter_lines or [""])[0])
    check(m is not None, f"counters {mode}: line lists tally.seen and tally.multiples only: {r.stdout}")
    row = table_row(r.stdout, "tally")
    if m and row:
        check(int(m.group(1)) == int(row[2]), f"counters {mode}: seen = the table's calls: {r.stdout}")
        if mode == "replay":
            check(m.groups() == ("12", "4"), f"counters replay: seen 12, multiples 4: {r.stdout}")
r = run(["run", "--quiet", os.path.join(tmp, "counters_replay.yaml")])
check(r.returncode == 0 and "counters:" not in r.stdout, f"counters --quiet: nothing printed: {r.stdout}")
r = run(["run", os.path.join(tmp, "branches.yaml"), "--frames", "5"])
check(r.returncode == 0 and "counters:" not in r.stdout, f"no counters line without counting nodes: {r.stdout}")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all graph run checks passed")
