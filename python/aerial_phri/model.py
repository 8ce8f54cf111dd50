"""The vehicle model from a URDF and the allocator (C++ core: model/, control/allocator.h).

VehicleModel.from_urdf(path): mass (kg), inertia (kg m^2), rotors, allocation_matrix (6 x n numpy),
controllability(), hover(), hover_wrench_envelope(), envelope_contains(w), max_acceleration(dir),
max_hold_angle(axis), scaled(mass_scale). Allocator(model).allocate(wrench_B) -> rotor speeds (rad/s)
with .saturated, .clipped, .group_fraction. See docs/python.md."""
import os

from ._core import Allocator, VehicleModel  # noqa: F401
from ._paths import package_dir


def urdf_path(vehicle):
    """urdf/<vehicle>.urdf of the package (package_dir())."""
    return os.path.join(package_dir(), "urdf", vehicle + ".urdf")


def load_vehicle(vehicle):
    """VehicleModel of urdf/<vehicle>.urdf ('hexarotor_tilted', 'crazyflie_x', ...)."""
    return VehicleModel.from_urdf(urdf_path(vehicle))
