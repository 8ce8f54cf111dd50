# wrench_observer settings for the Crazyflie-class quadrotor (+ layout) (src/nodes/observer/wrench_observer.h,
# include/aerial_phri/estimation/). Loaded as the observer's private parameters by
# launch/flight.launch (observer:=momentum | acceleration). Physical parameters come from the
# URDF (scaled like the controller's model), never from here. Axes: fx fy fz (N) tx ty tz (N m),
# body frame at the CoM.
#
# Noise (docs/conventions.md defaults): momentum force estimate K m sigma_v = 5 * 0.027 kg * 0.01 m/s
# = 1.4 mN RMS (no-push requirement < 5 mN).
momentum:
  gain: [5.0, 5.0, 5.0, 10.0, 10.0, 10.0]       # K per axis, rad/s (time constant 1/K), (0, 1000]
acceleration:
  # First-order low-pass cut-off per axis, Hz, (0, 100]. 2 Hz (tau 80 ms) is fast enough to feed
  # the estimate back to the controller (the haptic-interface paper's disturbance feedback) against a 20 ms impulse;
  # accelerometer noise 0.05 m/s^2 gives m sigma_a sqrt(pi f_c dt) = 0.15 mN RMS.
  cutoff_hz: [2.0, 2.0, 2.0, 4.0, 4.0, 4.0]
tare:
  # Guards (include/aerial_phri/estimation/bias_tare.h): the automatic tare and the `tare` service
  # only when steady (else refused, naming the guard); `tare/force` tares whatever the motion.
  automatic: true        # once, after a steady hover following takeoff (also when started airborne)
  min_altitude: 0.3      # m above the ground reference (where the rotors last did not carry the vehicle), > 0
  min_thrust_share: 0.5  # airborne: rotors carry >= this share of the model's weight, (0, 1]
  max_speed: 0.1         # |v| below this, m/s, > 0 (odometry noise 0.01 m/s per axis)
  max_rate: 0.5          # |omega| below this, rad/s, > 0 (the Crazyflie wobbles at 0.1-0.3 rad/s in hover with disturbance feedback; a push is caught by the estimate guards)
  # The raw estimate is not changing: newer- minus older-half mean over the last window, any
  # axis (noise: 1.4 mN per axis white), N and N m, > 0
  max_change_force: 0.005
  max_change_torque: 0.0002
  # Once tared, `tare` is refused while the tared estimate is at least this (a push: the admittance's deadbands)
  max_push_force: 0.006
  max_push_torque: 0.0003
  hold_time: 2.0         # s steady before averaging, >= 5 time constants of the slowest axis
  window: 1.0            # s the raw estimate is averaged over, > 0
  force_frame: world     # world | body: where the force bias is held (a model mass error in steady flight, pushed or not, is world-vertical)
  # world | body | empty (= force_frame): where the force residual is filtered. body for a
  # quadrotor: its model-mass error follows the thrust (body z) through manoeuvres, and a world
  # filter's lag under fast rotation leaks it sideways into disturbance feedback (wrench_observer_params.h)
  residual_frame: body
stale_timeout: 0.05      # s sim: an input older than this zeroes the estimate
