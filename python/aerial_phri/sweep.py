"""Push studies on Dask: many sampled push trials of the batch runner, one row per trial.

A *study* is the scenario (``options``: the batch runner's ScenarioOptions field names, plus
``overrides`` {"<node>/<key>": value} over the nodes' YAML), the push ranges (``ranges``: the
TrialRanges fields, src/tools/batch/push_trial.h), settings sampled per trial (``sample``:
{"<node>/<key>": Uniform(...) | Choice(...)}), a number of trials and a study seed. Trial i
draws its push, model scale and noise from seed + i (as ``aerial_phri_batch sweep --sweep-seed
seed`` run i does) and its sampled settings from numpy's SeedSequence([seed, i]): a row depends
on the study and its index only, never on the workers, their number or their order.

Trials are grouped into tasks of ``task_size`` trials (the task is Dask's unit of work: what it
costs, scheduling, transfer, a chunk written, is shared by its trials of 25-50 ms each).
Each finished task lands, through the client, as one CSV chunk in the study directory
(``chunks/task_NNNNNN.csv``, written to a temporary file and renamed: a chunk is whole or
absent, and writing it twice writes the same bytes). A rerun of the same study in the same
directory skips the tasks whose chunk is there; a worker killed mid-study loses only tasks whose
result the client has not received, and Dask runs those again elsewhere. At the end the chunks
are joined into ``trials.csv`` (sorted by trial, floats at full precision) after checking every
trial is there exactly once, and ``summary.png`` is drawn.

    from aerial_phri import sweep
    st = sweep.Study(trials=1000, seed=1, ranges={"force": (0.5, 3.0)},
                     sample={"admittance/stiffness": sweep.Uniform(10, 60, template=["x", "x", "x", 2, 2, 2])})
    df = sweep.run(st, "output/study1")                       # LocalCluster on this machine's cores
    df = sweep.run(st, "output/study1", scheduler="tcp://host:8786")   # a running Dask scheduler

docs/sweeps.md has the commands, the cluster set-ups and the figures.
"""
from __future__ import annotations

import glob
import hashlib
import json
import math
import os
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

from collections.abc import Mapping

import numpy as np
import pandas as pd

from . import _core
from ._paths import package_dir

__all__ = ["run_trials", "trial_columns", "sweep_defaults", "trial_range_defaults", "Study", "Uniform", "Choice",
           "SweepError", "run", "run_task", "trial_settings", "plot_summary",
           "COLUMNS", "connect"]

#: The columns ``aerial_phri_batch sweep`` writes (writeTrialCsv, src/tools/batch/push_trial.cpp), in
#: its order; a study's rows have these, then one column per sampled setting.
COLUMNS = ["run", "seed", "compliant", "model_scale", "force_N", "dir_x", "dir_y", "dir_z", "point_x_m",
           "point_y_m", "point_z_m", "push_start_s", "push_duration_s", "peak_deviation_m", "displacement_m",
           "f_over_k_m", "displacement_over_f_over_k", "recovery_time_s", "estimate_error_N", "estimate_error_rel",
           "saturation_time_s", "tared", "sim_time_s"]

_FORMAT = 1  # study.json layout version

#: Longest wait for a scheduler given by address (s): an unreachable one fails in this time.
CONNECT_TIMEOUT_S = 10.0


class SweepError(ValueError):
    """A study that cannot run as given (the message names the parameter or the address)."""


# ------------------------------------------------------------------------------------------------
# Trials: the batch runner's runTrial for a set of run indices (the Python API; the study
# machinery below calls run_trials once per task and set of sampled settings)


def trial_columns():
    """The columns of ``aerial_phri_batch sweep --out FILE.csv``, in order: the keys of every
    dict run_trials returns."""
    return list(_core.trial_columns())


