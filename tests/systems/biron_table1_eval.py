#!/usr/bin/python3
"""The gist place recognition paper's Table 1 (§5) on the simulated home tours, with truth:
configs/biron_places.yaml run unchanged, its switches set by `--set` only.

    /usr/bin/python3 tests/systems/biron_table1_eval.py build/release/bin/saccade table1.md
    /usr/bin/python3 tests/systems/biron_table1_eval.py build/release/bin/saccade table1.md --quick
    /usr/bin/python3 tests/systems/biron_table1_eval.py --self-test

Runs (JSON lines of the config's writers, matched by `timestamp_ns` to the truth):
  clear       scenes/apartment.yaml (the test tour, nobody in it), active vision off, once with
              the threshold scheme at t_max = -2 (the margin lies in [-1, 1]: nothing is
              rejected, so every frame carries the voted room and its margin), once with the
              perceptron.
  rearranged  scenes/apartment_rearranged.yaml, the same two runs (not with --quick).
  person      scenes/apartment_person.yaml, active vision off, simple (threshold, t_max = 0) and
              advanced (perceptron) scheme; then both again with active vision on (the config's
              avoid_person strategy; with --quick the perceptron only).
  clear, on   the test tour with active vision on and the perceptron (not with --quick): what
              active vision costs when nobody is in the way (moves after false rejections).
Active vision off is `--set look.reject_threshold=2` (no 0/1 flag reaches it), the simple
scheme `--set reject.mode=threshold --set reject.model=` (the config's header).

How the table reads. The left table ("no humans") is the share of the frames of a room whose
label is the room: no rejection is applied. It is given for the single frame's label (adaboost's
argmax, frames.jsonl) and for the system's label (the majority vote over 5, 10, 20 frames, from
the run where nothing is rejected). The middle and right tables ("humans, H < 0" and "c < 0")
give per room `correct` and `rejected`; the paper's living room reads 99 % correct and 14 %
rejected, which cannot both be shares of all frames (113 %): `rejected` is the share of the
frames that were rejected, `correct` the share of the ACCEPTED frames whose label is right. This
script computes both that way (and prints correct over all frames beside it).

A frame has the person "in view" when the truth's modal box of a person (what can be seen of
her, clipped by occluders; docs/drivers.md) covers at least IN_VIEW_AREA (5 %) of the image —
the paper's "images with human interacting with the robot"; the person scene's other frames are
left out of its table. The rejection of clear views is measured on the clear tour. Frames
outside every room (truth room "") are left out everywhere.

Active vision (person scene). The moments are the frames of the off run with the person in
view; the on run has the same frame times (same tour, same clock), so each moment is compared
between the two: `turned` counts the moments rejected without active vision that active vision
made accepted and correct, `lost` the moments accepted and correct without it that it made
rejected or wrong. Episodes (from active_view's status: an episode starts at attempt 1 from
idle, accepted or gave-up and ends accepted or gave-up) give how often the attempts found an
accepted view and whether its label was right. The cost: `commands` (packets on active_view's
command port, the moves home after giving up included), degrees panned (the sum of the camera's
|Δpan| frame to frame, pan-tilt state), frames moving (state `moving` = 1).

Checks (exit status 1 when one fails): the single-frame correct rate without people averaged
over the rooms at least NO_PEOPLE_MEAN_FLOOR (chance is 0.25 with four rooms); every room at
least NO_PEOPLE_ROOM_FLOOR; the advanced rejection rejects a larger share of the person-in-view
frames than of the clear tour's frames; active_view never goes beyond the config's
max_attempts in an episode.
"""

import argparse
import collections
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
CONFIG = ROOT / "configs" / "biron_places.yaml"
SCENES = ROOT / "configs" / "scenes"
ROOMS = ["living room", "hallway", "dining room", "kitchen"]
IN_VIEW_AREA = 0.05          # person's modal box / image area for "person in view"
NO_PEOPLE_MEAN_FLOOR = 0.5   # twice chance (0.25); the paper's mean is 0.82
NO_PEOPLE_ROOM_FLOOR = 0.35  # no room near or below chance

