// Shared helpers of the pybind11 bindings: one define_<area>(m) per area, and
// the conversions every area uses at the boundary.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "mocaplabel/core/corrections.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/core/progress.hpp"

namespace mocaplabel::bindings {

namespace py = pybind11;

void define_errors(py::module_& m);
void define_skeleton(py::module_& m);
void define_labeling(py::module_& m);
void define_som(py::module_& m);
void define_io(py::module_& m);
void define_robust(py::module_& m);

// float32 C-contiguous arrays pass through untouched; anything else is
// converted (one copy) by forcecast.
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;

// Checks a (frames, points, 3) array and views it without copying. The array
// must outlive the view (keep the py::array alive in the caller).
inline PointFrames point_frames(const FloatArray& a, const char* what = "points") {
  if (a.ndim() != 3 || a.shape(2) != 3)
    throw InvalidArgument(std::string(what) + " must have shape (frames, points, 3)");
  return PointFrames{a.data(), static_cast<Index>(a.shape(0)), static_cast<Index>(a.shape(1))};
}

// Hands a vector to NumPy without copying: the array owns it through a capsule.
template <class T>
py::array_t<T> to_numpy(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), free_when_done);
}

// Wraps an optional Python callable progress(done, total) -> bool|None for
// native code running without the GIL: the GIL is taken only around the call.
// A callback returning False cancels; None or True goes on.
inline ProgressFn progress_callback(const py::object& cb) {
  if (cb.is_none()) return {};
  auto held = std::make_shared<py::object>(cb);
  return [held](std::int64_t done, std::int64_t total) {
    py::gil_scoped_acquire gil;
    py::object r = (*held)(done, total);
    return r.is_none() || r.cast<bool>();
  };
}

// A sequence of (frame, column, marker index or None) as Corrections.
inline std::vector<Correction> corrections_from(const py::object& items) {
  std::vector<Correction> out;
  if (items.is_none()) return out;
  for (const py::handle item : items) {
    const auto t = py::reinterpret_borrow<py::sequence>(item);
    if (py::len(t) != 3) throw InvalidArgument("a correction is (frame, column, marker index or None)");
    out.push_back({t[0].cast<Index>(), t[1].cast<Index>(), t[2].is_none() ? -1 : t[2].cast<int>()});
  }
  return out;
}

}  // namespace mocaplabel::bindings