def sweep_defaults():
    """The ScenarioOptions run_trials starts from (the sweep CLI's: hovering, no scenario pushes,
    12 s, tare at 4 s); pkg_dir filled with package_dir()."""
    d = dict(_core.sweep_option_defaults())
    d["pkg_dir"] = package_dir()
    return d


def trial_range_defaults():
    """TrialRanges' fields and defaults: force (N), direction, point_radius (m), push_start (s),
    push_duration (s), model_scale, seed."""
    return dict(_core.trial_range_defaults())


def run_trials(options, ranges, runs, *, threads=1):
    """Runs the sampled push trials ``runs`` (indices; run i draws everything from ranges['seed'] + i)
    on the scenario loaded once from ``options``, and returns one dict per run, in the order of
    ``runs``, keyed exactly by trial_columns() with full-precision values (run, seed: int;
    compliant, tared: bool; the rest float, NaN where the CSV prints nan).

    options: ScenarioOptions fields (see sweep_defaults(); ``overrides`` a dict "<node>/<key>" ->
    str | number | bool | list of numbers). ranges: TrialRanges fields (see trial_range_defaults();
    a range is (min, max) or one number). The result of a run does not depend on which other runs,
    or how many threads, share the call. The GIL is released while the trials run.

    Raises ValueError naming the key for an unknown key, a wrong type (ParameterTypeError, also a
    TypeError), an empty or inverted range, or a file or setting the scenario loader refuses.
    """
    if not isinstance(options, Mapping):
        raise _core.ParameterTypeError("options must be a dict, got %s" % type(options).__name__)
    if not isinstance(ranges, Mapping):
        raise _core.ParameterTypeError("ranges must be a dict, got %s" % type(ranges).__name__)
    if isinstance(runs, (str, bytes)) or not isinstance(runs, (Sequence, range)) and not hasattr(runs, "__iter__"):
        raise _core.ParameterTypeError("runs must be a sequence of run indices, got %s" % type(runs).__name__)
    opts = dict(options)
    if not opts.get("pkg_dir"):
        opts["pkg_dir"] = package_dir()
    if not isinstance(threads, int) or isinstance(threads, bool):
        raise _core.ParameterTypeError("threads must be an int, got %s" % type(threads).__name__)
    return _core.run_trials(opts, dict(ranges), list(runs), threads)


# ------------------------------------------------------------------------------------------------
# Sampled settings


@dataclass(frozen=True)
class Uniform:
    """A setting drawn uniformly in [low, high] per trial (log: uniformly in log space, low > 0).

    template: the value handed to the node when the setting is a list, with "x" where the sample
    goes, e.g. ["x", "x", "x", 2, 2, 2] for the admittance's translational stiffness (N/m)."""

    low: float
    high: float
    log: bool = False
    template: Optional[Sequence[Any]] = None

    def to_json(self):
        return {"uniform": [self.low, self.high], "log": self.log,
                "template": list(self.template) if self.template is not None else None}


@dataclass(frozen=True)
class Choice:
    """A setting drawn per trial from a list of values (each a number, text or list), equally likely."""

    values: Sequence[Any]
    template: Optional[Sequence[Any]] = None

    def to_json(self):
        return {"choice": list(self.values), "template": list(self.template) if self.template is not None else None}


def _spec_from_json(d):
    if isinstance(d, (Uniform, Choice)):
        return d
    if "uniform" in d:
        lo, hi = d["uniform"]
        return Uniform(lo, hi, bool(d.get("log", False)), d.get("template"))
    if "choice" in d:
        return Choice(list(d["choice"]), d.get("template"))
    raise SweepError("sampled setting spec %r: expected {'uniform': [low, high]} or {'choice': [...]}" % (d,))


def _fill(template, x):
    if template is None:
        return x
    return [x if t == "x" else t for t in template]


