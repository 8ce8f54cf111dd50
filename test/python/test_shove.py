"""A person shoves the hovering hexarotor with its own weight: it must brake at its envelope and
come back, armed, not be cut out of the air.

Found by hand (interaction.launch, real time): a 30 N push for 1 s (the vehicle weighs 28.7 N;
the simulator's limit is 86 N) carried it 0.5 m in 0.34 s, where the hand's contact stroke ended
the push at about 3 m/s. The controller braked at its lateral limit with the allocation clipped,
and the loss-of-control monitor's saturation trigger cut the rotors 1 s into the clipping: upright,
at 0.99 m, braking, and it fell. The trigger now counts clipping only while the vehicle does not
converge (include/aerial_phri/control/loss_of_control_monitor.h); the same scenario in lockstep,
before and after, is this test.
"""
import numpy as np

import aerial_phri

PERIOD = 0.002  # s, the control period


def longest_run(flags):
    best = cur = 0
    for f in flags:
        cur = cur + 1 if f else 0
        best = max(best, cur)
    return best


def test_a_shove_of_its_own_weight_is_braked_and_flown_back():
    sc = aerial_phri.Scenario(start_hovering=True, duration=14.0, pushes_file="none",
                              pushes=[{"t": 8.0, "duration": 1.0, "force": [30.0, 0.0, 0.0]}])
    res = sc.run()
    t, p = res.time, res.true_position_W
    clipped = longest_run(res.saturated.astype(bool)) * PERIOD
    after = t >= 8.0
    print("30 N shove at 8 s: the push acted %.3f s; allocation clipped for %.3f s without a break "
          "(the saturation trigger's time is 1.0 s: before the fix it cut the rotors here and the "
          "vehicle fell to z = 0.03 m); carried to x = %.3f m; lowest z %.4f m; at 14 s (%.4f, %.4f, "
          "%.4f) m; armed throughout: %s"
          % (PERIOD * np.count_nonzero(np.abs(res.push_B[:, 0]) > 0), clipped, p[:, 0].max(),
             p[after, 2].min(), *p[-1], bool(res.armed[t > 0.1].all())))
    # The case is the one found: clipped for longer than the trigger's 1 s (measured 1.236 s).
    assert clipped > 1.1
    # Never cut, never low: measured lowest z 0.985 m, farthest x 2.200 m, back to 0.6 mm.
    assert res.armed[t > 0.1].all()
    assert p[after, 2].min() > 0.95
    assert 2.0 < p[:, 0].max() < 2.4
    assert np.linalg.norm(p[-1] - np.array([0.0, 0.0, 1.0])) < 0.01
