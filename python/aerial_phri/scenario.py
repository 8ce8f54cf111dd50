"""One lockstep scenario from Python: ``Scenario(**options).run()`` is ``aerial_phri_batch run``
(batch::loadScenario + batch::runScenario: the same core classes and ODE world), every state as
numpy arrays. Same options and seed -> the same numbers, bit for bit (test/python/test_scenario.py)."""
import numpy as np

from . import _core
from ._paths import package_dir


def scenario_defaults():
    """ScenarioOptions' fields and defaults (those of ``aerial_phri_batch run``:
    launch/push_interaction.launch's scenario), pkg_dir filled with package_dir()."""
    d = dict(_core.scenario_option_defaults())
    d["pkg_dir"] = package_dir()
    return d


class ScenarioResult:
    """Every state t_0 ... t_N of one run (N = duration / period), one row per state.

    Units SI, rad; W world (ENU), B body (FLU at the CoM); quaternions (w, x, y, z) body -> world.

    time (s), t_ns (int64 ns): the state's stamp.
    odom_*: the odometry as published (sensor noise included): odom_position_W (m),
        odom_quaternion_W_B, odom_velocity_B (m/s, body), odom_rate_B (rad/s, body),
        odom_specific_force_B (m/s^2, the accelerometer).
    true_*: the true state: true_position_W, true_quaternion_W_B, true_velocity_W (m/s, world),
        true_rate_B, true_rotor_speeds (rad/s, by rotor index).
    reference_*: what the controller flies (the admittance's output, else the nominal):
        reference_position_W, reference_velocity_W, reference_acceleration_W,
        reference_quaternion_W_B, reference_rate_W (rad/s, world).
    nominal_*: reference/nominal (the timeline): nominal_position_W, nominal_velocity_W,
        nominal_quaternion_W_B.
    estimate_B (N; N m, 6 columns force then torque, on the vehicle at the CoM): wrench/estimate;
        estimate_untared_B: before the tare's bias is removed.
    true_wrench_B: wrench/true, the mean external wrench over the last period; push_B: the push
        acting in the last physics step.
    rotor_command (rad/s, by rotor index): motor_speed/command answering the state.
    armed, saturated (the allocator clipped the demand), tared (a tare completed): bool flags.
    """

    def __init__(self, arrays):
        self._names = sorted(arrays)
        for k, v in arrays.items():
            setattr(self, k, v)
        for k, v in arrays.items():
            if isinstance(v, np.ndarray):
                v.setflags(write=False)

    @property
    def names(self):
        """The array names (attributes)."""
        return list(self._names)

    def __len__(self):
        return len(self.t_ns)

    def __repr__(self):
        return "ScenarioResult(%d states, %.3f s)" % (len(self), self.time[-1] if len(self) else 0.0)

    def to_dict(self):
        return {k: getattr(self, k) for k in self._names}

    def deviation_W(self):
        """true_position_W - nominal_position_W (m, world): how far the vehicle yielded."""
        return self.true_position_W - self.nominal_position_W

    def window(self, t0, t1):
        """A boolean mask of the states with t0 <= time < t1 (s)."""
        return (self.time >= t0) & (self.time < t1)


class Scenario:
    """A scenario of the lockstep stack, loaded (files read and validated) at construction.

    Scenario(**options, pushes=None): options are ScenarioOptions' fields (scenario_defaults():
    vehicle, law, observer, admittance, compliant, model_scale, noise, noise_seed, duration,
    start_hovering, hover_height, tare_at, overrides={"admittance/stiffness": [..6..]}, ...).
    pushes: a list of dicts {t (s), duration (s), force (N), torque (N m), point (m, body),
    frame ('world' | 'base_link')}, as the entries of config/pushes_*.yaml, added to the
    scenario's own (set pushes_file='none' for only these).

    An unknown option raises TypeError (as any Python call), a wrong type ParameterTypeError
    (a TypeError and a ValueError), a bad value or a file the loader refuses ValueError; each
    message names the parameter.
    """

    def __init__(self, pushes=None, **options):
        known = _core.scenario_option_defaults()
        for k in options:
            if k not in known:
                raise TypeError("Scenario() got an unexpected keyword argument '%s' (options: %s)"
                                % (k, ", ".join(list(known) + ["pushes"])))
        opts = dict(options)
        if not opts.get("pkg_dir"):
            opts["pkg_dir"] = package_dir()
        self._impl = _core.Scenario(opts, pushes)

    @property
    def options(self):
        """The ScenarioOptions this scenario was loaded with (every field)."""
        return dict(self._impl.options)

    @property
    def period_s(self):
        """Control period (s) between states."""
        return self._impl.period_s

    @property
    def admittance_stiffness(self):
        """The admittance's K (x, y, z in N/m; roll, pitch, yaw in N m/rad) after overrides."""
        return np.array(self._impl.admittance_stiffness)

    def run(self):
        """Runs the scenario (GIL released) and returns a ScenarioResult."""
        return ScenarioResult(dict(self._impl.run()))
