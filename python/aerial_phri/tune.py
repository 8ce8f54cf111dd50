"""Gain tuning with Optuna whose objective is a push sweep, evaluated on a Dask cluster.

Each Optuna trial is one candidate set of settings ({"<node>/<key>": value}, e.g. the
admittance's stiffness and damping ratio and the observer's gain), evaluated by a sweep
(aerial_phri.sweep) of the same sampled pushes for every candidate (the base study's seed:
common random numbers, so two candidates differ by their gains, not by their pushes). Several
candidates are in flight at once (`in_flight`): their sweeps' tasks share the cluster, so its
workers stay busy while the sampler waits for a batch. Candidates are asked and told in
batches of `in_flight`, in order, so the same seed gives the same candidates and the same result
whatever the number of workers; a rerun in the same directory finds each candidate's sweep on
disk (aerial_phri.sweep is resumable) and continues where it stopped.

(Optuna 3.1's optuna.integration.DaskStorage lets Dask workers each run study.optimize(); here the
objective is itself a sweep spread over the cluster, so the study is driven from the client with
ask/tell instead.)

    from aerial_phri import sweep, tune
    base = sweep.Study(trials=40, seed=7, task_size=10)
    space = tune.HEXAROTOR_SPACE
    st = tune.tune(base, space, "output/tune", n_trials=48, in_flight=4)
    print(st.best_trial.params)

The default objective (push_objective) is documented there; docs/sweeps.md has the worked
example and its figures.
"""
from __future__ import annotations

import json
import math
import os
import sys
import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
import pandas as pd

from . import sweep as _sweep

__all__ = ["Param", "HEXAROTOR_SPACE", "push_objective", "tune", "plot_tuning", "overshoot"]


@dataclass(frozen=True)
class Param:
    """One tuned setting: Optuna suggests a number in [low, high] (log: in log space); template as
    sweep.Uniform's (where the number goes in a list setting)."""

    low: float
    high: float
    log: bool = False
    template: Optional[Sequence[Any]] = None


#: The worked example (docs/sweeps.md): the tilted hexarotor's translational admittance stiffness
#: (N/m, x y z; rotation kept at 2 N m/rad) and damping ratio, and the momentum observer's force
#: gain (rad/s, fx fy fz; torque kept at 5; from 0.8: a slower observer needs a longer
#: tare/hold_time, >= 5 time constants, which the loader checks). Stiffness bounded to 15-45 N/m: the compliance a person
#: should feel (1.5 N moves it 3.3-10 cm); recovery time alone would ask for the stiffest spring.
HEXAROTOR_SPACE = {
    "admittance/stiffness": Param(15.0, 45.0, template=["x", "x", "x", 2.0, 2.0, 2.0]),
    "admittance/damping_ratio": Param(0.4, 2.0, template=["x", "x", "x", 1.0, 1.0, 1.0]),
    "observer/momentum/gain": Param(0.8, 6.0, log=True, template=["x", "x", "x", 5.0, 5.0, 5.0]),
}

#: The shipped values of the same settings (config/hexarotor_tilted_*.yaml), enqueued as trial 0.
HEXAROTOR_DEFAULTS = {"admittance/stiffness": 30.0, "admittance/damping_ratio": 1.0, "observer/momentum/gain": 0.8}


def overshoot(zeta: float) -> float:
    """Overshoot of a mass-spring-damper's step response with damping ratio zeta, relative to its
    steady state: exp(-pi zeta / sqrt(1 - zeta^2)) below 1, none at or above."""
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta)) if zeta < 1.0 else 0.0


