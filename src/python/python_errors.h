#pragma once
/**
 * @file python_errors.h
 * @brief How the Python API (module aerial_phri._core) refuses an argument: every message names the
 *        parameter (or the dict key) it is about, as the C++ side's validate() messages do.
 *
 * ValueError: a value out of range, an unknown key, an empty or inverted range, a file the scenario
 * loader refuses (its std::runtime_error message, which names the file and key).
 * ParameterTypeError (a subclass of both TypeError and ValueError, so `except ValueError` catches
 * every refusal of a dict entry and `except TypeError` the Python convention for a wrong type): a
 * value of the wrong type.
 */
#include <stdexcept>
#include <string>

#include <pybind11/pybind11.h>

namespace aerial_phri {
namespace python {

/// Thrown by the converters; translated to aerial_phri.ParameterTypeError.
struct ParameterTypeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Creates aerial_phri._core.ParameterTypeError and registers the translators (ParameterTypeError
/// -> it, std::invalid_argument and std::runtime_error from the core -> ValueError).
void registerErrors(pybind11::module_& m);

[[noreturn]] inline void valueError(const std::string& msg) { throw pybind11::value_error(msg); }
[[noreturn]] inline void typeError(const std::string& msg) { throw ParameterTypeError(msg); }

/// The Python type name of o, for messages ("got str").
std::string typeName(const pybind11::handle& o);

/// A real number (int or float, not bool), finite; `what` names it.
double toFinite(const pybind11::handle& o, const std::string& what);
/// A whole number (int, not bool) in [min, max].
long long toInt(const pybind11::handle& o, const std::string& what, long long min, long long max);
/// A bool (True/False or numpy.bool_).
bool toBool(const pybind11::handle& o, const std::string& what);
/// A str.
std::string toString(const pybind11::handle& o, const std::string& what);

}  // namespace python
}  // namespace aerial_phri
