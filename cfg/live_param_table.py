"""Reads the one range table, include/aerial_phri/common/live_param_table.h (the rows between
"// TABLE BEGIN" and "// TABLE END"), for the dynamic_reconfigure .cfg files of this directory.
The C++ validation includes the same header, so the served ranges and the start-up checks have one
source (docs/live_tuning.md; test/ros/tuning/live_ranges_agree_test.cpp checks they agree).
"""
import ast
import math
import os
import re

HEADER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "include", "aerial_phri",
                      "common", "live_param_table.h")
FIELDS = ("group", "key", "name", "first", "count", "lo", "lo_open", "hi", "hi_open", "default",
          "unit", "live", "axes", "description")
_CONSTANTS = {"kInf": "1e999",  # a float literal that reads as infinity
              "kHalfPi": repr(math.pi / 2), "kPi": repr(math.pi),
              "true": "True", "false": "False"}


def _row(line):
    body = line.strip().rstrip(",").strip()
    if not (body.startswith("{") and body.endswith("}")):
        raise ValueError("live_param_table.h: a row must be one {...} per line: %r" % line)
    body = "(" + body[1:-1] + ")"
    out = []
    # Replace the C identifiers outside string literals.
    tokens = re.split(r'("(?:[^"\\]|\\.)*")', body)
    for t in tokens:
        if not t.startswith('"'):
            for c, v in _CONSTANTS.items():
                t = re.sub(r"\b%s\b" % c, v, t)
        out.append(t)
    values = ast.literal_eval("".join(out))
    if len(values) != len(FIELDS):
        raise ValueError("live_param_table.h: %d fields, need %d (%s): %r" % (len(values), len(FIELDS),
                                                                             ", ".join(FIELDS), line))
    return dict(zip(FIELDS, values))


def rows(header=HEADER):
    """All rows, as dicts with the FIELDS keys (lo, hi, default as float; inf for kInf)."""
    out, inside = [], False
    with open(header) as f:
        for line in f:
            s = line.strip()
            if s == "// TABLE BEGIN":
                inside = True
            elif s == "// TABLE END":
                inside = False
            elif inside and s and not s.startswith("//"):
                r = _row(s)
                for k in ("lo", "hi", "default"):
                    r[k] = float(r[k])
                out.append(r)
    return out


def entries(group, header=HEADER):
    """The live parameters of `group`, one per index: (name, row, index)."""
    out = []
    for r in rows(header):
        if r["group"] != group or not r["live"]:
            continue
        axes = r["axes"].split()
        for i in range(r["first"], r["first"] + r["count"]):
            out.append((r["name"] + "_" + axes[i] if axes else r["name"], r, i))
    return out


def interval(r):
    lo = ("(" if r["lo_open"] else "[") + "%g" % r["lo"]
    hi = "inf)" if math.isinf(r["hi"]) else "%g" % r["hi"] + (")" if r["hi_open"] else "]")
    return lo + ", " + hi


def add_group(gen, group, level=1, header=HEADER):
    """Adds the live rows of `group` to a dynamic_reconfigure ParameterGenerator: double
    parameters with the table's range (an infinite end is left to the generator's infinity;
    an open end is declared as its bound and refused by the node's validation)."""
    from dynamic_reconfigure.parameter_generator_catkin import double_t
    for name, r, i in entries(group, header):
        key = r["key"] + ("[%d]" % i if r["axes"] else "")
        desc = "%s (%s/%s), %s%s" % (r["description"], group, key, (r["unit"] + ", ") if r["unit"] else "",
                                     interval(r))
        hi = None if math.isinf(r["hi"]) else r["hi"]
        gen.add(name, double_t, level, desc, r["default"], r["lo"], hi)


def generate_controller(law, config_name):
    """The controller's .cfg for one law: that law's gains and the live reference limits."""
    import sys
    from dynamic_reconfigure.parameter_generator_catkin import ParameterGenerator, double_t
    gen = ParameterGenerator()
    add_group(gen, law)
    add_group(gen, "reference_limits")
    gen.add("apply_at", double_t, 2, "sim time, s, from which this request applies (at the first period boundary "
            "at or after it); 0: the next period. Per request, not kept", 0.0, 0.0)
    sys.exit(gen.generate("aerial_phri", "controller", config_name))
