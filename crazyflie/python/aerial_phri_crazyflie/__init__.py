"""aerial_phri's Crazyflie side: the crazyflie_bridge node (on Bitcraze's cflib) and a fake
Crazyflie (CRTP over UDP, the project's simulator behind it) for tests. docs/crazyflie_bridge.md."""

import warnings as _warnings


def quiet_rospy_deprecations():
    """Debian's rospy calls Condition.notifyAll() (deprecated in Python 3.10) on every /clock tick;
    the warning would fill the log (10^4 lines per test run) and cost CPU. cflib's __init__ sets
    DeprecationWarnings to 'always' (in front of every filter), so call this again after importing
    cflib."""
    _warnings.filterwarnings('ignore', category=DeprecationWarning, module=r'rospy(\..*)?$')
    _warnings.filterwarnings('ignore', message=r".*'warn' method is deprecated.*", category=DeprecationWarning)


quiet_rospy_deprecations()
