// Argument refusals of the Python API (python_errors.h).
#include "python_errors.h"

#include <cmath>

namespace py = pybind11;

namespace aerial_phri {
namespace python {

namespace {
PyObject* g_parameter_type_error = nullptr;  // owned by the module (a module attribute)
}  // namespace

void registerErrors(py::module_& m) {
  // class ParameterTypeError(TypeError, ValueError): both bases share BaseException's layout.
  py::tuple bases = py::make_tuple(py::reinterpret_borrow<py::object>(PyExc_TypeError),
                                   py::reinterpret_borrow<py::object>(PyExc_ValueError));
  g_parameter_type_error = PyErr_NewExceptionWithDoc(
      "aerial_phri._core.ParameterTypeError",
      "A parameter of the wrong type (a TypeError and a ValueError); the message names it.", bases.ptr(), nullptr);
  if (!g_parameter_type_error) throw py::error_already_set();
  m.add_object("ParameterTypeError", py::handle(g_parameter_type_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParameterTypeError& e) {
      PyErr_SetString(g_parameter_type_error, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::domain_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

std::string typeName(const py::handle& o) { return py::str(py::type::handle_of(o).attr("__name__")); }

namespace {
bool isBool(const py::handle& o) {
  if (py::isinstance<py::bool_>(o)) return true;
  // numpy.bool_ is not a Python int subclass: recognise it by name without importing numpy.
  const std::string t = typeName(o);
  return t == "bool_" || t == "bool";
}
bool isInteger(const py::handle& o) {
  if (isBool(o)) return false;
  return py::isinstance<py::int_>(o) || PyObject_HasAttrString(o.ptr(), "__index__");
}
}  // namespace

double toFinite(const py::handle& o, const std::string& what) {
  if (isBool(o) || !(py::isinstance<py::float_>(o) || isInteger(o) || PyObject_HasAttrString(o.ptr(), "__float__")) ||
      py::isinstance<py::str>(o))
    typeError(what + " must be a number, got " + typeName(o));
  const double d = py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(o)));
  if (!std::isfinite(d)) valueError(what + " must be finite, got " + std::to_string(d));
  return d;
}

long long toInt(const py::handle& o, const std::string& what, long long min, long long max) {
  if (!isInteger(o)) typeError(what + " must be a whole number (int), got " + typeName(o));
  const py::int_ i(py::reinterpret_borrow<py::object>(o));
  // Compare as Python ints first: a value beyond long long must not overflow the cast.
  if (py::cast<bool>(i.attr("__lt__")(py::int_(min))) || py::cast<bool>(i.attr("__gt__")(py::int_(max))))
    valueError(what + " must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
               py::cast<std::string>(py::repr(i)));
  return py::cast<long long>(i);
}

bool toBool(const py::handle& o, const std::string& what) {
  if (!isBool(o)) typeError(what + " must be True or False, got " + typeName(o));
  return py::cast<bool>(py::bool_(py::reinterpret_borrow<py::object>(o)));
}

std::string toString(const py::handle& o, const std::string& what) {
  if (!py::isinstance<py::str>(o)) {
    // os.PathLike (pathlib.Path) is a path as good as a str.
    if (PyObject_HasAttrString(o.ptr(), "__fspath__")) return py::cast<std::string>(o.attr("__fspath__")());
    typeError(what + " must be a str, got " + typeName(o));
  }
  return py::cast<std::string>(o);
}

}  // namespace python
}  // namespace aerial_phri
