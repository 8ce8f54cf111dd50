"""The external-wrench estimators of the C++ core (estimation/): MomentumObserver (Ruggiero et al.,
ICRA 2014), AccelerationEstimator (the haptic-interface paper) and WrenchObserver (either, plus the
bias tare, as the observer node runs it). Each: construct from a VehicleModel and its gains, then
step(dt, attitude=, v_B=, omega_B=, rotor_speeds=, specific_force_B=, p_W=) -> (force_B; torque_B)."""
from ._core import AccelerationEstimator, MomentumObserver, WrenchEstimator, WrenchObserver  # noqa: F401
