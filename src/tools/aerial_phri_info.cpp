// aerial_phri_info <vehicle.urdf>: prints what the vehicle description implies (allocation,
// rank, conditioning, hover speeds, wrench envelope) as YAML. Exit 2 on a bad description.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "aerial_phri/model/controllability.h"
#include "aerial_phri/model/urdf_loader.h"
#include "aerial_phri/model/wrench_envelope.h"

namespace {

std::string num(double x) {
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  if (std::isnan(x)) return ".nan";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

std::string row(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s << "[";
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << num(v(i));
  s << "]";
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help") {
    std::cerr << "usage: aerial_phri_info <vehicle.urdf>\n";
    return argc == 2 ? 0 : 2;
  }
  using namespace aerial_phri;
  try {
    const VehicleParams p = loadVehicleFromUrdfFile(argv[1]);
    const ControllabilityReport r = analyzeControllability(p);
    const auto env = hoverWrenchEnvelope(p);
    const Matrix6Xd A = AllocationMatrix(p).matrix();
    std::ostringstream y;
    y << "# aerial_phri_info " << argv[1] << "  (SI units: kg, m, N, N m, rad/s; body frame FLU)\n";
    y << "name: " << p.name << "\n";
    y << "n: " << p.n() << "\n";
    y << "mass: " << num(p.mass) << "\n";
    y << "inertia: [" << row(p.inertia.row(0).transpose()) << ", " << row(p.inertia.row(1).transpose())
      << ", " << row(p.inertia.row(2).transpose()) << "]\n";
    y << "rotors:\n";
    for (const Rotor& rt : p.rotors) {
      y << "  - {index: " << rt.index << ", joint: " << rt.joint << ", spin: " << rt.spin
        << ", position: " << row(rt.position_B) << ", axis: " << row(rt.axis_B) << "}\n";
    }
    y << "# [F; H]: wrench per squared speed, rows fx fy fz (N) tx ty tz (N m), columns by rotor index\n";
    y << "allocation:\n";
    for (int k = 0; k < 6; ++k) y << "  - " << row(A.row(k).transpose()) << "\n";
    y << "rank: " << r.rank << "\n";
    y << "fully_actuated: " << (r.fully_actuated ? "true" : "false") << "\n";
    y << "controllable_axes: [";
    for (std::size_t k = 0; k < r.controllable_axes.size(); ++k)
      y << (k ? ", " : "") << r.controllable_axes[k];
    y << "]\n";
    y << "# cond(J) at hover, Rajappa's thesis eq. 6.7, over the " << r.rank << " non-zero singular values\n";
    y << "condition: " << num(r.condition_J) << "\n";
    y << "condition_allocation: " << num(r.condition_allocation) << "\n";
    y << "hover_feasible: " << (r.hover_feasible() ? "true" : "false") << "\n";
    if (!r.hover_feasible()) y << "hover_problem: \"" << r.hover.reason << "\"\n";
    y << "hover_speeds: " << row(r.hover.omega) << "\n";
    y << "# extremes of each axis while the other five hold hover (fz includes m g)\n";
    y << "envelope:\n";
    for (int k = 0; k < 6; ++k) {
      y << "  " << kWrenchAxisNames[k] << ": {min: " << num(env[k].min) << ", max: " << num(env[k].max)
        << "}\n";
    }
    // The same envelope the trajectory node checks timelines against (model/wrench_envelope.h):
    // the acceleration the rotors can add to a level hover along each world axis.
    const WrenchEnvelope envelope(p);
    if (envelope.fullyActuated()) {
      y << "# largest acceleration along each world axis from a level hover (m/s^2), the\n"
           "# envelope the trajectory node fits timelines to (docs/timelines.md)\n";
      y << "max_acceleration_at_hover:\n";
      const char* names[3] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
        y << "  " << names[k] << ": {min: "
          << num(-envelope.maxAcceleration(Eigen::Matrix3d::Identity(), -e)) << ", max: "
          << num(envelope.maxAcceleration(Eigen::Matrix3d::Identity(), e)) << "}\n";
      }
      y << "# largest roll and pitch (rad) the vehicle can hold at rest (timelines beyond are refused)\n";
      y << "max_hold_angle: {roll: {min: " << num(-envelope.maxHoldAngle(-Eigen::Vector3d::UnitX()))
        << ", max: " << num(envelope.maxHoldAngle(Eigen::Vector3d::UnitX())) << "}, pitch: {min: "
        << num(-envelope.maxHoldAngle(-Eigen::Vector3d::UnitY())) << ", max: "
        << num(envelope.maxHoldAngle(Eigen::Vector3d::UnitY())) << "}}\n";
    }
    std::cout << y.str();
    return 0;
  } catch (const ModelError& e) {
    std::cerr << "aerial_phri_info: " << argv[1] << ": " << e.what() << "\n";
    return 2;
  }
}
