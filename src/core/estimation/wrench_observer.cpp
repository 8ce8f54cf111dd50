#include "aerial_phri/estimation/wrench_observer.h"

#include "aerial_phri/estimation/acceleration_estimator.h"
#include "aerial_phri/estimation/momentum_observer.h"

namespace aerial_phri {

std::unique_ptr<WrenchObserver> WrenchObserver::create(const VehicleParams& model,
                                                       const WrenchObserverParams& params,
                                                       std::string* error) {
  std::string why = params.validate();
  if (why.empty()) {
    const std::string m = model.validate();
    if (!m.empty()) why = "vehicle model: " + m;
  }
  if (!why.empty()) {
    if (error) *error = why;
    return nullptr;
  }
  // The force residual is filtered in the frame its bias is held (wrench_estimator.h), unless
  // tare/residual_frame says otherwise (wrench_observer_params.h: quadrotors).
  const ForceFrame frame = params.tare.residualFrame() == "world" ? ForceFrame::kWorld : ForceFrame::kBody;
  std::unique_ptr<WrenchEstimator> est;
  if (params.mode == "acceleration")
    est.reset(new AccelerationEstimator(model, params.acceleration_cutoff_hz, kGravity, frame));
  else
    est.reset(new MomentumObserver(model, params.momentum_gain, kGravity, frame));
  return std::unique_ptr<WrenchObserver>(new WrenchObserver(std::move(est), params, model.mass * kGravity));
}

std::string WrenchObserver::setGains(const WrenchObserverParams& params) {
  WrenchObserverParams p = params_;
  p.momentum_gain = params.momentum_gain;
  p.acceleration_cutoff_hz = params.acceleration_cutoff_hz;
  const std::string error = p.validate();
  if (!error.empty()) return error;
  params_ = p;
  if (auto* m = dynamic_cast<MomentumObserver*>(estimator_.get())) m->setGain(p.momentum_gain);
  if (auto* a = dynamic_cast<AccelerationEstimator*>(estimator_.get())) a->setCutoffHz(p.acceleration_cutoff_hz);
  return "";
}

bool WrenchObserver::update(double dt) {
  tared_now_ = false;
  if (!estimator_->update(measurement_, dt)) return false;
  const ObserverMeasurement& m = measurement_;
  // dt == 0 (first sample, republished state) weighs nothing in the tare's averages.
  TareSample s;
  s.dt = dt;
  s.p_W = m.p_W;
  s.R_W_B = m.R_W_B;
  s.v_B = m.v_B;
  s.omega_B = m.omega_B;
  s.raw_B = estimator_->wrench();
  s.rotor_force_B = estimator_->rotorForce_B();
  tared_now_ = tare_.update(s);
  bias_ = tare_.count() > 0 ? tare_.bias_B(m.R_W_B) : BodyWrench();
  wrench_.force_B = estimator_->force_B() - bias_.force_B;
  wrench_.torque_B = estimator_->torque_B() - bias_.torque_B;
  return true;
}

}  // namespace aerial_phri