def _check_spec(key, spec):
    if not isinstance(key, str) or key.count("/") < 1 or key.startswith("/") or key.endswith("/"):
        raise SweepError("sample: %r must be '<node>/<key>' (node: controller, observer, admittance), "
                         "e.g. 'admittance/stiffness'" % (key,))
    if isinstance(spec, Uniform):
        lo, hi = spec.low, spec.high
        if not (isinstance(lo, (int, float)) and isinstance(hi, (int, float))) or not (
                math.isfinite(lo) and math.isfinite(hi)):
            raise SweepError("sample %s: low and high must be finite numbers, got %r, %r" % (key, lo, hi))
        if lo > hi:
            raise SweepError("sample %s: empty range [%g, %g] (low > high)" % (key, lo, hi))
        if spec.log and lo <= 0:
            raise SweepError("sample %s: a log range needs low > 0, got %g" % (key, lo))
    elif isinstance(spec, Choice):
        if len(spec.values) == 0:
            raise SweepError("sample %s: empty list of choices" % key)
    else:
        raise SweepError("sample %s: expected sweep.Uniform or sweep.Choice, got %r" % (key, spec))
    if spec.template is not None and sum(1 for t in spec.template if t == "x") == 0:
        raise SweepError("sample %s: template %r has no 'x' for the sample" % (key, list(spec.template)))


def trial_settings(seed: int, index: int, sample: Dict[str, Union[Uniform, Choice]]):
    """Trial `index`'s sampled settings: ({key: value for the node}, {key: sample for its column}).

    Drawn from numpy's SeedSequence([seed, index]) in key order, so a trial's settings depend
    on the study seed and its index only."""
    if not sample:
        return {}, {}
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))
    values, columns = {}, {}
    for key in sorted(sample):
        spec = sample[key]
        u = rng.random()  # one draw per key whatever its kind, so adding a choice does not move the others
        if isinstance(spec, Uniform):
            if spec.log:
                x = float(math.exp(math.log(spec.low) + u * (math.log(spec.high) - math.log(spec.low))))
            else:
                x = float(spec.low + u * (spec.high - spec.low))
            columns[key] = x
        else:
            x = spec.values[min(int(u * len(spec.values)), len(spec.values) - 1)]
            columns[key] = x if isinstance(x, (int, float, str)) else json.dumps(x)
        values[key] = _fill(spec.template, x)
    return values, columns


# ------------------------------------------------------------------------------------------------
# The study


