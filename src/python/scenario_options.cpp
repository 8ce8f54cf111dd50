// Python dicts -> ScenarioOptions / TrialRanges (scenario_options.h).
#include "scenario_options.h"

#include <cmath>
#include <cstdint>
#include <sstream>

#include "aerial_phri/control/controller_factory.h"
#include "python_errors.h"

namespace py = pybind11;

namespace aerial_phri {
namespace python {

namespace {

using batch::Range;
using batch::ScenarioOptions;
using batch::TrialRanges;

// Seeds stay below 2^53 (batch_main.cpp kMaxSeed: a seed printed in a CSV as a double reads back).
constexpr long long kMaxSeed = (1LL << 53);

enum class Kind { kString, kBool, kDouble, kSeed, kOverrides };

struct OptionField {
  const char* name;
  Kind kind;
  std::string ScenarioOptions::*s = nullptr;
  bool ScenarioOptions::*b = nullptr;
  double ScenarioOptions::*d = nullptr;
  uint64_t ScenarioOptions::*u = nullptr;
};

// One row per ScenarioOptions field (batch_scenario.h), in its order.
const std::vector<OptionField>& optionFields() {
  static const std::vector<OptionField> f = {
      {"pkg_dir", Kind::kString, &ScenarioOptions::pkg_dir},
      {"vehicle", Kind::kString, &ScenarioOptions::vehicle},
      {"law", Kind::kString, &ScenarioOptions::law},
      {"timeline_file", Kind::kString, &ScenarioOptions::timeline_file},
      {"pushes_file", Kind::kString, &ScenarioOptions::pushes_file},
      {"observer", Kind::kString, &ScenarioOptions::observer},
      {"admittance", Kind::kBool, nullptr, &ScenarioOptions::admittance},
      {"compliant", Kind::kBool, nullptr, &ScenarioOptions::compliant},
      {"disturbance_feedback", Kind::kBool, nullptr, &ScenarioOptions::disturbance_feedback},
      {"model_scale", Kind::kDouble, nullptr, nullptr, &ScenarioOptions::model_scale},
      {"noise", Kind::kBool, nullptr, &ScenarioOptions::noise},
      {"noise_seed", Kind::kSeed, nullptr, nullptr, nullptr, &ScenarioOptions::noise_seed},
      {"duration", Kind::kDouble, nullptr, nullptr, &ScenarioOptions::duration},
      {"start_hovering", Kind::kBool, nullptr, &ScenarioOptions::start_hovering},
      {"hover_height", Kind::kDouble, nullptr, nullptr, &ScenarioOptions::hover_height},
      {"tare_at", Kind::kDouble, nullptr, nullptr, &ScenarioOptions::tare_at},
      {"envelope_fit", Kind::kBool, nullptr, &ScenarioOptions::envelope_fit},
      {"envelope_share", Kind::kDouble, nullptr, nullptr, &ScenarioOptions::envelope_share},
      {"overrides", Kind::kOverrides},
  };
  return f;
}

std::string yamlNumber(double d) {
  std::ostringstream s;
  s.precision(17);
  s << d;
  return s.str();
}

// An override's value as the YAML text ScenarioOptions::overrides holds.
std::string overrideText(const py::handle& v, const std::string& what) {
  if (py::isinstance<py::str>(v)) return py::cast<std::string>(v);
  if (py::isinstance<py::bool_>(v)) return py::cast<bool>(v) ? "true" : "false";
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || PyObject_HasAttrString(v.ptr(), "tolist")) {
    py::object seq = py::reinterpret_borrow<py::object>(v);
    if (PyObject_HasAttrString(v.ptr(), "tolist")) seq = seq.attr("tolist")();  // numpy arrays and scalars
    if (!(py::isinstance<py::list>(seq) || py::isinstance<py::tuple>(seq))) return yamlNumber(toFinite(seq, what));
    std::string out = "[";
    size_t i = 0;
    for (const py::handle& x : seq) {
      out += (i ? ", " : "") + yamlNumber(toFinite(x, what + "[" + std::to_string(i) + "]"));
      ++i;
    }
    if (i == 0) valueError(what + " must not be an empty list");
    return out + "]";
  }
  return yamlNumber(toFinite(v, what));
}

Range toRange(const py::handle& v, const std::string& what) {
  if (py::isinstance<py::str>(v)) typeError(what + " must be a number or (min, max), got str");
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || PyObject_HasAttrString(v.ptr(), "__len__")) {
    py::sequence seq = py::reinterpret_borrow<py::sequence>(v);
    if (py::len(seq) != 2)
      valueError(what + " must be (min, max), got " + std::to_string(py::len(seq)) + " values" +
                 (py::len(seq) == 0 ? " (an empty range)" : ""));
    Range r{toFinite(seq[0], what + "[0]"), toFinite(seq[1], what + "[1]")};
    if (r.max < r.min)
      valueError(what + " = (" + yamlNumber(r.min) + ", " + yamlNumber(r.max) + ") is inverted: min must be <= max");
    return r;
  }
  const double d = toFinite(v, what);
  return {d, d};
}

py::tuple rangeTuple(const Range& r) { return py::make_tuple(r.min, r.max); }

}  // namespace

