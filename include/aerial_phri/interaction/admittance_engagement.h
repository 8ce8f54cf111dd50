#pragma once
/**
 * @file admittance_engagement.h
 * @brief When the admittance may shape the reference (issue 16, "Observer and admittance only
 *        when flying"): only while the controller is armed and flies the reference, the vehicle
 *        is airborne and the observer has tared. Otherwise the reference returns to the nominal
 *        one: smoothly while airborne, at once on the ground.
 *
 * Why: on the ground the observer reads the ground reaction (28.7 N on the hexarotor) as a push;
 * shaping it saturated the reference at nominal + 0.3 m and the next take-off overshot to
 * 1.243 m. The rule is written once here; the core admittance participant
 * (src/core/lockstep/admittance_participant.cpp), which the admittance node and the batch
 * runner both run, calls it.
 *
 * Inputs, for the answer to state t_k (lockstep: each from what is known before t_k):
 *  - the controller's mode: the newest `controller/state` stamped before t_k (kNone: none came);
 *  - tared: the observer's bias is in use (wrench/bias stamped before t_k, if ~wait_for_tare);
 *  - t_k - t_0 (s) and the odometry height z_W of state t_k (m, world, ENU: z up);
 *  - whether the estimate the admittance is about to use is above its deadband
 *    (Admittance::wrenchAboveDeadband()).
 *
 * Rule (each term named in reason() when it is false):
 *   ready   = flies_reference && airborne && tared && t_k - t_0 >= engage_after
 *   engaged = ready && (engaged at t_{k-1} || the estimate is within the deadband)
 *   flies_reference = mode == armed, or (no controller state came && !require_controller_state)
 * It engages into a quiet estimate only, and then stays engaged while ready: engaging into a
 * non-zero estimate would step the shaped reference's input. After a touchdown the observer
 * still carries the ground reaction when the vehicle lifts off (the hexarotor's momentum
 * observer: 28.6 N on the ground, 14 N at 0.1 m, 6 N a second later); shaping that as a push
 * lifted the reference 0.25 m above the nominal during the climb (a 212 mm overshoot). A person
 * holding the vehicle through take-off likewise engages it when they let go. In mode landing,
 * failsafe, blind failsafe, crashed, geofence and disarmed: the controller flies its own
 * descent or hold (or nothing) and `reference` would only be met again at the next take-off.
 *
 * Airborne (a physical rule, not a time): the height of the body origin above a ground
 * reference, h = z_W - z_ground. Airborne once h > airborne_height; on the ground again once
 * h < airborne_height / 2 (the hysteresis keeps sensor noise, sigma 1 mm, and a bounce at
 * touchdown from toggling it). The ground reference is ~ground_height if given; else the height
 * of the latest state answered while the controller was disarmed (it sits on the ground with the
 * rotors off: where it took off from, wherever that is); else, while no controller state came and
 * none is required, the first state's height (the admittance run alone starts on the ground, as
 * every launch does). With no ground reference at all (the controller was armed before this
 * admittance ever saw it disarmed: an admittance restarted in flight, a batch run that starts
 * hovering) the vehicle counts as airborne once a controller state came (the mode then decides).
 *
 * Return to the nominal reference when not engaged (action()):
 *  - kDecay (airborne, or the controller flies the reference): no input, the displacement decays
 *    along the admittance's own mass-spring-damper (critically damped on every shipped axis: no
 *    jump, no overshoot; the hexarotor's 5 cm offset is < 1 mm after 2.5 s). A land request
 *    mid-push thus never steps `reference`; the controller descends from where the vehicle is.
 *  - kReset (on the ground and the controller does not fly the reference): the state is zeroed,
 *    the reference is the nominal one at once. Nothing can be kicked: no law flies it, and the
 *    next take-off starts from the nominal reference with no stored offset or rate.
 *
 * API (as WrenchController): setters -> update() -> const getters. Units SI, heights in world z.
 */
#include <cmath>
#include <limits>
#include <string>

