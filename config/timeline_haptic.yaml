# Haptic scenario (launch/haptic.launch): take off to (0, 0, 1) m and hover there, where the hand
# grabs the handle (scripts/haptic_hand.py). Times in s from the first state, positions m in
# `world` (include/aerial_phri/trajectory/timeline.h). From ~haptic_start the controller holds the
# pose loosely and the hand positions the vehicle.
name: haptic
vehicle: any
end_time: 86400.0
start: {position: [0, 0, 0], rpy: [0, 0, 0], from_odometry: true}
events:
  - {t: 0.5, action: takeoff}
  - {t: 1.0, duration: 3.0, position: [0, 0, 1]}
