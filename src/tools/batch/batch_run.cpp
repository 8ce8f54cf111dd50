// One lockstep run without ROS (batch_run.h): multirotor_sim's loop with the participants inline.
#include "batch_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <ode/ode.h>

#include "aerial_phri/lockstep/admittance_participant.h"
#include "aerial_phri/lockstep/controller_participant.h"
#include "aerial_phri/lockstep/observer_participant.h"
#include "aerial_phri/lockstep/trajectory_participant.h"
#include "aerial_phri/lockstep/virtual_environment_participant.h"
#include "aerial_phri/sim/ode_world.h"
#include "aerial_phri/sim/rotor_command_queue.h"
#include "message_emulation.h"
#include "scripted_hand.h"

namespace aerial_phri {
namespace batch {

namespace {

// The push source of the scenario's scripted person (in ROS: push_script.py, the `person` node);
// pushes of one source replace each other, those of different sources add (PushSchedule).
const char* const kScriptedPushSource = "person";

// OdeWorld calls dInitODE2 / dCloseODE per world; with worlds made and destroyed on several
// threads, one initialisation held for the whole process keeps ODE's global and per-thread data
// alive, and the mutex serialises the (rare) construction and destruction.
std::mutex& odeMutex() {
  static std::mutex m;
  static const bool held = [] {
    dInitODE2(0);
    return true;
  }();
  (void)held;
  return m;
}

// multirotor_sim_messages.cpp buildState(): the sensor reading of vehicle state s, noise drawn.
sim::SensorReading read(const sim::SimVehicleState& s, sim::SensorNoise* noise) {
  sim::SensorReading r;
  r.p_W = s.x.p_W;
  r.q_W_B = s.x.q_W_B;
  r.v_B = s.x.R_W_B().transpose() * s.x.v_W;
  r.omega_B = s.x.omega_B;
  r.specific_force_B = s.specific_force_B;
  noise->apply(&r);
  return r;
}

}  // namespace

int64_t runScenario(const Scenario& sc, const std::function<bool(const StateSample&)>& on_state,
                    RunTiming* timing) {
  using Clock = std::chrono::steady_clock;
  Clock::time_point t_a, t_b;
  const ScenarioOptions& o = sc.options;
  // --- the simulator: multirotor_sim's world, noise, command queue --------------------------------
  sim::SimVehicleConfig c;
  c.name = "hex";
  c.params = sc.vehicle;
  c.shape = sc.shape;
  c.initial_position_W = sc.initial_position_W;
  c.initial_rotor_speeds = sc.initial_rotor_speeds;
  c.noise.enabled = o.noise;
  c.noise.seed = o.noise_seed;
  if (sc.use_virtual_environment) c.hand = sc.hand;  // haptic.launch's sim_vehicle_params hand: {...}
  std::unique_ptr<sim::OdeWorld> world;
  {
    std::lock_guard<std::mutex> lock(odeMutex());
    sim::WorldParams wp = sc.world;
    wp.physics_dt_ns = sc.period_ns / sc.steps_per_period;
    world.reset(new sim::OdeWorld(wp));
    world->addVehicle(c);
  }
  struct WorldDeleter {  // destroyed under the mutex too
    std::unique_ptr<sim::OdeWorld>* w;
    ~WorldDeleter() {
      std::lock_guard<std::mutex> lock(odeMutex());
      w->reset();
    }
  } deleter{&world};
  // The scripted person (push_script.py in ROS) is one source; the simulator's hand rules apply.
  world->pushes(0).setContactStroke(sc.push_limits.contact_stroke);
  for (const sim::Push& p : sc.pushes) world->pushes(0).add(p, kScriptedPushSource);
  sim::SensorNoise noise(c.noise, 0);
  sim::RotorCommandQueue commands(1000, sc.command_timeout_ns);
  bool command_timed_out = false;
  Eigen::VectorXd omega_due;

  // --- the participants -----------------------------------------------------------------------------
  // The controller is the node's own class (it scales the URDF model by the settings itself).
  lockstep::ControllerParticipant controller(sc.vehicle, sc.gains, sc.controller);
  lockstep::TrajectoryParticipant trajectory(sc.timeline, sc.trajectory.time_jump_tolerance);
  // The observer and the admittance: the nodes' own core participants (aerial_phri/lockstep/).
  std::unique_ptr<lockstep::ObserverParticipant> observer;
  if (sc.use_observer) observer.reset(new lockstep::ObserverParticipant(sc.vehicle, sc.observer));
  std::unique_ptr<lockstep::AdmittanceParticipant> admittance;
  if (o.admittance) admittance.reset(new lockstep::AdmittanceParticipant(sc.admittance));
  std::unique_ptr<lockstep::VirtualEnvironmentParticipant> environment;
  if (sc.use_virtual_environment) environment.reset(new lockstep::VirtualEnvironmentParticipant(sc.virtual_environment));
  // The scripted hand (haptic_hand.py): its pose answers each state, the world's hand coupling
  // applies it (multirotor_sim onHandAnswer -> applyHandPose).
  std::unique_ptr<ScriptedHand> hand;
  if (sc.use_hand) hand.reset(new ScriptedHand(sc.hand_script));
  if (o.start_hovering) controller.armAtStart();
  // The controller's mode as controller/state carries it (its start-up state, latched, before
  // any state; then each change, stamped with the state it stepped on last: see below).
  if (admittance) admittance->controllerMode(std::numeric_limits<int64_t>::min(), controller.mode());
  bool tare_requested = o.tare_at < 0.0;

  const int64_t n_states = std::llround(o.duration * 1e9 / static_cast<double>(sc.period_ns));
  read(world->state(0), &noise);  // waitForParticipants' buildState(): its draws are never published
  StateSample out;
  lockstep::TrajectoryAnswer trajectory_answer;
  TrajectoryPoint last_reference;  // the admittance's last answer as read
  int64_t k = 0;
  for (;; ++k) {
    if (timing) t_a = Clock::now();
    const int64_t t = world->timeNs();
    const sim::SimVehicleState& s = world->state(0);
    out.t_ns = t;
    out.odometry = read(s, &noise);
    out.truth = s.x;
    out.external_mean_B = s.external_mean_B;
    out.push_B = s.push_B;

    // Every participant answers t_k (inputs stamped t_{k-1} only: nothing of t_k is delivered yet).
    ControlState x;
    Eigen::Vector3d v_B;
    if (!readOdometry(out.odometry, &x.p_W, &x.R_W_B, &v_B, &x.omega_B))
      throw std::runtime_error("state t = " + std::to_string(1e-9 * t) + " s is not a valid odometry");
    x.v_W = x.R_W_B * v_B;
    controller.odometry(t, x);
    out.command = controller.answer(t, x);
    out.armed = controller.mode() == ControllerMode::kArmed;
    out.allocation_saturated = controller.allocationSaturated();
    // trajectory_player.cpp onOdometry: the pose as read from the odometry, the sample sent.
    if (!trajectory.answer(t, out.odometry.p_W, out.odometry.q_W_B, &trajectory_answer))
      throw std::runtime_error("trajectory: state t = " + std::to_string(1e-9 * t) + " s not answered");
    referenceRoundTrip(trajectory_answer.reference, &out.nominal);  // a timeline sample is always finite
    out.tared = false;
    if (observer) {
      if (!tare_requested && t >= std::llround(o.tare_at * 1e9)) {
        // The `tare` service, called before this state is answered; refused unless steady.
        const lockstep::ObserverParticipant::TareReply r = observer->requestTare();
        if (!r.success) std::fprintf(stderr, "batch: %s\n", r.message.c_str());
        tare_requested = true;
      }
      ObserverMeasurement m;
      m.p_W = x.p_W;
      m.R_W_B = x.R_W_B;
      m.v_B = v_B;
      m.omega_B = x.omega_B;
      m.rotor_speeds = s.x.rotor_speeds;  // motor_speed/measured (no noise)
      m.specific_force_B = out.odometry.specific_force_B;  // imu (acceleration mode; its gyro = odometry's rate)
      const lockstep::ObserverParticipant::Answer a = observer->answer(t, m);
      observer->events().take();  // what the node logs; a batch run reports its own figures
      out.estimate_B = a.estimate;
      out.estimate_untared_B = a.untared;
      out.tared = a.tared;
    }
    if (admittance) {
      // As the reader of `reference` gets it (message round trip); a point it would reject: the
      // last one read again.
      if (!referenceRoundTrip(admittance->answer(t, x.p_W, x.R_W_B), &out.reference)) out.reference = last_reference;
      admittance->events().take();
      last_reference = out.reference;
    } else {
      out.reference = out.nominal;
    }
    if (environment) {  // virtual_environment_server.cpp onOdometry: the odometry as read
      lockstep::HandleState hs;
      hs.p_W = x.p_W;
      hs.R_W_B = x.R_W_B;
      hs.v_B = v_B;
      hs.omega_B = x.omega_B;
      lockstep::VirtualEnvironmentAnswer ve;
      environment->answer(t, hs, &ve);
      environment->events().take();  // the node logs them; a batch run does not
      out.haptic_force_W = ve.force_W;
      out.haptic_torque_W = ve.torque_W;
    }

    // Deliver the answers stamped t_k (used from t_{k+1} on).
    for (TimelineAction a : trajectory_answer.actions) {
      if (a == TimelineAction::kTakeoff) controller.takeoff();
      if (a == TimelineAction::kLand) controller.land();
    }
    if (admittance) {
      // setMode inside the step of t_k or inside takeoff / land while the trajectory answers t_k:
      // stamped t_k, so the admittance uses it from t_{k+1} on.
      admittance->controllerMode(t, controller.mode());
      admittance->nominal(t, out.nominal);
      if (observer) admittance->estimate(t, out.estimate_B);
      if (out.tared) admittance->bias(t);
    }
    controller.reference(t, out.reference);
    // haptic/wrench_desired of t_k (used from t_{k+1}), as the controller takes it from the
    // environment nodelet in haptic.launch (on the scripted hand with --hand scripted).
    if (environment && sc.controller.haptic.enabled) {
      lockstep::HapticWrench w;
      w.world = true;
      w.force = out.haptic_force_W;
      w.torque = out.haptic_torque_W;
      controller.hapticWrench(t, w);
    }
    // hand/pose of t_k: in lockstep the simulator applies it from the physics step that starts at
    // t_k (the stamp), normalised as applyHandPose does; frame `none`: the hand holds nothing.
    if (hand) {
      const HandAnswer h = hand->answer(t, out.odometry.p_W, out.odometry.q_W_B);
      const bool kept = h.holding ? world->hand(0).setHandPose(t, h.p_W, h.q_W.normalized()) : world->hand(0).releaseHand(t);
      if (!kept) std::fprintf(stderr, "batch: hand/pose: the oldest buffered pose was dropped (hand/max_pending)\n");
    }
    // The haptic mode's accelerometer (imu t_k, used from t_{k+1}: the hand-hold detector).
    if (sc.controller.haptic.enabled) controller.hapticImu(t, out.odometry.specific_force_B);
    // reference/nominal, the controller's fallback, is its own topic only with the admittance.
    if (admittance) controller.nominal(t, out.nominal);
    // Disturbance feedback cancels the untared estimate (flight.launch), so a tare does not step it.
    if (observer && sc.controller.disturbance_feedback) controller.estimate(t, out.estimate_untared_B);
    // multirotor_sim onCommand: clamp to omega_max, act from t_k + delay.
    Eigen::VectorXd omega = out.command;
    for (int i = 0; i < omega.size(); ++i) omega(i) = std::min(omega(i), sc.vehicle.rotors[i].omega_max);
    commands.push(t, t + sc.command_delay_ns, omega);
    // What the node logs (throttled) the batch drops; mode changes reach the admittance above.
    controller.events().take();
    controller.takeModeChanges();
    if (command_timed_out) command_timed_out = false;

    if (timing) {
      t_b = Clock::now();
      timing->participants_s += std::chrono::duration<double>(t_b - t_a).count();
    }
    if (!on_state(out) || k >= n_states) break;
    if (timing) t_a = Clock::now();

    // multirotor_sim stepPeriod().
    world->resetExternalMean();
    for (int j = 0; j < sc.steps_per_period; ++j) {
      const int64_t ts = world->timeNs();
      if (commands.popDue(ts, &omega_due)) {
        world->setRotorCommand(0, omega_due);
      } else if (!command_timed_out && commands.timedOut(ts)) {
        command_timed_out = true;
        world->setRotorCommand(0, Eigen::VectorXd::Zero(sc.vehicle.n()));
      }
      world->step();
    }
    // As multirotor_sim reportPushEvents(): say when a push stopped beyond the contact stroke.
    for (const sim::PushEvent& e : world->pushes(0).takeEvents())
      std::fprintf(stderr, "batch: push from %s (started t = %.3f s) stopped acting at t = %.3f s: %.3f m from where it "
                   "started, beyond the contact stroke %.3f m (push/contact_stroke)\n", e.source.c_str(),
                   1e-9 * e.start_ns, 1e-9 * e.t_ns, e.distance, e.stroke);
    if (timing) {
      timing->physics_s += std::chrono::duration<double>(Clock::now() - t_a).count();
      ++timing->periods;
    }
  }
  return k + 1;
}

}  // namespace batch
}  // namespace aerial_phri