namespace aerial_phri {

class Admittance;

/// The flight controller's mode as `controller/state` names it (msg/ControllerStatus.msg).
enum class ControllerMode {
  kNone,           ///< no controller state yet
  kDisarmed,       ///< "disarmed": rotors off
  kArmed,          ///< "armed": flies `reference`
  kLanding,        ///< "landing": its own descent
  kFailsafe,       ///< "failsafe": its own descent
  kBlindFailsafe,  ///< "blind_failsafe": open loop, then off
  kCrashed,        ///< "crashed": rotors off
  kGeofence,       ///< "geofence": its own hold, then land
  kOther,          ///< a name this build does not know: treated as not flying the reference
};

/// The mode for `name` (e.g. "armed" -> kArmed). False and *mode = kOther for an unknown name.
bool controllerModeFromName(const std::string& name, ControllerMode* mode);
/// "none", "disarmed", "armed", ..., "other".
const char* controllerModeName(ControllerMode mode);

/// The engagement settings (private parameters of the admittance node, config/<vehicle>_admittance.yaml).
struct AdmittanceEngagementParams {
  /// `~engage_after`: s of sim time from the first state before which it never engages, >= 0.
  double engage_after = 0.0;
  /// `~wait_for_tare`: engage only once the observer has tared (its bias removes the model error).
  bool wait_for_tare = false;
  /// `~require_controller_state`: true: engage only once a controller published controller/state
  /// (and then only while armed); false: while none came, fly as if armed (an admittance run
  /// without a controller). A state that does come is always obeyed.
  bool require_controller_state = true;
  /// `~airborne_height`: m above the ground reference the body origin must rise to count as
  /// airborne, (0, 10]; on the ground again below half of it.
  double airborne_height = 0.1;
  /// `~ground_height`: world z (m) of the body origin when the vehicle rests on the ground, in
  /// [-1e4, 1e4]; NaN (default): learnt while disarmed (see the file comment).
  double ground_height = std::numeric_limits<double>::quiet_NaN();

  /// Empty if valid, else e.g. "`airborne_height` must be in (0, 10] m, got 0".
  std::string validate() const;
};

class AdmittanceEngagement {
 public:
  enum class Action {
    kShape,  ///< engaged: the admittance complies with the estimate
    kDecay,  ///< not engaged: no input, the displacement decays smoothly
    kReset,  ///< not engaged, on the ground: displacement and rate zeroed
  };

  /// Throws std::invalid_argument with validate()'s message.
  explicit AdmittanceEngagement(const AdmittanceEngagementParams& params);

  // --- setters: the inputs of the answer to state t_k ------------------------------------------
  /// The newest controller/state stamped before t_k (kNone while none came).
  void setControllerMode(ControllerMode mode) { mode_ = mode; }
  /// The observer's tare is in use (ignored unless wait_for_tare).
  void setTared(bool tared) { tared_ = tared; }
  /// The estimate for this answer is above the admittance's deadband (wrenchAboveDeadband()).
  void setWrenchActive(bool active) { wrench_active_ = active; }
  /// t_k - t_0 (s) and the odometry height z_W (m, world) of state t_k. A non-finite z keeps the
  /// last airborne decision (and teaches no ground).
  void setState(double time_since_first, double z_W) {
    time_ = time_since_first;
    z_W_ = z_W;
  }

  // --- update ------------------------------------------------------------------------------------
  /// Decides engaged(), airborne(), action() and reason() from the inputs. Always succeeds.
  void update();

  /// Applies the decision to the admittance before its update(dt) (after its setWrench, which
  /// setWrenchActive reflects): compliant iff engaged and the commanded mode (`compliant`, the
  /// ~compliant service) is compliant; reset on kReset.
  void apply(bool compliant, Admittance* admittance) const;

  // --- getters -----------------------------------------------------------------------------------
  bool engaged() const { return engaged_; }
  Action action() const { return action_; }
  /// True when engaged() differs from the previous update (and on the first update).
  bool changed() const { return changed_; }
  /// True when the reason (its kind: engaged, not flying, no controller state, on the ground,
  /// untared, before engage_after, wrench above the deadband) differs from the previous update.
  bool reasonChanged() const { return reason_changed_; }
  /// True on the first kReset after any other action (the node logs it once per ground phase).
  bool resetStarted() const { return reset_started_; }
  bool airborne() const { return airborne_; }
  /// The controller flies `reference` (see the file comment).
  bool fliesReference() const;
  bool haveGround() const { return std::isfinite(ground_W_); }
  /// World z of the ground reference, m (NaN: none yet).
  double groundHeight_W() const { return ground_W_; }
  /// Height above the ground reference at the last update, m (NaN without one).
  double heightAboveGround() const { return height_; }
  /// "engaged", or why not, naming the input and the numbers, e.g. "on the ground: 0.012 m above
  /// the ground reference (airborne above ~airborne_height 0.1 m)".
  const std::string& reason() const { return reason_; }
  const AdmittanceEngagementParams& params() const { return params_; }

 private:
  AdmittanceEngagementParams params_;
  ControllerMode mode_ = ControllerMode::kNone;
  bool tared_ = false, wrench_active_ = false;
  double time_ = 0.0, z_W_ = std::numeric_limits<double>::quiet_NaN();
  double ground_W_ = std::numeric_limits<double>::quiet_NaN();
  double height_ = std::numeric_limits<double>::quiet_NaN();
  bool first_ = true, first_state_seen_ = false;
  bool airborne_ = false, engaged_ = false, changed_ = false, reset_started_ = false;
  Action action_ = Action::kDecay;
  int why_ = -1;  // the kind of reason_, for reasonChanged()
  bool reason_changed_ = false;
  std::string reason_;
};

}  // namespace aerial_phri
