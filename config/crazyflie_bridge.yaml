# crazyflie_bridge parameters (private, ~), for a Crazyflie 2.x with the stock firmware.
# docs/crazyflie_bridge.md explains each choice. Units SI (angles rad) unless the name says
# otherwise; an invalid value stops the node with the parameter's full name in the message.

uri: radio://0/80/2M/E7E7E7E7E7   # radio://<dongle>/<channel>/<rate>/<address> | udp://host:port (SITL, fake)
command_level: attitude      # attitude: commander RPYT setpoints (stock firmware)
                             # motor: motorPowerSet.* parameters, BENCH ONLY (props off: no watchdog)
arm_on_connect: false        # true: arm (supervisor) as soon as the log blocks run; else call ~arm
rotor_count: 4
motor_map: [0, 1, 2, 3]      # motor of URDF rotor i is M(map[i] + 1); urdf/crazyflie_x.urdf rotors
                             # 0..3 are front-right, back-right, back-left, front-left = M1..M4

thrust_curve:                # motor PWM (0..65535) <-> rotor speed / thrust (thrust_curve.py)
  omega_max: 2500.0          # rad/s at PWM 65535 (urdf/crazyflie_x.urdf limit); measure it
  model_factor: 1.0          # k: thrust fraction f(u) = (1 - k) u + k u^2, u = PWM / 65535
  max_thrust: 0.575          # N, all four rotors at PWM 65535: 4 kf omega_max^2 (kf 2.3e-8)

attitude:
  yaw_gain: 2.0              # 1/s: the firmware takes a yaw *rate*: rate = ff + yaw_gain * yaw error
  max_tilt: 0.5              # rad: roll / pitch setpoints saturate here (named warning)
  max_yaw_rate: 3.0          # rad/s: yaw-rate setpoint saturation
  max_body_rate: 20.0        # rad/s: a larger commanded body rate rejects the command
  max_pwm: 60000             # thrust setpoint cap (crtp_commander_rpyt.c MAX_THRUST: 60000)

log:
  period_ms: 10              # every log block at 100 Hz, the protocol's maximum (periods count 10 ms)
  pair_window_ms: 5          # the three blocks of one cycle lie within this window (board time)

limits:                      # Crazyflie values beyond these are dropped (counted as rx_rejected)
  max_position: 100.0        # m
  max_velocity: 20.0         # m/s
  max_body_rate: 35.0        # rad/s (the gyro saturates at 2000 deg/s = 34.9 rad/s)
  max_acceleration: 156.0    # m/s^2 (the accelerometer's 16 g)

link_timeout: 0.3            # s (wall) without log data: link lost, commands stop
keepalive_period: 0.1        # s (wall): repeat the last setpoint if the controller is slower than this
command_timeout: 0.3         # s (wall): no keep-alive for a controller silent this long (< 0.5 s,
                             # the firmware's level-out watchdog, so its watchdog does act)
command_max_age: 0.1         # s (wall): a command must answer a state published this recently
command_source: ""           # publisher node name whose commands are forwarded ("" = any)
reconnect_period: 1.0        # s between connection attempts
stamps: synced               # synced: log time -> ROS time (BoardClock) | board: as is | arrival
clock:
  resync_threshold: 0.1      # s
world_frame: world
# body_frame: <ns>/base_link (default, from the node's namespace)
publish_tf: false            # not available: Debian 12 has no Python tf2_msgs (docs)
