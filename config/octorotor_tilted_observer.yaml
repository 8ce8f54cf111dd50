# wrench_observer settings for the generic tilted octorotor (src/nodes/observer/wrench_observer.h,
# include/aerial_phri/estimation/). Loaded as the observer's private parameters by
# launch/flight.launch (observer:=momentum | acceleration). Physical parameters come from the
# URDF (scaled like the controller's model), never from here. Axes: fx fy fz (N) tx ty tz (N m),
# body frame at the CoM.
#
# Noise (docs/conventions.md defaults): the momentum observer's force estimate carries about
# K m sigma_v = 0.8 * (model mass) * 0.01 m/s RMS per axis of velocity noise, hence the low
# translational gain; torque: K I sigma_omega.
momentum:
  gain: [0.8, 0.8, 0.8, 5.0, 5.0, 5.0]          # K per axis, rad/s (time constant 1/K), (0, 1000]
acceleration:
  # First-order low-pass cut-off per axis, Hz, (0, 100]; accelerometer noise 0.05 m/s^2 gives
  # m sigma_a sqrt(pi f_c dt) = 7 mN RMS at 0.5 Hz.
  cutoff_hz: [0.5, 0.5, 0.5, 1.0, 1.0, 1.0]
tare:
  # Guards (include/aerial_phri/estimation/bias_tare.h): the automatic tare and the `tare` service
  # only when steady (else refused, naming the guard); `tare/force` tares whatever the motion.
  automatic: true        # once, after a steady hover following takeoff (also when started airborne)
  min_altitude: 0.3      # m above the ground reference (where the rotors last did not carry the vehicle), > 0
  min_thrust_share: 0.5  # airborne: rotors carry >= this share of the model's weight, (0, 1]
  max_speed: 0.05        # |v| below this, m/s, > 0
  max_rate: 0.05         # |omega| below this, rad/s, > 0
  # The raw estimate is not changing: newer- minus older-half mean over the last window, any
  # axis (noise: about 0.025 N per axis white), N and N m, > 0
  max_change_force: 0.12
  max_change_torque: 0.024
  # Once tared, `tare` is refused while the tared estimate is at least this (a push: the admittance's deadbands)
  max_push_force: 0.35
  max_push_torque: 0.035
  hold_time: 6.5         # s steady before averaging, >= 5 time constants of the slowest axis
  window: 1.0            # s the raw estimate is averaged over, > 0
  force_frame: world     # world (a model mass error is a weight error) | body; the force residual is filtered in it too
stale_timeout: 0.05      # s sim: an input older than this zeroes the estimate
