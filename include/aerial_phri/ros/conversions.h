#pragma once
/**
 * @file conversions.h
 * @brief Message <-> Eigen/core conversions shared by every node (the only place that knows both).
 *
 * Frames (docs/conventions.md): odometry pose in `world` (ENU), twist in the child frame `<ns>/base_link`
 * (FLU); every `wrench/...` message is the wrench acting on the vehicle at the CoM in base_link.
 * Units SI, rotor speeds rad/s by rotor index.
 */
#include <string>

#include <Eigen/Geometry>
#include <aerial_phri/RotorSpeeds.h>
#include <geometry_msgs/Point.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Vector3.h>
#include <geometry_msgs/Wrench.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>

#include "aerial_phri/dynamics/multirotor_state.h"

namespace aerial_phri {
namespace ros_conv {

inline Eigen::Vector3d toEigen(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }
inline Eigen::Vector3d toEigen(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }
/// Not normalised: callers check the norm (a zero quaternion is bad input, not identity).
inline Eigen::Quaterniond toEigen(const geometry_msgs::Quaternion& q) { return {q.w, q.x, q.y, q.z}; }
geometry_msgs::Vector3 toVector3Msg(const Eigen::Vector3d& v);
geometry_msgs::Point toPointMsg(const Eigen::Vector3d& p);
geometry_msgs::Quaternion toQuaternionMsg(const Eigen::Quaterniond& q);

/// Odometry with pose (p_W, q_W_B) in `frame_id` (world) and twist (v_B, omega_B) in the body
/// `child_frame_id`. Covariance diagonals are the given standard deviations squared.
void toOdometryMsg(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W_B, const Eigen::Vector3d& v_B,
                   const Eigen::Vector3d& omega_B, nav_msgs::Odometry* msg, double sigma_p = 0.0,
                   double sigma_att = 0.0, double sigma_v = 0.0, double sigma_omega = 0.0);

/// MultirotorState from odometry (v_W = R_W_B v_B); rotor speeds left empty. False if any field is
/// not finite or the quaternion norm is far from 1 (|q| outside [0.9, 1.1]).
bool fromOdometryMsg(const nav_msgs::Odometry& msg, MultirotorState* x);

/// Pose (p_W, R_W_B: position and attitude in world) and body twist (v_B m/s, omega_B rad/s) of
/// an odometry message, every field checked: false with *why naming the first bad one
/// ("odometry.pose.pose.position.x is not finite", or "odometry.pose.pose.orientation has norm
/// 0.5": |q| must be within 1e-2 of 1; the quaternion is normalised). Shared by every node that
/// consumes odometry, so all reject the same states with the same words.
bool fromOdometryMsg(const nav_msgs::Odometry& msg, Eigen::Vector3d* p_W, Eigen::Matrix3d* R_W_B,
                     Eigen::Vector3d* v_B, Eigen::Vector3d* omega_B, std::string* why);

/// Imu with orientation, body rate and specific force (m/s^2, body frame).
void toImuMsg(const Eigen::Quaterniond& q_W_B, const Eigen::Vector3d& omega_B,
              const Eigen::Vector3d& specific_force_B, sensor_msgs::Imu* msg, double sigma_att = 0.0,
              double sigma_omega = 0.0, double sigma_acc = 0.0);

void toRotorSpeedsMsg(const Eigen::VectorXd& omega, aerial_phri::RotorSpeeds* msg);

/// Why a RotorSpeeds message cannot be used, naming the field; empty if it can. Checks the count
/// (== n), finiteness and sign of every entry (over-limit values are for the caller to clamp).
std::string checkRotorSpeeds(const aerial_phri::RotorSpeeds& msg, int n);
Eigen::VectorXd fromRotorSpeedsMsg(const aerial_phri::RotorSpeeds& msg);

geometry_msgs::Wrench toWrenchMsg(const BodyWrench& w);
BodyWrench fromWrenchMsg(const geometry_msgs::Wrench& w);

}  // namespace ros_conv
}  // namespace aerial_phri