@dataclass
class Study:
    """What a sweep runs: trials 0 .. trials-1 of one scenario with sampled pushes and settings.

    options: ScenarioOptions fields (vehicle, law, observer, admittance, compliant, duration, ...;
        sweep_defaults() under them) and `overrides` {"<node>/<key>": value} fixed for every trial;
    ranges: TrialRanges fields (force=(min, max) N, direction "sphere"|"horizontal", point_radius m,
        push_start, push_duration s, model_scale), the batch runner's defaults for the others;
    sample: {"<node>/<key>": Uniform | Choice} drawn per trial (see trial_settings);
    seed: trial i uses push and noise seed seed + i (aerial_phri_batch's --sweep-seed);
    task_size: trials per Dask task."""

    trials: int
    seed: int = 1
    options: Dict[str, Any] = field(default_factory=dict)
    ranges: Dict[str, Any] = field(default_factory=dict)
    sample: Dict[str, Union[Uniform, Choice]] = field(default_factory=dict)
    task_size: int = 25

    def __post_init__(self):
        self.sample = {k: _spec_from_json(v) for k, v in dict(self.sample).items()}
        self.options = dict(self.options)
        self.ranges = {k: (tuple(v) if isinstance(v, list) else v) for k, v in dict(self.ranges).items()}
        self.validate()

    # -- checks that need no scenario (the scenario's own: check_scenario)
    def validate(self):
        if not isinstance(self.trials, int) or isinstance(self.trials, bool) or self.trials < 1:
            raise SweepError("trials must be a whole number >= 1, got %r" % (self.trials,))
        if not isinstance(self.task_size, int) or isinstance(self.task_size, bool) or self.task_size < 1:
            raise SweepError("task_size must be a whole number >= 1, got %r" % (self.task_size,))
        if not isinstance(self.seed, int) or isinstance(self.seed, bool) or not 0 <= self.seed < 2 ** 53 - self.trials:
            raise SweepError("seed must be a whole number in [0, 2^53 - trials), got %r" % (self.seed,))
        defaults = trial_range_defaults()  # TrialRanges' fields (push_trial.h); `seed` is the study's own
        known = [k for k in defaults if k != "seed"]
        for k, v in self.ranges.items():
            if k == "seed":
                raise SweepError("ranges: 'seed' is the study's (Study.seed): trial i uses seed + i")
            if k not in known:
                raise SweepError("ranges: unknown parameter %r (known: %s)" % (k, ", ".join(known)))
            if isinstance(defaults[k], (tuple, list)):
                lo, hi = _interval(k, v)
                if lo > hi:
                    raise SweepError("ranges %s: empty range (%g, %g) (min > max)" % (k, lo, hi))
        for k in ("overrides",):
            ov = self.options.get(k, {})
            if not isinstance(ov, dict):
                raise SweepError("options overrides must be a dict {'<node>/<key>': value}, got %r" % (ov,))
        for k in ("noise_seed",):
            if k in self.options:
                raise SweepError("options: %r is per trial (Study.seed + trial index)" % k)
        fixed = set(self.options.get("overrides", {}))
        for k, spec in self.sample.items():
            _check_spec(k, spec)
            if k in fixed:
                raise SweepError("sample %s is also a fixed override in options: give it once" % k)

    @property
    def tasks(self) -> int:
        return (self.trials + self.task_size - 1) // self.task_size

    def task_trials(self, task: int) -> range:
        return range(task * self.task_size, min(self.trials, (task + 1) * self.task_size))

    def scenario_options(self) -> Dict[str, Any]:
        o = sweep_defaults()  # aerial_phri_batch sweep's (hovering, tare at 4 s, 12 s) and pkg_dir here
        o.update(self.options)
        o["overrides"] = dict(self.options.get("overrides", {}))
        return o

    def trial_ranges(self) -> Dict[str, Any]:
        r = {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.ranges.items()}
        r["seed"] = int(self.seed)
        return r

    def to_json(self) -> Dict[str, Any]:
        return {"format": _FORMAT, "trials": self.trials, "seed": self.seed, "task_size": self.task_size,
                "options": _jsonable(self.options), "ranges": _jsonable(self.ranges),
                "sample": {k: v.to_json() for k, v in sorted(self.sample.items())}}

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "Study":
        return cls(trials=d["trials"], seed=d["seed"], options=d.get("options", {}), ranges=d.get("ranges", {}),
                   sample=d.get("sample", {}), task_size=d["task_size"])

    def key(self) -> str:
        """A short hash of what determines the rows (names the Dask tasks)."""
        return hashlib.sha1(json.dumps(self.to_json(), sort_keys=True).encode()).hexdigest()[:12]


def _interval(key, v):
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v), float(v)
    try:
        lo, hi = v
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        raise SweepError("ranges %s: expected (min, max) or a number, got %r" % (key, v)) from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise SweepError("ranges %s: min and max must be finite, got %r" % (key, v))
    return lo, hi


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in sorted(x.items())}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    return x


# ------------------------------------------------------------------------------------------------
# One task (runs on a worker; pure: the same study and task give the same rows)