# Table 1 of the paper (fractions). Rearranged: the living room only (Fig. 4c).
PAPER_NO_PEOPLE = {"living room": 0.89, "hallway": 0.76, "dining room": 0.89, "kitchen": 0.75}
PAPER_REARRANGED = {"living room": 0.90}
PAPER_SIMPLE = {"living room": (0.99, 0.14), "hallway": (0.16, 0.43),
                "dining room": (0.61, 0.52), "kitchen": (0.25, 0.35)}
PAPER_ADVANCED = {"living room": (1.00, 0.07), "hallway": (0.00, 0.27),
                  "dining room": (0.61, 0.12), "kitchen": (0.18, 0.03)}

PANTILT, ADABOOST = "saccade.drivers.pantilt", "saccade.classify.adaboost"
REJECT, VOTE, ACTIVE = "saccade.classify.reject", "saccade.filter.majority_vote", \
    "saccade.control.active_view"
WRITER = "saccade.io.jsonl_writer"
IDLE, MOVING, JUDGING, ACCEPTED, GAVE_UP = range(5)


def fail(message):
    sys.exit("biron_table1_eval: " + message)


# ---------------------------------------------------------------------------------------------
# The config: which node is which, and which file logs which port.

def config_layout(config_path):
    """Node names by role and, for every logged port `node.port`, its JSON-lines file."""
    nodes = yaml.safe_load(pathlib.Path(config_path).read_text())["nodes"]

    def one(plugin):
        names = [n for n, s in nodes.items() if s.get("plugin") == plugin]
        if len(names) != 1:
            fail(f"{config_path}: expected one {plugin} node, found {names}")
        return names[0]

    layout = {"camera": one(PANTILT), "classifier": one(ADABOOST), "reject": one(REJECT),
              "look": one(ACTIVE), "logs": {}}
    camera = nodes[layout["camera"]].get("params") or {}
    layout["image_area"] = camera.get("width", 640) * camera.get("height", 480)
    layout["max_attempts"] = (nodes[layout["look"]].get("params") or {}).get("max_attempts", 3)
    for spec in nodes.values():
        if spec.get("plugin") != WRITER:
            continue
        for edge in (spec.get("inputs") or {}).values():
            source = edge if isinstance(edge, str) else edge.get("from", "")
            layout["logs"][source] = spec["params"]["path"]
    return layout


def log_of(layout, node_role, port):
    source = f"{layout[node_role]}.{port}"
    if source not in layout["logs"]:
        fail(f"the config logs no JSON lines of '{source}' (a saccade.io.jsonl_writer on it is "
             f"needed); logged: {', '.join(sorted(layout['logs']))}")
    return layout["logs"][source]


def read_jsonl(path):
    """{timestamp_ns: record} of a JSON-lines file (one record per packet)."""
    records = {}
    with open(path) as f:
        for number, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
            except json.JSONDecodeError as e:
                fail(f"{path} line {number}: not JSON ({e})")
            records[record["timestamp_ns"]] = record
    return records


def named(record, name):
    names = record.get("names") or []
    if name not in names:
        fail(f"a vector record at {record['timestamp_ns']} ns has no element '{name}' "
             f"(its elements: {names})")
    return record["vector"][names.index(name)]


def person_area(truth):
    """Largest person box area in the frame (pixels), 0 without anyone in view."""
    return max((p["box"][2] * p["box"][3] for p in truth.get("people", [])), default=0.0)


def load_frames(out, layout):
    """One dict per frame with truth, in time order: room, person area share, the single
    frame's label, the system's output (room or the reject label), rejected, camera pan and
    moving, active_view state and attempt, whether a command was sent."""
    out = pathlib.Path(out)
    truth = read_jsonl(out / log_of(layout, "camera", "truth"))
    labels = read_jsonl(out / log_of(layout, "classifier", "label"))
    classes = read_jsonl(out / log_of(layout, "reject", "class"))
    rejection = read_jsonl(out / log_of(layout, "reject", "rejection"))
    optional = {}
    for role, port in (("camera", "state"), ("look", "status"), ("look", "command")):
        source = f"{layout[role]}.{port}"
        path = out / layout["logs"].get(source, "-")
        optional[port] = read_jsonl(path) if source in layout["logs"] and path.exists() else {}
    frames = []
    for t in sorted(truth):
        doc = json.loads(truth[t]["text"])
        if t not in labels or t not in rejection or t not in classes:
            fail(f"{out}: the frame at {t} ns has truth but no label, class or rejection")
        frame = {"t": t, "room": doc.get("room", ""),
                 "person": person_area(doc) / layout["image_area"],
                 "label": labels[t]["text"], "output": classes[t]["text"],
                 "rejected": named(rejection[t], "rejected") >= 0.5,
                 "value": rejection[t]["vector"][1] if len(rejection[t]["vector"]) > 1 else None,
                 "command": t in optional["command"]}
        if t in optional["state"]:
            frame["pan"] = named(optional["state"][t], "pan")
            frame["moving"] = named(optional["state"][t], "moving") >= 0.5
        if t in optional["status"]:
            frame["state"] = int(named(optional["status"][t], "state"))
            frame["attempt"] = int(named(optional["status"][t], "attempt"))
        frames.append(frame)
    if not frames:
        fail(f"{out}: no frames")
    return frames


