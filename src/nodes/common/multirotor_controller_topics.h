#pragma once
/**
 * @file multirotor_controller_topics.h
 * @brief Default (relative) topic and service names of every aerial_phri node (controller,
 *        trajectory, wrench observer, admittance, bridge), in one place (docs/conventions.md topic contract). Push the nodes into a vehicle namespace
 *        (`/hex`) and remap there; never hard-code an absolute name.
 */
namespace aerial_phri {
namespace topics {

constexpr const char* kOdometry = "odometry";                  // nav_msgs/Odometry, in
constexpr const char* kImu = "imu";                            // sensor_msgs/Imu, in
constexpr const char* kReference = "reference";                // MultiDOFJointTrajectory, in
constexpr const char* kReferenceNominal = "reference/nominal";  // MultiDOFJointTrajectory, out
constexpr const char* kMotorCommand = "motor_speed/command";   // aerial_phri/RotorSpeeds, out
constexpr const char* kControllerStatus = "controller/status";  // std_msgs/String, out, latched
constexpr const char* kControllerState = "controller/state";    // aerial_phri/ControllerStatus, out, latched
constexpr const char* kTakeoff = "takeoff";                    // std_srvs/Trigger
constexpr const char* kLand = "land";                          // std_srvs/Trigger
constexpr const char* kMotorMeasured = "motor_speed/measured";  // aerial_phri/RotorSpeeds
constexpr const char* kWrenchEstimate = "wrench/estimate";     // WrenchStamped, on the vehicle, CoM, body
constexpr const char* kWrenchEstimateUntared = "wrench/estimate/untared";  // WrenchStamped, before the tare's bias is removed
constexpr const char* kWrenchBias = "wrench/bias";             // WrenchStamped, tared bias, CoM, body
constexpr const char* kTare = "tare";                          // std_srvs/Trigger (observer): only when steady
constexpr const char* kTareForce = "tare/force";               // std_srvs/Trigger (observer): unconditionally
constexpr const char* kAttitudeThrust = "command/attitude_thrust";  // aerial_phri/AttitudeThrust, out
constexpr const char* kHapticWrenchDesired = "haptic/wrench_desired";  // WrenchStamped, on the hand
constexpr const char* kHapticRenderedMask = "haptic/rendered_mask";    // std_msgs/String (YAML), latched

}  // namespace topics
}  // namespace aerial_phri
