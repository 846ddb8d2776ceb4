// The Python module `mop` (its compiled part, mop._mop): one submodule per library area, errors
// as Python exceptions with mop's message.

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "mop/core/error.hpp"
#include "mop/core/version.hpp"

namespace py = pybind11;

namespace {

// An exception class `mop.<name>` deriving from `bases` (a tuple).
PyObject* newException(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  PyObject* e =
      PyErr_NewExceptionWithDoc((std::string("mop.") + name).c_str(), doc, bases.ptr(), nullptr);
  if (!e) throw py::error_already_set();
  m.add_object(name, py::handle(e));
  return e;
}

}  // namespace

PYBIND11_MODULE(_mop, m) {
  m.doc() = "mop: multimodal object perception for robots (C++ library bindings)";
  m.attr("__version__") = mop::versionString();

  static PyObject* error = newException(m, "Error", py::make_tuple(py::handle(PyExc_RuntimeError)),
                                        "Any error of mop (mop::Error).");
  static PyObject* io_error =
      newException(m, "IoError", py::make_tuple(py::handle(error), py::handle(PyExc_OSError)),
                   "A file could not be read or written; the message names it.");
  static PyObject* data_error =
      newException(m, "DataError", py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)),
                   "Data that mop cannot use (the message says why).");
  static PyObject* invalid = newException(
      m, "InvalidArgument", py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)),
      "An option or argument holds an invalid value (array shape, dtype, option).");
  static PyObject* unavailable =
      newException(m, "UnavailableError", py::make_tuple(py::handle(error)),
                   "A facility is missing on this machine (e.g. no EGL for the renderer).");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mop::IoError& e) {
      PyErr_SetString(io_error, e.what());
    } catch (const mop::DataError& e) {
      PyErr_SetString(data_error, e.what());
    } catch (const mop::InvalidArgument& e) {
      PyErr_SetString(invalid, e.what());
    } catch (const mop::UnavailableError& e) {
      PyErr_SetString(unavailable, e.what());
    } catch (const mop::Error& e) {
      PyErr_SetString(error, e.what());
    }
  });

  mop::python::bindIo(m.def_submodule("io", "clouds, Kinect frames, datasets"));
  mop::python::bindScene(m.def_submodule("scene", "table-top scene segmentation (sec. 2.6.4)"));
  mop::python::bindFeatures(m.def_submodule("features", "fusion and the eight descriptors"));
  mop::python::bindClassify(m.def_submodule("classify", "the composite 2D+3D classifier"));
  mop::python::bindSegment(m.def_submodule("segment", "in-hand figure/ground segmentation"));
  mop::python::bindActive(m.def_submodule("active", "active in-hand recognition (chapter 3)"));
  mop::python::bindSim(m.def_submodule("sim", "the simulator's rigs"));
}
