"""aerial_phri from Python: the vehicle model, allocator, wrench estimators and admittance of the
C++ core, and the batch runner's lockstep scenarios (docs/python.md).

The same package holds the generated ROS messages (``aerial_phri.msg``) and dynamic_reconfigure
configs (``aerial_phri.cfg``); importing those stays cheap: the compiled module ``aerial_phri._core``
and numpy load on first use of a name below (PEP 562 module ``__getattr__``).
"""

__all__ = [
    "run_trials", "trial_columns", "sweep_defaults", "trial_range_defaults",
    "Scenario", "ScenarioResult", "scenario_defaults",
    "VehicleModel", "Allocator", "MomentumObserver", "AccelerationEstimator", "WrenchObserver",
    "Admittance", "ParameterTypeError", "package_dir",
]

# name -> submodule that defines it
_LAZY = {
    "run_trials": "sweep", "trial_columns": "sweep", "sweep_defaults": "sweep",
    "trial_range_defaults": "sweep",
    "Scenario": "scenario", "ScenarioResult": "scenario", "scenario_defaults": "scenario",
    "VehicleModel": "model", "Allocator": "model",
    "MomentumObserver": "estimation", "AccelerationEstimator": "estimation", "WrenchObserver": "estimation",
    "Admittance": "interaction",
    "ParameterTypeError": "_errors", "package_dir": "_paths",
}


def __getattr__(name):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError("module 'aerial_phri' has no attribute %r" % name)
    import importlib
    value = getattr(importlib.import_module("." + module, __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(list(globals().keys()) + __all__)
