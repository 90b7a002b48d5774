// Placeholder until the som area lands; replaced wholesale by it.
#include "bindings.hpp"

namespace mocaplabel::bindings {

void define_som(py::module_&) {}

}  // namespace mocaplabel::bindings
