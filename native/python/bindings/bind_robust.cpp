// Placeholder until the robust area lands; replaced wholesale by it.
#include "bindings.hpp"

namespace mocaplabel::bindings {

void define_robust(py::module_&) {}

}  // namespace mocaplabel::bindings
