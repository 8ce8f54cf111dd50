"""The core classes from Python: vehicle model, allocator, estimators, admittance, checked against
physics (closed forms), and their refusals naming the parameter."""
import math

import numpy as np
import pytest

import aerial_phri

G = 9.81


@pytest.fixture(scope="module")
def hexa():
    return aerial_phri.load_vehicle("hexarotor_tilted")


def test_vehicle_model_from_urdf(hexa):
    # Rajappa's thesis, Table 5.2 (the tilted hexarotor): 2.925 kg, diag(0.099, 0.098, 0.191)
    assert hexa.mass == 2.925 and np.allclose(np.diag(hexa.inertia), [0.099, 0.098, 0.191])
    assert hexa.n_rotors == 6 and hexa.allocation_matrix.shape == (6, 6)
    A = hexa.allocation_matrix
    # column i = (kf a_i; p_i x kf a_i - s_i km a_i)
    for i in range(6):
        kf, km, a, p, s = hexa.kf[i], hexa.km[i], hexa.rotor_axes_B[i], hexa.rotor_positions_B[i], hexa.spins[i]
        assert np.allclose(A[:3, i], kf * a, rtol=0, atol=1e-15)
        assert np.allclose(A[3:, i], np.cross(p, kf * a) - s * km * a, rtol=0, atol=1e-15)
    c = hexa.controllability()
    assert c["rank"] == 6 and c["fully_actuated"]
    print("cond([F; H]) %.3f (the design figure: 5.41)" % c["condition_allocation"])
    assert c["condition_allocation"] == pytest.approx(5.41, abs=0.01)
    h = hexa.hover()
    assert h["feasible"] and np.allclose(h["omega"], 412.088, atol=1e-3)  # the design figure: hover ~412 rad/s
    assert np.allclose(hexa.wrench(h["omega"]), [0, 0, hexa.mass * G, 0, 0, 0], atol=1e-9)
    env = hexa.hover_wrench_envelope()
    # the design figures: lateral force at hover +-0.25 g in x, -0.43...+0.22 g in y
    assert env["fx"][1] / (hexa.mass * G) == pytest.approx(0.25, abs=0.005)
    assert env["fy"][0] / (hexa.mass * G) == pytest.approx(-0.43, abs=0.005)
    assert env["fy"][1] / (hexa.mass * G) == pytest.approx(0.22, abs=0.005)
    assert hexa.envelope_contains([0, 0, hexa.mass * G, 0, 0, 0])
    assert not hexa.envelope_contains([10, 0, hexa.mass * G, 0, 0, 0])
    assert hexa.max_acceleration([1, 0, 0]) == pytest.approx(env["fx"][1] / hexa.mass, rel=1e-3)
    light = hexa.scaled(0.9)
    assert light.mass == pytest.approx(0.9 * 2.925) and np.allclose(light.inertia, 0.9 * hexa.inertia)


def test_allocator_round_trip_and_saturation(hexa):
    alloc = aerial_phri.Allocator(hexa)
    w = np.array([0.5, -0.3, hexa.mass * G + 1.0, 0.1, -0.05, 0.02])
    omega = alloc.allocate(w)
    assert not alloc.saturated
    assert np.allclose(hexa.wrench(omega), w, atol=1e-9)
    assert np.all(omega >= hexa.omega_min) and np.all(omega <= hexa.omega_max)
    # 20 N lateral is beyond the envelope (~7 N): clipped, direction kept (no sideways force)
    alloc.allocate([20, 0, hexa.mass * G, 0, 0, 0])
    assert alloc.saturated and alloc.clipped[0]
    s = alloc.group_fraction[3]
    print("lateral 20 N on the hexarotor: %.3f of the demand, f_y %.2e N" % (s, alloc.achieved_wrench[1]))
    assert 0.3 < s < 0.4 and abs(alloc.achieved_wrench[1]) < 1e-6
    # a quadrotor cannot make a lateral force: unreachable, not clipped
    cf = aerial_phri.load_vehicle("crazyflie_x")
    q = aerial_phri.Allocator(cf)
    q.allocate([0.1, 0, cf.mass * G, 0, 0, 0])
    assert q.unreachable[0] and q.unreachable[1] and not q.clipped[0] and q.rank == 4


