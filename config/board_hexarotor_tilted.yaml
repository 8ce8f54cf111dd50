# The PX4-shaped attitude level of the simulated flight board (test/ros/bridge/board_emulator.cpp,
# include/aerial_phri/board/), tilted hexarotor. Names as PX4's parameters; units SI (rates rad/s,
# PX4 uses deg/s for *_MAX) and the rate loop's output is an angular acceleration (rad/s^2) that
# the allocation multiplies by the inertia, so the gains are 1/s, 1/s^2 (PX4: normalised torque).
# docs/mavlink_bridge.md "The board emulator's attitude level" explains each choice; ranges in board_params.h.
board:
  MC_ROLL_P: 7.0          # 1/s: attitude error (rad) -> rate setpoint
  MC_PITCH_P: 7.0
  MC_YAW_P: 3.0
  MC_YAW_WEIGHT: 1.0      # fully actuated: roll, pitch and yaw tracked alike (PX4 default 0.4)
  MC_REF_W_N: 7.0         # rad/s: the reference model bounds the board's angular-acceleration demand
  MC_REF_FF: 1.0
  MC_REF_FF_MAX: 0.0      # rad/s, 0: no cap
  BOARD_SP_RATE_FF: 0.0   # the sender's body rates ignored (as PX4 does with an attitude given)
  MC_ROLLRATE_MAX: 3.84   # rad/s (PX4 220 deg/s)
  MC_PITCHRATE_MAX: 3.84
  MC_YAWRATE_MAX: 0.6     # rad/s: the yaw torque authority is small (its demand would clip the lateral force)
  MC_ROLLRATE_P: 25.0     # 1/s: rate error (rad/s) -> angular acceleration (rad/s^2)
  MC_PITCHRATE_P: 25.0
  MC_YAWRATE_P: 6.0
  MC_ROLLRATE_I: 20.0     # 1/s^2
  MC_PITCHRATE_I: 20.0
  MC_YAWRATE_I: 3.0
  MC_ROLLRATE_D: 0.0
  MC_PITCHRATE_D: 0.0
  MC_YAWRATE_D: 0.0
  MC_ROLLRATE_FF: 0.0
  MC_PITCHRATE_FF: 0.0
  MC_YAWRATE_FF: 0.0
  MC_ROLLRATE_K: 1.0
  MC_PITCHRATE_K: 1.0
  MC_YAWRATE_K: 1.0
  MC_RR_INT_LIM: 5.0      # rad/s^2
  MC_PR_INT_LIM: 5.0
  MC_YR_INT_LIM: 5.0
  IMU_DGYRO_CUTOFF: 30.0  # Hz
