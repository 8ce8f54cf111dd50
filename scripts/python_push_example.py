#!/usr/bin/env python3
"""The walk-through of docs/python.md: a push experiment and a gain comparison from Python.

The tilted hexarotor hovers at 1 m (momentum observer, compliant admittance, model 3 % light as a sweep samples it (0.97-1.03), noise
on, seed 1); the observer tares at 2.5 s (the `tare` service; it averages the next 1 s); a hand pushes 1.5 N along world x for 3 s from t = 4 s.
We compare the steady displacement (mean over the push's last 0.5 s) with the admittance spring's
F/K, for the configured stiffness and two overridden ones, and plot x(t) - x_nominal(t) against F/K.

    /usr/bin/python3 scripts/python_push_example.py [--out push.png] [--duration 10]

(source install/setup.bash first.) The test suite runs it (test/python/test_example.py).
"""
import argparse
import sys

import numpy as np

import aerial_phri

FORCE = 1.5                     # N, world x
PUSH_START, PUSH_DURATION = 4.0, 3.0
PUSH = {"t": PUSH_START, "duration": PUSH_DURATION, "force": [FORCE, 0.0, 0.0], "frame": "world"}


def push_experiment(stiffness=None, duration=10.0, seed=1):
    """One run; stiffness (N/m, x y z) over config/hexarotor_tilted_admittance.yaml if given.
    Returns (result, K_x, steady displacement along the push in m)."""
    overrides = {}
    if stiffness is not None:
        overrides["admittance/stiffness"] = [stiffness] * 3 + [2.0, 2.0, 2.0]
    sc = aerial_phri.Scenario(start_hovering=True, duration=duration, tare_at=2.5, pushes_file="none",
                              model_scale=0.97, noise_seed=seed, overrides=overrides, pushes=[PUSH])
    res = sc.run()
    k_x = sc.admittance_stiffness[0]
    dev = res.deviation_W()                     # true position - nominal reference, m, world
    settle = res.window(PUSH_START + PUSH_DURATION - 0.5, PUSH_START + PUSH_DURATION)
    return res, k_x, float(dev[settle, 0].mean())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", help="write the plot here (PNG; needs matplotlib)")
    ap.add_argument("--duration", type=float, default=10.0, help="s of sim time per run (10)")
    args = ap.parse_args(argv)

    rows = []
    for stiffness in (None, 20.0, 60.0):
        res, k, disp = push_experiment(stiffness, args.duration)
        f_over_k = FORCE / k
        back = res.window(args.duration - 0.5, args.duration + 1)
        rows.append((k, res, disp, f_over_k))
        print("K = %4.0f N/m: steady displacement %.4f m, F/K %.4f m, ratio %.3f; peak %.4f m; "
              "tared %s; at the end %.1f mm from the nominal"
              % (k, disp, f_over_k, disp / f_over_k, np.abs(res.deviation_W()[:, 0]).max(),
                 bool(res.tared.any()), 1e3 * np.linalg.norm(res.deviation_W()[back], axis=1).max()))

    if args.out:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for k, res, disp, f_over_k in rows:
            line, = ax.plot(res.time, 1e3 * res.deviation_W()[:, 0], label="K = %.0f N/m" % k)
            ax.axhline(1e3 * f_over_k, color=line.get_color(), ls="--", lw=0.8)
        ax.axvspan(PUSH_START, PUSH_START + PUSH_DURATION, color="0.9", zorder=0)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("x - x_nominal (mm)")
        ax.set_title("tilted hexarotor pushed %.1f N along x for %.0f s; dashed: F/K" % (FORCE, PUSH_DURATION))
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.out, dpi=100)
        print("wrote %s" % args.out)
    return rows


if __name__ == "__main__":
    main()
    sys.exit(0)
