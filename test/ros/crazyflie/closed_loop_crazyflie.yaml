# crazyflie_bridge for crazyflie_closed_loop.test: config/crazyflie_bridge.yaml's keys, set for the
# fake Crazyflie with the simulator behind it (board time = sim time) in lockstep.
command_level: attitude
arm_on_connect: true
stamps: board            # board time = sim time
link_timeout: 2.0        # s wall: a lockstep round trip can take long on a loaded machine
command_max_age: 2.0     # likewise
keepalive_period: 0.4    # in lockstep every state is answered; a keep-alive would only duplicate
command_timeout: 0.45
