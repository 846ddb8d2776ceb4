#pragma once
#include <pybind11/pybind11.h>

namespace mop::python {
void bindIo(pybind11::module_ m);
void bindScene(pybind11::module_ m);
void bindFeatures(pybind11::module_ m);
void bindClassify(pybind11::module_ m);
void bindSegment(pybind11::module_ m);
void bindActive(pybind11::module_ m);
void bindSim(pybind11::module_ m);
}  // namespace mop::python
