# Virtual environment of the haptic scenario, tilted hexarotor: a one-sided wall 10 cm in +x of
# the grab point (launch/haptic.launch: the handle, 0.10 m below the CoM, is at (0, 0, 0.9) m when
# the hand grabs it). Keys and ranges: include/aerial_phri/interaction/virtual_environment_params.h.
# All in `world`, SI. The wrench is the one the vehicle exerts ON THE HAND at the handle point.
virtual_environment:
  walls:
    - point: [0.10, 0.0, 0.9]   # m, a point on the plane
      normal: [-1.0, 0.0, 0.0]  # unit, into free space (solid behind: x > 0.10)
      stiffness: 200.0          # N/m, >= 0
      damping: 5.0              # N s/m, >= 0 (only while in contact; never pulls)
  max_force: 6.0                # N, > 0: the hexarotor's lateral envelope at hover is ~7 N
  max_torque: 1.0               # N m, > 0
# The hand script (scripts/haptic_hand.py, hand:=scripted): offsets from the grab pose, world.
hand_script:
  grab_time: 5.0                # s sim: the hand takes the handle where it is
  release_time: 12.0            # s sim: the hand lets go
  waypoints:                    # {t: s, offset: [m], rpy: [rad]} reached at t (smooth in between)
    - {t: 6.0, offset: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
    - {t: 8.0, offset: [0.125, 0.0, 0.0], rpy: [0, 0, 0]}   # 2.5 cm behind the wall plane
