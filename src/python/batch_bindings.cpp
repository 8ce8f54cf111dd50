// aerial_phri._core: the batch runner from Python (run_trials, Scenario). No ROS: like the batch
// runner it composes the core classes and the ODE world (src/tools/batch/).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>

#include "batch_run.h"
#include "batch_scenario.h"
#include "push_trial.h"
#include "python_errors.h"
#include "scenario_options.h"

namespace py = pybind11;

namespace aerial_phri {
namespace python {

namespace {

using batch::Scenario;
using batch::ScenarioOptions;
using batch::TrialRanges;
using batch::TrialResult;

// The loader's and runner's refusals (std::runtime_error naming the file and key) as ValueError.
template <typename F>
auto refusingAsValueError(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const ParameterTypeError&) {
    throw;
  } catch (const std::exception& e) {
    throw py::value_error(e.what());
  }
}

Scenario load(const ScenarioOptions& o) {
  if (o.pkg_dir.empty()) valueError("options['pkg_dir'] is empty (aerial_phri.package_dir() gives the default)");
  return refusingAsValueError([&] { return batch::loadScenario(o); });
}

// The CSV header of writeTrialCsv, read from the function itself (the one list of columns).
std::vector<std::string> trialColumns() {
  std::ostringstream s;
  batch::writeTrialCsv(s, {});
  std::string header = s.str();
  while (!header.empty() && (header.back() == '\n' || header.back() == '\r')) header.pop_back();
  std::vector<std::string> cols;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  return cols;
}

// One result as a dict keyed exactly by the CSV columns, values at full precision (the CSV's
// formulas for the two derived ratios). A column the map below lacks is refused by name: the CSV
// grew and this binding must follow.
py::dict trialDict(const TrialResult& r, const std::vector<std::string>& columns) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, py::object> v;
  v["run"] = py::int_(r.run);
  v["seed"] = py::int_(r.seed);
  v["compliant"] = py::bool_(r.compliant);
  v["model_scale"] = py::float_(r.model_scale);
  v["force_N"] = py::float_(r.force);
  v["dir_x"] = py::float_(r.direction_W.x());
  v["dir_y"] = py::float_(r.direction_W.y());
  v["dir_z"] = py::float_(r.direction_W.z());
  v["point_x_m"] = py::float_(r.point_B.x());
  v["point_y_m"] = py::float_(r.point_B.y());
  v["point_z_m"] = py::float_(r.point_B.z());
  v["push_start_s"] = py::float_(r.push_start);
  v["push_duration_s"] = py::float_(r.push_duration);
  v["peak_deviation_m"] = py::float_(r.peak_deviation);
  v["displacement_m"] = py::float_(r.displacement);
  v["f_over_k_m"] = py::float_(r.f_over_k);
  v["displacement_over_f_over_k"] = py::float_(r.f_over_k > 0 ? r.displacement / r.f_over_k : nan);
  v["recovery_time_s"] = py::float_(r.recovery_time);
  v["estimate_error_N"] = py::float_(r.estimate_error);
  v["estimate_error_rel"] = py::float_(r.force > 0 ? r.estimate_error / r.force : nan);
  v["saturation_time_s"] = py::float_(r.saturation_time);
  v["tared"] = py::bool_(r.tared);
  v["sim_time_s"] = py::float_(r.sim_time);
  py::dict d;
  for (const std::string& c : columns) {
    auto it = v.find(c);
    if (it == v.end())
      throw std::logic_error("aerial_phri._core: writeTrialCsv has a column `" + c +
                             "` that run_trials does not fill (src/python/batch_bindings.cpp)");
    d[py::str(c)] = it->second;
  }
  return d;
}

py::list runTrials(const py::dict& options, const py::dict& ranges, const py::iterable& runs, int threads) {
  const ScenarioOptions so = toScenarioOptions(options, sweepDefaults(), "options");
  const TrialRanges tr = toTrialRanges(ranges, "ranges");
  std::vector<size_t> run_ids;
  size_t i = 0;
  for (const py::handle& r : runs) {
    const long long max_run = (1LL << 53) - static_cast<long long>(tr.seed);
    run_ids.push_back(static_cast<size_t>(toInt(r, "runs[" + std::to_string(i) + "]", 0, max_run)));
    ++i;
  }
  if (threads < 1 || threads > 1024) valueError("threads must be in [1, 1024], got " + std::to_string(threads));
  const Scenario base = load(so);  // the files are read once; each run copies it
  const std::vector<std::string> columns = trialColumns();
  std::vector<TrialResult> results(run_ids.size());
  std::string first_error;
  {
    py::gil_scoped_release release;
    std::atomic<size_t> next{0};
    std::mutex error_mutex;
    auto worker = [&]() {
      for (size_t k = next++; k < run_ids.size(); k = next++) {
        try {
          results[k] = batch::runTrial(base, tr, run_ids[k]);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (first_error.empty()) first_error = "run " + std::to_string(run_ids[k]) + ": " + e.what();
          next = run_ids.size();
        }
      }
    };
    const size_t n_threads = std::min<size_t>(static_cast<size_t>(threads), std::max<size_t>(1, run_ids.size()));
    if (n_threads <= 1) {
      worker();
    } else {
      std::vector<std::thread> pool;
      for (size_t k = 0; k < n_threads; ++k) pool.emplace_back(worker);
      for (auto& t : pool) t.join();
    }
  }
  if (!first_error.empty()) throw py::value_error(first_error);
  py::list out;
  for (const TrialResult& r : results) out.append(trialDict(r, columns));
  return out;
}

// --- Scenario.run(): every state as numpy arrays -------------------------------------------------

// Row-major N x k doubles, filled one row per state.
struct Table {
  int cols = 0;
  std::vector<double> data;
  explicit Table(int k = 0) : cols(k) {}
  void add(std::initializer_list<double> row) { data.insert(data.end(), row.begin(), row.end()); }
  template <typename V>
  void addVec(const V& v) {
    for (int i = 0; i < v.size(); ++i) data.push_back(v[i]);
  }
  py::array_t<double> array() const {
    const py::ssize_t rows = cols ? static_cast<py::ssize_t>(data.size() / cols) : 0;
    py::array_t<double> a({rows, static_cast<py::ssize_t>(cols)});
    std::copy(data.begin(), data.end(), a.mutable_data());
    return a;
  }
};

void addQuat(Table* t, const Eigen::Quaterniond& q) { t->add({q.w(), q.x(), q.y(), q.z()}); }

struct Recording {
  std::vector<int64_t> t_ns;
  std::map<std::string, Table> tables;
  std::vector<uint8_t> armed, saturated, tared;
  Table& operator[](const std::string& k) { return tables[k]; }
};

py::dict runLoaded(const Scenario& sc) {
  Recording rec;
  const int n = sc.vehicle.n();
  const std::pair<const char*, int> layout[] = {
      {"odom_position_W", 3},     {"odom_quaternion_W_B", 4},     {"odom_velocity_B", 3},  {"odom_rate_B", 3},
      {"odom_specific_force_B", 3},
      {"true_position_W", 3},     {"true_quaternion_W_B", 4},     {"true_velocity_W", 3},  {"true_rate_B", 3},
      {"true_rotor_speeds", n},
      {"reference_position_W", 3}, {"reference_velocity_W", 3}, {"reference_acceleration_W", 3},
      {"reference_quaternion_W_B", 4}, {"reference_rate_W", 3},
      {"nominal_position_W", 3},  {"nominal_velocity_W", 3},      {"nominal_quaternion_W_B", 4},
      {"estimate_B", 6},          {"estimate_untared_B", 6},      {"true_wrench_B", 6},    {"push_B", 6},
      {"rotor_command", n}};
  for (const auto& l : layout) rec.tables.emplace(l.first, Table(l.second));
  {
    py::gil_scoped_release release;
    refusingAsValueError([&] {
      return batch::runScenario(sc, [&](const batch::StateSample& s) {
        rec.t_ns.push_back(s.t_ns);
        const auto& o = s.odometry;
        rec["odom_position_W"].addVec(o.p_W);
        addQuat(&rec["odom_quaternion_W_B"], o.q_W_B);
        rec["odom_velocity_B"].addVec(o.v_B);
        rec["odom_rate_B"].addVec(o.omega_B);
        rec["odom_specific_force_B"].addVec(o.specific_force_B);
        rec["true_position_W"].addVec(s.truth.p_W);
        addQuat(&rec["true_quaternion_W_B"], s.truth.q_W_B);
        rec["true_velocity_W"].addVec(s.truth.v_W);
        rec["true_rate_B"].addVec(s.truth.omega_B);
        Eigen::VectorXd speeds = s.truth.rotor_speeds;
        if (speeds.size() != n) speeds = Eigen::VectorXd::Constant(n, std::nan(""));
        rec["true_rotor_speeds"].addVec(speeds);
        rec["reference_position_W"].addVec(s.reference.p_W);
        rec["reference_velocity_W"].addVec(s.reference.v_W);
        rec["reference_acceleration_W"].addVec(s.reference.a_W);
        addQuat(&rec["reference_quaternion_W_B"], Eigen::Quaterniond(s.reference.R_W_B));
        rec["reference_rate_W"].addVec(s.reference.omega_W);
        rec["nominal_position_W"].addVec(s.nominal.p_W);
        rec["nominal_velocity_W"].addVec(s.nominal.v_W);
        addQuat(&rec["nominal_quaternion_W_B"], Eigen::Quaterniond(s.nominal.R_W_B));
        auto wrench = [](Table* t, const BodyWrench& w) {
          t->addVec(w.force_B);
          t->addVec(w.torque_B);
        };
        wrench(&rec["estimate_B"], s.estimate_B);
        wrench(&rec["estimate_untared_B"], s.estimate_untared_B);
        wrench(&rec["true_wrench_B"], s.external_mean_B);
        wrench(&rec["push_B"], s.push_B);
        Eigen::VectorXd cmd = s.command;
        if (cmd.size() != n) cmd = Eigen::VectorXd::Zero(n);
        rec["rotor_command"].addVec(cmd);
        rec.armed.push_back(s.armed);
        rec.saturated.push_back(s.allocation_saturated);
        rec.tared.push_back(s.tared);
        return true;
      });
    });
  }
  py::dict d;
  const py::ssize_t rows = static_cast<py::ssize_t>(rec.t_ns.size());
  py::array_t<int64_t> t_ns(rows);
  std::copy(rec.t_ns.begin(), rec.t_ns.end(), t_ns.mutable_data());
  py::array_t<double> t(rows);
  for (py::ssize_t i = 0; i < rows; ++i) t.mutable_data()[i] = 1e-9 * static_cast<double>(rec.t_ns[i]);
  d["t_ns"] = t_ns;
  d["time"] = t;
  for (const auto& kv : rec.tables) d[py::str(kv.first)] = kv.second.array();
  auto flags = [&](const std::vector<uint8_t>& f) {
    py::array_t<bool> a(rows);
    for (py::ssize_t i = 0; i < rows; ++i) a.mutable_data()[i] = f[i] != 0;
    return a;
  };
  d["armed"] = flags(rec.armed);
  d["saturated"] = flags(rec.saturated);
  d["tared"] = flags(rec.tared);
  d["period_s"] = 1e-9 * static_cast<double>(sc.period_ns);
  return d;
}

// A push given from Python: {t, duration, force, torque, point, frame}, as a config/pushes_*.yaml
// entry (batch_scenario.cpp reads the same keys).
sim::Push toPush(const py::handle& h, const sim::PushLimits& limits, const std::string& what, double* t_out) {
  if (!py::isinstance<py::dict>(h)) typeError(what + " must be a dict {t, duration, force, torque, point, frame}, got " + typeName(h));
  const py::dict d = py::reinterpret_borrow<py::dict>(h);
  auto vec3 = [&](const char* key) -> Eigen::Vector3d {
    if (!d.contains(key)) return Eigen::Vector3d::Zero();
    const py::object v = d[key];
    const std::string name = what + "['" + key + "']";
    if (py::isinstance<py::str>(v) || !PyObject_HasAttrString(v.ptr(), "__len__"))
      typeError(name + " must be 3 numbers, got " + typeName(v));
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(v);
    if (py::len(seq) != 3) valueError(name + " must be 3 numbers, got " + std::to_string(py::len(seq)));
    return Eigen::Vector3d(toFinite(seq[0], name + "[0]"), toFinite(seq[1], name + "[1]"), toFinite(seq[2], name + "[2]"));
  };
  for (const auto& kv : d) {
    const std::string k = py::str(kv.first);
    if (k != "t" && k != "duration" && k != "force" && k != "torque" && k != "point" && k != "frame")
      valueError(what + ": unknown key '" + k + "' (known: t, duration, force, torque, point, frame)");
  }
  if (!d.contains("t")) valueError(what + " needs a time 't' (s)");
  const double t = toFinite(d["t"], what + "['t']");
  const double duration = d.contains("duration") ? toFinite(d["duration"], what + "['duration']") : 0.0;
  const std::string frame = d.contains("frame") ? toString(d["frame"], what + "['frame']") : "world";
  if (frame != "world" && frame != "base_link") valueError(what + "['frame'] must be 'world' or 'base_link', got '" + frame + "'");
  *t_out = t;
  return refusingAsValueError([&] {
    return batch::makePush(t, duration, vec3("force"), vec3("torque"), vec3("point"), frame == "world", limits, what);
  });
}

class PyScenario {
 public:
  PyScenario(const py::dict& options, const py::object& pushes) {
    ScenarioOptions so = toScenarioOptions(options, ScenarioOptions(), "Scenario");
    scenario_ = load(so);
    if (!pushes.is_none()) {
      if (py::isinstance<py::str>(pushes) || py::isinstance<py::dict>(pushes) ||
          !PyObject_HasAttrString(pushes.ptr(), "__iter__"))
        typeError("Scenario: pushes must be a list of dicts, got " + typeName(pushes));
      std::vector<std::pair<double, sim::Push>> sorted;
      for (const sim::Push& p : scenario_.pushes) sorted.emplace_back(1e-9 * static_cast<double>(p.start_ns), p);
      size_t i = 0;
      for (const py::handle& h : pushes) {
        double t = 0.0;
        sim::Push p = toPush(h, scenario_.push_limits, "pushes[" + std::to_string(i++) + "]", &t);
        sorted.emplace_back(t, p);
      }
      // push_script.py sends the pushes sorted by t (stable), as loadScenario orders a file's.
      std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      scenario_.pushes.clear();
      for (const auto& p : sorted) scenario_.pushes.push_back(p.second);
    }
  }
  py::dict run() const { return runLoaded(scenario_); }
  py::dict options() const { return scenarioOptionDefaults(scenario_.options); }
  const Scenario& scenario() const { return scenario_; }

