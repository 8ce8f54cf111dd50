"""aerial_phri.run_trials: the sweep's push trials from Python, equal to `aerial_phri_batch sweep`."""
import csv
import math

import pytest

import aerial_phri

# Short trials (6 s: the tare at 2.5 s completes after its 1 s window, the push of 1-1.5 s from 4 s) so three of them cost ~2 s of CPU.
OPTIONS = {"duration": 8.0}
RANGES = {"force": (0.5, 2.0), "push_start": (5.1, 5.3), "push_duration": (1.0, 1.5), "seed": 7}
CLI = ["--duration", "8", "--force", "0.5:2", "--push-start", "5.1:5.3", "--push-duration", "1:1.5",
       "--sweep-seed", "7"]


@pytest.fixture(scope="module")
def three(pkg_dir):
    return aerial_phri.run_trials(dict(OPTIONS, pkg_dir=pkg_dir), RANGES, [0, 1, 2])


def _decimals(text):
    return len(text.split(".")[1]) if "." in text else 0


def test_equals_the_cli_sweep_to_its_printed_precision(three, batch_bin, pkg_dir, tmp_path):
    out = tmp_path / "sweep.csv"
    batch_bin("sweep", "--pkg", pkg_dir, "--runs", 3, "--threads", 1, "--out", out, *CLI)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 3
    assert list(rows[0].keys()) == aerial_phri.trial_columns()
    worst = 0.0
    for row, res in zip(rows, three):
        assert list(res.keys()) == list(row.keys()), "keys are exactly the CSV columns, in order"
        for key, text in row.items():
            value = res[key]
            if text == "nan":
                assert math.isnan(value), key
                continue
            # The CSV rounds to its printf precision: the full value must round to the same text.
            tol = 0.5 * 10 ** -_decimals(text) * (1 + 1e-9)
            err = abs(float(value) - float(text))
            assert err <= tol, "%s: run_trials %r vs CSV %s" % (key, value, text)
            worst = max(worst, err / tol)
    print("run_trials vs CLI sweep: worst |difference| / half a printed digit = %.3f (bound 1)" % worst)


def test_a_run_does_not_depend_on_the_others(three, pkg_dir):
    alone = aerial_phri.run_trials(dict(OPTIONS, pkg_dir=pkg_dir), RANGES, [2])
    assert repr(alone[0]) == repr(three[2])  # NaN (not recovered by the end) compares unequal
    # any order, on two threads: the same dicts (NaN compares unequal: compare the reprs)
    shuffled = aerial_phri.run_trials(dict(OPTIONS, pkg_dir=pkg_dir), RANGES, [2, 0, 1], threads=2)
    assert repr(shuffled) == repr([three[2], three[0], three[1]])


def test_values_are_full_precision_and_typed(three):
    r = three[1]
    assert r["run"] == 1 and r["seed"] == 8  # seed + run
    assert isinstance(r["run"], int) and isinstance(r["compliant"], bool) and isinstance(r["tared"], bool)
    assert r["tared"], "the observer tared at 4-5 s, before the push"
    assert 0.5 <= r["force_N"] <= 2.0 and 5.1 <= r["push_start_s"] <= 5.3
    assert abs(math.hypot(r["dir_x"], r["dir_y"], r["dir_z"]) - 1.0) < 1e-12
    # A printed CSV value has 4-6 decimals; the dict keeps the double (more digits than that).
    assert r["force_N"] != round(r["force_N"], 6)
    assert r["sim_time_s"] == pytest.approx(OPTIONS["duration"])


@pytest.mark.parametrize("options, ranges, runs, message", [
    ({"duraton": 5.0}, {}, [0], "duraton"),
    ({"duration": "5"}, {}, [0], "duration"),
    ({"compliant": 1}, {}, [0], "compliant"),
    ({"overrides": {"admittance/stifness": 20}}, {}, [0], "admittance/stifness"),
    ({"overrides": "admittance/stiffness=20"}, {}, [0], "overrides"),
    ({}, {"forc": (1, 2)}, [0], "forc"),
    ({}, {"force": (2, 1)}, [0], "force"),
    ({}, {"force": ()}, [0], "force"),
    ({}, {"push_start": "3"}, [0], "push_start"),
    ({}, {"direction": "up"}, [0], "direction"),
    ({}, {"seed": -1}, [0], "seed"),
    ({}, {}, [-1], "runs[0]"),
    ({}, {}, [0, 1.5], "runs[1]"),
])
def test_bad_arguments_raise_value_error_naming_the_key(options, ranges, runs, message):
    with pytest.raises(ValueError) as e:
        aerial_phri.run_trials(options, ranges, runs)
    assert message in str(e.value)
    print("refused: %s" % e.value)


def test_wrong_type_is_also_a_type_error():
    with pytest.raises(TypeError, match="noise_seed"):
        aerial_phri.run_trials({"noise_seed": 1.0}, {}, [0])
