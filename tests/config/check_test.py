"""`saccade check` and `saccade graph` end to end on the example configs of this folder.

Usage: check_test.py SACCADE CONFIG_TEST_PLUGIN_DIR CONFIG_DIR

bad.yaml's "expect LINE:COL MESSAGE" comments are the problems `saccade check` must print,
each as "FILE:LINE:COL: error: ...MESSAGE...", and nothing else; good.yaml must pass.
"""
import re
import subprocess
import sys
from pathlib import Path

saccade, plugin_dir, config_dir = sys.argv[1], sys.argv[2], Path(sys.argv[3])
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def run(*args):
    r = subprocess.run([saccade, *args, "--plugin-path", plugin_dir],
                       capture_output=True, text=True, timeout=60)
    return r.returncode, r.stdout, r.stderr


# The planted mistakes: every one at its place, and the count.
bad = config_dir / "bad.yaml"
expected = re.findall(r"# expect (\d+):(\d+) (.*)$", bad.read_text(), re.M)
check(len(expected) >= 8, "bad.yaml has at least eight planted mistakes")
code, out, err = run("check", str(bad))
check(code == 1, f"check bad.yaml exits 1 (got {code})")
error_lines = [line for line in err.splitlines() if ": error: " in line]
for line, col, text in expected:
    pattern = re.escape(f"bad.yaml:{line}:{col}: error: ") + ".*" + re.escape(text)
    check(any(re.search(pattern, l) for l in error_lines), f"bad.yaml reports {line}:{col} {text}")
check(len(error_lines) == len(expected),
      f"bad.yaml: {len(error_lines)} errors printed, {len(expected)} expected")
check(f"{len(expected)} problems" in err.splitlines(), "the count line ends the report")
check(out == "", "nothing on stdout for a bad config")

# A correct config.
code, out, err = run("check", str(config_dir / "good.yaml"))
check(code == 0, f"check good.yaml exits 0 (got {code}): {err}")
check("OK" in out and "6 nodes, 8 edges" in out, f"one-line OK summary: {out!r}")
check("error" not in err, f"no error for good.yaml: {err!r}")

# A folder or a missing file instead of a config: said so, not read as an empty config.
code, out, err = run("check", str(config_dir))
check(code == 1 and f"{config_dir}: error: is a directory; give the config file" in err,
      f"check on a folder: exit {code}: {err!r}")
code, out, err = run("check", str(config_dir / "absent.yaml"))
check(code == 1 and "absent.yaml: error: no such config file" in err,
      f"check on a missing file: exit {code}: {err!r}")

# --set overrides are validated like the file's params.
code, out, err = run("check", str(config_dir / "good.yaml"), "--set", "blend.alpha=0.3",
                     "--set", "blend.alph=3", "--set", "cam.fps=10")
check(code == 1, "a bad --set fails")
check("--set 'blend.alph=3': node 'blend': unknown param 'alph' (did you mean 'alpha'?)" in err,
      f"unknown --set param named: {err!r}")
check("--set 'cam.fps=10': unknown node 'cam' (did you mean 'ctl'?)" in err or
      "--set 'cam.fps=10': unknown node 'cam'" in err, f"unknown --set node named: {err!r}")
check("2 problems" in err.splitlines(), "two --set problems counted")
code, out, err = run("check", str(config_dir / "good.yaml"), "--set", "blend.alpha=1.5")
check(code == 1 and "param 'alpha' = 1.5 is out of range [0, 1]" in err,
      f"out-of-range --set refused: {err!r}")

# Malformed YAML: one problem where yaml-cpp (and PyYAML) place it.
code, out, err = run("check", str(config_dir / "bad_syntax.yaml"))
check(code == 1 and "bad_syntax.yaml:5:24: error: malformed YAML" in err and
      "1 problem" in err.splitlines(), f"malformed YAML positioned: {err!r}")

# Graphviz output: sane syntax, every edge between declared nodes and ports.
code, out, err = run("graph", str(config_dir / "good.yaml"))
check(code == 0, f"graph good.yaml exits 0: {err}")
check(out.startswith('digraph "feedback_loop" {') and out.rstrip().endswith("}"),
      "a digraph named after the config")
unquoted = re.sub(r'"(\\.|[^"\\])*"', '""', out)
check(unquoted.count("{") == unquoted.count("}") == 1, "braces balanced outside strings")
for label in re.findall(r'\[label="((?:\\.|[^"\\])*)"', out):
    bare = re.sub(r"\\.", "", label)
    check(bare.count("{") == bare.count("}"), f"record braces balanced: {label}")
nodes = dict(re.findall(r'^  "([\w-]+)" \[label="(.*)"\];$', out, re.M))
check(set(nodes) == {"camera", "blend", "sound", "ctl", "ptu", "record"},
      f"every node declared: {sorted(nodes)}")
edges = re.findall(r'^  "([\w-]+)":"(out_\w+)":e -> "([\w-]+)":"(in_\w+)":w \[label="([^"]*)"(.*)\];$',
                   out, re.M)
check(len(edges) == 8, f"8 edges drawn, got {len(edges)}")
for src, out_port, dst, in_port, label, rest in edges:
    check(src in nodes and f"<{out_port}>" in nodes[src], f"edge source {src}:{out_port} declared")
    check(dst in nodes and f"<{in_port}>" in nodes[dst], f"edge target {dst}:{in_port} declared")
check(("ctl", "out_command", "ptu", "in_command", "saccade.vector\\nlatest, delay 1",
       ", style=dashed, constraint=false") in edges, "the delayed edge is dashed and labelled")
check(any(e[2:4] == ("sound", "in_audio") and e[4] == "saccade.audio\\nwindow 33 ms" for e in edges),
      "the window edge names its span")
code, out, err = run("graph", str(bad))
check(code == 1 and out == "" and f"{len(expected)} problems" in err, "graph refuses a bad config")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all checks passed")