# ---------------------------------------------------------------------------------------------
# Metrics.

def correct_rates(frames, key):
    """{room: (right, frames)}: the label `key` against the truth room, no rejection."""
    rates = collections.defaultdict(lambda: [0, 0])
    for f in frames:
        if f["room"]:
            rates[f["room"]][0] += f[key] == f["room"]
            rates[f["room"]][1] += 1
    return {room: tuple(v) for room, v in rates.items()}


def rejection_rates(frames, select=lambda f: True, rejected=lambda f: f["rejected"]):
    """{room: {frames, rejected, accepted, correct}} over the selected frames; `correct` counts
    the accepted frames whose output is the room."""
    rates = collections.defaultdict(lambda: {"frames": 0, "rejected": 0, "accepted": 0,
                                             "correct": 0})
    for f in frames:
        if not f["room"] or not select(f):
            continue
        r = rates[f["room"]]
        r["frames"] += 1
        if rejected(f):
            r["rejected"] += 1
        else:
            r["accepted"] += 1
            r["correct"] += f["output"] == f["room"]
    return dict(rates)


def in_view(frame):
    return frame["person"] >= IN_VIEW_AREA


def good(frame):
    return not frame["rejected"] and frame["output"] == frame["room"]


def active_effect(off, on):
    """Per room, over the moments with the person in view in the off run: {moments,
    off_rejected, off_good, on_rejected, on_good, turned, lost}."""
    on_at = {f["t"]: f for f in on}
    effect = collections.defaultdict(lambda: collections.Counter())
    for f in off:
        if not f["room"] or not in_view(f) or f["t"] not in on_at:
            continue
        g = on_at[f["t"]]
        e = effect[f["room"]]
        e["moments"] += 1
        e["off_rejected"] += f["rejected"]
        e["off_good"] += good(f)
        e["on_rejected"] += g["rejected"]
        e["on_good"] += good(g)
        e["turned"] += f["rejected"] and good(g)
        e["lost"] += good(f) and not good(g)
    return {room: dict(e) for room, e in effect.items()}


def episodes(frames):
    """active_view's episodes: [{room, start, end, outcome, attempts, correct}]. An episode
    starts when the status reaches attempt 1 in state moving from idle, accepted or gave_up
    (or from the start), and ends at the first frame accepted (outcome 'accepted', `correct`:
    that frame's output is the room) or gave_up ('gave_up'); an unfinished one is 'open'."""
    found, current, previous = [], None, None
    for f in frames:
        if "state" not in f:
            continue
        starts = (f["state"] == MOVING and f["attempt"] == 1 and
                  (previous is None or previous["state"] in (IDLE, ACCEPTED, GAVE_UP)))
        if starts:
            if current is not None:
                current["outcome"] = "open"
                found.append(current)
            current = {"room": f["room"], "start": f["t"], "attempts": 1}
        elif current is not None:
            current["attempts"] = max(current["attempts"], f["attempt"])
            if f["state"] in (ACCEPTED, GAVE_UP):
                current.update(end=f["t"], outcome="accepted" if f["state"] == ACCEPTED
                               else "gave_up", correct=f["state"] == ACCEPTED and good(f))
                found.append(current)
                current = None
        previous = f
    if current is not None:
        current["outcome"] = "open"
        found.append(current)
    return found


