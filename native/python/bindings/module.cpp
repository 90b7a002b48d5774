// The mocaplabel._core extension module: one define_<area>(m) per area.
#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  namespace b = mocaplabel::bindings;
  m.doc() = "Native core of Mocap Labeler: skeleton models, labelers and mocap file formats.";
  m.attr("__version__") = MOCAPLABEL_VERSION;
  b::define_errors(m);
  b::define_skeleton(m);
  b::define_labeling(m);
  b::define_som(m);
  b::define_io(m);
  b::define_robust(m);
}
