"""aerial_phri.Scenario(...).run(): the batch runner's run from Python, bit-identical to
`aerial_phri_batch run --trace FILE` (docs/batch.md: the trace's columns)."""
import numpy as np
import pytest

import aerial_phri

# The trace's columns (batch_main.cpp runOnce) -> the ScenarioResult arrays they print.
TRACE = [("p", "odom_position_W", 3), ("q", "odom_quaternion_W_B", 4), ("v", "odom_velocity_B", 3),
         ("w", "odom_rate_B", 3), ("true_p", "true_position_W", 3), ("ref_p", "reference_position_W", 3),
         ("est_f", "estimate_B", 3)]


def read_trace(path):
    rows = [line.split(",") for line in open(path) if line[0].isdigit()]
    t_ns = np.array([int(r[0]) for r in rows], dtype=np.int64)
    values = np.array([[float(x) for x in r[1:]] for r in rows])  # 17 digits: each double exactly
    return t_ns, values


def python_columns(res):
    return np.hstack([getattr(res, name)[:, :k] for _, name, k in TRACE])


def assert_bit_identical(res, trace_path):
    t_ns, values = read_trace(trace_path)
    assert len(res) == len(t_ns)
    assert np.array_equal(res.t_ns, t_ns)
    ours = python_columns(res)
    diff = np.abs(ours - values)
    print("Scenario.run() vs aerial_phri_batch trace: %d states, max |difference| %.3g (bound 0: bit-identical)"
          % (len(t_ns), diff.max()))
    assert np.array_equal(ours, values), "first difference at state %d" % np.argwhere(diff > 0)[0][0]


def test_main_scenario_equals_the_batch_run(batch_bin, pkg_dir, tmp_path):
    """The main job's scenario (push_interaction.launch: take-off, tare, three pushes; 42 s)."""
    trace = tmp_path / "trace.csv"
    batch_bin("run", "--pkg", pkg_dir, "--seed", 3, "--trace", trace)
    res = aerial_phri.Scenario(noise_seed=3).run()
    assert_bit_identical(res, trace)
    assert res.time[-1] == pytest.approx(42.0)
    assert res.armed.any() and res.tared.any()
    # and the runs are not all the same: another seed differs
    other = aerial_phri.Scenario(noise_seed=4, duration=5.0).run()
    assert not np.array_equal(other.odom_position_W, res.odom_position_W[:len(other)])


def test_hover_push_with_overrides_equals_the_batch_run(batch_bin, pkg_dir, tmp_path):
    pushes = tmp_path / "pushes.yaml"
    pushes.write_text("pushes:\n  - {t: 2.5, duration: 2.0, force: [1.5, 0.0, 0.0], frame: world}\n")
    trace = tmp_path / "trace.csv"
    batch_bin("run", "--pkg", pkg_dir, "--hover", "true", "--duration", 6, "--tare-at", 0.5, "--pushes", pushes,
              "--law", "feedback_linearization", "--observer", "acceleration",
              "--set", "admittance/stiffness=[20,20,20,2,2,2]", "--trace", trace)
    common = dict(start_hovering=True, duration=6.0, tare_at=0.5, law="feedback_linearization",
                  observer="acceleration", overrides={"admittance/stiffness": [20, 20, 20, 2, 2, 2]})
    from_file = aerial_phri.Scenario(pushes_file=str(pushes), **common).run()
    assert_bit_identical(from_file, trace)
    # the same push given as a list is the same run
    from_list = aerial_phri.Scenario(pushes_file="none", **common,
                                     pushes=[{"t": 2.5, "duration": 2.0, "force": [1.5, 0, 0]}]).run()
    assert_bit_identical(from_list, trace)
    assert np.abs(from_list.push_B[:, 0]).max() == pytest.approx(1.5)


def test_result_arrays_have_their_shapes():
    sc = aerial_phri.Scenario(start_hovering=True, duration=1.0, pushes_file="none")
    res = sc.run()
    n = len(res)
    assert n == 501  # t_0 ... t_N, N = 1 s / 2 ms
    assert res.time.shape == (n,) and res.t_ns.dtype == np.int64
    for name, k in [("odom_position_W", 3), ("odom_quaternion_W_B", 4), ("true_velocity_W", 3),
                    ("reference_quaternion_W_B", 4), ("estimate_B", 6), ("true_wrench_B", 6),
                    ("rotor_command", 6), ("true_rotor_speeds", 6)]:
        assert getattr(res, name).shape == (n, k), name
    assert res.armed.dtype == bool and res.armed.all(), "start_hovering: armed from t_0"
    # hovering at 1 m: the truth stays there (no push), within 1 cm
    assert np.abs(res.true_position_W - [0, 0, 1]).max() < 0.01
    assert np.allclose(np.linalg.norm(res.true_quaternion_W_B, axis=1), 1.0)


@pytest.mark.parametrize("kwargs, exc, message", [
    (dict(duraton=5.0), TypeError, "duraton"),
    (dict(duration="5"), TypeError, "duration"),
    (dict(duration=-1.0), ValueError, "duration"),
    (dict(noise_seed=-2), ValueError, "noise_seed"),
    (dict(noise=1), TypeError, "noise"),
    (dict(vehicle="no_such_vehicle"), ValueError, "no_such_vehicle"),
    (dict(law="pid"), ValueError, "pid"),
    (dict(observer="kalman"), ValueError, "observer"),
    (dict(model_scale=0.1), ValueError, "model_scale"),
    (dict(overrides={"admittance/stifness": 20}), ValueError, "admittance/stifness"),
    (dict(overrides={"admittance/stiffness": [1, 2]}), ValueError, "stiffness"),
    (dict(overrides={"admittance/stiffness": [1, 2, float("nan"), 1, 1, 1]}), ValueError, "stiffness"),
    (dict(pushes=[{"t": 1.0, "forse": [1, 0, 0]}]), ValueError, "forse"),
    (dict(pushes=[{"t": 1.0, "force": [1, 0]}]), ValueError, "pushes[0]['force']"),
    (dict(pushes=[{"duration": 1.0}]), ValueError, "'t'"),
    (dict(pushes=[{"t": 1.0, "force": [500, 0, 0]}]), ValueError, "pushes[0]"),
    (dict(pushes={"t": 1.0}), TypeError, "pushes"),
])
def test_bad_arguments_raise_naming_the_parameter(kwargs, exc, message):
    with pytest.raises(exc) as e:
        aerial_phri.Scenario(**kwargs)
    assert message in str(e.value)
    print("refused (%s): %s" % (type(e.value).__name__, e.value))
