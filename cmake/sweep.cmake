# Push studies and gain tuning on Dask (docs/sweeps.md): the CLI (no .py suffix, so
# `rosrun aerial_phri sweep`; not in the scripts/*.py glob). Its modules (python/aerial_phri/sweep.py,
# tune.py) are installed with the Python package; its tests are test/python/test_sweep*.py and
# test_tune*.py, run by the Python API's pytest ctest.
catkin_install_python(PROGRAMS scripts/sweep DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
