# catkin_python_setup() (CMakeLists.txt) reads this: the pure-Python part of the `aerial_phri`
# package lives in python/aerial_phri/ and is merged with the package catkin generates (the
# messages aerial_phri.msg, the dynamic_reconfigure configs aerial_phri.cfg) in the devel and
# install spaces; the compiled part, aerial_phri/_core*.so, is built and installed by
# cmake/python.cmake. Do not run this file by hand (docs/python.md).
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=['aerial_phri'], package_dir={'': 'python'}))
