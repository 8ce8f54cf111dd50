#pragma once
/**
 * @file haptic_renderer.h
 * @brief Haptic rendering of the flying haptic interface (the haptic-interface paper, pseudostatics): from the
 *        wrench the vehicle shall exert ON THE HAND at the handle point, the wrench the rotors
 *        must add on the vehicle (at the CoM, body frame) on top of what the flight law demands
 *        (the law carries the vehicle's own weight).
 *
 * Pseudostatics (the haptic-interface paper, corrected in docs/conventions.md): with the hand at rest the rotors'
 * extra force F and torque tau balance the hand's reaction, so the hand feels F and the couple
 * M = tau - P x F, P the handle point (body, from the CoM). Hence tau = M + P x F.
 *
 *  - Fully actuated (rank [F; H] = 6, e.g. the tilted hexarotor): all six components.
 *  - Quadrotor (thrust only along body z): f_z and m_z always; the lateral pairs are coupled
 *    (the haptic-interface paper: "f_y OR m_x; f_x OR m_y"), chosen by QuadLateral:
 *      kForce (default): f_x, f_y rendered; the vehicle tilts its thrust towards them (the flight
 *        law's force includes them) and the rotors add the lever torque P x F so the handle
 *        force balances: tau = (-p_z f_y, p_z f_x, m_z) for P = (0, 0, p_z). Needs a grip that
 *        lets the vehicle pivot about the handle. m_x, m_y are not rendered.
 *      kMoment: m_x, m_y rendered as a couple (tau_x = m_x, tau_y = m_y, a firm grip holds the
 *        attitude); f_x, f_y are not rendered (no lateral force).
 *    Components that are not rendered are set to zero in the demand and reported in
 *    renderedMask(); nothing pretends them.
 *
 * API: setDesiredWrench -> update() -> getters. Non-finite input makes update() return false,
 * zeroes the output and names the field in rejectReason(). Units N, N m; frames in the names.
 */
#include <array>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace aerial_phri {

struct HapticRendererParams {
  enum class QuadLateral { kForce, kMoment };
  /// From the vehicle model (the controller's law: !isUnderactuated()).
  bool fully_actuated = true;
  /// haptic_handle_point: m, body frame, from the CoM; |.| <= 2 m. Must equal the grip point
  /// the hand coupling (simulator) or the real handle uses.
  Eigen::Vector3d handle_point_B = Eigen::Vector3d::Zero();
  /// haptic_quad_lateral: force | moment (quadrotor only).
  QuadLateral quad_lateral = QuadLateral::kForce;
  /// haptic_max_force, max_torque: |desired| above this is absurd: rejected (N / N m, > 0).
  double max_force = 50.0;
  double max_torque = 5.0;

  /// Empty if valid, else e.g. "`haptic_max_force` must be > 0, got 0".
  std::string validate() const;
  /// "force" | "moment" -> quad_lateral; false for anything else.
  bool setQuadLateral(const std::string& name);
};

class HapticRenderer {
 public:
  /// Order of renderedMask(): f_x, f_y, f_z, m_x, m_y, m_z (body frame, on the hand).
  static constexpr const char* kComponentNames[6] = {"f_x", "f_y", "f_z", "m_x", "m_y", "m_z"};
  using Mask = std::array<bool, 6>;

  /// Throws std::invalid_argument with validate()'s message.
  explicit HapticRenderer(const HapticRendererParams& params);

  /// Desired wrench on the hand at the handle point, body frame: force N, couple N m.
  void setDesiredWrench(const Eigen::Vector3d& force_on_hand_B, const Eigen::Vector3d& couple_on_hand_B);
  bool update();

  /// The wrench the rotors must add on the vehicle, at the CoM, body frame (N, N m).
  const Eigen::Vector3d& rotorForce_B() const { return rotor_force_B_; }
  const Eigen::Vector3d& rotorTorque_B() const { return rotor_torque_B_; }
  /// What the hand will feel at the handle point (the rendered part of the desired wrench;
  /// unrendered components are zero), body frame.
  const Eigen::Vector3d& renderedForce_B() const { return rendered_force_B_; }
  const Eigen::Vector3d& renderedCouple_B() const { return rendered_couple_B_; }
  /// Which components are rendered (fixed by the parameters).
  const Mask& renderedMask() const { return mask_; }
  /// True if the last desired wrench had a non-zero component that is not rendered (|.| >
  /// 1e-9): the node warns about it by name.
  bool droppedComponents() const { return dropped_; }
  /// "m_x, m_y" (comma-separated names of the unrendered components; empty if none).
  std::string unrenderedNames() const;
  const std::string& rejectReason() const { return reject_reason_; }
  const HapticRendererParams& params() const { return params_; }

 private:
  HapticRendererParams params_;
  Mask mask_{};
  Eigen::Vector3d desired_force_B_ = Eigen::Vector3d::Zero(), desired_couple_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotor_force_B_ = Eigen::Vector3d::Zero(), rotor_torque_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rendered_force_B_ = Eigen::Vector3d::Zero(), rendered_couple_B_ = Eigen::Vector3d::Zero();
  bool dropped_ = false;
  std::string reject_reason_;
};

}  // namespace aerial_phri
