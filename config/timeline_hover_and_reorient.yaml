# Hover and reorient (Rajappa (thesis) §5.7.1), tilted-propeller hexarotor.
# Times in s from the start of the timeline (the first lockstep state), positions in m in
# `world` (ENU), angles in rad as Z-Y-X roll, pitch, yaw of the body (FLU) in world. Format:
# include/aerial_phri/trajectory/timeline.h.
name: hover_and_reorient
vehicle: hexarotor_tilted
end_time: 80.0
attitude_step_duration: 0.3          # s, (0, 0.3]: every attitude step is smoothed over this
# The 0.3 s steps are this scenario's attitude-response requirement (each angle at 90 % within 1.0 s, yaw 1.2 s); they
# ask the rotors briefly for more torque than they have (the yaw step ~20x its envelope), which the
# allocator clips for a few tenths of a second. Keep the timing: the trajectory node only warns.
envelope_stretch: false
start: {position: [0, 0, 0], rpy: [0, 0, 0], from_odometry: true}
events:
  - {t: 0.5, action: takeoff}                      # arm: the controller climbs to the reference
  - {t: 1.0, duration: 4.0, position: [0, 0, 1]}   # take off to (0, 0, 1), minimum jerk
  - {t: 20.0, rpy: [0.2, 0.0, 0.0]}                # roll -> 0.2
  - {t: 25.0, rpy: [0.2, -0.2, 0.0]}               # pitch -> -0.2, roll held
  - {t: 30.0, rpy: [0.2, -0.2, -0.52]}             # yaw -> -0.52, both held
  - {t: 40.0, rpy: [0.0, 0.0, 0.0]}                # all back to 0
  - {t: 50.0, rpy: [0.2, 0.0, 0.0]}                # the same again
  - {t: 55.0, rpy: [0.2, -0.2, 0.0]}
  - {t: 60.0, rpy: [0.2, -0.2, -0.52]}
  - {t: 70.0, rpy: [0.0, 0.0, 0.0]}
