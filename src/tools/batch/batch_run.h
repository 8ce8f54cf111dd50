#pragma once
/**
 * @file batch_run.h
 * @brief One lockstep run of a Scenario without ROS: the ODE world, sensor noise and delayed rotor
 *        commands as multirotor_sim runs them, and the nodes' own core participants (aerial_phri/lockstep/).
 *
 * Order per control period (multirotor_sim.cpp run(), stepPeriod()):
 *  1. the state of t_k is built: the true state read, sensor noise drawn (always, in a fixed
 *     order: position, attitude, velocity, body rate, accelerometer);
 *  2. every participant answers t_k from that state and the others' outputs stamped t_{k-1}:
 *     controller (rotor command), trajectory (reference/nominal; its takeoff / land requests
 *     reach the controller after its answer, as the blocking service call does), observer
 *     (wrench/estimate, wrench/bias on a tare), admittance (reference), virtual environment
 *     (haptic/wrench_desired, in a haptic scenario), the scripted hand (hand/pose, --hand
 *     scripted: the world's hand coupling applies it from the step that starts at t_k);
 *  3. the answers are delivered (stamped t_k) and the command queued to act at t_k + delay;
 *  4. physics steps to t_{k+1}, popping the command due at each step.
 * multirotor_sim builds the t_0 state once before its loop (waitForParticipants) and again in it:
 * one set of noise draws is discarded before t_0 here too.
 */
#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "aerial_phri/dynamics/multirotor_state.h"
#include "aerial_phri/sim/sensor_noise.h"
#include "aerial_phri/trajectory/trajectory_point.h"
#include "batch_scenario.h"

namespace aerial_phri {
namespace batch {

/// What a run shows at each state t_k (after every participant answered it).
struct StateSample {
  int64_t t_ns = 0;
  sim::SensorReading odometry;          ///< the published odometry (noisy): p_W, q_W_B, v_B, omega_B
  MultirotorState truth;                ///< the true state (v_W in world)
  BodyWrench external_mean_B;           ///< wrench/true: mean external wrench over [t_{k-1}, t_k)
  BodyWrench push_B;                    ///< the push acting in the last physics step
  TrajectoryPoint nominal;              ///< reference/nominal answering t_k
  TrajectoryPoint reference;            ///< what the controller will fly (admittance output or nominal)
  BodyWrench estimate_B;                ///< wrench/estimate answering t_k (zero without observer)
  BodyWrench estimate_untared_B;        ///< wrench/estimate/untared: the same before the tare's bias is removed
  Eigen::VectorXd command;              ///< motor_speed/command answering t_k, rad/s
  bool armed = false;
  bool allocation_saturated = false;    ///< the allocator clipped the demand of this answer
  bool tared = false;                   ///< the observer completed a tare with this answer
  /// haptic/wrench_desired answering t_k (the virtual environment's wrench ON THE HAND, world; zero
  /// without one); the controller takes it only in its haptic mode.
  Eigen::Vector3d haptic_force_W = Eigen::Vector3d::Zero();   ///< N
  Eigen::Vector3d haptic_torque_W = Eigen::Vector3d::Zero();  ///< N m
};

/// Where a run's time goes (thread CPU time would need a syscall per period: steady clock, s).
struct RunTiming {
  double physics_s = 0.0;       ///< stepping the ODE world (with the command queue)
  double participants_s = 0.0;  ///< the state (noise) and every participant's answer
  int64_t periods = 0;
};

/// Runs states t_0 ... t_N (N = duration / period) and calls on_state for each; returns the
/// number of states. on_state returning false stops the run early. Throws std::runtime_error for
/// a scenario the nodes would refuse at start-up.
int64_t runScenario(const Scenario& scenario, const std::function<bool(const StateSample&)>& on_state,
                    RunTiming* timing = nullptr);

}  // namespace batch
}  // namespace aerial_phri
