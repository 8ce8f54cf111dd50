"""Shared fixtures of the Python API tests (pytest; ctest `python_api`, cmake/python.cmake)."""
import os
import shutil
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.normpath(os.path.join(HERE, "..", ".."))


def _batch_bin():
    env = os.environ.get("AERIAL_PHRI_BATCH_BIN")
    if env:
        return env
    for rel in ("build/aerial_phri/devel/lib/aerial_phri/aerial_phri_batch",
                "install/aerial_phri/lib/aerial_phri/aerial_phri_batch"):
        p = os.path.join(SOURCE_DIR, rel)
        if os.path.exists(p):
            return p
    return shutil.which("aerial_phri_batch")


@pytest.fixture(scope="session")
def batch_bin():
    """Runs `aerial_phri_batch ARGS...`, returns its stdout; fails the test on a non-zero exit."""
    path = _batch_bin()
    if not path or not os.path.exists(path):
        pytest.fail("aerial_phri_batch not found (build first, or set AERIAL_PHRI_BATCH_BIN)")

    def run(*args):
        p = subprocess.run([path] + [str(a) for a in args], capture_output=True, text=True)
        assert p.returncode == 0, "aerial_phri_batch %s failed: %s" % (" ".join(map(str, args)), p.stderr)
        return p.stdout
    return run


@pytest.fixture(scope="session")
def pkg_dir():
    import aerial_phri
    return aerial_phri.package_dir()
