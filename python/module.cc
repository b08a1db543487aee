// The compiled part of the Python package fls3d (python/fls3d/__init__.py
// re-exports it): pybind11 bindings of the library, numpy in and out.
#include <pybind11/pybind11.h>

#include "python/bindings.h"

PYBIND11_MODULE(_fls3d, m) {
  m.doc() = "fls3d: elevation of forward-looking sonar images (C++ core)";
  using namespace fls3d::python;
  BindSonar(m);
  BindSequence(m);
  BindOptions(m);
  BindSolve(m);
  BindDiagnose(m);
  BindMotion(m);
  BindLabelManifest(m);
}
