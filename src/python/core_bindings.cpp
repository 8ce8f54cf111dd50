// aerial_phri._core: the core classes from Python (docs/python.md): the vehicle model from a URDF
// (allocation matrix, controllability, wrench envelope), the allocator, the wrench estimators
// (momentum observer, acceleration estimator, the observer with its tare) and the admittance.
// Thin: every rule stays in the C++ class; this file converts numpy <-> Eigen and names arguments.
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>

#include "aerial_phri/control/allocator.h"
#include "aerial_phri/control/controller_factory.h"
#include "aerial_phri/estimation/acceleration_estimator.h"
#include "aerial_phri/estimation/momentum_observer.h"
#include "aerial_phri/estimation/wrench_observer.h"
#include "aerial_phri/interaction/admittance.h"
#include "aerial_phri/model/controllability.h"
#include "aerial_phri/model/model_error.h"
#include "aerial_phri/model/static_wrench_solver.h"
#include "aerial_phri/model/urdf_loader.h"
#include "aerial_phri/model/wrench_envelope.h"
#include "python_errors.h"

namespace py = pybind11;

namespace aerial_phri {
namespace python {

namespace {

using VectorXb = Eigen::Matrix<bool, Eigen::Dynamic, 1>;

// A vector of exactly n finite numbers (list, tuple, numpy array); `what` names it.
Eigen::VectorXd toVector(const py::handle& o, int n, const std::string& what) {
  if (py::isinstance<py::str>(o) || !PyObject_HasAttrString(o.ptr(), "__len__"))
    typeError(what + " must be " + std::to_string(n) + " numbers, got " + typeName(o));
  py::object seq = py::reinterpret_borrow<py::object>(o);
  if (PyObject_HasAttrString(o.ptr(), "tolist")) seq = seq.attr("tolist")();
  if (!PyObject_HasAttrString(seq.ptr(), "__len__")) typeError(what + " must be " + std::to_string(n) + " numbers");
  const py::sequence s = py::reinterpret_borrow<py::sequence>(seq);
  if (static_cast<int>(py::len(s)) != n)
    valueError(what + " must be " + std::to_string(n) + " numbers, got " + std::to_string(py::len(s)));
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = toFinite(s[i], what + "[" + std::to_string(i) + "]");
  return v;
}
Eigen::Vector3d toVec3(const py::handle& o, const std::string& what) { return toVector(o, 3, what); }
Vector6d toVec6(const py::handle& o, const std::string& what) { return toVector(o, 6, what); }

// An attitude: a 3 x 3 rotation matrix or a quaternion (w, x, y, z), normalised.
Eigen::Matrix3d toRotation(const py::handle& o, const std::string& what) {
  py::object a = py::reinterpret_borrow<py::object>(o);
  if (PyObject_HasAttrString(o.ptr(), "tolist")) a = a.attr("tolist")();
  if (py::isinstance<py::str>(a) || !PyObject_HasAttrString(a.ptr(), "__len__"))
    typeError(what + " must be a 3x3 rotation matrix or a quaternion (w, x, y, z), got " + typeName(o));
  const py::sequence s = py::reinterpret_borrow<py::sequence>(a);
  if (py::len(s) == 4) {
    const Eigen::VectorXd q = toVector(s, 4, what);
    if (q.norm() < 1e-9) valueError(what + " is a zero quaternion");
    return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
  }
  if (py::len(s) != 3) valueError(what + " must be a 3x3 rotation matrix or a quaternion (w, x, y, z)");
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) R.row(r) = toVec3(s[r], what + "[" + std::to_string(r) + "]").transpose();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    valueError(what + " is not a rotation matrix (|R^T R - I| > 1e-6 or det < 0)");
  return R;
}

std::string axisName(int k) { return kWrenchAxisNames[k]; }

// --- the vehicle model ---------------------------------------------------------------------------

class PyVehicleModel {
 public:
  explicit PyVehicleModel(VehicleParams p) : p_(std::move(p)), alloc_(p_) {}
  static PyVehicleModel fromUrdf(const std::string& path) {
    try {
      return PyVehicleModel(loadVehicleFromUrdfFile(path));
    } catch (const ModelError& e) {
      valueError(path + ": " + e.what());
    }
  }
  static PyVehicleModel fromUrdfString(const std::string& xml) {
    try {
      return PyVehicleModel(loadVehicleFromUrdfString(xml));
    } catch (const ModelError& e) {
      valueError(std::string("urdf: ") + e.what());
    }
  }
  const VehicleParams& params() const { return p_; }
  const AllocationMatrix& allocation() const { return alloc_; }
  const WrenchEnvelope& envelope() const {
    if (!envelope_) envelope_ = std::make_shared<WrenchEnvelope>(p_);
    return *envelope_;
  }
  Eigen::MatrixXd rotorRows(Eigen::Vector3d Rotor::*m) const {
    Eigen::MatrixXd out(p_.n(), 3);
    for (int i = 0; i < p_.n(); ++i) out.row(i) = (p_.rotors[i].*m).transpose();
    return out;
  }
  Eigen::VectorXd rotorValues(double Rotor::*m) const {
    Eigen::VectorXd out(p_.n());
    for (int i = 0; i < p_.n(); ++i) out(i) = p_.rotors[i].*m;
    return out;
  }

