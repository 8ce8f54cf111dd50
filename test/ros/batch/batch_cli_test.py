#!/usr/bin/env python3
"""aerial_phri_batch refuses absurd counts and seeds, naming the option and the valid range.

Requirement: `--runs -5` and `--runs 0` are refused with the valid range (before, -5 was read as a
double and cast to 2^64 - 5 runs; 0 ran an empty sweep and printed a summary of nothing). A valid
count still runs (a 2-run sweep of 1 s each, so the test can fail if the parser refuses good input).
Usage: batch_cli_test.py PATH_TO_aerial_phri_batch
"""
import os
import subprocess
import sys
import tempfile

BATCH = sys.argv[1]

REFUSED = [
    (["--runs", "-5"], "--runs must be a whole number in [1, 10000000], got `-5`"),
    (["--runs", "0"], "--runs must be a whole number in [1, 10000000], got `0`"),
    (["--runs", "2.5"], "--runs must be a whole number in [1, 10000000], got `2.5`"),
    (["--runs", "1e9"], "--runs must be a whole number"),
    (["--runs", "99999999999999999999"], "--runs must be a whole number"),
    (["--threads", "0"], "--threads must be a whole number in [1, 1024], got `0`"),
    (["--sweep-seed", "-1"], "--sweep-seed must be a whole number in [0, 9007199254740992]"),
    (["--seed", "nan"], "--seed must be a whole number"),
]
# The haptic scenario's hand (haptic.launch hand, hand_*): a bad value is named (run: the scenario is
# loaded before anything runs).
RUN_REFUSED = [
    (["--hand", "left"], "hand must be scripted or none, got `left`"),
    (["--hand", "scripted"], "hand scripted needs a haptic environment"),
    (["--haptic-environment", "wall", "--hand-stiffness", "-1"], "hand/stiffness must be >= 0"),
    (["--haptic-environment", "wall", "--hand-damping", "x"], "--hand-damping must be a number, got `x`"),
]

failures = []
for command, args, expected in [("sweep",) + c for c in REFUSED] + [("run",) + c for c in RUN_REFUSED]:
    p = subprocess.run([BATCH, command] + args, capture_output=True, text=True, timeout=60)
    ok = p.returncode == 1 and expected in p.stderr and p.stdout == ""
    print(("ok      " if ok else "FAILED  ") + " ".join(args) + f" -> rc {p.returncode}: {p.stderr.strip()}")
    if not ok:
        failures.append(f"{args}: expected rc 1 and `{expected}`, got rc {p.returncode}, stderr `{p.stderr.strip()}`")

with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "sweep.csv")
    p = subprocess.run([BATCH, "sweep", "--runs", "2", "--threads", "1", "--duration", "1", "--out", out],
                       capture_output=True, text=True, timeout=300)
    rows = open(out).read().strip().splitlines() if os.path.exists(out) else []
    print(f"valid: --runs 2 -> rc {p.returncode}, {len(rows) - 1} rows")
    if p.returncode != 0 or len(rows) != 3:
        failures.append(f"--runs 2: rc {p.returncode}, {len(rows)} lines, stderr `{p.stderr.strip()[-300:]}`")

if failures:
    print("\n".join(failures))
    sys.exit(1)
