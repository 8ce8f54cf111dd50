# mavlink_bridge for bridge_closed_loop.test: config/mavlink_bridge.yaml's keys, set for the board
# emulator (the simulator behind MAVLink, on the ROS clock) in lockstep.
transport: udp
command_level: motor
rotor_count: 6
motor_map: [1, 0, 3, 2, 5, 4]
thrust_curve: {omega_max: 754.0, model_factor: 0.6}
stamps: board            # board time = sim time
command_max_age: 1.0     # a lockstep round trip may take longer than 0.1 s wall on a loaded machine
streams: {request: false}  # the emulator streams at the simulator's rate and answers no COMMAND_LONG
