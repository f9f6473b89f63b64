// The Motion part of the _choreo module (bind_motion.cc).
#pragma once

#include <pybind11/pybind11.h>

#include <optional>

#include "choreo/sdk/motion_filter.h"
#include "choreo/sdk/params.h"

namespace choreo::python {

/// Adds _choreo.Model, _choreo.Motion, read_motion and builtin_model to `m` (after SceneError).
void BindMotion(pybind11::module_& m);
/// Adds _choreo.Path (sdk::PathCurve) and PathError to `m` (bind_path.cc).
void BindPath(pybind11::module_& m);
/// A MOTION parameter value when `h` is a choreo.Motion (a copy of it), else nothing.
std::optional<sdk::Value> MotionValue(const pybind11::handle& h);
/// A filter's report as a dict.
pybind11::dict ReportDict(const sdk::FilterReport& report);

}  // namespace choreo::python
