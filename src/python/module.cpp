// aerial_phri._core: the compiled part of `import aerial_phri` (docs/python.md). The pure-Python
// package python/aerial_phri/ wraps it; keep this module ROS-free, like the core it binds.
#include <pybind11/pybind11.h>

#include "python_errors.h"

namespace py = pybind11;

namespace aerial_phri {
namespace python {
void bindBatch(py::module_& m);
}  // namespace python
}  // namespace aerial_phri

PYBIND11_MODULE(_core, m) {
  m.doc() = "aerial_phri core (C++/Eigen) and batch runner, bound with pybind11";
  aerial_phri::python::registerErrors(m);
#ifdef AERIAL_PHRI_SOURCE_DIR
  m.attr("SOURCE_DIR") = AERIAL_PHRI_SOURCE_DIR;
#endif
  aerial_phri::python::bindBatch(m);
}
