# config/pushes_interaction.yaml's person, scaled to the Crazyflie-class quadrotor: the same
# times, directions and frames; forces / 100 (30 g vs 2.925 kg), torques / 650 (mass times size:
# arm 46 mm vs 0.3 m), the arm-tip point at the quadrotor's arm tip. Used by quad_vs_hex.launch.
# With config/crazyflie_x_admittance.yaml (K 0.5 N/m, 0.01 N m/rad; roll and pitch are not shaped
# on a quadrotor) the 0.02 N shove moves it F/K = 4 cm. Fields: scripts/push_script.py.
pushes:
  - {t: 15.0, force: [0.02, 0.0, 0.0], point: [0.0, 0.0, 0.0], frame: world, duration: 3.0}      # steady shove along +x: F/K 4 cm
  - {t: 22.0, force: [0.0, -0.015, 0.0], point: [0.046, 0.0, 0.008], frame: world, duration: 3.0} # on an arm tip: force and torque P x F
  - {t: 29.0, torque: [0.0, 0.0, 5.0e-4], frame: world, duration: 3.0}                           # twist about the vertical: tau/K 0.05 rad
  - {t: 35.0, torque: [-2.3e-4, 0.0, 0.0], frame: base_link, duration: 3.0}                      # a roll torque: not shaped, rejected by the attitude loop
