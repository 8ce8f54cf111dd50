"""Sweeps of push trials from Python: the batch runner's ``aerial_phri_batch sweep`` one run at a
time, so a scheduler (a thread pool, Dask) can spread the runs (docs/python.md)."""
from collections.abc import Mapping, Sequence

from . import _core
from ._paths import package_dir


def trial_columns():
    """The columns of ``aerial_phri_batch sweep --out FILE.csv``, in order: the keys of every
    dict run_trials returns."""
    return list(_core.trial_columns())


def sweep_defaults():
    """The ScenarioOptions run_trials starts from (the sweep CLI's: hovering, no scenario pushes,
    10 s, tare at 2.5 s); pkg_dir filled with package_dir()."""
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
