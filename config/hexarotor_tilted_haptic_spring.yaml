# Virtual environment of the haptic scenario, tilted hexarotor: a 6-DoF spring-damper to the grab
# pose of the handle ((0, 0, 0.9) m, level; launch/haptic.launch). Keys and ranges:
# include/aerial_phri/interaction/virtual_environment_params.h. All in `world`, SI.
virtual_environment:
  spring:
    anchor_position: [0.0, 0.0, 0.9]   # m
    anchor_rpy: [0.0, 0.0, 0.0]        # rad (Z-Y-X roll, pitch, yaw)
    stiffness: 30.0                    # N/m, >= 0
    damping: 8.0                       # N s/m, >= 0
    rotational_stiffness: 1.0          # N m/rad, >= 0, on log(R_anchor R_hand^T)
    rotational_damping: 0.3            # N m s/rad, >= 0
  max_force: 6.0
  max_torque: 1.0
hand_script:
  grab_time: 5.0
  release_time: 12.0
  waypoints:
    - {t: 6.0, offset: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
    - {t: 8.0, offset: [0.05, -0.04, 0.03], rpy: [0.08, -0.05, 0.2]}
