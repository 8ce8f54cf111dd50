#include "aerial_phri/model/wrench_envelope.h"

#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "aerial_phri/control/bounded_least_squares.h"

namespace aerial_phri {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRankTolerance = 1e-9;
constexpr double kResidualTolerance = 1e-7;  // relative: rounding of the active-set solve
}  // namespace

WrenchEnvelope::WrenchEnvelope(const VehicleParams& params, double gravity)
    : params_(params), gravity_(gravity), A_(AllocationMatrix(params).matrix()),
      u_min_(params.uMin()), u_max_(params.uMax()) {
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(A_).singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i) rank += sv(i) > kRankTolerance * sv(0);
  fully_actuated_ = rank == 6;
  square_ = fully_actuated_ && A_.cols() == 6;
  if (square_) A_inv_ = Matrix6d(A_).inverse();
}

bool WrenchEnvelope::contains(const Vector6d& w_B) const {
  if (!w_B.allFinite()) return false;
  const int n = static_cast<int>(A_.cols());
  if (square_) {
    const Vector6d u = A_inv_ * w_B;
    const double tol = 1e-9 * u_max_.maxCoeff();
    return ((u - u_min_).array() >= -tol).all() && ((u - u_max_).array() <= tol).all();
  }
  if (n > BoundedLeastSquares::kMaxVars) return false;
  // min |D (A u - w)|^2 over the box, in x = u / u_max (as the allocator scales it), rows of A
  // normalised (D) so force and torque rows weigh alike; feasible iff the residual vanishes.
  using Mat = BoundedLeastSquares::Mat;
  using Vec = BoundedLeastSquares::Vec;
  Mat C(6, n);
  Vec d(6);
  for (int k = 0; k < 6; ++k) {
    const double norm = (A_.row(k).transpose().cwiseProduct(u_max_)).norm();
    const double s = norm > 0.0 ? 1.0 / norm : 0.0;
    for (int i = 0; i < n; ++i) C(k, i) = A_(k, i) * u_max_(i) * s;
    d(k) = w_B(k) * s;
  }
  Vec l(n), h(n), x(n);
  for (int i = 0; i < n; ++i) {
    l(i) = u_min_(i) / u_max_(i);
    h(i) = 1.0;
  }
  x = (C.completeOrthogonalDecomposition().solve(d)).cwiseMax(l).cwiseMin(h);
  const Mat E(0, n);
  BoundedLeastSquares::solve(C, d, E, l, h, &x);
  return (C * x - d).norm() <= kResidualTolerance * std::max(1.0, d.norm());
}

double WrenchEnvelope::demandSquare(const Vector6d& static_B, const Vector6d& dynamic_B) const {
  const Vector6d u_s = A_inv_ * static_B, u_d = A_inv_ * dynamic_B;
  const double tol = 1e-9 * u_max_.maxCoeff();
  if (((u_s - u_min_).array() < -tol).any() || ((u_s - u_max_).array() > tol).any()) return kInf;
  // lambda* = min over rotors of the distance to the bound u_d points at, in units of u_d; rho is
  // its inverse, i.e. the largest share of any rotor's margin that u_d uses.
  double rho = 0.0;
  for (int i = 0; i < 6; ++i) {
    if (u_d(i) == 0.0) continue;
    const double margin = u_d(i) > 0.0 ? u_max_(i) - u_s(i) : u_min_(i) - u_s(i);
    if (std::abs(margin) <= 0.0) return kInf;
    rho = std::max(rho, u_d(i) / margin);
  }
  return rho;
}

double WrenchEnvelope::demand(const Vector6d& static_B, const Vector6d& dynamic_B) const {
  if (!static_B.allFinite() || !dynamic_B.allFinite()) return kInf;
  if (square_) return demandSquare(static_B, dynamic_B);
  if (!contains(static_B)) return kInf;
  if (dynamic_B.isZero(0.0)) return 0.0;
  // Bisection on lambda in [0, hi]: feasibility is monotone along the ray (convex set containing
  // w_s). 60 halvings of the bracket are below double precision of any useful rho.
  double lo = 0.0, hi = 1.0;
  while (contains(static_B + hi * dynamic_B)) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e9) return 0.0;  // practically unbounded
  }
  for (int it = 0; it < 60 && hi - lo > 1e-10 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (contains(static_B + mid * dynamic_B) ? lo : hi) = mid;
  }
  return lo > 0.0 ? 1.0 / lo : kInf;
}

WrenchDemand WrenchEnvelope::demandOf(const Eigen::Matrix3d& R_W_B, const Eigen::Vector3d& a_W,
                                      const Eigen::Vector3d& omega_W,
                                      const Eigen::Vector3d& alpha_W) const {
  WrenchDemand out;
  const Eigen::Matrix3d Rt = R_W_B.transpose();
  const Eigen::Vector3d g_W(0.0, 0.0, gravity_);
  out.static_B.head<3>() = Rt * (params_.mass * g_W);
  const Eigen::Vector3d omega_B = Rt * omega_W, alpha_B = Rt * alpha_W;
  const Eigen::Matrix3d& J = params_.inertia;
  out.dynamic_B.head<3>() = Rt * (params_.mass * a_W);
  // Euler's equation about the CoM (the rotor gyroscopic term I_P is small and not a reference
  // property; the feedback keeps it).
  out.dynamic_B.tail<3>() = J * alpha_B + omega_B.cross(J * omega_B);
  out.static_feasible = contains(out.static_B);
  out.demand = out.static_feasible ? demand(out.static_B, out.dynamic_B) : kInf;
  return out;
}

double WrenchEnvelope::maxAcceleration(const Eigen::Matrix3d& R_W_B,
                                       const Eigen::Vector3d& dir_W) const {
  const WrenchDemand d = demandOf(R_W_B, dir_W.normalized(), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Zero());
  if (!d.static_feasible) return 0.0;
  return d.demand > 0.0 ? 1.0 / d.demand : kInf;
}

double WrenchEnvelope::maxHoldAngle(const Eigen::Vector3d& axis_W) const {
  const Eigen::Vector3d axis = axis_W.normalized();
  auto holds = [&](double angle) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    Vector6d w = Vector6d::Zero();
    w.head<3>() = R.transpose() * Eigen::Vector3d(0.0, 0.0, params_.mass * gravity_);
    return contains(w);
  };
  if (!holds(0.0)) return 0.0;
  double lo = 0.0, hi = M_PI / 2;
  if (holds(hi)) return hi;
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace aerial_phri