def push_objective(df: pd.DataFrame, params: Dict[str, float], ratio_bounds=(0.9, 1.1), overshoot_margin=0.1,
                   reference: Optional[Tuple[float, float]] = None) -> Tuple[float, List[float], Dict[str, float]]:
    """Scores one candidate's sweep: (value to minimise, constraints (<= 0 feasible), figures).

    value: median relative estimate error / e0 + median recovery time / t0 (a trial not back
        within 1 cm by the end counts as the time left after its release), with (e0, t0) the
        reference candidate's medians (the shipped gains score 2); reference None: (0.1, 1 s);
    constraints: the median displacement / (F/K) within ratio_bounds (the vehicle yields like the
        spring it was given), and the 95th percentile of peak deviation / (F/K) at most
        1 + overshoot(zeta) + overshoot_margin (no overshoot beyond what the damping ratio gives;
        zeta from params["admittance/damping_ratio"], 1 if not tuned)."""
    e0, t0 = reference or (0.1, 1.0)
    horizon = df["sim_time_s"] - df["push_start_s"] - df["push_duration_s"]
    rec = df["recovery_time_s"].where(np.isfinite(df["recovery_time_s"]), horizon)
    err = float(np.nanmedian(df["estimate_error_rel"]))
    t_rec = float(np.median(rec))
    ratio = float(np.nanmedian(df["displacement_over_f_over_k"]))
    peak = float(np.nanpercentile(df["peak_deviation_m"] / df["f_over_k_m"], 95))
    zeta = float(params.get("admittance/damping_ratio", 1.0))
    peak_bound = 1.0 + overshoot(zeta) + overshoot_margin
    value = err / e0 + t_rec / t0
    constraints = [ratio_bounds[0] - ratio, ratio - ratio_bounds[1], peak - peak_bound]
    figures = {"estimate_error_rel": err, "recovery_time_s": t_rec, "displacement_over_f_over_k": ratio,
               "peak_over_f_over_k_p95": peak, "peak_bound": peak_bound,
               "not_recovered": int(df["recovery_time_s"].isna().sum())}
    if not all(math.isfinite(x) for x in [value] + constraints):
        value, constraints = float("inf"), [float("inf")] * 3
    return value, constraints, figures


def _candidate(base: _sweep.Study, space: Dict[str, Param], params: Dict[str, float]) -> _sweep.Study:
    options = dict(base.options)
    ov = dict(options.get("overrides", {}))
    for k, p in space.items():
        ov[k] = _sweep._fill(p.template, float(params[k]))
    options["overrides"] = ov
    return _sweep.Study(trials=base.trials, seed=base.seed, options=options, ranges=base.ranges, sample=base.sample,
                        task_size=base.task_size)


