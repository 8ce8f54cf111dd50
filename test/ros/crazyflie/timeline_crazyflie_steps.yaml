# Crazyflie hover and 0.5 m steps (the experiments of "Flying robots used as haptic interfaces",
# shortened for CI): take off to (0, 0, 1), hover, unsmoothed step to (0.5, 0.5, 1) at 7 s, step
# back at 12 s. Flown directly (crazyflie_direct.test) and through CRTP (crazyflie_closed_loop.test).
name: crazyflie_steps
vehicle: crazyflie_x
end_time: 17.0
attitude_step_duration: 0.3
start: {position: [0, 0, 0], rpy: [0, 0, 0], from_odometry: true}
events:
  - {t: 0.5, action: takeoff}
  - {t: 1.0, duration: 2.5, position: [0, 0, 1]}
  - {t: 7.0, position: [0.5, 0.5, 1]}
  - {t: 12.0, position: [0, 0, 1]}
