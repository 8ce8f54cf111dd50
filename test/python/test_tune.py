"""aerial_phri.tune: an Optuna study whose objective is a push sweep, on the embedded LocalCluster.

Three candidates (the shipped gains first, then two from the sampler) of four short push trials
each, two in flight: the table has the shipped gains as candidate 0 scoring 2 (its own
reference), the same seed on another number of workers gives the same table, a rerun in the same
directory computes nothing again, and a bad search-space key is named before any trial runs."""
import os

import pandas as pd
import pytest

from aerial_phri import sweep, tune

BASE = dict(trials=4, seed=5, task_size=2, options={"duration": 9.5},
            ranges={"push_start": (5.1, 5.5), "push_duration": (1.5, 1.5), "force": (1.5, 2.5),
                    "direction": "horizontal"})


def test_tuning_is_deterministic_resumable_and_scores_the_shipped_gains_first(tmp_path):
    base = sweep.Study(**BASE)
    st = tune.tune(base, tune.HEXAROTOR_SPACE, str(tmp_path / "a"), n_trials=3, in_flight=2, workers=2,
                   progress=False)
    table = pd.read_csv(tmp_path / "a" / "tuning.csv")
    print(table.to_string())
    assert list(table["candidate"]) == [0, 1, 2]
    for k, v in tune.HEXAROTOR_DEFAULTS.items():
        assert table.loc[0, k] == v
    assert table.loc[0, "value"] == pytest.approx(2.0, abs=1e-12)
    assert len(st.trials) == 3
    # each candidate's sweep is a study on disk (four trials, its gains as fixed overrides)
    for c in range(3):
        d = pd.read_csv(tmp_path / "a" / ("candidate_%04d" % c) / "trials.csv")
        assert list(d["run"]) == [0, 1, 2, 3]
    assert (tmp_path / "a" / "tuning.png").stat().st_size > 10000

    # one worker instead of two: the same candidates, the same figures
    tune.tune(base, tune.HEXAROTOR_SPACE, str(tmp_path / "b"), n_trials=3, in_flight=2, workers=1, progress=False)
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "b" / "tuning.csv"), table, check_exact=True)

    # a rerun finds every candidate's sweep on disk: no chunk is written again
    chunks = [os.path.join(r, f) for r, _, fs in os.walk(tmp_path / "a") for f in fs if f.startswith("task_")]
    mtimes = {p: os.stat(p).st_mtime_ns for p in chunks}
    tune.tune(base, tune.HEXAROTOR_SPACE, str(tmp_path / "a"), n_trials=3, in_flight=2, workers=1, progress=False)
    assert {p: os.stat(p).st_mtime_ns for p in chunks} == mtimes
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "a" / "tuning.csv"), table, check_exact=True)


def test_bad_search_space_is_named(tmp_path):
    base = sweep.Study(**BASE)
    with pytest.raises(sweep.SweepError, match="admittance/stifness"):
        tune.tune(base, {"admittance/stifness": tune.Param(10, 50)}, str(tmp_path / "x"), n_trials=2, workers=1)
    with pytest.raises(sweep.SweepError, match="sample admittance/stiffness: empty range"):
        tune.tune(base, {"admittance/stiffness": tune.Param(50, 10)}, str(tmp_path / "y"), n_trials=2, workers=1)


def test_overshoot_of_the_damping_ratio():
    # mass-spring-damper step response: 16.3 % at zeta 0.5, none from zeta 1
    assert tune.overshoot(0.5) == pytest.approx(0.1630, abs=1e-4)
    assert tune.overshoot(1.0) == 0.0 and tune.overshoot(1.5) == 0.0


def test_an_end_of_the_space_a_node_refuses_is_named_before_any_trial(tmp_path):
    # an observer gain of 0.3 rad/s: the tare's 6.5 s hold is shorter than 5 time constants
    space = {"observer/momentum/gain": tune.Param(0.3, 2.0, template=["x", "x", "x", 5, 5, 5])}
    with pytest.raises(sweep.SweepError, match=r"tare/hold_time.*observer/momentum/gain=0.3"):
        tune.tune(sweep.Study(**BASE), space, str(tmp_path / "z"), n_trials=2, workers=1)
    assert not (tmp_path / "z" / "candidate_0000").exists()
