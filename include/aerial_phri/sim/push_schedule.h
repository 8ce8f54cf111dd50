#pragma once
/**
 * @file push_schedule.h
 * @brief External wrenches people or tests apply to one vehicle (the `push` topic), with the rules
 *        of a hand (DESIGN.md "A push is a hand"): bounded per vehicle, acting only within a
 *        contact stroke of where it started, and pushes from different sources adding up.
 *
 * Shared by the multirotor_sim node and the batch runner (both through OdeWorld), so a batch run
 * applies exactly the rules of a ROS run.
 */
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerial_phri/dynamics/multirotor_state.h"
#include "aerial_phri/model/vehicle_params.h"

namespace aerial_phri {
namespace sim {

/// One push, already validated (the semantics of msg/Push.msg).
struct Push {
  int64_t start_ns = 0;        ///< sim time from which it acts, ns
  int64_t duration_ns = 0;     ///< > 0: acts for that long; 0: held until replaced (or beyond the stroke)
  bool world_frame = true;     ///< force and torque in world (ENU) if true, else body (FLU)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< N, in the frame above
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< N m, pure couple, in the frame above
  Eigen::Vector3d point_B = Eigen::Vector3d::Zero(); ///< m, application point, body, from the CoM
  bool isZero() const { return force.isZero(0.0) && torque.isZero(0.0); }
};

/**
 * @brief What a push must respect to be accepted, and how far the hand follows, for one vehicle.
 *
 * A push beyond a limit is REJECTED whole (not clipped): a clipped push would act with a wrench
 * nobody asked for, and rejecting is what the simulator does with every other absurd input. The
 * host names the parameter and both numbers in its warning (check()).
 */
struct PushLimits {
  double max_force = 500.0;      ///< N, |force| above this is rejected (default: pushLimitsForVehicle())
  double max_torque = 100.0;     ///< N m, |couple| above this is rejected (default: pushLimitsForVehicle())
  double max_point = 5.0;        ///< m, |point| from the CoM
  double max_duration = 1e4;     ///< s
  /// m, >= 0: a push acts while the CoM has moved at most this far along the push's force (world
  /// direction now) from where it was when the push started acting; beyond, the push stops (a
  /// hand cannot keep up with a vehicle escaping along its push). Motion across the force (a
  /// vehicle landing or sliding sideways under a held push) and back toward the hand do not count;
  /// a couple without force counts the whole distance. 0 = unbounded.
  double contact_stroke = 0.5;
  std::string validate() const;  ///< names the field (push/max_force ...), empty if valid

  /// Why `p` (duration in s) breaks a limit, naming the field and both numbers; empty if it does
  /// not. Checks finiteness too. `prefix` is prepended to field names (e.g. "~push/").
  std::string check(const Push& p, double duration_s, const std::string& prefix = "") const;
};

/// How per-vehicle push limits are derived when a vehicle does not set them.
struct PushLimitRatios {
  /// -, > 0: max |force| = this x the vehicle's weight m g0 (g0 = 9.81 m/s^2 whatever the world's
  /// gravity, so a free-floating test keeps sensible limits). 3: a person may push three times the
  /// weight (well past what any of the vehicles can resist: the hexarotor's lateral envelope at
  /// hover is +-0.25 m g), while the Crazyflie's 2 N (7 m g) of issue 16 is refused.
  double force_per_weight = 3.0;
  /// -, > 0: max |couple| = this x the largest torque the rotors can exert about any body axis
  /// while holding the other wrench components at hover (hoverWrenchEnvelope).
  double torque_per_authority = 3.0;
  std::string validate() const;
};

/// Limits for a vehicle: `base` with max_force and max_torque from `ratios` (the vehicle's mass
/// and hover torque envelope; see PushLimitRatios). Throws ModelError if there is no hover.
PushLimits pushLimitsForVehicle(const VehicleParams& vehicle, const PushLimitRatios& ratios, PushLimits base = {});

/// Something the host should tell the user about (PushSchedule::takeEvents()).
struct PushEvent {
  enum Kind { kBeyondStroke };
  Kind kind = kBeyondStroke;
  std::string source;       ///< who pushed (publisher node name; "" for an unnamed source)
  int64_t start_ns = 0;     ///< the push's start
  int64_t t_ns = 0;         ///< sim time it stopped acting
  double distance = 0.0;    ///< m, CoM along the push from where it started acting (contact_stroke)
  double stroke = 0.0;      ///< m, the contact stroke it went beyond
};

/**
 * @brief The pushes of one vehicle over time, one schedule per source.
 *
 * Per source (the publisher's node name in ROS; the scripted pushes of a scenario are one source):
 * at time t the push with the latest start <= t is the one in force (a new push from that source
 * replaces only that source's previous one from its start; a zero wrench releases); a push with
 * positive duration stops acting at start + duration; a push stops for good when the CoM gets
 * farther than contact_stroke along the push from its anchor, the CoM position at the first step
 * it acted (PushLimits::contact_stroke). A
 * push that replaces one of the same source still in contact keeps that contact's anchor (the
 * same hand pushing on: streaming pushes do not let a hand follow).
 * The wrench acting is the sum over the sources (summed in source-name order, so the result does
 * not depend on which message arrived first).
 */
class PushSchedule {
 public:
  /// Adds a push from `source` (start times may be in the past or the future).
  void add(const Push& push, const std::string& source = "");

  /// m, >= 0 (0 = unbounded): see PushLimits::contact_stroke. Applies to pushes acting from now on.
  void setContactStroke(double stroke_m) { stroke_ = stroke_m; }
  double contactStroke() const { return stroke_; }

  /// Wrench at the CoM in the body frame acting at sim time t_ns on a body with CoM p_W (m, world)
  /// at attitude R_W_B: the sum over sources. Anchors pushes starting to act, stops pushes beyond
  /// the stroke (an event each), drops pushes a later-starting one of their source replaced.
  BodyWrench wrenchAt(int64_t t_ns, const Eigen::Matrix3d& R_W_B, const Eigen::Vector3d& p_W);

  /// The source's hand left (its publisher is gone): its held pushes (duration 0) end at t_ns, and
  /// those starting at or after t_ns never act (each becomes a release at its start, so it still
  /// ends what it would have replaced there); its pushes with a duration keep it (what a hand
  /// scheduled for a time runs out as scheduled). Returns true if a held push with a non-zero
  /// wrench, not stopped by the stroke, was in force or pending at t_ns (something was let go).
  bool letGo(const std::string& source, int64_t t_ns);

  /// The push of `source` in force at t_ns as of the last wrenchAt(), or nullptr.
  const Push* activeAt(int64_t t_ns, const std::string& source = "") const;

  /// Events since the last call (oldest first).
  std::vector<PushEvent> takeEvents();

  void clear() { sources_.clear(); }
  size_t size() const;           ///< pushes held, all sources
  size_t sources() const { return sources_.size(); }

 private:
  struct Entry {
    Push push;
    bool anchored = false;       // acted at least once; anchor_W is where the CoM was then
    bool beyond_stroke = false;  // stopped for good by the stroke
    Eigen::Vector3d anchor_W = Eigen::Vector3d::Zero();
  };
  /// The entry of `list` in force at t_ns (not the stroke), or nullptr.
  static const Entry* inForce(const std::vector<Entry>& list, int64_t t_ns);

  std::map<std::string, std::vector<Entry>> sources_;  // each sorted by start; equal starts keep arrival order
  double stroke_ = 0.5;
  std::vector<PushEvent> events_;
};

}  // namespace sim
}  // namespace aerial_phri
