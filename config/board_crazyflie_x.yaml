# The PX4-shaped attitude level of the simulated flight board (test/ros/bridge/board_emulator.cpp,
# include/aerial_phri/board/), Crazyflie-class quadrotor, x layout (the same values as the + layout,
# config/board_crazyflie_plus.yaml). Units and meaning as config/board_hexarotor_tilted.yaml.
# P gains as the project's own cascade for this vehicle (config/crazyflie_plus_cascaded_pid.yaml:
# attitude kp 10, 10, 6; rate kp 40, 40, 20). Without D a 0.18 rad attitude step rings at ~7 Hz for
# seconds (0.02 rad left after 2.7 s: the rotors' 0.072 s lag); MC_ROLLRATE_D 2.5 settles it
# (test/unit/board_attitude_test.cpp: 0.0045 rad left after 0.7 s, < 2e-4 rad after).
board:
  MC_ROLL_P: 10.0
  MC_PITCH_P: 10.0
  MC_YAW_P: 6.0
  MC_YAW_WEIGHT: 0.4      # underactuated: yaw yields to roll/pitch (PX4 default)
  MC_REF_W_N: 0.0         # no reference model: the setpoint is tracked as sent
  MC_REF_FF: 1.0
  MC_REF_FF_MAX: 0.0
  BOARD_SP_RATE_FF: 1.0   # the sender's body rates fed forward
  MC_ROLLRATE_MAX: 10.0   # rad/s
  MC_PITCHRATE_MAX: 10.0
  MC_YAWRATE_MAX: 5.0
  MC_ROLLRATE_P: 40.0
  MC_PITCHRATE_P: 40.0
  MC_YAWRATE_P: 20.0
  MC_ROLLRATE_I: 0.0
  MC_PITCHRATE_I: 0.0
  MC_YAWRATE_I: 0.0
  MC_ROLLRATE_D: 2.5      # angular acceleration feedback (~ P / 16): a lead against the rotors' 0.072 s lag
  MC_PITCHRATE_D: 2.5
  MC_YAWRATE_D: 0.0
  MC_ROLLRATE_FF: 0.0
  MC_PITCHRATE_FF: 0.0
  MC_YAWRATE_FF: 0.0
  MC_ROLLRATE_K: 1.0
  MC_PITCHRATE_K: 1.0
  MC_YAWRATE_K: 1.0
  MC_RR_INT_LIM: 5.0
  MC_PR_INT_LIM: 5.0
  MC_YR_INT_LIM: 5.0
  IMU_DGYRO_CUTOFF: 50.0
