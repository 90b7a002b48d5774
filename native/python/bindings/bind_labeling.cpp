// The Labeling result shared by every method. Its arrays are views of the
// C++ buffers, kept alive by the Labeling object: nothing is copied.
#include "bindings.hpp"
#include "mocaplabel/core/labeling.hpp"

namespace mocaplabel::bindings {
namespace {

template <class T>
py::array_t<T> view(const std::vector<T>& v, std::vector<py::ssize_t> shape, py::handle owner) {
  return py::array_t<T>(shape, v.data(), owner);
}

}  // namespace

void define_labeling(py::module_& m) {
  py::class_<Labeling>(m, "Labeling", "Labels of every point of a take, with confidences and fitted positions.")
      .def_readonly("frames", &Labeling::frames)
      .def_readonly("points", &Labeling::points)
      .def_readonly("markers", &Labeling::markers)
      .def_property_readonly(
          "labels",
          [](py::object self) {
            auto& l = self.cast<const Labeling&>();
            return view(l.labels, {l.frames, l.points}, self);
          },
          "(frames, points) int32: marker index of each point, -1 where unlabeled or no point.")
      .def_property_readonly(
          "confidence",
          [](py::object self) {
            auto& l = self.cast<const Labeling&>();
            return view(l.confidence, {l.frames, l.points}, self);
          },
          "(frames, points) float32 in [0, 1]; 0 where unlabeled.")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            auto& l = self.cast<const Labeling&>();
            // A method may skip storing positions to save memory: then (0, markers, 3).
            py::ssize_t rows = l.positions.empty() ? 0 : l.frames;
            return view(l.positions, {rows, l.markers, 3}, self);
          },
          "(frames, markers, 3) float32: fitted marker positions in metres (the SOM's neurons); "
          "(0, markers, 3) when the method was asked not to keep them.")
      .def_property_readonly(
          "iterations",
          [](py::object self) {
            auto& l = self.cast<const Labeling&>();
            return view(l.iterations, {l.frames}, self);
          },
          "(frames,) int32: adaptation iterations used per frame (0 for non-iterative methods).")
      .def_property_readonly(
          "stage_names",
          [](const Labeling& l) {
            py::list names;
            for (const auto& n : l.stage_names) names.append(n);
            return names;
          },
          "Names of the stages that ran (the robust method with trace_stages), else empty.")
      .def_property_readonly(
          "changed_by",
          [](py::object self) {
            auto& l = self.cast<const Labeling&>();
            py::ssize_t rows = l.changed_by.empty() ? 0 : l.frames;
            return view(l.changed_by, {rows, l.points}, self);
          },
          "(frames, points) int8: index into stage_names of the stage that last changed each label, -1 where "
          "none did; (0, points) unless traced.");
}

}  // namespace mocaplabel::bindings
