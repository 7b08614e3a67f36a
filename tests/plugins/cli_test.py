"""End-to-end test of `saccade plugins` and `saccade inspect` on the test libraries.

Usage: cli_test.py SACCADE_EXECUTABLE TEST_PLUGIN_DIR

The expected values are the ones written in tests/plugins/valid.c; the refusals are those the
other test libraries are built to trigger.
"""
import json
import os
import re
import subprocess
import sys

SACCADE, PLUGIN_DIR = sys.argv[1], sys.argv[2]
VALID = os.path.join(PLUGIN_DIR, "libtest_valid.so")
ABI2 = os.path.join(PLUGIN_DIR, "libtest_abi2.so")
failures = []


def run(*args):
    env = dict(os.environ)
    env.pop("SACCADE_PLUGIN_PATH", None)
    p = subprocess.run([SACCADE, *args], capture_output=True, text=True, env=env, timeout=60)
    for stream in (p.stdout, p.stderr):
        if "terminate called" in stream or "Traceback" in stream:
            failures.append(f"{args}: crashed: {stream}")
    return p


def check(condition, what):
    if not condition:
        failures.append(what)


def has_line(text, pattern, what):
    """`pattern` is a regex matched against whole lines, with runs of spaces as \\s+."""
    regex = re.compile(pattern)
    check(any(regex.fullmatch(line) for line in text.splitlines()),
          f"{what}: no line matches {pattern!r} in:\n{text}")


# --version and --help
p = run("--version")
check(p.returncode == 0 and re.match(r"saccade \S+ \(plugin ABI 1\.\d+\.\d+\)", p.stdout),
      f"--version: {p.returncode} {p.stdout!r}")
for verb in ("plugins", "inspect"):
    p = run(verb, "--help")
    check(p.returncode == 0 and "Usage:" in p.stdout, f"{verb} --help: {p.returncode} {p.stdout!r}")

# plugins: table
p = run("plugins", "--plugin-path", PLUGIN_DIR)
check(p.returncode == 0, f"plugins exit {p.returncode}: {p.stderr}")
has_line(p.stdout, r"ID\s+VERSION\s+KIND\s+LIBRARY\s+SUMMARY", "plugins header")
has_line(p.stdout, r"test\.valid\.filter\s+0\.1\.0-rc\.1\+build\.5\s+filter\s+libtest_valid\.so\s+"
         r"Blends test frames\.", "plugins row of test.valid.filter")
has_line(p.stdout, r"test\.valid\.source\s+1\.2\.3\s+source\s+libtest_valid\.so\s+Produces test frames\.",
         "plugins row of test.valid.source")
has_line(p.stdout, r"test\.dup\.node\s+1\.0\.0\s+filter\s+libtest_dup_a\.so\s+Does nothing\.",
         "the first of two duplicate libraries wins")
check("test.abi2.node" not in p.stdout, "a refused library is listed")
has_line(p.stderr, re.escape(f"saccade: warning: {ABI2}: built for Saccade ABI 2.0; this host supports 1.x"),
         "plugins warns about the ABI 2 library")
has_line(p.stderr, re.escape(f"saccade: warning: {PLUGIN_DIR}/libtest_dup_b.so: node 'test.dup.node' is "
                             f"already provided by {PLUGIN_DIR}/libtest_dup_a.so; ignoring this one"),
         "plugins warns about the duplicate id naming both files")

# plugins: JSON
p = run("plugins", "--json", "--plugin-path", PLUGIN_DIR)
out = json.loads(p.stdout)
check(out["format"] == "saccade.plugins/1", "plugins --json format")
check(out["search_path"][0] == PLUGIN_DIR, f"search path starts with --plugin-path: {out['search_path']}")
by_id = {n["id"]: n for n in out["plugins"]}
check(by_id.get("test.valid.source", {}).get("kind") == "source", "plugins --json kind")
check(os.path.samefile(by_id["test.valid.filter"]["library"], VALID), "plugins --json library")
check(len(out["problems"]) == 8, f"plugins --json problems: {out['problems']}")

# inspect ID: text
p = run("inspect", "test.valid.filter", "--plugin-path", PLUGIN_DIR)
check(p.returncode == 0, f"inspect exit {p.returncode}: {p.stderr}")
for pattern in [
    r"  File\s+" + re.escape(os.path.realpath(VALID)),
    r"  Version\s+2\.0\.1", r"  ABI\s+1\.4\.0 \(host 1\.\d+\.\d+\)",
    r"Node test\.valid\.filter", r"  Name\s+Test filter", r"  Version\s+0\.1\.0-rc\.1\+build\.5",
    r"  Summary\s+Blends test frames\.", r"  Vendor\s+Saccade tests", r"  License\s+Apache-2\.0 OR MIT",
    r"  Kind\s+filter", r"  Tags\s+test", r"  Paper\s+Doe and Roe \(2020\), Sec\. 3\.1",
    r"  Deterministic\s+no", r"  Serial\s+yes.*", r"  Realtime\s+no",
    r"    image\s+saccade\.image, formats GRAY8 RGB8", r"\s+The frame to process\.",
    r"    mask\s+saccade\.image, any format, optional",
    r"    map\s+saccade\.image, formats GRAY32F",
    r"    alpha\s+float, default 0\.8, range \[0, 1\], step 0\.05, tunable", r"\s+Blend factor\.",
    r"    grayscale\s+bool, default true",
    r"    count\s+int, default 3, range \[1, 10\], step 1, unit frames",
    r"    mode\s+enum, default max, one of minmax \| max",
    r"    label\s+string, default \"hello\"",
    r"    model\s+path, required",
    r"    weights\s+float_list, default \[0\.25, 0\.75\], each in \[0, 1\], 2 to 4 elements",
]:
    has_line(p.stdout, pattern, "inspect test.valid.filter")

