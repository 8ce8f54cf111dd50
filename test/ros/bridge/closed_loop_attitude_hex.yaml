# mavlink_bridge for bridge_attitude_hexarotor.test: config/mavlink_bridge.yaml's keys at the
# attitude level (SET_ATTITUDE_TARGET with thrust_body), for the board emulator in lockstep.
transport: udp
command_level: attitude
rotor_count: 6
motor_map: [1, 0, 3, 2, 5, 4]
thrust_curve: {omega_max: 754.0, model_factor: 0.6, max_thrust: 96.0}
attitude: {use_thrust_body: true, max_body_rate: 20.0}
stamps: board            # board time = sim time
command_max_age: 1.0     # a lockstep round trip may take longer than 0.1 s wall on a loaded machine
streams: {request: false}  # the emulator streams at the simulator's rate and answers no COMMAND_LONG
