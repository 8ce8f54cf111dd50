"""aerial_phri.sweep without a cluster: bad input fails fast naming it, a study resumes where it
stopped without running a finished task again, a trial's sampled settings depend on the study seed
and its index only. (test_sweep_dask.py runs studies on real Dask processes.)"""
import os
import socket
import time

import pandas as pd
import pytest

from aerial_phri import sweep

# Short trials (hover, tare called at 2.5 s, a push of 1 s from 3.6-4 s, 7 s of sim).
SHORT = dict(options={"duration": 8.5}, ranges={"push_start": (5.1, 5.5), "push_duration": (1.0, 1.0)})


def test_unknown_range_parameter_is_named():
    with pytest.raises(sweep.SweepError, match="forse"):
        sweep.Study(trials=4, ranges={"forse": (1, 2)})


def test_empty_ranges_are_named():
    with pytest.raises(sweep.SweepError, match=r"ranges force: empty range"):
        sweep.Study(trials=4, ranges={"force": (3.0, 1.0)})
    with pytest.raises(sweep.SweepError, match=r"sample admittance/stiffness: empty range"):
        sweep.Study(trials=4, sample={"admittance/stiffness": sweep.Uniform(60, 10)})
    with pytest.raises(sweep.SweepError, match=r"sample observer/momentum/gain: empty list of choices"):
        sweep.Study(trials=4, sample={"observer/momentum/gain": sweep.Choice([])})
    with pytest.raises(sweep.SweepError, match="trials must be"):
        sweep.Study(trials=0)


def test_unknown_scenario_option_and_setting_are_named_before_any_trial(tmp_path):
    # the scenario is loaded once in the caller (run_trials with no run) before anything is sent
    with pytest.raises(sweep.SweepError, match="vehicel"):
        sweep.run(sweep.Study(trials=4, options={"vehicel": "hexarotor_tilted"}), str(tmp_path / "a"), workers=0)
    with pytest.raises(sweep.SweepError, match="admittance/stifness"):
        sweep.run(sweep.Study(trials=4, sample={"admittance/stifness": sweep.Uniform(10, 60)}), str(tmp_path / "b"),
                  workers=0)
    with pytest.raises(sweep.SweepError, match="observer/momentum/gian"):
        sweep.run(sweep.Study(trials=4, options={"overrides": {"observer/momentum/gian": 1.0}}), str(tmp_path / "c"),
                  workers=0)
    # every choice and both ends of every range are loaded once before any trial: a bad one is named
    with pytest.raises(sweep.SweepError, match=r"damping_ratio.*needs 6 values.*\(with admittance/damping_ratio=0.7\)"):
        sweep.run(sweep.Study(trials=4, sample={"admittance/damping_ratio": sweep.Choice([[1, 1, 1, 1, 1, 1], 0.7])}),
                  str(tmp_path / "d"), workers=0)
    for d in "abcd":
        assert not (tmp_path / d / "chunks").exists(), "nothing written for a refused study"


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_unreachable_scheduler_is_named_within_the_timeout(tmp_path):
    import distributed  # noqa: F401  (its import is not the connect time printed below)
    addr = "tcp://127.0.0.1:%d" % _free_port()  # nothing listens there
    t0 = time.monotonic()
    with pytest.raises(sweep.SweepError, match="scheduler %s unreachable within 2 s" % addr):
        sweep.connect(addr, timeout=2.0)
    waited = time.monotonic() - t0
    print("unreachable scheduler refused after %.1f s (timeout 2 s)" % waited)
    with pytest.raises(sweep.SweepError, match="unreachable"):
        sweep.run(sweep.Study(trials=2, **SHORT), str(tmp_path / "u"), scheduler=addr, check=False)


def test_trial_settings_depend_on_seed_and_index_only():
    sample = {"admittance/stiffness": sweep.Uniform(10, 60, template=["x", "x", "x", 2, 2, 2]),
              "observer/momentum/gain": sweep.Uniform(0.3, 6, log=True),
              "admittance/damping_ratio": sweep.Choice([0.7, 1.0, 1.4])}
    forward = [sweep.trial_settings(5, i, sample) for i in range(50)]
    backward = [sweep.trial_settings(5, i, sample) for i in reversed(range(50))][::-1]
    assert forward == backward
    v, cols = forward[3]
    assert v["admittance/stiffness"][3:] == [2, 2, 2] and 10 <= cols["admittance/stiffness"] <= 60
    assert 0.3 <= cols["observer/momentum/gain"] <= 6
    assert {c["admittance/damping_ratio"] for _, c in forward} == {0.7, 1.0, 1.4}
    assert sweep.trial_settings(6, 3, sample) != forward[3]


