#pragma once
/**
 * @file wrench_observer.h
 * @brief The wrench observer the node runs: one estimator (MomentumObserver or
 *        AccelerationEstimator, by WrenchObserverParams::mode) plus BiasTare. Publishes the
 *        bias-free estimate of the external wrench on the vehicle (CoM, body frame).
 *
 * Setters -> update(dt) -> const getters, as every core class. Build it with the controller's
 * model: scaledModel(loadVehicleFromUrdfFile(urdf), model_mass_scale, model_inertia_scale).
 */
#include <memory>
#include <string>

#include "aerial_phri/estimation/bias_tare.h"
#include "aerial_phri/estimation/wrench_estimator.h"
#include "aerial_phri/estimation/wrench_observer_params.h"

namespace aerial_phri {

class WrenchObserver {
 public:
  /// Returns nullptr and sets *error (one line naming the parameter) for invalid params or a
  /// model that fails VehicleParams::validate().
  static std::unique_ptr<WrenchObserver> create(const VehicleParams& model,
                                                const WrenchObserverParams& params,
                                                std::string* error = nullptr);

  void setMeasurement(const ObserverMeasurement& m) { measurement_ = m; }
  /// See WrenchEstimator::update(); on success also advances the tare. False: output unchanged,
  /// rejectReason() names the field.
  bool update(double dt);
  bool update(const ObserverMeasurement& m, double dt) {
    setMeasurement(m);
    return update(dt);
  }
  /// Restarts the estimator after a gap in the input: the recursion re-initialises on the next
  /// sample, the filtered residual and the bias are held (no transient: wrench_estimator.h).
  void resetEstimator() { estimator_->restart(); }
  /// The `tare` service: "" if a tare over the next window starts, else why it is refused (the
  /// vehicle is not steady: BiasTare guards, named with their number and parameter).
  std::string requestTare() { return tare_.requestTare(); }
  /// The `tare/force` service: tare over the next window whatever the motion (experts).
  void forceTare() { tare_.forceTare(); }
  void clearBias() { tare_.clear(); }
  /// Live tuning (docs/live_tuning.md): momentum/gain and acceleration/cutoff_hz of `params`
  /// from the next update() on (the estimator's state and the bias are kept; the mode and the
  /// tare settings are not live: they must equal the current ones). Returns "" or why refused
  /// (validate()'s message), keeping the old gains.
  std::string setGains(const WrenchObserverParams& params);

  /// Bias-free estimate on the vehicle at the CoM, body frame (N; N m).
  const BodyWrench& wrench() const { return wrench_; }
  const Eigen::Vector3d& force_B() const { return wrench_.force_B; }
  const Eigen::Vector3d& torque_B() const { return wrench_.torque_B; }
  /// Raw estimate (bias included) and the bias removed from it at the last attitude, body frame.
  const BodyWrench& raw() const { return estimator_->wrench(); }
  const BodyWrench& bias() const { return bias_; }
  /// True if the last update completed a tare.
  bool taredNow() const { return tared_now_; }
  const BiasTare& tare() const { return tare_; }
  const WrenchEstimator& estimator() const { return *estimator_; }
  const WrenchObserverParams& params() const { return params_; }
  const std::string& rejectReason() const { return estimator_->rejectReason(); }

 private:
  WrenchObserver(std::unique_ptr<WrenchEstimator> estimator, const WrenchObserverParams& params,
                 double model_weight)
      : estimator_(std::move(estimator)), params_(params), tare_(params.tare, model_weight) {}

  std::unique_ptr<WrenchEstimator> estimator_;
  WrenchObserverParams params_;
  BiasTare tare_;
  ObserverMeasurement measurement_;
  BodyWrench wrench_, bias_;
  bool tared_now_ = false;
};

}  // namespace aerial_phri
