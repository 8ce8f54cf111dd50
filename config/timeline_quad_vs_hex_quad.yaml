# quad_vs_hex (launch/quad_vs_hex.launch): the quad takes off from where it stands, y = -0.6 m (the
# two vehicles side by side in one world), and hovers at 1 m while the scripted person pushes it
# (config/pushes_interaction.yaml for the hexarotor, config/pushes_quad.yaml for the quadrotor).
# Times in s from the first lockstep state; positions in m in `world`. Format:
# include/aerial_phri/trajectory/timeline.h.
name: quad_vs_hex_quad
vehicle: any
end_time: 86400.0
start: {position: [0, -0.6, 0], rpy: [0, 0, 0], from_odometry: true}
events:
  - {t: 0.5, action: takeoff}
  - {t: 1.0, duration: 4.0, position: [0, -0.6, 1]}
