"""The refusal types of the Python API (src/python/python_errors.h)."""
from ._core import ParameterTypeError  # noqa: F401  (a TypeError and a ValueError)
