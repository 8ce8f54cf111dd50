# Admittance of the tilted hexarotor (include/aerial_phri/interaction/admittance_params.h), loaded
# as private parameters of the `admittance` node. Six axes: x, y, z (translation, world; m) then
# roll, pitch, yaw (rotation about the shaped body axes; rad). Per axis M e'' + D e' + K e = w.
# Requirement: K_x = 30 N/m (1.5 N -> 5 cm), K_roll = 2 N m/rad (0.2 N m -> 0.1 rad).
mass: [3.0, 3.0, 3.0, 0.2, 0.2, 0.2]             # M: kg, kg m^2, range (0, inf); about the vehicle's own (2.925 kg, 0.1-0.19 kg m^2), so a push onset asks for no more angular acceleration (tau/M) than the controller's attitude/alpha_max
stiffness: [30.0, 30.0, 30.0, 2.0, 2.0, 2.0]     # K: N/m, N m/rad, range [0, inf) (0: a pure damper)
damping_ratio: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]    # zeta: D = 2 zeta sqrt(K M), range [0, inf) (1: no overshoot)
force_deadband: 0.3                              # |force_W| at or below: no push, N (observer noise, tare residual)
torque_deadband: 0.03                            # |torque_B| at or below: no twist, N m
max_displacement: [0.5, 0.5, 0.3, 0.25, 0.25, 1.0]  # |e| limits, m and rad (rotation <= pi/2); clamped, no windup
max_velocity: [1.0, 1.0, 0.5, 1.0, 1.0, 1.5]     # |e'| limits, m/s and rad/s
max_force: 50.0                                  # a larger estimate is absurd (broken): counted as zero, N
max_torque: 10.0                                 # the same for the torque, N m
# Node behaviour (src/nodes/admittance/admittance_shaper.h).
compliant: true          # start mode (service ~compliant, std_srvs/SetBool, switches at run time)
engage_after: 8.0        # s of sim time from the first state: stiff before (takeoff), and with an observer until its tare (~wait_for_tare)
airborne_height: 0.1      # m: shapes only while the body origin is this far above the ground reference (where it last sat disarmed; ~ground_height overrides), the controller armed and the observer tared; on the ground again below half (admittance_engagement.h)
estimate_timeout: 0.05   # s sim: an older estimate is missing, i.e. zero
estimate_wait: 0.25      # s wall: longest wait for the observer's answer to t_{k-1}