# inspect ID --json
p = run("inspect", "test.valid.filter", "--json", "--plugin-path", PLUGIN_DIR)
out = json.loads(p.stdout)
check(out["format"] == "saccade.inspect/1", "inspect --json format")
check(out["library"] == {"path": os.path.realpath(VALID), "name": "saccade-test-valid",
                         "version": "2.0.1", "abi_version": "1.4.0"}, f"library: {out['library']}")
check(len(out["nodes"]) == 1, "inspect ID shows one node")
node = out["nodes"][0]
expected = {"id": "test.valid.filter", "name": "Test filter", "version": "0.1.0-rc.1+build.5",
            "summary": "Blends test frames.", "vendor": "Saccade tests", "license": "Apache-2.0 OR MIT",
            "kind": "filter", "tags": ["test"], "paper": "Doe and Roe (2020), Sec. 3.1",
            "flags": {"deterministic": False, "serial_instances": True, "realtime": False}}
for key, value in expected.items():
    check(node[key] == value, f"node {key}: {node[key]!r} != {value!r}")
ports = {p_["name"]: p_ for p_ in node["ports"]}
check([p_["name"] for p_ in node["ports"]] == ["image", "mask", "map"], "port order")
check(ports["image"] == {"name": "image", "direction": "input", "type": "saccade.image",
                         "formats": ["GRAY8", "RGB8"], "optional": False, "doc": "The frame to process."},
      f"port image: {ports['image']}")
check(ports["mask"]["optional"] is True and ports["mask"]["formats"] == [], f"port mask: {ports['mask']}")
check(ports["map"]["direction"] == "output" and ports["map"]["formats"] == ["GRAY32F"], "port map")
params = {p_["name"]: p_ for p_ in node["params"]}
check([p_["name"] for p_ in node["params"]] ==
      ["alpha", "grayscale", "count", "mode", "label", "model", "weights"], "param order")
alpha = params["alpha"]
check((alpha["type"], alpha["default"], alpha["default_text"], alpha["min"], alpha["max"], alpha["step"],
       alpha["tunable"], alpha["required"], alpha["doc"], alpha["unit"]) ==
      ("float", 0.8, "0.8", 0, 1, 0.05, True, False, "Blend factor.", ""), f"alpha: {alpha}")
check(params["grayscale"]["default"] is True and params["grayscale"]["min"] is None, "grayscale")
check((params["count"]["type"], params["count"]["default"], params["count"]["unit"]) == ("int", 3, "frames"),
      f"count: {params['count']}")
check((params["mode"]["default"], params["mode"]["enum_labels"]) == ("max", ["minmax", "max"]), "mode")
check(params["label"]["default"] == "hello", "label")
check((params["model"]["type"], params["model"]["required"], params["model"]["default"]) == ("path", True, None),
      f"model: {params['model']}")
w = params["weights"]
check((w["type"], w["default"], w["list_min_count"], w["list_max_count"], w["min"], w["max"]) ==
      ("float_list", [0.25, 0.75], 2, 4, 0, 1), f"weights: {w}")

# inspect LIB.so shows every node; LIB.so:ID one of them
p = run("inspect", VALID, "--json")
check([n["id"] for n in json.loads(p.stdout)["nodes"]] == ["test.valid.source", "test.valid.filter"],
      "inspect LIB.so lists both nodes")
p = run("inspect", VALID)
has_line(p.stdout, r"Node test\.valid\.source", "inspect LIB.so text, first node")
has_line(p.stdout, r"Node test\.valid\.filter", "inspect LIB.so text, second node")
has_line(p.stdout, r"  Deterministic\s+yes", "source flags")
has_line(p.stdout, r"    fps\s+float, default 30, range \[1, 120\], step 1, unit Hz", "source param")
p = run("inspect", VALID + ":test.valid.source", "--json")
check([n["id"] for n in json.loads(p.stdout)["nodes"]] == ["test.valid.source"], "inspect LIB.so:ID")

# errors: one line on stderr, non-zero exit, nothing on stdout
p = run("inspect", "test.valid.filtr", "--plugin-path", PLUGIN_DIR)
check(p.returncode != 0 and p.stdout == "", f"unknown id: exit {p.returncode}, stdout {p.stdout!r}")
check(p.stderr == "saccade: error: unknown plugin 'test.valid.filtr' (did you mean 'test.valid.filter'?)\n",
      f"unknown id message: {p.stderr!r}")
p = run("inspect", ABI2)
check(p.returncode != 0 and p.stderr ==
      f"saccade: error: {ABI2}: built for Saccade ABI 2.0; this host supports 1.x\n",
      f"ABI 2 library: {p.returncode} {p.stderr!r}")
p = run("inspect", os.path.join(PLUGIN_DIR, "libnothing.so"))
check(p.returncode != 0 and "libnothing.so: no such file" in p.stderr, f"missing file: {p.stderr!r}")
p = run("inspec", "x")
check(p.returncode != 0 and "did you mean 'inspect'?" in p.stderr, f"unknown verb: {p.stderr!r}")
p = run("inspect")
check(p.returncode != 0 and p.stderr.startswith("saccade: error: ") and p.stderr.count("\n") == 1,
      f"missing argument: {p.stderr!r}")
p = run("plugins", "--plugin-path", os.path.join(PLUGIN_DIR, "no_such_dir"))
check(p.returncode != 0 and "no_such_dir: no such directory" in p.stderr, f"bad --plugin-path: {p.stderr!r}")

if failures:
    print("\n\n".join(failures))
    sys.exit(1)
print("cli_test: all checks passed")
