#pragma once
/**
 * @file multirotor_controller_clock.h
 * @brief Clock checks shared by the lockstep participants (controller, trajectory player).
 *
 * The simulator publishes /clock t_k before the state t_k, but on another connection: roscpp
 * delivers /clock on its internal thread, so a participant may see the state first. A state
 * stamp ahead of ros::Time::now() is therefore given a short wall-clock wait before it is called
 * future-stamped; a genuine one is reached within the delivery latency, a foreign one never (in
 * lockstep the simulator cannot advance while a participant has not answered).
 */
#include <chrono>
#include <thread>

#include <ros/ros.h>

namespace aerial_phri {

/// Waits up to wait_s of wall time until pred() holds; returns its last value.
template <class Pred>
bool waitForClock(Pred pred, double wait_s) {
  if (pred()) return true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (std::chrono::steady_clock::now() < deadline && ros::ok()) {
    std::this_thread::sleep_for(std::chrono::microseconds(20));
    if (pred()) return true;
  }
  return false;
}

/// True if ros::Time::now() + tolerance_s reaches `stamp` within wait_s of wall time.
inline bool clockReaches(const ros::Time& stamp, double tolerance_s, double wait_s) {
  const ros::Duration tol(tolerance_s);
  return waitForClock([&] { return ros::Time::now() + tol >= stamp; }, wait_s);
}

/// The wall time a stamp may wait for the clock (see the file comment).
inline double clockWaitFor(const ros::Time& stamp, bool have_newest, const ros::Time& newest,
                           double max_state_step_s, double next_wait_s, double far_wait_s) {
  return (!have_newest || (stamp - newest).toSec() <= max_state_step_s) ? next_wait_s : far_wait_s;
}

/// True if ros::Time::now() goes more than jump_s below `before` within wait_s of wall time
/// (the clock itself went back: a restarted simulator or bag, not one old message).
inline bool clockWentBack(const ros::Time& before, double jump_s, double wait_s) {
  return waitForClock([&] { return (before - ros::Time::now()).toSec() > jump_s; }, wait_s);
}

}  // namespace aerial_phri