 private:
  VehicleParams p_;
  AllocationMatrix alloc_;
  mutable std::shared_ptr<WrenchEnvelope> envelope_;
};

py::dict solutionDict(const StaticWrenchSolution& s) {
  py::dict d;
  d["omega"] = s.omega;
  d["u"] = s.u;
  d["feasible"] = s.feasible();
  d["exact"] = s.exact;
  d["within_limits"] = s.within_limits;
  d["residual"] = s.residual;
  d["reason"] = s.reason;
  return d;
}

// hoverWrenchEnvelope throws ModelError beyond 14 rotors: a ValueError naming it.
std::array<AxisRange, 6> refusingEnvelope(const PyVehicleModel& v, double g) {
  try {
    return hoverWrenchEnvelope(v.params(), g);
  } catch (const ModelError& e) {
    valueError(std::string("hover_wrench_envelope: ") + e.what());
  }
}

}  // namespace

void bindModel(py::module_& m) {
  py::class_<PyVehicleModel>(m, "VehicleModel", R"doc(
A multirotor's physics from its URDF (urdf/*.urdf): mass (kg), inertia (kg m^2, body FLU at the CoM),
rotors (position m and thrust axis, body; spin; kf N/(rad/s)^2; km N m/(rad/s)^2; speed limits rad/s),
the allocation matrix [F; H] (6 x n: wrench (N; N m) per squared speed (rad/s)^2), controllability and
the wrench envelope. A file the loader refuses raises ValueError naming the element.)doc")
      .def_static("from_urdf", &PyVehicleModel::fromUrdf, py::arg("path"), "Reads and validates a URDF file.")
      .def_static("from_urdf_string", &PyVehicleModel::fromUrdfString, py::arg("xml"))
      .def_property_readonly("name", [](const PyVehicleModel& v) { return v.params().name; })
      .def_property_readonly("base_link", [](const PyVehicleModel& v) { return v.params().base_link; })
      .def_property_readonly("mass", [](const PyVehicleModel& v) { return v.params().mass; }, "kg")
      .def_property_readonly("inertia", [](const PyVehicleModel& v) { return Eigen::Matrix3d(v.params().inertia); },
                             "kg m^2, about the CoM, body frame")
      .def_property_readonly("n_rotors", [](const PyVehicleModel& v) { return v.params().n(); })
      .def_property_readonly("rotor_positions_B", [](const PyVehicleModel& v) { return v.rotorRows(&Rotor::position_B); },
                             "n x 3, m, body frame, from the CoM")
      .def_property_readonly("rotor_axes_B", [](const PyVehicleModel& v) { return v.rotorRows(&Rotor::axis_B); },
                             "n x 3 unit thrust directions, body frame")
      .def_property_readonly("spins", [](const PyVehicleModel& v) {
        Eigen::VectorXi s(v.params().n());
        for (int i = 0; i < s.size(); ++i) s(i) = v.params().rotors[i].spin;
        return s;
      })
      .def_property_readonly("kf", [](const PyVehicleModel& v) { return v.rotorValues(&Rotor::kf); }, "N/(rad/s)^2")
      .def_property_readonly("km", [](const PyVehicleModel& v) { return v.rotorValues(&Rotor::km); }, "N m/(rad/s)^2")
      .def_property_readonly("omega_min", [](const PyVehicleModel& v) { return v.rotorValues(&Rotor::omega_min); }, "rad/s")
      .def_property_readonly("omega_max", [](const PyVehicleModel& v) { return v.rotorValues(&Rotor::omega_max); }, "rad/s")
      .def_property_readonly("time_constant", [](const PyVehicleModel& v) { return v.rotorValues(&Rotor::time_constant); }, "s")
      .def_property_readonly("rotor_inertia", [](const PyVehicleModel& v) { return v.rotorValues(&Rotor::rotor_inertia); }, "kg m^2")
      .def_property_readonly("rotor_joints", [](const PyVehicleModel& v) {
        std::vector<std::string> j;
        for (const Rotor& r : v.params().rotors) j.push_back(r.joint);
        return j;
      })
      .def_property_readonly("allocation_matrix", [](const PyVehicleModel& v) { return Eigen::MatrixXd(v.allocation().matrix()); },
                             "[F; H], 6 x n: (force_B N; torque_B N m) per u_i = Omega_i^2 (rad/s)^2")
      .def("wrench", [](const PyVehicleModel& v, const py::object& omega) {
             const Eigen::VectorXd w = toVector(omega, v.params().n(), "omega");
             return Vector6d(v.allocation().wrench(w.cwiseAbs2()));
           }, py::arg("omega"), "The body wrench (N; N m) rotor speeds omega (rad/s) produce.")
      .def("scaled", [](const PyVehicleModel& v, double mass_scale, py::object inertia_scale) {
             const double is = inertia_scale.is_none() ? mass_scale : toFinite(inertia_scale, "inertia_scale");
             if (!(mass_scale > 0.0)) valueError("mass_scale must be > 0");
             if (!(is > 0.0)) valueError("inertia_scale must be > 0");
             return PyVehicleModel(scaledModel(v.params(), mass_scale, is));
           }, py::arg("mass_scale"), py::arg("inertia_scale") = py::none(),
           "The model with mass and inertia scaled (0.9: a model 10 % light, as model_scale).")
      .def("hover", [](const PyVehicleModel& v, double g) { return solutionDict(solveHover(v.params(), g)); },
           py::arg("gravity") = kGravity, "Level hover: omega (rad/s), u, feasible, reason.")
      .def("solve_wrench", [](const PyVehicleModel& v, const py::object& w) {
             return solutionDict(solveStaticWrench(v.params(), toVec6(w, "wrench_B")));
           }, py::arg("wrench_B"), "Rotor speeds producing a body wrench exactly (no saturation logic).")
      .def("controllability", [](const PyVehicleModel& v, double g) {
             const ControllabilityReport r = analyzeControllability(v.params(), g);
             py::dict d;
             d["n"] = r.n;
             d["rank"] = r.rank;
             d["condition_J"] = r.condition_J;
             d["condition_allocation"] = r.condition_allocation;
             d["fully_actuated"] = r.fully_actuated;
             d["controllable_axes"] = r.controllable_axes;
             d["hover"] = solutionDict(r.hover);
             return d;
           }, py::arg("gravity") = kGravity, "rank [F; H], cond(J) at hover, fully_actuated, controllable axes, hover.")
      .def("hover_wrench_envelope", [](const PyVehicleModel& v, double g) {
             py::dict d;
             const auto env = refusingEnvelope(v, g);
             for (int k = 0; k < 6; ++k)
               d[py::str(axisName(k))] = env[k].feasible ? py::object(py::make_tuple(env[k].min, env[k].max)) : py::object(py::none());
             return d;
           }, py::arg("gravity") = kGravity,
           "Per wrench axis (fx fy fz N, tx ty tz N m, body): (min, max) reachable while the other five hold hover.")
      .def_property_readonly("fully_actuated", [](const PyVehicleModel& v) { return v.envelope().fullyActuated(); })
      .def("envelope_contains", [](const PyVehicleModel& v, const py::object& w) {
             return v.envelope().contains(toVec6(w, "wrench_B"));
           }, py::arg("wrench_B"), "Is the body wrench (N; N m) producible within the rotor limits?")
      .def("max_acceleration", [](const PyVehicleModel& v, const py::object& dir, const py::object& att) {
             const Eigen::Matrix3d R = att.is_none() ? Eigen::Matrix3d::Identity() : toRotation(att, "attitude");
             const Eigen::Vector3d d = toVec3(dir, "direction_W");
             if (d.norm() < 1e-12) valueError("direction_W must not be zero");
             return v.envelope().maxAcceleration(R, d.normalized());
           }, py::arg("direction_W"), py::arg("attitude") = py::none(),
           "Largest acceleration (m/s^2) along direction_W (world) the rotors can add to holding `attitude` at rest.")
      .def("max_hold_angle", [](const PyVehicleModel& v, const py::object& axis) {
             const Eigen::Vector3d a = toVec3(axis, "axis_W");
             if (a.norm() < 1e-12) valueError("axis_W must not be zero");
             return v.envelope().maxHoldAngle(a.normalized());
           }, py::arg("axis_W"), "Largest tilt (rad) about axis_W from level that can be held at rest.")
      .def("__repr__", [](const PyVehicleModel& v) {
        return "VehicleModel('" + v.params().name + "', " + std::to_string(v.params().n()) + " rotors, " +
               std::to_string(v.params().mass) + " kg)";
      });
}

// --- the allocator ------------------------------------------------------------------------------

void bindAllocator(py::module_& m) {
  py::class_<Allocator>(m, "Allocator", R"doc(
Desired body wrench (force_B N; torque_B N m, at the CoM) -> rotor speeds (rad/s), with the prioritised
saturation of control/allocator.h (roll/pitch, then thrust, yaw, lateral force kept in direction).)doc")
      .def(py::init([](const PyVehicleModel& model, const py::object& weights) {
             AllocatorParams p;
             if (!weights.is_none()) p.rotor_weights = toVector(weights, model.params().n(), "rotor_weights");
             const std::string bad = p.validate(model.params().n());
             if (!bad.empty()) valueError(bad);
             try {
               return std::make_unique<Allocator>(model.params(), p);
             } catch (const ModelError& e) {
               valueError(e.what());
             }
           }), py::arg("model"), py::arg("rotor_weights") = py::none())
      .def("allocate", [](Allocator& a, const py::object& w) {
             const Vector6d d = toVec6(w, "wrench_B");
             if (!a.allocate(d)) valueError("Allocator.allocate: " + a.rejectReason());
             return Eigen::VectorXd(a.omega());
           }, py::arg("wrench_B"), "Returns the rotor speeds (rad/s, by rotor index); ValueError naming the axis for an absurd demand.")
      .def_property_readonly("omega", [](const Allocator& a) { return Eigen::VectorXd(a.omega()); }, "rad/s")
      .def_property_readonly("u", [](const Allocator& a) { return Eigen::VectorXd(a.u()); }, "(rad/s)^2")
      .def_property_readonly("achieved_wrench", [](const Allocator& a) { return Vector6d(a.achievedWrench()); })
      .def_property_readonly("axis_error", [](const Allocator& a) { return Vector6d(a.axisError()); },
                             "achieved - demanded per axis (N, N m)")
      .def_property_readonly("saturated", &Allocator::saturated, "True if any demand was clipped")
      .def_property_readonly("clipped", [](const Allocator& a) { return Eigen::Matrix<bool, 6, 1>(a.clipped()); })
      .def_property_readonly("unreachable", [](const Allocator& a) { return Eigen::Matrix<bool, 6, 1>(a.unreachable()); })
      .def_property_readonly("rotor_saturated", [](const Allocator& a) { return VectorXb(a.rotorSaturated()); })
      .def_property_readonly("group_fraction", [](const Allocator& a) { return Eigen::Vector4d(a.groupFraction()); },
                             "achieved fraction per group: roll/pitch, thrust, yaw, lateral")
      .def_property_readonly("saturation_summary", &Allocator::saturationSummary)
      .def_property_readonly("rank", &Allocator::rank)
      .def_property_readonly("pseudo_inverse", [](const Allocator& a) { return Eigen::MatrixXd(a.pseudoInverse()); })
      .def_property_readonly("authority_scale", [](const Allocator& a) { return Vector6d(a.authorityScale()); });
}

// --- the estimators -------------------------------------------------------------------------------

ForceFrame toForceFrame(const std::string& f) {
  if (f == "body") return ForceFrame::kBody;
  if (f == "world") return ForceFrame::kWorld;
  valueError("force_frame must be 'body' or 'world', got '" + f + "'");
}

ObserverMeasurement toMeasurement(int n, const py::object& attitude, const py::object& v_B, const py::object& omega_B,
                                  const py::object& rotor_speeds, const py::object& specific_force_B,
                                  const py::object& p_W) {
  ObserverMeasurement ms;
  ms.R_W_B = toRotation(attitude, "attitude");
  ms.v_B = toVec3(v_B, "v_B");
  ms.omega_B = toVec3(omega_B, "omega_B");
  ms.rotor_speeds = toVector(rotor_speeds, n, "rotor_speeds");
  ms.specific_force_B = specific_force_B.is_none() ? Eigen::Vector3d(ms.R_W_B.transpose() * Eigen::Vector3d(0, 0, kGravity))
                                                   : toVec3(specific_force_B, "specific_force_B");
  ms.p_W = p_W.is_none() ? Eigen::Vector3d::Zero() : toVec3(p_W, "p_W");
  return ms;
}

#define AERIAL_PHRI_MEASUREMENT_ARGS                                                                  \
  py::arg("dt"), py::kw_only(), py::arg("attitude"), py::arg("v_B"), py::arg("omega_B"), py::arg("rotor_speeds"), \
      py::arg("specific_force_B") = py::none(), py::arg("p_W") = py::none()

const char* kStepDoc =
    "Advances by dt (s) to one measurement: attitude (3x3 R_W_B or quaternion w,x,y,z), v_B (m/s, body),\n"
    "omega_B (rad/s, body), rotor_speeds (rad/s), specific_force_B (m/s^2, the accelerometer; default: at rest,\n"
    "R^T g e_z), p_W (m, world). The first call initialises (zero estimate). Returns the estimate\n"
    "(force_B N; torque_B N m) on the vehicle at the CoM; ValueError naming the field if refused.";

template <typename Est>
void bindEstimatorCommon(py::class_<Est, WrenchEstimator>& c) {
  c.def("step", [](Est& e, double dt, const py::object& att, const py::object& v, const py::object& w,
                   const py::object& rs, const py::object& sf, const py::object& p) {
         const ObserverMeasurement ms = toMeasurement(e.model().n(), att, v, w, rs, sf, p);
         if (!e.update(ms, dt)) valueError(e.name() + ".step: " + e.rejectReason());
         return Vector6d(toVector(e.wrench()));
       }, AERIAL_PHRI_MEASUREMENT_ARGS, kStepDoc);
}

void bindEstimation(py::module_& m) {
  py::class_<WrenchEstimator>(m, "WrenchEstimator", "The estimators' common interface (wrench_estimator.h).")
      .def_property_readonly("estimate", [](const WrenchEstimator& e) { return Vector6d(toVector(e.wrench())); },
                             "raw estimate (force_B N; torque_B N m) on the vehicle at the CoM")
      .def_property_readonly("force_B", [](const WrenchEstimator& e) { return Eigen::Vector3d(e.force_B()); })
      .def_property_readonly("torque_B", [](const WrenchEstimator& e) { return Eigen::Vector3d(e.torque_B()); })
      .def_property_readonly("initialized", &WrenchEstimator::initialized)
      .def_property_readonly("name", &WrenchEstimator::name)
      .def("reset", &WrenchEstimator::reset, "Forgets the history and zeroes the estimate.")
      .def("restart", &WrenchEstimator::restart, "After a gap: re-initialise the recursion, hold the residual.");
  py::class_<MomentumObserver, WrenchEstimator> mo(m, "MomentumObserver", R"doc(
Momentum-based external wrench observer (Ruggiero, Cacace, Sadeghian, Lippiello, ICRA 2014; De Luca's
generalized-momentum residual): each component follows the external wrench as 1 - exp(-K t).
MomentumObserver(model, gain=(1,1,1,5,5,5) rad/s, gravity=9.81, force_frame='body'|'world').)doc");
  mo.def(py::init([](const PyVehicleModel& model, const py::object& gain, double g, const std::string& frame) {
           const Vector6d k = toVec6(gain, "gain");
           for (int i = 0; i < 6; ++i)
             if (!(k(i) > 0.0 && k(i) <= 1000.0))
               valueError("gain[" + std::to_string(i) + "] must be in (0, 1000] rad/s, got " + std::to_string(k(i)));
           return std::make_unique<MomentumObserver>(model.params(), k, g, toForceFrame(frame));
         }), py::arg("model"), py::arg("gain") = std::vector<double>{1, 1, 1, 5, 5, 5}, py::arg("gravity") = kGravity,
         py::arg("force_frame") = "body")
      .def_property_readonly("gain", [](const MomentumObserver& o) { return Vector6d(o.gain()); });
  bindEstimatorCommon(mo);
  py::class_<AccelerationEstimator, WrenchEstimator> ae(m, "AccelerationEstimator", R"doc(
Acceleration-based estimator (the haptic-interface paper: inverse dynamics from the accelerometer and gyro,
minus the rotor wrench, low-pass filtered): a step rises as 1 - exp(-2 pi f_c t).
AccelerationEstimator(model, cutoff_hz=(0.5,0.5,0.5,1,1,1), gravity=9.81, force_frame='body'|'world').)doc");
  ae.def(py::init([](const PyVehicleModel& model, const py::object& cutoff, double g, const std::string& frame) {
           const Vector6d f = toVec6(cutoff, "cutoff_hz");
           for (int i = 0; i < 6; ++i)
             if (!(f(i) > 0.0 && f(i) <= 100.0))
               valueError("cutoff_hz[" + std::to_string(i) + "] must be in (0, 100] Hz, got " + std::to_string(f(i)));
           return std::make_unique<AccelerationEstimator>(model.params(), f, g, toForceFrame(frame));
         }), py::arg("model"), py::arg("cutoff_hz") = std::vector<double>{0.5, 0.5, 0.5, 1, 1, 1},
         py::arg("gravity") = kGravity, py::arg("force_frame") = "body")
      .def_property_readonly("cutoff_hz", [](const AccelerationEstimator& o) { return Vector6d(o.cutoffHz()); });
  bindEstimatorCommon(ae);

  py::class_<WrenchObserver>(m, "WrenchObserver", R"doc(
The observer the node runs: one estimator (mode 'momentum' | 'acceleration') plus the bias tare; `estimate`
is bias-free. WrenchObserver(model, mode, momentum_gain, acceleration_cutoff_hz, tare={...}) with the keys of
config/<vehicle>_observer.yaml (tare: automatic, min_altitude, max_speed, max_rate, hold_time, window,
force_frame, residual_frame, ...).)doc")
      .def(py::init([](const PyVehicleModel& model, const std::string& mode, const py::object& gain,
                       const py::object& cutoff, const py::object& tare) {
             WrenchObserverParams p;
             p.mode = mode;
             if (!gain.is_none()) p.momentum_gain = toVec6(gain, "momentum_gain");
             if (!cutoff.is_none()) p.acceleration_cutoff_hz = toVec6(cutoff, "acceleration_cutoff_hz");
             if (!tare.is_none()) {
               if (!py::isinstance<py::dict>(tare)) typeError("tare must be a dict, got " + typeName(tare));
               TareParams& t = p.tare;
               const std::map<std::string, double*> nums = {
                   {"min_altitude", &t.min_altitude}, {"min_thrust_share", &t.min_thrust_share},
                   {"max_speed", &t.max_speed}, {"max_rate", &t.max_rate}, {"max_change_force", &t.max_change_force},
                   {"max_change_torque", &t.max_change_torque}, {"max_push_force", &t.max_push_force},
                   {"max_push_torque", &t.max_push_torque}, {"hold_time", &t.hold_time}, {"window", &t.window}};
               for (const auto& kv : py::reinterpret_borrow<py::dict>(tare)) {
                 const std::string k = py::str(kv.first);
                 const std::string name = "tare['" + k + "']";
                 if (nums.count(k)) *nums.at(k) = toFinite(kv.second, name);
                 else if (k == "automatic") t.automatic = toBool(kv.second, name);
                 else if (k == "force_frame") t.force_frame = toString(kv.second, name);
                 else if (k == "residual_frame") t.residual_frame = toString(kv.second, name);
                 else valueError("tare: unknown key '" + k + "'");
               }
             }
             std::string err;
             std::unique_ptr<WrenchObserver> o = WrenchObserver::create(model.params(), p, &err);
             if (!o) valueError("WrenchObserver: " + err);
             return o;
           }), py::arg("model"), py::arg("mode") = "momentum", py::arg("momentum_gain") = py::none(),
           py::arg("acceleration_cutoff_hz") = py::none(), py::arg("tare") = py::none())
      .def("step", [](WrenchObserver& o, double dt, const py::object& att, const py::object& v, const py::object& w,
                      const py::object& rs, const py::object& sf, const py::object& p) {
             const ObserverMeasurement ms = toMeasurement(o.estimator().model().n(), att, v, w, rs, sf, p);
             if (!o.update(ms, dt)) valueError("WrenchObserver.step: " + o.rejectReason());
             return Vector6d(toVector(o.wrench()));
           }, AERIAL_PHRI_MEASUREMENT_ARGS, kStepDoc)
      .def_property_readonly("estimate", [](const WrenchObserver& o) { return Vector6d(toVector(o.wrench())); },
                             "bias-free estimate (force_B N; torque_B N m)")
      .def_property_readonly("raw", [](const WrenchObserver& o) { return Vector6d(toVector(o.raw())); })
      .def_property_readonly("bias", [](const WrenchObserver& o) { return Vector6d(toVector(o.bias())); })
      .def_property_readonly("tared_now", &WrenchObserver::taredNow, "the last step completed a tare")
      .def("request_tare", [](WrenchObserver& o) {
             const std::string why = o.requestTare();
             if (!why.empty()) valueError("tare refused: " + why);
           }, "The `tare` service: a tare over the next window starts, or ValueError saying why not.")
      .def("force_tare", &WrenchObserver::forceTare)
      .def("clear_bias", &WrenchObserver::clearBias);
}

// --- the admittance -------------------------------------------------------------------------------

void bindInteraction(py::module_& m) {
  py::class_<Admittance>(m, "Admittance", R"doc(
Admittance reference shaper (interaction/admittance.h): M e'' + D e' + K e = force_W per translation axis
(world, m), the same on SO(3) for the body torque. Admittance(mass=, stiffness=, damping= | damping_ratio=,
force_deadband=, torque_deadband=, max_displacement=, max_velocity=, max_force=, max_torque=,
shape_roll_pitch=True), each 6 values (x y z roll pitch yaw) or one number as in
config/<vehicle>_admittance.yaml; unset keys keep AdmittanceParams' defaults.)doc")
      .def(py::init([](const py::kwargs& kw) {
             AdmittanceParams p;
             std::map<std::string, std::vector<double>> values;
             bool shape_roll_pitch = true;
             for (const auto& kv : kw) {
               const std::string k = py::str(kv.first);
               if (k == "shape_roll_pitch") {
                 shape_roll_pitch = toBool(kv.second, k);
                 continue;
               }
               std::vector<double> v;
               if (PyObject_HasAttrString(kv.second.ptr(), "__len__") && !py::isinstance<py::str>(kv.second)) {
                 const Eigen::VectorXd x = toVector(kv.second, static_cast<int>(py::len(kv.second)), k);
                 v.assign(x.data(), x.data() + x.size());
               } else {
                 v.push_back(toFinite(kv.second, k));
                 // One number for a per-axis key: every axis (the YAML needs the six).
                 static const char* const kPerAxis[] = {"mass", "stiffness", "damping", "damping_ratio",
                                                        "max_displacement", "max_velocity"};
                 for (const char* a : kPerAxis)
                   if (k == a) v.assign(6, v[0]);
               }
               // Named here: fromMap would derive the damping from a negative K or M first and
               // report a NaN damping instead.
               if (k == "mass" || k == "stiffness")
                 for (size_t i = 0; i < v.size(); ++i)
                   if (k == "mass" ? !(v[i] > 0.0) : !(v[i] >= 0.0))
                     valueError("Admittance: `admittance/" + k + "[" + std::to_string(i) + "]` must be " +
                                (k == "mass" ? "> 0" : ">= 0") + ", got " + std::to_string(v[i]));
               values[k] = v;
             }
             std::string err = p.fromMap(values);
             if (err.empty()) err = p.validate();
             if (!err.empty()) valueError("Admittance: " + err);
             p.shape_roll_pitch = shape_roll_pitch;
             return std::make_unique<Admittance>(p);
           }))
      .def("set_nominal", [](Admittance& a, const py::object& p, const py::object& v, const py::object& acc,
                             const py::object& att) {
             TrajectoryPoint n;
             n.p_W = toVec3(p, "p_W");
             if (!v.is_none()) n.v_W = toVec3(v, "v_W");
             if (!acc.is_none()) n.a_W = toVec3(acc, "a_W");
             if (!att.is_none()) n.R_W_B = toRotation(att, "attitude");
             a.setNominal(n);
           }, py::arg("p_W"), py::arg("v_W") = py::none(), py::arg("a_W") = py::none(), py::arg("attitude") = py::none(),
           "The nominal reference (m, m/s, m/s^2, world; attitude R_W_B or quaternion).")
      .def("step", [](Admittance& a, double dt, const py::object& f, const py::object& t, const py::object& att) {
             const Eigen::Vector3d force = f.is_none() ? Eigen::Vector3d::Zero() : toVec3(f, "force_B");
             const Eigen::Vector3d torque = t.is_none() ? Eigen::Vector3d::Zero() : toVec3(t, "torque_B");
             const Eigen::Matrix3d R = att.is_none() ? Eigen::Matrix3d::Identity() : toRotation(att, "attitude");
             a.setWrench(force, torque, R);
             if (!a.update(dt)) valueError("Admittance.step: " + a.rejectReason());
             return Eigen::Vector3d(a.shaped().p_W);
           }, py::arg("dt"), py::arg("force_B") = py::none(), py::arg("torque_B") = py::none(), py::arg("attitude") = py::none(),
           "Advances dt (s) with the estimated wrench on the vehicle (force_B N, torque_B N m, body, estimated at\n"
           "`attitude`) held; returns the shaped position (m, world). ValueError naming the field if refused.")
      .def_property("compliant", &Admittance::compliant, &Admittance::setCompliant)
      .def("reset", &Admittance::reset)
      .def_property_readonly("displacement_W", &Admittance::displacement_W, "e = p_shaped - p_nominal, m, world")
      .def_property_readonly("displacement_rate_W", &Admittance::displacementRate_W, "m/s, world")
      .def_property_readonly("rotation_displacement", &Admittance::rotationDisplacement, "xi = Log(R_e), rad")
      .def_property_readonly("shaped_position_W", [](const Admittance& a) { return Eigen::Vector3d(a.shaped().p_W); })
      .def_property_readonly("shaped_velocity_W", [](const Admittance& a) { return Eigen::Vector3d(a.shaped().v_W); })
      .def_property_readonly("shaped_attitude", [](const Admittance& a) { return Eigen::Matrix3d(a.shaped().R_W_B); })
      .def_property_readonly("saturated", &Admittance::saturated)
      .def_property_readonly("stiffness", [](const Admittance& a) { return Vector6d(a.params().stiffness); })
      .def_property_readonly("mass", [](const Admittance& a) { return Vector6d(a.params().mass); })
      .def_property_readonly("damping", [](const Admittance& a) { return Vector6d(a.params().damping); });
}

}  // namespace python
}  // namespace aerial_phri