def tune(base: _sweep.Study, space: Dict[str, Param], out_dir: str, n_trials: int = 32, in_flight: int = 4,
         seed: int = 1, objective: Callable = push_objective, defaults: Optional[Dict[str, float]] = None,
         scheduler: Optional[str] = None, workers: Optional[int] = None, client=None, progress: bool = True,
         plot: bool = True):
    """Runs an Optuna study of `n_trials` candidates over `space`, each scored by `objective` on a
    sweep of `base` (its trials, seed, pushes and fixed options) stored in out_dir/candidate_NNNN.

    defaults: a candidate evaluated first (trial 0; its medians are the objective's reference);
    HEXAROTOR_DEFAULTS when space is HEXAROTOR_SPACE. Sampler: Optuna's TPE (seeded, with the
    constraints). Writes out_dir/tuning.csv (one row per candidate) and tuning.png; returns the
    optuna.Study."""
    import optuna

    if not isinstance(base, _sweep.Study):
        raise _sweep.SweepError("tune: base must be a sweep.Study, got %r" % (base,))
    if not space:
        raise _sweep.SweepError("tune: empty search space")
    for k, p in space.items():
        _sweep._check_spec(k, _sweep.Uniform(p.low, p.high, p.log, p.template))
        if k in base.sample:
            raise _sweep.SweepError("tune: %s is both tuned and sampled per trial" % k)
    if not isinstance(n_trials, int) or n_trials < 1 or not isinstance(in_flight, int) or in_flight < 1:
        raise _sweep.SweepError("tune: n_trials and in_flight must be whole numbers >= 1, got %r, %r" %
                                (n_trials, in_flight))
    if defaults is None and space is HEXAROTOR_SPACE:
        defaults = HEXAROTOR_DEFAULTS
    os.makedirs(out_dir, exist_ok=True)
    # The scenario loaded with the first candidate's settings and with each end of the space: a bad
    # key or an end a node refuses fails here, named, before any trial runs.
    first = {k: (defaults or {}).get(k, p.low) for k, p in space.items()}
    for probe in (first, {k: p.low for k, p in space.items()}, {k: p.high for k, p in space.items()}):
        try:
            _sweep.check_scenario(_candidate(base, space, probe))
        except _sweep.SweepError as e:
            raise _sweep.SweepError("tune: %s (with %s)" % (e, ", ".join("%s=%g" % kv for kv in sorted(probe.items()))))

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)  # constraints_func (3.1)
    sampler = optuna.samplers.TPESampler(seed=seed, constraints_func=lambda t: t.user_attrs["constraints"],
                                         n_startup_trials=max(8, in_flight))
    study = optuna.create_study(direction="minimize", sampler=sampler, study_name="aerial_phri_tune")
    if defaults:
        study.enqueue_trial({k: float(defaults[k]) for k in space if k in defaults})
    dists = {k: optuna.distributions.FloatDistribution(p.low, p.high, log=p.log) for k, p in space.items()}

    own = client is None
    c = client if client is not None else _sweep.connect(scheduler, workers)
    reference = None
    rows = []
    bar = _sweep._progress(progress, _sweep.Study(trials=n_trials), 0, desc="tune", unit="candidate")
    try:
        with ThreadPoolExecutor(max_workers=in_flight) as pool:
            number = 0
            while number < n_trials:
                # Trial 0 (the reference) alone, then batches of in_flight.
                k = 1 if (number == 0 and defaults) else min(in_flight, n_trials - number)
                trials = [study.ask(dists) for _ in range(k)]
                studies = [_candidate(base, space, t.params) for t in trials]
                dirs = [os.path.join(out_dir, "candidate_%04d" % t.number) for t in trials]
                frames = list(pool.map(lambda sd: _sweep.run(sd[0], sd[1], client=c, progress=False, plot=False,
                                                             check=False), zip(studies, dirs)))
                for t, df, d in zip(trials, frames, dirs):
                    value, cons, fig = objective(df, t.params, reference=reference)
                    if reference is None and defaults:
                        reference = (fig["estimate_error_rel"], max(fig["recovery_time_s"], 1e-3))
                        value, cons, fig = objective(df, t.params, reference=reference)
                    t.set_user_attr("constraints", cons)
                    for name, x in fig.items():
                        t.set_user_attr(name, x)
                    study.tell(t, value)
                    row = {"candidate": t.number, "value": value, "feasible": all(x <= 0 for x in cons)}
                    row.update(t.params)
                    row.update(fig)
                    rows.append(row)
                    bar.update(1)
                number += k
    finally:
        bar.close()
        if own:
            _sweep._close(c)
    table = pd.DataFrame(rows)
    table.to_csv(os.path.join(out_dir, "tuning.csv"), index=False, lineterminator="\n")
    with open(os.path.join(out_dir, "best.json"), "w") as f:
        json.dump(best_feasible(table), f, indent=1)
    if plot:
        plot_tuning(table, list(space), os.path.join(out_dir, "tuning.png"))
    return study


def best_feasible(table: pd.DataFrame) -> Dict[str, Any]:
    """The feasible candidate with the lowest value (all candidates if none is feasible)."""
    t = table[table["feasible"]] if table["feasible"].any() else table
    row = t.sort_values(["value", "candidate"]).iloc[0]
    return {k: (v.item() if isinstance(v, np.generic) else v) for k, v in row.items()}


