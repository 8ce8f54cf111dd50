# crazyflie_bridge for crazyflie_closed_loop.test: config/crazyflie_bridge.yaml's keys, set for the
# fake Crazyflie with the simulator behind it (board time = sim time) in lockstep.
command_level: attitude
arm_on_connect: true
stamps: board            # board time = sim time
link_timeout: 2.0        # s wall: a lockstep round trip can take long on a loaded machine
command_max_age: 2.0     # likewise
keepalive_period: 0.4    # in lockstep every state is answered; a keep-alive would only duplicate
command_timeout: 0.45
# The stock attitude loop (pid_attitude.roll_kp = pitch_kp = 6 1/s) is slower than the attitude
# loop the controller's gains assume: through it the 0.5 m steps overshoot 20 % (settle 3.2-3.8 s).
# A Crazyflie is tuned through its parameters; these make the on-board attitude loop as fast as the
# controller's (docs/crazyflie_bridge.md, "Tuning"):
board_params:
  pid_attitude.roll_kp: 10.0
  pid_attitude.pitch_kp: 10.0