def camera_cost(frames):
    """{commands, degrees, moving_frames, frames} over the run."""
    degrees, last = 0.0, None
    for f in frames:
        if "pan" in f:
            if last is not None:
                degrees += abs(f["pan"] - last)
            last = f["pan"]
    return {"commands": sum(f["command"] for f in frames), "degrees": degrees,
            "moving_frames": sum(f.get("moving", False) for f in frames), "frames": len(frames)}


# ---------------------------------------------------------------------------------------------
# Tables.

def pct(a, b):
    return f"{100 * a / b:.0f} %" if b else "–"


def paper_pct(x):
    return f"{100 * x:.0f} %"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def no_people_table(title, single, voted, paper):
    rows = []
    for room in ROOMS:
        s, v = single.get(room, (0, 0)), voted.get(room, (0, 0))
        rows.append([room, f"{pct(*s)} ({s[0]}/{s[1]})", f"{pct(*v)} ({v[0]}/{v[1]})",
                     paper_pct(paper[room]) if room in paper else "–"])
    return f"**{title}**\n\n" + table(["room", "correct, single frame", "correct, voted",
                                        "paper"], rows)


def rejection_table(title, rates, paper):
    rows = []
    for room in ROOMS:
        r = rates.get(room, {"frames": 0, "rejected": 0, "accepted": 0, "correct": 0})
        p = paper.get(room)
        rows.append([room, r["frames"], f"{pct(r['correct'], r['accepted'])} "
                     f"({r['correct']}/{r['accepted']})",
                     f"{pct(r['rejected'], r['frames'])} ({r['rejected']}/{r['frames']})",
                     pct(r["correct"], r["frames"]),
                     f"{paper_pct(p[0])} / {paper_pct(p[1])}" if p else "–"])
    return f"**{title}**\n\n" + table(
        ["room", "frames", "correct (of accepted)", "rejected", "correct (of all)",
         "paper correct / rejected"], rows)


def active_table(title, effect, eps, cost):
    rows = []
    for room in ROOMS:
        e = effect.get(room, {})
        n = e.get("moments", 0)
        room_eps = [x for x in eps if x["room"] == room]
        acc = [x for x in room_eps if x["outcome"] == "accepted"]
        rows.append([room, n, pct(e.get("off_rejected", 0), n), pct(e.get("on_rejected", 0), n),
                     pct(e.get("off_good", 0), n), pct(e.get("on_good", 0), n),
                     e.get("turned", 0), e.get("lost", 0),
                     f"{len(room_eps)}: {len(acc)} accepted ({sum(x['correct'] for x in acc)}"
                     f" right), {sum(x['outcome'] == 'gave_up' for x in room_eps)} gave up"])
    text = f"**{title}**\n\n" + table(
        ["room", "moments", "rejected off", "rejected on", "accepted & right off",
         "accepted & right on", "turned", "lost", "episodes"], rows)
    return text + (f"\n\nCost over the {cost['frames']} frames of the tour: {cost['commands']} "
                   f"commands, {cost['degrees']:.0f}° panned, {cost['moving_frames']} frames "
                   f"moving ({pct(cost['moving_frames'], cost['frames'])}).")


# ---------------------------------------------------------------------------------------------
# Runs.

def run(saccade, config, out, sets):
    shutil.rmtree(out, ignore_errors=True)
    command = [saccade, "run", str(config), "--out", str(out), "--quiet"]
    for s in sets:
        command += ["--set", s]
    print("$ " + " ".join(command[1:]), flush=True)
    p = subprocess.run(command, capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout + p.stderr)
        fail(f"saccade run failed ({' '.join(command)})")


def evaluate(saccade, config, work, quick):
    layout = config_layout(config)
    cam, rej, look = layout["camera"], layout["reject"], layout["look"]
    scene = {name: f"{cam}.scene={SCENES / (name + '.yaml')}"
             for name in ("apartment", "apartment_rearranged", "apartment_person")}
    off = [f"{look}.reject_threshold=2"]
    simple = [f"{rej}.mode=threshold", f"{rej}.model=", f"{rej}.t_max=0"]
    accept_all = [f"{rej}.mode=threshold", f"{rej}.model=", f"{rej}.t_max=-2"]
    plan = {"clear_all": [scene["apartment"]] + off + accept_all,
            "clear_advanced": [scene["apartment"]] + off,
            "person_simple": [scene["apartment_person"]] + off + simple,
            "person_advanced": [scene["apartment_person"]] + off,
            "person_advanced_on": [scene["apartment_person"]]}
    if not quick:
        plan.update({"rearranged_all": [scene["apartment_rearranged"]] + off + accept_all,
                     "rearranged_advanced": [scene["apartment_rearranged"]] + off,
                     "person_simple_on": [scene["apartment_person"]] + simple,
                     "clear_advanced_on": [scene["apartment"]]})
    frames = {}
    for name, sets in plan.items():
        run(saccade, config, work / name, sets)
        frames[name] = load_frames(work / name, layout)
    return layout, frames, plan