def plot_tuning(table: pd.DataFrame, params: Sequence[str], path: str, title: str = "") -> str:
    """Objective per candidate (feasible ones filled), each tuned setting against the objective,
    and the two figures the objective weighs (estimate error vs recovery time)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(params) + 2
    fig, ax = plt.subplots(1, n, figsize=(4.2 * n, 4))
    feas = table["feasible"].astype(bool)
    best = best_feasible(table)
    v = table["value"].replace([np.inf], np.nan)
    ax[0].scatter(table["candidate"][feas], v[feas], s=14, label="feasible")
    ax[0].scatter(table["candidate"][~feas], v[~feas], s=14, facecolors="none", edgecolors="tab:red",
                  label="infeasible")
    ax[0].plot(table["candidate"], v.where(feas).cummin(), "k-", lw=1, label="best so far")
    ax[0].set(xlabel="candidate (Optuna trial)", ylabel="objective (shipped gains: 2)")
    ax[0].legend(fontsize=8)
    for a, p in zip(ax[1:], params):
        a.scatter(table[p][feas], v[feas], s=14)
        a.scatter(table[p][~feas], v[~feas], s=14, facecolors="none", edgecolors="tab:red")
        a.axvline(best[p], color="k", lw=1, ls="--")
        a.set(xlabel=p, ylabel="objective")
    a = ax[-1]
    a.scatter(100 * table["estimate_error_rel"][feas], table["recovery_time_s"][feas], s=14)
    a.scatter(100 * table["estimate_error_rel"][~feas], table["recovery_time_s"][~feas], s=14, facecolors="none",
              edgecolors="tab:red")
    a.scatter([100 * best["estimate_error_rel"]], [best["recovery_time_s"]], marker="*", s=150, color="k",
              label="best (candidate %d)" % best["candidate"])
    if len(table):
        r0 = table.iloc[0]
        a.scatter([100 * r0["estimate_error_rel"]], [r0["recovery_time_s"]], marker="s", s=60, color="tab:orange",
                  label="shipped (candidate 0)")
    a.set(xlabel="median estimate error (% of |F|)", ylabel="median recovery time (s)")
    a.legend(fontsize=8)
    for x in ax:
        x.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def example_base(pushes: int = 40, seed: int = 7, task_size: int = 10) -> _sweep.Study:
    """The worked example's pushes: hovering, tare at 4 s (the sweep's), a horizontal push of 0.5-3 N
    held 5 s from 5-5.5 s (after the tare's 1 s window), 14.5 s of sim (4 s after the latest release)."""
    return _sweep.Study(trials=pushes, seed=seed, task_size=task_size, options={"duration": 14.5},
                        ranges={"force": (0.5, 3.0), "direction": "horizontal", "push_start": (5.0, 5.5),
                                "push_duration": (5.0, 5.0)})


def main(argv=None) -> int:
    """The worked example of docs/sweeps.md: python3 -m aerial_phri.tune --out DIR [...]."""
    import argparse

    ap = argparse.ArgumentParser(description="Tune the tilted hexarotor's admittance stiffness and damping "
                                             "ratio and its observer gain on push sweeps (docs/sweeps.md).")
    ap.add_argument("--out", required=True, help="directory (resumable: rerun to continue)")
    ap.add_argument("--candidates", type=int, default=48)
    ap.add_argument("--in-flight", type=int, default=4)
    ap.add_argument("--pushes", type=int, default=40, help="push trials per candidate")
    ap.add_argument("--seed", type=int, default=7, help="push seed (the same pushes for every candidate)")
    ap.add_argument("--sampler-seed", type=int, default=1)
    ap.add_argument("--task-size", type=int, default=10)
    ap.add_argument("--scheduler", default=None)
    ap.add_argument("--workers", type=int, default=None)
    a = ap.parse_args(argv)
    base = example_base(a.pushes, a.seed, a.task_size)
    try:
        tune(base, HEXAROTOR_SPACE, a.out, n_trials=a.candidates, in_flight=a.in_flight, seed=a.sampler_seed,
             scheduler=a.scheduler, workers=a.workers)
    except _sweep.SweepError as e:
        print("aerial_phri.tune: %s" % e, file=sys.stderr)
        return 1
    print(json.dumps(best_feasible(pd.read_csv(os.path.join(a.out, "tuning.csv"))), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