def run_task(study: Union[Study, Dict[str, Any]], task: int) -> List[Dict[str, Any]]:
    """The rows of task `task` of `study` (a Study or its to_json()), in trial order.

    Trials sharing a set of sampled settings share one scenario load (aerial_phri.run_trials reads
    the files once per call); trials with continuous samples each load their own."""
    st = study if isinstance(study, Study) else Study.from_json(study)
    options = st.scenario_options()
    ranges = st.trial_ranges()
    groups: Dict[str, List[int]] = {}
    settings: Dict[int, Any] = {}
    for i in st.task_trials(task):
        values, columns = trial_settings(st.seed, i, st.sample)
        settings[i] = (values, columns)
        groups.setdefault(json.dumps(values, sort_keys=True), []).append(i)
    rows: Dict[int, Dict[str, Any]] = {}
    for gkey, runs in groups.items():
        o = dict(options)
        o["overrides"] = dict(options["overrides"])
        o["overrides"].update(settings[runs[0]][0])
        for i, row in zip(runs, run_trials(o, ranges, runs)):
            if int(row["run"]) != i:
                raise RuntimeError("aerial_phri.run_trials returned run %s for run %d" % (row["run"], i))
            row = dict(row)
            row.update(settings[i][1])
            rows[i] = row
    return [rows[i] for i in st.task_trials(task)]


def check_scenario(study: Study) -> None:
    """Loads the study's scenario here (no trial), so a bad option or setting fails before anything
    is sent to a cluster, naming it (the loader's message): once with trial 0's sampled settings,
    then with each end of every sampled range and each value of every list of choices."""
    base, _ = trial_settings(study.seed, 0, study.sample)
    variants = [base]
    for key in sorted(study.sample):
        spec = study.sample[key]
        xs = [spec.low, spec.high] if isinstance(spec, Uniform) else list(spec.values)
        for x in xs:
            v = dict(base)
            v[key] = _fill(spec.template, x)
            if v not in variants:
                variants.append(v)
    ranges = study.trial_ranges()
    for v in variants:
        o = study.scenario_options()
        o["overrides"].update(v)
        try:
            run_trials(o, ranges, [])
        except (ValueError, KeyError, TypeError, RuntimeError) as e:
            what = ", ".join("%s=%s" % (k, json.dumps(v[k])) for k in sorted(study.sample))
            raise SweepError("study: %s%s" % (e, " (with %s)" % what if what else "")) from e


# ------------------------------------------------------------------------------------------------
# The study directory


def _chunk_path(out_dir, task):
    return os.path.join(out_dir, "chunks", "task_%06d.csv" % task)


def _write_atomic(path, write):
    d = os.path.dirname(path)
    fd, tmp = tempfile.mkstemp(prefix=".tmp_", suffix=os.path.basename(path), dir=d)
    try:
        with os.fdopen(fd, "w") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _frame(rows: List[Dict[str, Any]], sampled: Sequence[str]) -> pd.DataFrame:
    cols = COLUMNS + [k for k in sorted(sampled) if k not in COLUMNS]
    df = pd.DataFrame.from_records(rows)
    missing = [c for c in cols if c not in df.columns]
    if missing and len(df):
        raise RuntimeError("aerial_phri.run_trials rows lack the columns %s" % missing)
    return df.reindex(columns=cols)


def _write_csv(df: pd.DataFrame, f):
    # float_format None: pandas writes repr(), the shortest text that reads back to the same double
    df.to_csv(f, index=False, lineterminator="\n")


def _read_csv(path) -> pd.DataFrame:
    return pd.read_csv(path, float_precision="round_trip")


def _prepare_dir(study: Study, out_dir: str) -> None:
    os.makedirs(os.path.join(out_dir, "chunks"), exist_ok=True)
    spec_path = os.path.join(out_dir, "study.json")
    want = study.to_json()
    if os.path.exists(spec_path):
        with open(spec_path) as f:
            have = json.load(f)
        if have != json.loads(json.dumps(want)):
            diff = sorted(k for k in set(have) | set(want) if have.get(k) != json.loads(json.dumps(want)).get(k))
            raise SweepError("%s holds a different study (differs in: %s); use another directory" %
                             (out_dir, ", ".join(diff)))
    else:
        _write_atomic(spec_path, lambda f: json.dump(want, f, indent=1, sort_keys=True))