def report(layout, frames, plan, quick):
    checks, parts = [], []
    clear = frames["clear_all"]
    single, voted = correct_rates(clear, "label"), correct_rates(clear, "output")
    parts.append(no_people_table("No people, test tour (apartment.yaml), active vision off",
                                 single, voted, PAPER_NO_PEOPLE))
    if "rearranged_all" in frames:
        r = frames["rearranged_all"]
        parts.append(no_people_table("No people, rearranged furniture (apartment_rearranged.yaml)",
                                     correct_rates(r, "label"), correct_rates(r, "output"),
                                     PAPER_REARRANGED))
    # Simple rejection of the clear views: the margin the node compares, at t_max = 0, from the
    # run that accepted everything (the same vote-averaged margin the threshold node reads).
    clear_simple = rejection_rates(clear, rejected=lambda f: f["value"] < 0)
    clear_advanced = rejection_rates(frames["clear_advanced"])
    parts.append(rejection_table("No people, simple rejection (margin < 0)", clear_simple, {}))
    parts.append(rejection_table("No people, advanced rejection (c < 0)", clear_advanced, {}))
    person_simple = rejection_rates(frames["person_simple"], in_view)
    person_advanced = rejection_rates(frames["person_advanced"], in_view)
    parts.append(rejection_table(f"Person in view (box ≥ {IN_VIEW_AREA:.0%} of the image), "
                                 "simple rejection H < 0, active vision off", person_simple,
                                 PAPER_SIMPLE))
    parts.append(rejection_table(f"Person in view, advanced rejection c < 0, active vision off",
                                 person_advanced, PAPER_ADVANCED))
    for scheme in ("advanced", "simple"):
        key = f"person_{scheme}_on"
        if key not in frames:
            continue
        eps = episodes(frames[key])
        parts.append(active_table(
            f"Active vision on ({scheme} rejection), person scene, moments with the person in "
            "view in the run without it", active_effect(frames[f"person_{scheme}"], frames[key]),
            eps, camera_cost(frames[key])))
        worst = max((e["attempts"] for e in eps), default=0)
        checks.append((worst <= layout["max_attempts"],
                       f"{scheme}: at most {layout['max_attempts']} attempts per episode "
                       f"(most: {worst})"))
    if "clear_advanced_on" in frames:
        eps = episodes(frames["clear_advanced_on"])
        cost = camera_cost(frames["clear_advanced_on"])
        parts.append(f"**Active vision on, test tour without people (advanced rejection)**: "
                     f"{len(eps)} episodes, {sum(e['outcome'] == 'accepted' for e in eps)} "
                     f"accepted; {cost['commands']} commands, {cost['degrees']:.0f}° panned, "
                     f"{cost['moving_frames']} of {cost['frames']} frames moving.")

    rates = [single[r][0] / single[r][1] for r in ROOMS if single.get(r, (0, 0))[1]]
    mean = sum(rates) / len(ROOMS)
    checks.append((len(rates) == len(ROOMS) and mean >= NO_PEOPLE_MEAN_FLOOR,
                   f"no people: single-frame correct rate over the rooms {mean:.3f} "
                   f">= {NO_PEOPLE_MEAN_FLOOR} (chance 0.25)"))
    checks.append((min(rates, default=0) >= NO_PEOPLE_ROOM_FLOOR,
                   f"no people: every room >= {NO_PEOPLE_ROOM_FLOOR} (lowest "
                   f"{min(rates, default=0):.3f})"))

    def share(rates_by_room):
        n = sum(r["frames"] for r in rates_by_room.values())
        return sum(r["rejected"] for r in rates_by_room.values()) / n if n else math.nan, n

    p_share, p_n = share(person_advanced)
    c_share, c_n = share(clear_advanced)
    checks.append((p_n > 0 and c_n > 0 and p_share > c_share,
                   f"advanced rejection: person-in-view frames rejected {p_share:.3f} "
                   f"({p_n} frames) > clear frames rejected {c_share:.3f} ({c_n} frames)"))
    return "\n\n".join(parts) + "\n", checks


