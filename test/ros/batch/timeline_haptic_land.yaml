# The haptic scenario's timeline (config/timeline_haptic.yaml) with a land mid-run, for
# batch_reproduces_ros_haptic.test: take off to (0, 0, 1) m and hover there (the scripted hand
# grabs at 5 s, the controller renders from 6 s, the hand lets go at 12 s), then the land action
# (the controller's land service, called by the player while it answers the state of 13 s: a
# timeline action is deterministic, a service call from a test is not). Times in s from the first
# state, positions m in `world` (include/aerial_phri/trajectory/timeline.h).
name: haptic_land
vehicle: any
end_time: 86400.0
start: {position: [0, 0, 0], rpy: [0, 0, 0], from_odometry: true}
events:
  - {t: 0.5, action: takeoff}
  - {t: 1.0, duration: 3.0, position: [0, 0, 1]}
  - {t: 13.0, action: land}