def _done_tasks(study: Study, out_dir: str) -> Dict[int, pd.DataFrame]:
    """The tasks whose chunk is on disk and holds exactly its trials (others run again)."""
    done = {}
    for path in sorted(glob.glob(os.path.join(out_dir, "chunks", "task_*.csv"))):
        try:
            task = int(os.path.basename(path)[5:-4])
        except ValueError:
            continue
        if not 0 <= task < study.tasks:
            continue
        df = _read_csv(path)
        if list(df["run"]) == list(study.task_trials(task)):
            done[task] = df
        else:
            print("aerial_phri.sweep: %s does not hold trials %s: running that task again" %
                  (path, study.task_trials(task)), file=sys.stderr)
    return done


def _store(study: Study, out_dir: str, task: int, rows: List[Dict[str, Any]]) -> pd.DataFrame:
    df = _frame(rows, study.sample)
    if list(df["run"]) != list(study.task_trials(task)):
        raise RuntimeError("task %d returned trials %s, expected %s" % (task, list(df["run"]), study.task_trials(task)))
    _write_atomic(_chunk_path(out_dir, task), lambda f: _write_csv(df, f))
    return df


def _finish(study: Study, out_dir: str, plot: bool) -> pd.DataFrame:
    parts = [_read_csv(_chunk_path(out_dir, t)) for t in range(study.tasks)]
    df = pd.concat(parts, ignore_index=True).sort_values("run", kind="stable").reset_index(drop=True)
    runs = df["run"].to_numpy()
    dup = df["run"][df["run"].duplicated()].unique()
    if len(dup):
        raise RuntimeError("study %s: trials %s appear more than once" % (out_dir, list(dup[:10])))
    if len(runs) != study.trials or not np.array_equal(runs, np.arange(study.trials)):
        missing = sorted(set(range(study.trials)) - set(runs.tolist()))
        raise RuntimeError("study %s: %d of %d trials missing (%s ...)" % (out_dir, len(missing), study.trials,
                                                                        missing[:10]))
    _write_atomic(os.path.join(out_dir, "trials.csv"), lambda f: _write_csv(df, f))
    df = _read_csv(os.path.join(out_dir, "trials.csv"))
    if plot:
        plot_summary(df, os.path.join(out_dir, "summary.png"), title="%s: %d trials" % (out_dir, len(df)))
    return df


# ------------------------------------------------------------------------------------------------
# Clusters


#: Dask settings for the embedded LocalCluster (and recommended for `dask worker`, docs/sweeps.md):
#: the worker's statistical profiler (a stack sample every 10 ms) and the 20 ms event-loop health
#: tick cost CPU time in proportion to wall time, about 6 % of a core per worker when idle on this
#: machine; a sweep task is one long C++ call that gains nothing from either.
QUIET_DASK = {"distributed.worker.profile.enabled": False, "distributed.admin.tick.interval": "200ms",
              "distributed.admin.system-monitor.interval": "2s", "distributed.worker.memory.monitor-interval": "1s"}


