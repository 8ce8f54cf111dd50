# mavlink_bridge parameters (private, ~), for the tilted hexarotor on a PX4 board.
# docs/mavlink_bridge.md explains each choice. Units SI; invalid values stop the node with the
# parameter's full name in the message. The node's built-in defaults equal this file; with
# launch/mavlink_bridge.launch an argument given on the command line (bind_port:=...) wins over the
# config:= file, and the file wins over the defaults.

transport: udp               # udp | serial
udp:
  bind_address: 127.0.0.1    # loopback by default; a board on the network needs its interface address
  bind_port: 14540           # PX4 SITL / companion link: PX4 sends from 14580 to 14540
  remote_address: 127.0.0.1  # the board (dotted IPv4)
  remote_port: 14580         # 0: answer whatever address the first board datagram came from
serial:
  device: /dev/ttyACM0       # character device under /dev (TELEM2 via a USB-UART: /dev/ttyUSB0)
  baud: 921600               # one of 57600 ... 3000000; PX4: SER_TEL2_BAUD

system_id: 245               # ours (1..255): not the board's
component_id: 191            # MAV_COMP_ID_ONBOARD_COMPUTER
board:
  system_id: 1               # MAV_SYS_ID of the board; messages from other systems are dropped
  component_id: 1            # MAV_COMP_ID_AUTOPILOT1; 0 accepts any component of that system

command_level: motor         # motor: SET_ACTUATOR_CONTROL_TARGET (PX4 <= 1.13, custom firmware)
                             # attitude: SET_ATTITUDE_TARGET (PX4 offboard, ArduPilot GUIDED)
rotor_count: 6
motor_map: [0, 1, 2, 3, 4, 5]  # board output index of rotor i (URDF index -> PX4 motor number - 1)
actuator_group: 0            # SET_ACTUATOR_CONTROL_TARGET.group_mlx (a pass-through mixer reads it)

thrust_curve:                # u in [0, 1] <-> rotor speed / thrust (PX4 THR_MDL_FAC model)
  omega_max: 754.0           # rad/s at u = 1 (urdf/hexarotor_tilted.urdf limit 120 rev/s); measure it
  model_factor: 1.0          # k = THR_MDL_FAC of the board: f(u) = (1 - k) u + k u^2
  max_thrust: 96.0           # N of body-z thrust at u = 1 (attitude level): 6 kf omega_max^2 cos(28.9 deg)

attitude:
  use_thrust_body: true      # fully actuated: thrust_body[3] (PX4 reads it with THRUST_BODY_SET); quadrotor: false
  max_body_rate: 20.0        # rad/s; a larger commanded rate rejects the command

limits:                      # board values beyond these are dropped (counted as rx_rejected)
  max_position: 10000.0      # m
  max_velocity: 100.0        # m/s
  max_body_rate: 50.0        # rad/s
  max_acceleration: 1000.0   # m/s^2

link_timeout: 0.5            # s without a valid board message: link lost, commands stop
heartbeat_timeout: 1.5       # s without a board HEARTBEAT: link lost (boards send 1 Hz)
command_max_age: 0.1         # s: a command must answer a state published this recently
command_source: ""           # publisher node name whose commands are forwarded ("" = any)
world_frame: world
# body_frame: <ns>/base_link (default, from the node's namespace)
publish_tf: true
command_queue_size: 100      # commands queued before roscpp drops the oldest (0: unbounded); losses
                             # are counted from header.seq gaps (status cmd_lost)
pairing:
  max_skew: 0.02             # s: ATTITUDE_QUATERNION + LOCAL_POSITION_NED paired by board time within this

streams:                     # SET_MESSAGE_INTERVAL once the link is up (again after a link loss)
  request: true              # false for boards that refuse or ignore it (configure their streams instead)
  rates: {ODOMETRY: 250.0, HIGHRES_IMU: 250.0, ESC_STATUS: 50.0}  # Hz; 0 stops a stream. Also
                             # ATTITUDE_QUATERNION, LOCAL_POSITION_NED (boards without ODOMETRY)
  ack_timeout: 1.0           # s to wait for COMMAND_ACK before asking again
  retries: 3                 # then a named warning (streams_unanswered)

signing:                     # MAVLink 2 signing, off unless key_file is set (docs/mavlink_bridge.md)
  key_file: ""               # 32 raw bytes or 64 hex digits, mode 0600 (group/others: refused)
  sign_outgoing: true        # sign every frame the bridge sends
  require_incoming: true     # drop board frames that are unsigned, forged or replayed (counted)
  link_id: 0                 # this link's id in our signatures (0..255)
