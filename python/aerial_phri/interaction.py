"""The admittance shaper of the C++ core (interaction/admittance.h): Admittance(stiffness=..., ...)
.set_nominal(p_W) then .step(dt, force_B=...) -> the shaped position (m, world)."""
from ._core import Admittance  # noqa: F401