std::vector<std::string> scenarioOptionNames() {
  std::vector<std::string> n;
  for (const auto& f : optionFields()) n.push_back(f.name);
  return n;
}

py::dict scenarioOptionDefaults(const ScenarioOptions& o) {
  py::dict d;
  for (const auto& f : optionFields()) {
    switch (f.kind) {
      case Kind::kString: d[f.name] = o.*(f.s); break;
      case Kind::kBool: d[f.name] = o.*(f.b); break;
      case Kind::kDouble: d[f.name] = o.*(f.d); break;
      case Kind::kSeed: d[f.name] = o.*(f.u); break;
      case Kind::kOverrides: {
        py::dict ov;
        for (const auto& kv : o.overrides) ov[py::str(kv.first)] = kv.second;
        d[f.name] = ov;
        break;
      }
    }
  }
  return d;
}

ScenarioOptions toScenarioOptions(const py::dict& options, ScenarioOptions o, const std::string& what) {
  for (const auto& item : options) {
    if (!py::isinstance<py::str>(item.first)) typeError(what + " keys must be str, got " + typeName(item.first));
    const std::string key = py::cast<std::string>(item.first);
    const std::string name = what + "['" + key + "']";
    const OptionField* field = nullptr;
    for (const auto& f : optionFields())
      if (key == f.name) field = &f;
    if (!field) {
      std::string known;
      for (const auto& f : optionFields()) known += (known.empty() ? "" : ", ") + std::string(f.name);
      valueError(what + ": unknown key '" + key + "' (known: " + known + ")");
    }
    const py::handle v = item.second;
    switch (field->kind) {
      case Kind::kString: o.*(field->s) = toString(v, name); break;
      case Kind::kBool: o.*(field->b) = toBool(v, name); break;
      case Kind::kDouble: o.*(field->d) = toFinite(v, name); break;
      case Kind::kSeed: o.*(field->u) = static_cast<uint64_t>(toInt(v, name, 0, kMaxSeed)); break;
      case Kind::kOverrides: {
        if (!py::isinstance<py::dict>(v)) typeError(name + " must be a dict '<node>/<key>' -> value, got " + typeName(v));
        for (const auto& kv : py::reinterpret_borrow<py::dict>(v)) {
          if (!py::isinstance<py::str>(kv.first)) typeError(name + " keys must be str, got " + typeName(kv.first));
          const std::string k = py::cast<std::string>(kv.first);
          o.overrides[k] = overrideText(kv.second, name + "['" + k + "']");
        }
        break;
      }
    }
  }
  // The loader's checks (batch_scenario.cpp), here with the key's name (the loader would name the
  // file it did not find); the laws from the one list the controller factory builds from.
  if (options.contains("law")) {
    std::string known;
    bool ok = false;
    for (const std::string& l : controllerLawNames()) {
      known += (known.empty() ? "" : ", ") + l;
      ok = ok || l == o.law;
    }
    if (!ok) valueError(what + "['law'] must be one of " + known + ", got '" + o.law + "'");
  }
  if (options.contains("observer") && o.observer != "momentum" && o.observer != "acceleration" && o.observer != "none")
    valueError(what + "['observer'] must be momentum, acceleration or none, got '" + o.observer + "'");
  if (options.contains("duration") && !(o.duration > 0.0))
    valueError(what + "['duration'] must be > 0 s, got " + yamlNumber(o.duration));
  if (options.contains("model_scale") && !(o.model_scale >= 0.2 && o.model_scale <= 5.0))
    valueError(what + "['model_scale'] must be in [0.2, 5], got " + yamlNumber(o.model_scale));
  return o;
}

