# report_push.test: one push after the observer's automatic tare (~12.5 s), held 8 s (as admittance_hexarotor.test) for
# the compliant admittance (K 30 N/m, M 3 kg, critically damped: settles in ~2 s) to settle.
pushes:
  - {t: 14.0, force: [1.5, 0.0, 0.0], point: [0.0, 0.0, 0.0], frame: world, duration: 8.0}  # F/K 50 mm