# ---------------------------------------------------------------------------------------------
# Self-test: the metric functions on a hand-made run folder.

def self_test():
    work = pathlib.Path(tempfile.mkdtemp(prefix="biron_table1_selftest_"))
    config = work / "c.yaml"
    config.write_text("""
nodes:
  ptu: {plugin: saccade.drivers.pantilt, params: {width: 100, height: 100}}
  places: {plugin: saccade.classify.adaboost}
  reject: {plugin: saccade.classify.reject}
  look: {plugin: saccade.control.active_view, params: {max_attempts: 2}}
  a: {plugin: saccade.io.jsonl_writer, inputs: {text: ptu.truth}, params: {path: truth.jsonl}}
  b: {plugin: saccade.io.jsonl_writer, inputs: {text: places.label}, params: {path: f.jsonl}}
  c: {plugin: saccade.io.jsonl_writer, inputs: {text: reject.class}, params: {path: r.jsonl}}
  d: {plugin: saccade.io.jsonl_writer, inputs: {vector: {from: reject.rejection}},
      params: {path: d.jsonl}}
  e: {plugin: saccade.io.jsonl_writer, inputs: {vector: look.status}, params: {path: s.jsonl}}
  f: {plugin: saccade.io.jsonl_writer, inputs: {vector: look.command}, params: {path: k.jsonl}}
  g: {plugin: saccade.io.jsonl_writer, inputs: {vector: ptu.state}, params: {path: p.jsonl}}
""")
    layout = config_layout(config)
    assert layout["image_area"] == 10000 and layout["max_attempts"] == 2
    assert layout["logs"]["reject.rejection"] == "d.jsonl"
    # Frames: (room, person box w x h, label, class, rejected, c, state, attempt, pan, moving, cmd)
    rows = [("kitchen", (0, 0), "kitchen", "kitchen", 0, 0.5, IDLE, 0, 0, 0, False),
            ("kitchen", (50, 20), "hallway", "unknown", 1, -0.2, MOVING, 1, 0, 1, True),
            ("kitchen", (40, 20), "kitchen", "kitchen", 0, 0.1, JUDGING, 1, 30, 0, False),
            ("kitchen", (10, 10), "kitchen", "hallway", 0, 0.2, ACCEPTED, 1, 30, 0, False),
            ("hallway", (80, 80), "kitchen", "unknown", 1, -0.5, IDLE, 1, 30, 0, False),
            ("hallway", (80, 80), "hallway", "hallway", 0, 0.3, MOVING, 1, 30, 1, True),
            ("hallway", (60, 50), "hallway", "unknown", 1, -0.1, MOVING, 2, 60, 1, True),
            ("hallway", (0, 0), "hallway", "unknown", 1, -0.1, GAVE_UP, 2, 0, 1, True),
            ("", (0, 0), "hallway", "hallway", 0, 0.1, GAVE_UP, 2, 0, 0, False)]
    files = {n: open(work / n, "w") for n in ("truth.jsonl", "f.jsonl", "r.jsonl", "d.jsonl",
                                              "s.jsonl", "k.jsonl", "p.jsonl")}
    for i, (room, (w, h), label, cls, rej, c, st, att, pan, mov, cmd) in enumerate(rows):
        t = i * 100_000_000
        people = [{"box": [5, 5, w, h], "visibility": 1.0}] if w else []

        def put(name, **payload):
            files[name].write(json.dumps({"port": "x", "timestamp_ns": t, **payload}) + "\n")
        put("truth.jsonl", text=json.dumps({"room": room, "people": people}))
        put("f.jsonl", text=label)
        put("r.jsonl", text=cls)
        put("d.jsonl", vector=[rej, c], names=["rejected", "c"])
        put("s.jsonl", vector=[st, att, 0, 0, pan], names=["state", "attempt", "target_pan",
                                                             "target_tilt", "pan"])
        put("p.jsonl", vector=[pan, 0, 0, 0, mov], names=["pan", "tilt", "pan_speed",
                                                           "tilt_speed", "moving"])
        if cmd:
            put("k.jsonl", vector=[pan, 0], names=["pan", "tilt"])
    for f in files.values():
        f.close()
    frames = load_frames(work, layout)
    assert len(frames) == 9 and frames[1]["person"] == 0.1 and frames[3]["person"] == 0.01
    # No rejection: kitchen labels right 3 of 4, hallway 3 of 4; the roomless frame left out.
    assert correct_rates(frames, "label") == {"kitchen": (3, 4), "hallway": (3, 4)}
    # Person in view (>= 5 %): kitchen frames 1, 2 (frame 3 has 1 %), hallway frames 4, 5, 6.
    r = rejection_rates(frames, in_view)
    assert r["kitchen"] == {"frames": 2, "rejected": 1, "accepted": 1, "correct": 1}, r
    assert r["hallway"] == {"frames": 3, "rejected": 2, "accepted": 1, "correct": 1}, r
    # Every frame: kitchen frame 3 accepted but its output (the voted room) wrong.
    r = rejection_rates(frames)
    assert r["kitchen"] == {"frames": 4, "rejected": 1, "accepted": 3, "correct": 2}, r
    assert rejection_rates(frames, rejected=lambda f: f["value"] < 0.15)["kitchen"][
        "rejected"] == 2
    # Active vision: "off" run where every in-view moment is rejected; the on run is `frames`.
    off = [dict(f, rejected=True, output="unknown") for f in frames]
    e = active_effect(off, frames)
    assert e["kitchen"] == {"moments": 2, "off_rejected": 2, "off_good": 0, "on_rejected": 1,
                            "on_good": 1, "turned": 1, "lost": 0}, e
    assert e["hallway"]["turned"] == 1 and e["hallway"]["moments"] == 3
    e = active_effect(frames, off)
    assert e["kitchen"]["lost"] == 1 and e["kitchen"]["turned"] == 0
    # Episodes: kitchen 1-3 accepted (output wrong), hallway 5-7 gave up after 2 attempts.
    eps = episodes(frames)
    assert [(x["room"], x["outcome"], x["attempts"], x.get("correct")) for x in eps] == [
        ("kitchen", "accepted", 1, False), ("hallway", "gave_up", 2, False)], eps
    cost = camera_cost(frames)
    assert cost == {"commands": 4, "degrees": 30 + 30 + 60, "moving_frames": 4, "frames": 9}, cost
    text = active_table("t", active_effect(off, frames), eps, cost)
    assert "120°" in text and "| kitchen | 2 | 100 % | 50 % |" in text, text
    shutil.rmtree(work)
    print("self-test: ok")


