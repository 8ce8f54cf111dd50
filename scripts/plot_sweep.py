#!/usr/bin/python3
"""Summary plot of aerial_phri_batch sweeps (docs/batch.md): one or more CSV files (one row per
run, units in the header), each a labelled group, e.g. compliant vs stiff.

  /usr/bin/python3 scripts/plot_sweep.py --out docs/sweep_hexarotor.png \
      compliant=output/sweep_compliant.csv stiff=output/sweep_stiff.csv

Panels: peak deviation vs push force; steady displacement along the push vs F/K (the line is the
admittance's spring law); recovery time after the release (runs not back within 1 cm by the end
are drawn at the top edge); estimate error relative to |F|."""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    out = {}
    for k in rows[0].keys() if rows else []:
        out[k] = [float(r[k]) if r[k] not in ("", "nan", "-nan") else math.nan for r in rows]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("groups", nargs="+", help="label=file.csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    groups = []
    for g in args.groups:
        label, _, path = g.partition("=")
        if not path:
            sys.exit("expected label=file.csv, got %r" % g)
        groups.append((label, read(path)))

    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    colors = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    t_max = 0.0
    for (label, d), c in zip(groups, colors):
        n = len(d.get("run", []))
        if not n:
            continue
        ax[0, 0].scatter(d["force_N"], [1e3 * x for x in d["peak_deviation_m"]], s=6, color=c, alpha=0.5,
                         label="%s (%d runs)" % (label, n))
        ax[0, 1].scatter([1e3 * x for x in d["f_over_k_m"]], [1e3 * x for x in d["displacement_m"]], s=6, color=c,
                         alpha=0.5, label=label)
        rec = d["recovery_time_s"]
        horizon = [s - (a + b) for s, a, b in zip(d["sim_time_s"], d["push_start_s"], d["push_duration_s"])]
        t_max = max(t_max, max(horizon))
        shown = [r if not math.isnan(r) else h for r, h in zip(rec, horizon)]
        ax[1, 0].scatter(d["force_N"], shown, s=6, color=c, alpha=0.5,
                         label="%s: %d not back" % (label, sum(math.isnan(r) for r in rec)))
        ax[1, 1].hist([100 * x for x in d["estimate_error_rel"] if not math.isnan(x)], bins=40, color=c, alpha=0.5,
                      label=label)
    lim = max([1e3 * max(d["f_over_k_m"]) for _, d in groups if d.get("f_over_k_m")] + [1.0])
    ax[0, 1].plot([0, lim], [0, lim], "k--", lw=1, label="e = F/K (the spring)")
    ax[0, 0].set(xlabel="push force |F| (N)", ylabel="peak deviation from the nominal reference (mm)")
    ax[0, 1].set(xlabel="F/K along the push (mm)", ylabel="steady displacement along the push (mm)")
    ax[1, 0].set(xlabel="push force |F| (N)", ylabel="recovery to within 1 cm after release (s)")
    if t_max > 0:
        ax[1, 0].axhline(t_max, color="gray", lw=0.5)
    ax[1, 1].set(xlabel="estimate error over the push, RMS (% of |F|)", ylabel="runs")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print("wrote %s" % args.out)


if __name__ == "__main__":
    main()
