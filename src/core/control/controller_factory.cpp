#include "aerial_phri/control/controller_factory.h"

#include <sstream>

#include "aerial_phri/control/cascaded_pid_controller.h"
#include "aerial_phri/control/feedback_linearization_controller.h"
#include "aerial_phri/control/geometric_controller.h"
#include "aerial_phri/control/super_twisting_controller.h"
#include "aerial_phri/model/allocation_matrix.h"

namespace aerial_phri {
namespace {

int allocationRank(const VehicleParams& model) {
  const AllocationMatrix A(model);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A.matrix());
  const Eigen::VectorXd& sv = svd.singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv(i) > 1e-9 * sv(0);
  return rank;
}

template <typename Gains, typename Law>
std::unique_ptr<WrenchController> build(const VehicleParams& model, const GainMap& values,
                                        std::string* error) {
  Gains g;
  const std::string e = g.fromMap(values);
  if (!e.empty()) {
    *error = e;
    return nullptr;
  }
  return std::make_unique<Law>(model, g);
}

}  // namespace

namespace {

template <class Gains>
std::string checkGains(const GainMap& values) {
  Gains g;
  const std::string e = g.fromMap(values);
  return e.empty() ? g.validate() : e;
}

template <class Gains, class Law>
bool trySet(WrenchController* law, const GainMap& values, std::string* error) {
  Law* l = dynamic_cast<Law*>(law);
  if (!l) return false;
  Gains g = l->gains();
  *error = g.fromMap(values);
  if (error->empty()) *error = g.validate();
  if (error->empty()) l->setGains(g);
  return true;
}

}  // namespace

GainMap controllerGains(const WrenchController& law) {
  if (auto* l = dynamic_cast<const CascadedPidController*>(&law)) return l->gains().toMap();
  if (auto* l = dynamic_cast<const GeometricController*>(&law)) return l->gains().toMap();
  if (auto* l = dynamic_cast<const FeedbackLinearizationController*>(&law)) return l->gains().toMap();
  if (auto* l = dynamic_cast<const SuperTwistingController*>(&law)) return l->gains().toMap();
  return GainMap();
}

std::string checkControllerGains(const std::string& law_name, const GainMap& gains) {
  if (law_name == CascadedPidGains::kLaw) return checkGains<CascadedPidGains>(gains);
  if (law_name == GeometricGains::kLaw) return checkGains<GeometricGains>(gains);
  if (law_name == FeedbackLinearizationGains::kLaw) return checkGains<FeedbackLinearizationGains>(gains);
  if (law_name == SuperTwistingGains::kLaw) return checkGains<SuperTwistingGains>(gains);
  return "unknown law `" + law_name + "`";
}

std::string setControllerGains(WrenchController* law, const GainMap& gains) {
  std::string e;
  if (trySet<CascadedPidGains, CascadedPidController>(law, gains, &e) ||
      trySet<GeometricGains, GeometricController>(law, gains, &e) ||
      trySet<FeedbackLinearizationGains, FeedbackLinearizationController>(law, gains, &e) ||
      trySet<SuperTwistingGains, SuperTwistingController>(law, gains, &e))
    return e;
  return "this law has no live gains";
}

std::vector<std::string> controllerLawNames() {
  return {CascadedPidGains::kLaw, GeometricGains::kLaw, FeedbackLinearizationGains::kLaw,
          SuperTwistingGains::kLaw};
}

std::unique_ptr<WrenchController> makeController(const std::string& law_name,
                                                 const VehicleParams& model, const GainMap& gains,
                                                 std::string* error) {
  std::string local;
  std::string* err = error ? error : &local;
  err->clear();
  const std::string model_error = model.validate();
  if (!model_error.empty()) {
    *err = "controller model: " + model_error;
    return nullptr;
  }
  const int rank = allocationRank(model);
  const bool fully_actuated_law = law_name == FeedbackLinearizationGains::kLaw ||
                                  law_name == SuperTwistingGains::kLaw;
  const bool quad_law = law_name == CascadedPidGains::kLaw || law_name == GeometricGains::kLaw;
  if (!fully_actuated_law && !quad_law) {
    std::ostringstream os;
    os << "unknown law `" << law_name << "` (known: cascaded_pid, geometric, "
       << "feedback_linearization, super_twisting)";
    *err = os.str();
    return nullptr;
  }
  if (fully_actuated_law && rank < 6) {
    std::ostringstream os;
    os << law_name << " needs a fully-actuated vehicle: allocation matrix of `" << model.name
       << "` has rank " << rank << ", need 6";
    *err = os.str();
    return nullptr;
  }
  if (quad_law && rank < 4) {
    std::ostringstream os;
    os << law_name << " needs thrust and three torques: allocation matrix of `" << model.name
       << "` has rank " << rank << ", need >= 4";
    *err = os.str();
    return nullptr;
  }
  if (law_name == CascadedPidGains::kLaw) return build<CascadedPidGains, CascadedPidController>(model, gains, err);
  if (law_name == GeometricGains::kLaw) return build<GeometricGains, GeometricController>(model, gains, err);
  if (law_name == FeedbackLinearizationGains::kLaw)
    return build<FeedbackLinearizationGains, FeedbackLinearizationController>(model, gains, err);
  return build<SuperTwistingGains, SuperTwistingController>(model, gains, err);
}

VehicleParams scaledModel(const VehicleParams& model, double mass_scale, double inertia_scale) {
  VehicleParams m = model;
  m.mass *= mass_scale;
  m.inertia *= inertia_scale;
  return m;
}

}  // namespace aerial_phri