 private:
  Scenario scenario_;
};

}  // namespace

void bindBatch(py::module_& m) {
  m.def("scenario_option_defaults", [] { return scenarioOptionDefaults(ScenarioOptions()); },
        "ScenarioOptions' fields and their C++ defaults (pkg_dir empty: aerial_phri.package_dir()).");
  m.def("sweep_option_defaults", [] { return scenarioOptionDefaults(sweepDefaults()); },
        "The defaults run_trials starts from (`aerial_phri_batch sweep`'s).");
  m.def("trial_range_defaults", &trialRangeDefaults, "TrialRanges' fields and defaults.");
  m.def("trial_columns", &trialColumns, "The CSV columns of aerial_phri_batch sweep, in order.");
  m.def("run_trials", &runTrials, py::arg("options"), py::arg("ranges"), py::arg("runs"), py::arg("threads") = 1,
        "Runs the push trials `runs` of a sweep (batch::runTrial) on the scenario loaded once from `options`;\n"
        "one dict per run keyed by the sweep CSV's columns, full precision. The GIL is released.");
  py::class_<PyScenario>(m, "Scenario")
      .def(py::init<const py::dict&, const py::object&>(), py::arg("options"), py::arg("pushes") = py::none())
      .def("run", &PyScenario::run, "Runs the scenario; every state t_0 ... t_N as numpy arrays (GIL released).")
      .def_property_readonly("options", &PyScenario::options)
      .def_property_readonly("period_s", [](const PyScenario& s) { return 1e-9 * s.scenario().period_ns; })
      .def_property_readonly("n_rotors", [](const PyScenario& s) { return s.scenario().vehicle.n(); })
      .def_property_readonly("admittance_stiffness", [](const PyScenario& s) {
        Eigen::Matrix<double, 6, 1> k = s.scenario().admittance.params.stiffness;
        return std::vector<double>(k.data(), k.data() + 6);
      })
      .def_property_readonly("push_count", [](const PyScenario& s) { return s.scenario().pushes.size(); });
}

}  // namespace python
}  // namespace aerial_phri
