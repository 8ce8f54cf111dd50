#pragma once
/**
 * @file admittance_settings.h
 * @brief Every setting the admittance participant's behaviour uses (the admittance node's
 *        private parameters: config/<vehicle>_admittance.yaml plus what flight.launch sets with
 *        <param>), and the one reader both hosts call: the node through RosParamSource(pnh), the
 *        batch runner through a YamlParamSource of the same files. No setting is parsed twice.
 */
#include <string>

#include "aerial_phri/common/param_source.h"
#include "aerial_phri/interaction/admittance_engagement.h"
#include "aerial_phri/interaction/admittance_params.h"

namespace aerial_phri {
namespace lockstep {

struct AdmittanceSettings {
  /// mass, stiffness, damping | damping_ratio, force_deadband, torque_deadband,
  /// max_displacement, max_velocity, max_force, max_torque (admittance_params.h).
  /// shape_roll_pitch is not a key: the host sets it from the URDF (fully actuated iff
  /// rank [F; H] = 6).
  AdmittanceParams params;
  /// `compliant`: the start mode (true: comply; false: stiff). flight.launch sets it.
  bool compliant = true;
  /// `engage_after`, `wait_for_tare`, `require_controller_state`, `airborne_height`,
  /// `ground_height` (admittance_engagement.h).
  AdmittanceEngagementParams engagement;
  /// `estimate_timeout`: s of sim time; an older estimate is missing, i.e. zero, in (0, 1].
  double estimate_timeout = 0.05;
  /// `estimate_wait`: s of wall time the node waits at most for the observer's answer to
  /// t_{k-1}, in (0, 5]. Transport only (a batch run is never late).
  double estimate_wait = 0.25;
  /// `lockstep`: true: the answer to t_k waits for the inputs stamped t_{k-1}; false (the
  /// simulator paced to the wall clock): never wait, use the newest inputs stamped before t_k.
  bool lockstep = true;

  /// Empty if valid, else one line naming the key and the number.
  std::string validate() const;
  /// One line for the start-up log: axes shaped, K, zeta, start mode, when it engages.
  std::string describe() const;
};

/// Reads every key above from `src` (a missing key keeps the default); throws
/// std::runtime_error naming src.where() and the key for a wrong type or invalid value (the
/// messages of AdmittanceParams::validate() and AdmittanceEngagementParams::validate()).
AdmittanceSettings readAdmittanceSettings(const ParamSource& src);

}  // namespace lockstep
}  // namespace aerial_phri
