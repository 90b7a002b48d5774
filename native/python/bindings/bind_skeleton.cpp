// MarkerSet and SkeletonModel.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"

namespace mocaplabel::bindings {

void define_skeleton(py::module_& m) {
  py::class_<MarkerSet>(m, "MarkerSet", "Named markers, the segment each sits on, and the segment hierarchy.")
      .def(py::init<std::string, std::vector<std::string>, std::vector<int>, std::vector<std::string>,
                    std::vector<int>>(),
           py::arg("name"), py::arg("segment_names"), py::arg("segment_parents"), py::arg("marker_names"),
           py::arg("marker_segments"),
           "segment_parents[i]: index of segment i's parent or -1 for a root; marker_segments[j]: index of the "
           "segment marker j sits on. Raises ValueError on empty sets, duplicate names, cycles or bad indices.")
      .def_property_readonly("name", &MarkerSet::name)
      .def_property_readonly("segment_names", &MarkerSet::segment_names)
      .def_property_readonly("segment_parents", &MarkerSet::segment_parents)
      .def_property_readonly("marker_names", &MarkerSet::marker_names)
      .def_property_readonly("marker_segments", &MarkerSet::marker_segments)
      .def_property_readonly("marker_count", &MarkerSet::marker_count)
      .def("marker_index", &MarkerSet::marker_index, py::arg("marker"), "Index of a marker, -1 if absent.")
      .def("__repr__", [](const MarkerSet& s) {
        return "<MarkerSet '" + s.name() + "': " + std::to_string(s.marker_count()) + " markers on " +
               std::to_string(s.segment_count()) + " segments>";
      });

  py::class_<SkeletonModel>(m, "SkeletonModel",
                            "A marker set with rest positions in metres: the reference skeleton the labelers fit.")
      .def(py::init<MarkerSet, Positions>(), py::arg("marker_set"), py::arg("rest"),
           "rest: (markers, 3) float array in metres, one row per marker of the set (copied). Raises ValueError on "
           "a size mismatch or a non-finite position.")
      .def_property_readonly("marker_set", &SkeletonModel::marker_set)
      .def_property_readonly("rest", &SkeletonModel::rest, "(markers, 3) rest positions in metres.")
      .def_property_readonly("marker_parents", &SkeletonModel::marker_parents,
                             "Parent marker of each marker in the SOM's tree (-1 for roots).")
      .def_property_readonly("rest_lengths", &SkeletonModel::rest_lengths,
                             "Rest distance of each marker to its tree parent, metres.");
}

}  // namespace mocaplabel::bindings