def main():
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("saccade", nargs="?", help="the saccade CLI")
    a.add_argument("table", nargs="?", help="markdown file to write")
    a.add_argument("--config", default=str(CONFIG), help="system config (default: %(default)s)")
    a.add_argument("--quick", action="store_true",
                   help="clear and person tours only, active vision with the perceptron only")
    a.add_argument("--work", help="keep the runs in this folder")
    a.add_argument("--self-test", action="store_true", help="test the metrics on a made-up run")
    args = a.parse_args()
    if args.self_test:
        self_test()
        return
    if not args.saccade or not args.table:
        a.error("SACCADE and TABLE are required (or --self-test)")
    self_test()
    work = pathlib.Path(args.work or tempfile.mkdtemp(prefix="biron_table1_")).resolve()
    layout, frames, plan = evaluate(os.path.abspath(args.saccade), args.config, work, args.quick)
    text, checks = report(layout, frames, plan, args.quick)
    text += "\nRuns (`saccade run " + os.path.relpath(args.config, ROOT) + " --set ...`):\n\n"
    text += "\n".join(f"- {name}: " + " ".join(
        "--set " + s.replace(str(ROOT) + "/", "") for s in sets) for name, sets in plan.items())
    print(text)
    pathlib.Path(args.table).write_text(text + "\n")
    for ok, message in checks:
        print(("ok    " if ok else "FAIL  ") + message)
    if not args.work:
        shutil.rmtree(work, ignore_errors=True)
    if not all(ok for ok, _ in checks):
        sys.exit(1)


if __name__ == "__main__":
    main()
