"""Where the package's urdf/ and config/ are (ScenarioOptions.pkg_dir's default)."""
import os

_HERE = os.path.dirname(os.path.abspath(__file__))


def _candidates():
    env = os.environ.get("AERIAL_PHRI_PKG_DIR")
    if env:
        yield env
    # install space: <prefix>/lib/python3/dist-packages/aerial_phri -> <prefix>/share/aerial_phri
    yield os.path.normpath(os.path.join(_HERE, "..", "..", "..", "..", "share", "aerial_phri"))
    # source tree (the devel space executes python/aerial_phri/ in place): the repository root
    yield os.path.normpath(os.path.join(_HERE, "..", ".."))
    try:
        from ._core import SOURCE_DIR
        yield SOURCE_DIR
    except ImportError:
        pass


def package_dir():
    """The first of $AERIAL_PHRI_PKG_DIR, the install space's share/aerial_phri, the source tree
    that holds both ``urdf/`` and ``config/``; raises FileNotFoundError naming what was tried."""
    tried = []
    for d in _candidates():
        if os.path.isdir(os.path.join(d, "urdf")) and os.path.isdir(os.path.join(d, "config")):
            return d
        tried.append(d)
    raise FileNotFoundError("aerial_phri: no package directory with urdf/ and config/ (tried %s; set "
                            "AERIAL_PHRI_PKG_DIR)" % ", ".join(tried))