class Stop(Exception):
    pass


def test_rerun_continues_and_never_runs_a_task_twice(tmp_path):
    study = sweep.Study(trials=12, seed=3, task_size=3, **SHORT)
    ref = sweep.run(study, str(tmp_path / "ref"), workers=0, progress=False, plot=False)

    landed = []

    def stop_after_two(done, total):
        landed.append(done)
        if done == 2:
            raise Stop()

    with pytest.raises(Stop):
        sweep.run(study, str(tmp_path / "r"), workers=0, progress=False, plot=False, on_task=stop_after_two)
    assert sorted(os.listdir(tmp_path / "r" / "chunks")) == ["task_000000.csv", "task_000001.csv"]
    mtimes = {f: os.stat(tmp_path / "r" / "chunks" / f).st_mtime_ns for f in os.listdir(tmp_path / "r" / "chunks")}
    calls = []
    df = sweep.run(study, str(tmp_path / "r"), workers=0, progress=False, plot=False,
                   on_task=lambda d, t: calls.append(d))
    assert calls == [3, 4], "the rerun ran only the two missing tasks"
    for f, m in mtimes.items():
        assert os.stat(tmp_path / "r" / "chunks" / f).st_mtime_ns == m, "%s was rewritten" % f
    pd.testing.assert_frame_equal(df, ref, check_exact=True)
    with open(tmp_path / "r" / "trials.csv") as a, open(tmp_path / "ref" / "trials.csv") as b:
        assert a.read() == b.read()
    # a finished study reruns nothing
    again = []
    sweep.run(study, str(tmp_path / "r"), workers=0, progress=False, plot=False, on_task=lambda d, t: again.append(d))
    assert again == []


def test_another_study_in_the_same_directory_is_refused(tmp_path):
    sweep.run(sweep.Study(trials=2, seed=1, **SHORT), str(tmp_path / "s"), workers=0, progress=False, plot=False)
    with pytest.raises(sweep.SweepError, match=r"holds a different study \(differs in: seed\)"):
        sweep.run(sweep.Study(trials=2, seed=2, **SHORT), str(tmp_path / "s"), workers=0, progress=False, plot=False)


def test_rows_are_the_batch_runner_columns_and_a_sampled_setting_acts(tmp_path):
    # the stiffness sampled per trial: the steady displacement follows F/K with each trial's own K
    study = sweep.Study(trials=6, seed=4, task_size=6, options={"duration": 10.5},
                        ranges={"push_start": (5.1, 5.1), "push_duration": (3.0, 3.0), "force": (2.0, 2.0),
                                "direction": "horizontal"},
                        sample={"admittance/stiffness": sweep.Uniform(15, 60, template=["x", "x", "x", 2, 2, 2])})
    df = sweep.run(study, str(tmp_path / "k"), workers=0, progress=False)
    assert list(df.columns) == sweep.COLUMNS + ["admittance/stiffness"]
    k = df["admittance/stiffness"]
    assert k.nunique() == 6
    # f_over_k = F^T K^-1 F / |F| = |F| / k for a horizontal push and equal x, y stiffness
    assert ((df["f_over_k_m"] - 2.0 / k).abs() < 1e-12).all()
    tared = df[df["tared"].astype(bool)]
    assert len(tared) >= 4
    ratio = tared["displacement_over_f_over_k"]
    print("displacement / (F/K) with K sampled in 15-60 N/m:", ratio.round(3).tolist())
    # yields like its own spring (the observer's lag leaves a few tens of % after a 3 s push)
    assert ratio.between(0.5, 1.1).all()
    assert (tmp_path / "k" / "summary.png").stat().st_size > 10000


def test_columns_are_the_batch_runners():
    # sweep.COLUMNS (the plot's and the docs' names) is the C++ writeTrialCsv header, not a copy that drifts
    assert sweep.COLUMNS == sweep.trial_columns()