def hover_measurement(model, thrust_share):
    """Held still (v = 0, omega = 0, level) with all rotors at sqrt(share) x hover speed: the rotors
    give share x m g upwards, so the hand holding it pushes (1 - share) m g (world z = body z)."""
    omega = np.sqrt(thrust_share) * model.hover()["omega"]
    return dict(attitude=[1, 0, 0, 0], v_B=[0, 0, 0], omega_B=[0, 0, 0], rotor_speeds=omega,
                specific_force_B=[0, 0, G])


def test_momentum_observer_follows_a_step_as_one_minus_exp(hexa):
    K = np.array([2.0, 2.0, 2.0, 5.0, 5.0, 5.0])
    obs = aerial_phri.MomentumObserver(hexa, gain=K)
    f_ext = 1.0  # N, world z
    m = hover_measurement(hexa, 1 - f_ext / (hexa.mass * G))
    dt = 0.002
    assert np.all(obs.step(dt, **m) == 0)  # the first sample initialises
    worst = 0.0
    for k in range(1, 1001):
        est = obs.step(dt, **m)
        expected = f_ext * (1 - math.exp(-K[2] * k * dt))  # Ruggiero eq. 10: dr/dt = K (w - r)
        worst = max(worst, abs(est[2] - expected))
    print("momentum observer, 1 N step: |f_z - (1 - e^-Kt)| <= %.2e N over 2 s (bound 1e-9)" % worst)
    assert worst < 1e-9
    assert np.abs(est[[0, 1, 3, 4, 5]]).max() < 1e-9


def test_acceleration_estimator_follows_a_step_as_its_filter(hexa):
    fc = np.array([1.0, 1.0, 1.0, 2.0, 2.0, 2.0])
    est_ = aerial_phri.AccelerationEstimator(hexa, cutoff_hz=fc)
    m = hover_measurement(hexa, 1 - 1.0 / (hexa.mass * G))
    dt = 0.002
    est_.step(dt, **m)
    a = math.exp(-2 * math.pi * fc[2] * dt)
    for k in range(1, 501):
        est = est_.step(dt, **m)
    assert est[2] == pytest.approx(1.0 * (1 - a ** 500), abs=1e-9)


def test_wrench_observer_tares_a_model_error(hexa):
    """A model 10 % light sees a constant false push of 0.1 m g down; a forced tare removes it."""
    obs = aerial_phri.WrenchObserver(hexa.scaled(0.9), mode="momentum", momentum_gain=[5] * 6,
                                     tare={"automatic": False, "window": 0.5})
    m = hover_measurement(hexa, 1.0)  # the true vehicle hovers freely: no external wrench
    for _ in range(2000):
        obs.step(0.002, **m)
    # the rotors carry m g, the model's weight is 0.9 m g: it infers a hand pushing down 0.1 m g
    assert obs.estimate[2] == pytest.approx(-0.1 * hexa.mass * G, rel=1e-6)
    obs.force_tare()
    for _ in range(500):
        obs.step(0.002, **m)
    assert abs(obs.estimate[2]) < 1e-6 and obs.bias[2] == pytest.approx(-0.1 * hexa.mass * G, rel=1e-6)


def test_admittance_matches_the_mass_spring_damper():
    M, K = 2.0, 30.0
    adm = aerial_phri.Admittance(mass=M, stiffness=K, damping_ratio=1.0, force_deadband=0.0,
                                 max_displacement=[10, 10, 10, 0.25, 0.25, 1], max_velocity=[10, 10, 10, 1, 1, 1])
    adm.set_nominal([0, 0, 1])
    F, dt, w = 1.5, 0.002, math.sqrt(K / M)
    worst = 0.0
    for k in range(1, 3001):
        p = adm.step(dt, force_B=[F, 0, 0])
        t = k * dt
        expected = F / K * (1 - (1 + w * t) * math.exp(-w * t))  # critically damped step response
        worst = max(worst, abs(p[0] - expected))
    print("admittance, 1.5 N step: |x - F/K (1 - (1 + wt) e^-wt)| <= %.2e m over 6 s (bound 1e-9)" % worst)
    assert worst < 1e-9 and p[2] == 1.0
    assert adm.displacement_W[0] == pytest.approx(F / K, rel=1e-3)
    adm.compliant = False
    for _ in range(5000):
        adm.step(dt, force_B=[F, 0, 0])
    assert abs(adm.displacement_W[0]) < 1e-4  # stiff: decays back to the nominal


