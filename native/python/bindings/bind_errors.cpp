// Error translation: InvalidArgument is a std::invalid_argument, which pybind11
// already raises as ValueError; the domain errors get Python classes of their own.
#include "bindings.hpp"

namespace mocaplabel::bindings {

void define_errors(py::module_& m) {
  static py::exception<MocapError> mocap_error(m, "MocapError");
  static py::exception<FileFormatError> file_error(m, "FileFormatError", mocap_error.ptr());
  static py::exception<Cancelled> cancelled(m, "Cancelled", mocap_error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Cancelled& e) {
      PyErr_SetString(cancelled.ptr(), e.what());
    } catch (const FileFormatError& e) {
      PyErr_SetString(file_error.ptr(), e.what());
    } catch (const MocapError& e) {
      PyErr_SetString(mocap_error.ptr(), e.what());
    }
  });
}

}  // namespace mocaplabel::bindings
