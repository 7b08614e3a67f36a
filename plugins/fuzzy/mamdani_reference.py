"""Independent Mamdani reference for the tests of saccade.fuzzy.engine (numpy only).

Reads the FLL subset the tests use, written from the FLL format's description rather than from
fuzzylite's code: input and output variables with `range`, terms Triangle, Trapezoid and Ramp
(optionally with a height), `default`; a rule block of rules
`if V is t [and V is t]... then W is t [and W is t]...` with conjunction Minimum or
AlgebraicProduct, implication Minimum or AlgebraicProduct, aggregation Maximum or
AlgebraicSum, and the Centroid defuzzifier with a resolution N, i.e. the centroid integral of
the aggregated set over the output range by the midpoint rule on N equal intervals.

usage: mamdani_reference.py ENGINE.fll POINTS.txt clamp|nan
POINTS.txt: one point a line, the input values in FLL order. Prints one line per point with
the output values (FLL order), "nan" where the output is undefined.
"""
import sys

import numpy as np


def membership(term, x):
    # Every supported term is piecewise linear: numpy's interpolation between its corners.
    kind, p, height = term
    x = np.asarray(x, dtype=float)
    if kind == "Triangle":
        y = np.interp(x, p, [0.0, 1.0, 0.0], left=0.0, right=0.0)
    elif kind == "Trapezoid":
        y = np.interp(x, p, [0.0, 1.0, 1.0, 0.0], left=0.0, right=0.0)
    elif kind == "Ramp":
        start, end = p
        if start < end:
            y = np.interp(x, [start, end], [0.0, 1.0])
        else:
            y = np.interp(x, [end, start], [1.0, 0.0])
    else:
        raise SystemExit("reference: term kind %s not supported" % kind)
    return height * y


TNORMS = {"Minimum": np.minimum, "AlgebraicProduct": np.multiply}
SNORMS = {"Maximum": np.maximum, "AlgebraicSum": lambda a, b: a + b - a * b}


def parse(path):
    inputs, outputs, rules, ops = [], [], [], {}
    current = None
    for raw in open(path, encoding="utf-8"):
        line = raw.split("#", 1)[0].strip()
        if ":" not in line:
            continue
        key, value = (s.strip() for s in line.split(":", 1))
        if key in ("InputVariable", "OutputVariable"):
            current = {"name": value, "terms": {}, "order": [], "default": float("nan")}
            (inputs if key == "InputVariable" else outputs).append(current)
        elif key == "RuleBlock":
            current = ops
        elif key == "range":
            current["range"] = tuple(float(v) for v in value.split())
        elif key == "term":
            words = value.split()
            name, kind, numbers = words[0], words[1], [float(v) for v in words[2:]]
            arity = {"Triangle": 3, "Trapezoid": 4, "Ramp": 2}[kind]
            height = numbers[arity] if len(numbers) > arity else 1.0
            current["terms"][name] = (kind, numbers[:arity], height)
        elif key == "default":
            current["default"] = float(value)
        elif key == "defuzzifier":
            words = value.split()
            if words[0] != "Centroid":
                raise SystemExit("reference: defuzzifier %s not supported" % words[0])
            current["resolution"] = int(words[1])
        elif key == "aggregation":
            current["aggregation"] = SNORMS[value]
        elif key in ("conjunction", "implication"):
            ops[key] = TNORMS[value]
        elif key == "rule":
            words = value.split()
            assert words[0] == "if" and "then" in words
            split = words.index("then")

            def propositions(tokens):
                # "V is t and V is t ..."
                return [(tokens[i], tokens[i + 2]) for i in range(0, len(tokens), 4)]

            rules.append((propositions(words[1:split]), propositions(words[split + 1:])))
    return inputs, outputs, rules, ops


def evaluate(inputs, outputs, rules, ops, point, clamp):
    values = {}
    for variable, x in zip(inputs, point):
        lo, hi = variable["range"]
        if np.isnan(x) or (not clamp and (x < lo or x > hi)):
            return [float("nan")] * len(outputs)
        values[variable["name"]] = min(max(x, lo), hi)
    by_name = {v["name"]: v for v in inputs + outputs}
    grids = {}
    for out in outputs:
        lo, hi = out["range"]
        n = out["resolution"]
        grids[out["name"]] = lo + (np.arange(n) + 0.5) * (hi - lo) / n
    aggregated = {out["name"]: None for out in outputs}
    for antecedent, consequent in rules:
        strength = 1.0
        for k, (name, term) in enumerate(antecedent):
            mu = float(membership(by_name[name]["terms"][term], values[name]))
            strength = mu if k == 0 else float(ops["conjunction"](strength, mu))
        if strength <= 0.0:
            continue
        for name, term in consequent:
            clipped = ops["implication"](strength, membership(by_name[name]["terms"][term],
                                                              grids[name]))
            previous = aggregated[name]
            aggregated[name] = clipped if previous is None else by_name[name]["aggregation"](
                previous, clipped)
    results = []
    for out in outputs:
        mu = aggregated[out["name"]]
        if mu is None or mu.sum() == 0.0:
            results.append(out["default"])
        else:
            results.append(float((mu * grids[out["name"]]).sum() / mu.sum()))
    return results


def main():
    engine, points, mode = sys.argv[1], sys.argv[2], sys.argv[3]
    inputs, outputs, rules, ops = parse(engine)
    for line in open(points, encoding="utf-8"):
        if line.strip():
            point = [float(v) for v in line.split()]
            result = evaluate(inputs, outputs, rules, ops, point, mode == "clamp")
            print(" ".join("%.12g" % r for r in result))


if __name__ == "__main__":
    main()
