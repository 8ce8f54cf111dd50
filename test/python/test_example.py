"""docs/python.md's walk-through runs as written (scripts/python_push_example.py), with the numbers the
page quotes (measured: ratio displacement / (F/K) 0.797, 0.766, 0.830 for K = 30, 20, 60 N/m)."""
import importlib.util
import os

import pytest

from conftest import SOURCE_DIR


def load_example():
    path = os.path.join(SOURCE_DIR, "scripts", "python_push_example.py")
    spec = importlib.util.spec_from_file_location("python_push_example", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_push_walk_through(tmp_path):
    ex = load_example()
    out = tmp_path / "push.png"
    try:
        import matplotlib  # noqa: F401
        args = ["--out", str(out)]
    except ImportError:
        args = []
    rows = ex.main(args)
    by_k = {k: (disp, f_over_k, res) for k, res, disp, f_over_k in rows}
    assert sorted(by_k) == [20.0, 30.0, 60.0]
    for k, (disp, f_over_k, res) in by_k.items():
        ratio = disp / f_over_k
        # The spring is the only thing that sets the size: the ratio is the same within a few per cent for
        # every K (the observer's 1 s lag leaves ~20 % after a 3 s push; measured 0.77-0.83, margin 0.07).
        assert 0.70 < ratio < 0.90, "K %.0f: displacement / (F/K) = %.3f" % (k, ratio)
        assert res.tared.any()
    # softer spring, larger displacement
    assert by_k[20.0][0] > by_k[30.0][0] > by_k[60.0][0]
    if args:
        assert out.stat().st_size > 10000
