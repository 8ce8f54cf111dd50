#pragma once
/**
 * @file batch_scenario.h
 * @brief One scenario of the batch runner: the vehicle, law and gains, observer, admittance,
 *        timeline and pushes, read from the same YAML files flight.launch and
 *        push_interaction.launch load (urdf/<vehicle>.urdf, config/<vehicle>_<law>.yaml,
 *        config/<vehicle>_observer.yaml, config/<vehicle>_admittance.yaml,
 *        config/timeline_*.yaml, config/pushes_*.yaml), with the launch files' overrides
 *        (model scale, compliant, disturbance feedback, wait_for_tare) as options.
 *
 * Simulator settings are multirotor_sim's defaults (flight.launch sets none but noise): 500 Hz
 * control, 1 kHz physics, command delay one period, command timeout 0.2 s, the default ground.
 * Errors throw std::runtime_error naming the file and key.
 */
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerial_phri/control/controller_gains.h"
#include "aerial_phri/lockstep/admittance_settings.h"
#include "aerial_phri/lockstep/controller_settings.h"
#include "aerial_phri/lockstep/observer_settings.h"
#include "aerial_phri/lockstep/trajectory_settings.h"
#include "aerial_phri/lockstep/virtual_environment_settings.h"
#include "aerial_phri/model/vehicle_params.h"
#include "aerial_phri/sim/collision_shape.h"
#include "aerial_phri/sim/hand_coupling.h"
#include "aerial_phri/sim/push_schedule.h"
#include "aerial_phri/sim/world_params.h"
#include "aerial_phri/trajectory/timeline.h"
#include "scripted_hand.h"