std::vector<std::string> trialRangeNames() {
  return {"force", "direction", "point_radius", "push_start", "push_duration", "model_scale", "seed"};
}

py::dict trialRangeDefaults() {
  const TrialRanges r;
  py::dict d;
  d["force"] = rangeTuple(r.force);
  d["direction"] = r.direction;
  d["point_radius"] = r.point_radius;
  d["push_start"] = rangeTuple(r.push_start);
  d["push_duration"] = rangeTuple(r.push_duration);
  d["model_scale"] = rangeTuple(r.model_scale);
  d["seed"] = r.seed;
  return d;
}

TrialRanges toTrialRanges(const py::dict& ranges, const std::string& what) {
  TrialRanges r;
  for (const auto& item : ranges) {
    if (!py::isinstance<py::str>(item.first)) typeError(what + " keys must be str, got " + typeName(item.first));
    const std::string key = py::cast<std::string>(item.first);
    const std::string name = what + "['" + key + "']";
    const py::handle v = item.second;
    if (key == "force") r.force = toRange(v, name);
    else if (key == "push_start") r.push_start = toRange(v, name);
    else if (key == "push_duration") r.push_duration = toRange(v, name);
    else if (key == "model_scale") r.model_scale = toRange(v, name);
    else if (key == "point_radius") {
      r.point_radius = toFinite(v, name);
      if (r.point_radius < 0.0) valueError(name + " must be >= 0 m, got " + yamlNumber(r.point_radius));
    } else if (key == "direction") {
      r.direction = toString(v, name);
      if (r.direction != "sphere" && r.direction != "horizontal")
        valueError(name + " must be 'sphere' or 'horizontal', got '" + r.direction + "'");
    } else if (key == "seed") r.seed = static_cast<uint64_t>(toInt(v, name, 0, kMaxSeed));
    else {
      std::string known;
      for (const auto& n : trialRangeNames()) known += (known.empty() ? "" : ", ") + n;
      valueError(what + ": unknown key '" + key + "' (known: " + known + ")");
    }
  }
  // The same physical checks runTrial applies per run, named here before any run starts.
  if (r.force.min < 0.0) valueError(what + "['force'] must be >= 0 N, got min " + yamlNumber(r.force.min));
  if (r.push_start.min < 0.0) valueError(what + "['push_start'] must be >= 0 s, got min " + yamlNumber(r.push_start.min));
  if (r.push_duration.min < 0.0)
    valueError(what + "['push_duration'] must be >= 0 s, got min " + yamlNumber(r.push_duration.min));
  if (r.model_scale.min < 0.2 || r.model_scale.max > 5.0)
    valueError(what + "['model_scale'] must lie in [0.2, 5], got (" + yamlNumber(r.model_scale.min) + ", " +
               yamlNumber(r.model_scale.max) + ")");
  return r;
}

ScenarioOptions sweepDefaults() { return batch::sweepScenarioDefaults(); }  // the CLI's own

}  // namespace python
}  // namespace aerial_phri
