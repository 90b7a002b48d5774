// Placeholder until the io area lands; replaced wholesale by it.
#include "bindings.hpp"

namespace mocaplabel::bindings {

void define_io(py::module_&) {}

}  // namespace mocaplabel::bindings
