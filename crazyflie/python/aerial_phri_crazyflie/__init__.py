"""aerial_phri's Crazyflie side: the crazyflie_bridge node (on Bitcraze's cflib) and a fake
Crazyflie (CRTP over UDP, the project's simulator behind it) for tests. docs/crazyflie_bridge.md."""
