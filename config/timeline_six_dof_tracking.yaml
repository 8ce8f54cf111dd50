# 6-DoF trajectory tracking (Rajappa (thesis) §5.7.2), tilted-propeller hexarotor.
# Units and frames as timeline_hover_and_reorient.yaml. The moves made while tilted (20 s, 30 s)
# and the return home ask for more than the hexarotor's rotor envelope gives at those attitudes,
# so the trajectory node stretches them to 80 % of it at load and logs each stretch
# (docs/timelines.md).
# The roll and pitch changes take 1.5 s, not a 0.3 s step: the largest roll the hexarotor can hold
# at rest is 0.215 rad (aerial_phri_info: max_hold_angle), so an attitude overshoot past it leaves
# the static envelope and the vehicle slides and sinks until its position loop recovers (measured
# in the closed-loop harness with the shipped feedback-linearization gains: a 0.3-0.6 s step
# overshoots to 0.24-0.25 rad and the vehicle drops 0.75 m; 1.0 s and slower: no overshoot, 4 mm
# RMS). The envelope check cannot see this (it is the law's transient, not the reference's demand).
name: six_dof_tracking
vehicle: hexarotor_tilted
end_time: 55.0
attitude_step_duration: 0.3
start: {position: [0, 0, 0], rpy: [0, 0, 0], from_odometry: true}
events:
  - {t: 0.5, action: takeoff}
  - {t: 1.0, duration: 4.0, position: [0, 0, 1]}                  # take off to (0, 0, 1)
  - {t: 15.0, duration: 1.5, rpy: [0.2, 0.0, 0.0]}                # roll -> 0.2
  - {t: 20.0, duration: 4.0, position: [1, -1, 1]}                # 20-24 s move to (1, -1, 1)
  - {t: 25.0, duration: 1.5, rpy: [0.2, -0.2, 0.0]}               # pitch -> -0.2
  - {t: 30.0, duration: 5.0, position: [-1, -1, 1], rpy: [0.2, -0.2, -0.52]}  # 30-35 s yaw, 2 m
  - {t: 40.0, duration: 5.0, position: [0, 0, 1], rpy: [0.0, 0.0, 0.0]}       # 40-45 s home, level