namespace aerial_phri {
namespace batch {

/// What a user chooses (command line); the files are found under pkg_dir as the launch files do.
struct ScenarioOptions {
  std::string pkg_dir;                     ///< the package (source tree or share directory)
  std::string vehicle = "hexarotor_tilted";
  std::string law = "super_twisting";
  std::string timeline_file;               ///< empty: config/timeline_push_interaction.yaml
  std::string pushes_file;                 ///< empty: config/pushes_interaction.yaml; "none": no pushes
  std::string observer = "momentum";       ///< momentum | acceleration | none
  bool admittance = true;
  bool compliant = true;
  bool disturbance_feedback = true;
  double model_scale = 0.9;                ///< mass and inertia (push_interaction.launch model_scale)
  bool noise = true;
  uint64_t noise_seed = 1;
  double duration = 42.0;                  ///< s of sim time (states t_0 ... t_N, N = duration / period)
  /// Start hovering at `hover_height` (m) with hover rotor speeds and the controller armed, the
  /// timeline replaced by a hold there (a sweep trial needs no take-off); the admittance then
  /// engages after the observer's tare only (engage_after 0).
  bool start_hovering = false;
  double hover_height = 1.0;
  double tare_at = -1.0;                   ///< s: `tare` service call at the first state >= this; < 0: none
  /// The trajectory player fits the timeline to the rotor envelope of a fully-actuated vehicle
  /// (flight.launch gives it the URDF; ~envelope_share, flight.launch envelope_share).
  bool envelope_fit = true;
  double envelope_share = 0.8;
  /// Settings set over the nodes' YAML files, as a launch file's <param> or a sweep's sampled
  /// gain would: "<node>/<key>" (node: controller, observer, admittance, trajectory (the player's
  /// <param>s: envelope_share, envelope_stretch, ...), virtual_environment; key as in its YAML file,
  /// e.g. "admittance/stiffness") -> a YAML value as text ("[30, 30, 30, 1, 1, 1]", "0.8").
  /// A key the node does not read is refused, naming it.
  std::map<std::string, std::string> overrides;
  /// The haptic scenario's virtual environment (launch/haptic.launch `environment`): empty = none,
  /// else config/<vehicle>_haptic_<name>.yaml ("wall", "spring") answered by the core
  /// VirtualEnvironmentParticipant each state (StateSample::haptic_*), fed to the controller when its
  /// haptic mode is on (--set controller/haptic=true); the batch world has no hand coupling yet.
  std::string haptic_environment;
  /// m, body, from the CoM (haptic.launch handle_point); NaN: haptic.launch's default for the vehicle.
  Eigen::Vector3d handle_point_B = Eigen::Vector3d::Constant(std::nan(""));
  /// haptic.launch `hand`: "scripted" = the hand of scripts/haptic_hand.py (the environment file's
  /// hand_script) holds the handle through the simulator's hand coupling; empty or "none": no hand.
  /// Needs haptic_environment.
  std::string hand;
  /// The grip (haptic.launch hand_stiffness N/m, hand_damping N s/m, hand_rotational_stiffness
  /// N m/rad, hand_rotational_damping N m s/rad: the simulator's hand/...); NaN: haptic.launch's
  /// default for the vehicle.
  double hand_stiffness = std::nan("");
  double hand_damping = std::nan("");
  double hand_rotational_stiffness = std::nan("");
  double hand_rotational_damping = std::nan("");
};

struct Scenario {
  ScenarioOptions options;
  // Simulator (multirotor_sim defaults).
  sim::WorldParams world;
  int64_t period_ns = 2000000;
  int steps_per_period = 2;
  int64_t command_delay_ns = 2000000;
  int64_t command_timeout_ns = 200000000;
  sim::PushLimits push_limits;
  VehicleParams vehicle;                 ///< the URDF (the world's physics)
  sim::CollisionShape shape;
  Eigen::Vector3d initial_position_W = Eigen::Vector3d::Zero();
  Eigen::VectorXd initial_rotor_speeds;  ///< empty: 0
  std::vector<sim::Push> pushes;         ///< as the simulator accepts them from push_script.py
  // Participants.
  VehicleParams model;                   ///< the controller's and observer's (scaled)
  GainMap gains;
  lockstep::ControllerSettings controller;  ///< readControllerSettings of the controller's YAML (as the node)
  /// The trajectory player's settings as flight.launch sets them (lockstep::readTrajectorySettings).
  lockstep::TrajectorySettings trajectory;
  Timeline timeline;                     ///< as the player plays it: loaded (or the hold), fitted to the envelope
  bool use_observer = true;
  /// The observer's and the admittance's settings, read by the nodes' own readers
  /// (readObserverSettings, readAdmittanceSettings) with the launch files' overrides.
  lockstep::ObserverSettings observer;
  lockstep::AdmittanceSettings admittance;
  bool use_virtual_environment = false;  ///< options.haptic_environment not empty
  /// The virtual_environment node's settings as haptic.launch gives them (its YAML + handle_point).
  lockstep::VirtualEnvironmentSettings virtual_environment;
  /// The simulator's hand coupling as haptic.launch gives it (sim_vehicle_params hand: {stiffness,
  /// damping, rotational_stiffness, rotational_damping, handle_point}, the rest multirotor_sim's
  /// defaults); set with a haptic environment, engaged only while a hand holds the handle.
  sim::HandCouplingParams hand;
  bool use_hand = false;                 ///< options.hand == "scripted"
  HandScript hand_script;                ///< the scripted hand (haptic_hand.py's ~hand_script)
};

/// haptic.launch's handle_point default for `vehicle` (m, body): (0, 0, -0.10) for the tilted
/// hexarotor, 0 for the Crazyflie; throws for a vehicle haptic.launch does not run.
Eigen::Vector3d hapticHandlePointDefault(const std::string& vehicle);

/// haptic.launch's grip defaults for `vehicle` (hand_stiffness, hand_damping,
/// hand_rotational_stiffness, hand_rotational_damping); throws for a vehicle haptic.launch does not run.
sim::HandCouplingParams hapticHandDefault(const std::string& vehicle);

/// Reads and validates everything; throws std::runtime_error naming the file and key.
Scenario loadScenario(const ScenarioOptions& options);

/// A push as push_script.py sends it (header.stamp = rospy.Time.from_sec(t), duration in s) and
/// multirotor_sim::onPush accepts it; throws naming `what` if the simulator would reject it.
sim::Push makePush(double t, double duration, const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
                   const Eigen::Vector3d& point_B, bool world_frame, const sim::PushLimits& limits,
                   const std::string& what);

}  // namespace batch
}  // namespace aerial_phri