@pytest.mark.parametrize("call, exc, message", [
    (lambda m: aerial_phri.VehicleModel.from_urdf("/no/such.urdf"), ValueError, "/no/such.urdf"),
    (lambda m: aerial_phri.Allocator(m).allocate([0, 0, 1]), ValueError, "wrench_B"),
    (lambda m: aerial_phri.Allocator(m).allocate([0, 0, float("nan"), 0, 0, 0]), ValueError, "wrench_B[2]"),
    (lambda m: aerial_phri.Allocator(m).allocate([0, 0, 1e12, 0, 0, 0]), ValueError, "f_z"),
    (lambda m: aerial_phri.Allocator(m, rotor_weights=[1, 1, 1, 1, 1, -1]), ValueError, "rotor_weights"),
    (lambda m: aerial_phri.MomentumObserver(m, gain=[1, 1, -1, 5, 5, 5]), ValueError, "gain[2]"),
    (lambda m: aerial_phri.MomentumObserver(m, gain="fast"), TypeError, "gain"),
    (lambda m: aerial_phri.MomentumObserver(m, force_frame="ned"), ValueError, "force_frame"),
    (lambda m: aerial_phri.AccelerationEstimator(m, cutoff_hz=[1] * 5), ValueError, "cutoff_hz"),
    (lambda m: aerial_phri.MomentumObserver(m).step(0.002, attitude=[1, 0, 0, 0], v_B=[0, 0], omega_B=[0, 0, 0],
                                                    rotor_speeds=[400] * 6), ValueError, "v_B"),
    (lambda m: aerial_phri.MomentumObserver(m).step(0.002, attitude=[1, 0, 0, 0], v_B=[0, 0, 0], omega_B=[0, 0, 0],
                                                    rotor_speeds=[400] * 4), ValueError, "rotor_speeds"),
    (lambda m: aerial_phri.MomentumObserver(m).step(-1.0, attitude=[1, 0, 0, 0], v_B=[0, 0, 0], omega_B=[0, 0, 0],
                                                    rotor_speeds=[400] * 6), ValueError, "dt"),
    (lambda m: aerial_phri.MomentumObserver(m).step(0.002, attitude=[[2, 0, 0], [0, 1, 0], [0, 0, 1]], v_B=[0, 0, 0],
                                                    omega_B=[0, 0, 0], rotor_speeds=[400] * 6), ValueError, "attitude"),
    (lambda m: aerial_phri.WrenchObserver(m, mode="kalman"), ValueError, "mode"),
    (lambda m: aerial_phri.WrenchObserver(m, tare={"windw": 1.0}), ValueError, "windw"),
    (lambda m: aerial_phri.Admittance(stiffness=[30, 30, -1, 2, 2, 2]), ValueError, "stiffness[2]"),
    (lambda m: aerial_phri.Admittance(stifness=30), ValueError, "stifness"),
    (lambda m: aerial_phri.Admittance(mass=[1, 2]), ValueError, "mass"),
    (lambda m: aerial_phri.Admittance().step(0.002, force_B=[100, 0, 0]), ValueError, "force"),
    (lambda m: aerial_phri.Admittance().step(float("nan")), ValueError, "dt"),
])
def test_bad_arguments_raise_naming_the_parameter(hexa, call, exc, message):
    with pytest.raises(exc) as e:
        call(hexa)
    assert message in str(e.value)
    print("refused (%s): %s" % (type(e.value).__name__, e.value))