def connect(scheduler: Optional[str] = None, workers: Optional[int] = None, timeout: float = CONNECT_TIMEOUT_S):
    """A dask.distributed Client: to `scheduler` (an address, e.g. tcp://host:8786) or to a new
    LocalCluster of `workers` processes with one thread each (default: this machine's cores).
    An unreachable scheduler fails within `timeout` s, naming it."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            with dask.config.set({"distributed.comm.timeouts.connect": "%gs" % timeout}):
                return Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError) as e:
            raise SweepError("scheduler %s unreachable within %g s: %s" % (scheduler, timeout, e)) from None
    _pin_package_for_children()
    n = workers or os.cpu_count() or 1
    with dask.config.set(QUIET_DASK):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=40)
    client = Client(cluster)
    client._aerial_phri_cluster = cluster  # closed with the client (run() owns both)
    return client


def _pin_package_for_children():
    """LocalCluster's workers are spawned with this process's sys.path. In a catkin devel space,
    importing aerial_phri put the source python/ first on it (catkin's generated __init__), where a
    fresh process finds the package without its compiled _core: put the directory this process
    imported aerial_phri from first, so the workers import the same package."""
    import aerial_phri

    parent = os.path.dirname(os.path.dirname(os.path.abspath(aerial_phri.__file__)))
    if not sys.path or sys.path[0] != parent:
        sys.path.insert(0, parent)


def _close(client):
    cluster = getattr(client, "_aerial_phri_cluster", None)
    client.close()
    if cluster is not None:
        cluster.close()


def run(study: Study, out_dir: str, scheduler: Optional[str] = None, workers: Optional[int] = None,
        client=None, progress: bool = True, plot: bool = True, check: bool = True,
        on_task: Optional[Callable[[int, int], None]] = None) -> pd.DataFrame:
    """Runs (or continues) `study` in `out_dir` and returns its rows (the DataFrame of trials.csv).

    Where: `client` (a dask.distributed Client you hold), else `scheduler` (an address), else a
    LocalCluster of `workers` processes (default: the cores); workers=0 runs every task here, in
    this process, without Dask (the reference the distributed runs are compared with).
    on_task(done, total): called after each task lands (tests use it to kill a worker)."""
    if not isinstance(study, Study):
        raise SweepError("run: expected a sweep.Study, got %r" % (study,))
    if check:
        check_scenario(study)
    _prepare_dir(study, out_dir)
    done = _done_tasks(study, out_dir)
    todo = [t for t in range(study.tasks) if t not in done]
    inline = workers == 0 and client is None and not scheduler
    c, own = client, False
    if todo and not inline and c is None:
        c, own = connect(scheduler, workers), True  # an unreachable scheduler fails here, before the bar
    bar = _progress(progress, study, sum(len(study.task_trials(t)) for t in done))
    spec = study.to_json()
    landed = len(done)
    try:
        if todo and inline:
            for t in todo:
                try:
                    rows = run_task(spec, t)
                except (ValueError, KeyError, TypeError, RuntimeError) as e:
                    r = study.task_trials(t)
                    raise SweepError("task %d (trials %d-%d) failed: %s: %s" %
                                     (t, r.start, r.stop - 1, type(e).__name__, e)) from e
                _store(study, out_dir, t, rows)
                landed += 1
                bar.update(len(study.task_trials(t)))
                if on_task:
                    on_task(landed, study.tasks)
        elif todo:
            for t in _submit(c, study, spec, todo, out_dir):
                landed += 1
                bar.update(len(study.task_trials(t)))
                if on_task:
                    on_task(landed, study.tasks)
    finally:
        bar.close()
        if own:
            _close(c)
    return _finish(study, out_dir, plot)


def _submit(client, study: Study, spec, todo: List[int], out_dir: str):
    """Keeps a window of tasks in flight on `client` (4 per worker thread, at least 8, so a study
    of millions of trials does not hold millions of futures) and stores each result as it lands;
    yields the task index. A task that raises stops the study, naming the task's trials."""
    from distributed import as_completed

    prefix = "aerial_phri-sweep-%s" % study.key()
    pending = list(reversed(todo))
    in_flight = {}
    queue = as_completed()

    def window():
        try:
            return max(8, 4 * sum(client.nthreads().values()))
        except Exception:  # noqa: BLE001 (no answer now: keep the window as it is)
            return max(8, len(in_flight))

    def top_up(limit):
        while pending and len(in_flight) < limit:
            t = pending.pop()
            # The key names the study and the task: a task Dask runs again after a worker died is
            # the same task, and its result reaches this client once.
            f = client.submit(run_task, spec, t, key="%s-%06d" % (prefix, t), pure=False)
            in_flight[f.key] = (t, f)
            queue.add(f)

    limit = window()
    top_up(limit)
    n = 0
    try:
        for fut in queue:
            t, _ = in_flight.pop(fut.key)
            try:
                rows = fut.result()
            except Exception as e:
                r = study.task_trials(t)
                raise SweepError("task %d (trials %d-%d) failed: %s: %s" %
                                 (t, r.start, r.stop - 1, type(e).__name__, e)) from e
            fut.release()
            _store(study, out_dir, t, rows)
            n += 1
            if n % 16 == 0:
                limit = window()
            top_up(limit)
            yield t
    finally:
        if in_flight:
            client.cancel([f for _, f in in_flight.values()])


def _progress(enabled: bool, study: Study, initial: int, desc: str = "sweep", unit: str = "trial"):
    if enabled:
        try:
            from tqdm import tqdm
            return tqdm(total=study.trials, initial=initial, unit=unit, desc=desc, smoothing=0.05,
                        file=sys.stderr, dynamic_ncols=True)
        except ImportError:  # tqdm is optional for the module (the CLI and the docs install it)
            pass

    class _Quiet:
        def update(self, n):
            pass

        def close(self):
            pass

    return _Quiet()


# ------------------------------------------------------------------------------------------------
# Summary plot


def plot_summary(df: pd.DataFrame, path: str, title: str = "", color_by: Optional[str] = None) -> str:
    """Four panels (matplotlib Agg): peak deviation vs |F|, steady displacement vs F/K (the line is
    the admittance's spring), recovery time vs |F| (trials not back within 1 cm by the end at the
    horizon line), estimate error relative to |F|. Points coloured by `color_by` (default: the
    first sampled setting, if any)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if color_by is None:
        extra = [c for c in df.columns if c not in COLUMNS and pd.api.types.is_numeric_dtype(df[c])]
        color_by = extra[0] if extra else None
    c = df[color_by] if color_by else None
    kw = dict(s=7, alpha=0.6, c=c, cmap="viridis") if c is not None else dict(s=7, alpha=0.6, color="tab:blue")
    fig, ax = plt.subplots(2, 2, figsize=(11, 8), constrained_layout=True)
    sc = ax[0, 0].scatter(df["force_N"], 1e3 * df["peak_deviation_m"], **kw)
    ax[0, 0].set(xlabel="push force |F| (N)", ylabel="peak deviation from the nominal reference (mm)")
    ax[0, 1].scatter(1e3 * df["f_over_k_m"], 1e3 * df["displacement_m"], **kw)
    lim = float(np.nanmax(1e3 * df["f_over_k_m"])) if len(df) and np.isfinite(np.nanmax(df["f_over_k_m"])) else 1.0
    ax[0, 1].plot([0, lim], [0, lim], "k--", lw=1, label="e = F/K (the spring)")
    ax[0, 1].set(xlabel="F/K along the push (mm)", ylabel="steady displacement along the push (mm)")
    ax[0, 1].legend(fontsize=8)
    horizon = df["sim_time_s"] - df["push_start_s"] - df["push_duration_s"]
    rec = df["recovery_time_s"].where(np.isfinite(df["recovery_time_s"]), horizon)
    ax[1, 0].scatter(df["force_N"], rec, **kw)
    ax[1, 0].set(xlabel="push force |F| (N)", ylabel="recovery to within 1 cm after release (s)",
                 title="%d of %d not back by the end (drawn at the horizon)" %
                       (int(df["recovery_time_s"].isna().sum()), len(df)))
    err = 100 * df["estimate_error_rel"].dropna()
    ax[1, 1].hist(err, bins=40, color="tab:blue", alpha=0.7)
    ax[1, 1].set(xlabel="estimate error over the push, RMS (% of |F|)", ylabel="trials")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    if c is not None:
        fig.colorbar(sc, ax=ax.ravel().tolist(), shrink=0.6, label=color_by)
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
