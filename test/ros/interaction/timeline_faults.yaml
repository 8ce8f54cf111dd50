# Interaction rostest "faults": take off to (0, 0, 1) and hover; at 36 s (after the admittance is
# killed at 32 s) the nominal reference moves 0.3 m along world x, so the test sees whether the
# controller flies reference/nominal (~nominal_fallback) or holds the last shaped reference.
# Times in s from the first lockstep state, positions m in world (timeline.h).
name: interaction_faults
vehicle: any
end_time: 60.0
start: {position: [0, 0, 0], rpy: [0, 0, 0], from_odometry: true}
events:
  - {t: 0.5, action: takeoff}
  - {t: 1.0, duration: 3.0, position: [0, 0, 1]}
  - {t: 36.0, duration: 2.0, position: [0.3, 0, 1]}
