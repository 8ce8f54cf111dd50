# mavlink_bridge for bridge_attitude_quadrotor.test: the Crazyflie-class quadrotor at the attitude
# level with the scalar thrust (no thrust_body), for the board emulator in lockstep.
# max_thrust = 4 kf omega_max^2 = 4 * 2.3e-8 * 2500^2 = 0.575 N (urdf/crazyflie_plus.urdf).
transport: udp
command_level: attitude
rotor_count: 4
thrust_curve: {omega_max: 2500.0, model_factor: 1.0, max_thrust: 0.575}
attitude: {use_thrust_body: false, max_body_rate: 20.0}
stamps: board
command_max_age: 1.0
streams: {request: false}  # the emulator streams at the simulator's rate and answers no COMMAND_LONG
