// libFuzzer target: the C3D reader must throw FileFormatError or return a
// consistent capture for any bytes; never crash, hang or over-allocate.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/c3d.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto c = mocaplabel::io::read_c3d_bytes(data, size, "fuzz.c3d");
    const auto samples = static_cast<std::size_t>(c.frames * c.columns);
    if (c.xyz.size() != samples * 3 || c.labels.size() != static_cast<std::size_t>(c.columns)) std::abort();
    // What was read must also write.
    if (c.columns <= 1000 && samples <= 100000 && c.rate > 0) {
      try {
        (void)mocaplabel::io::c3d_bytes(c);
      } catch (const mocaplabel::InvalidArgument&) {
        // labels over 255 characters cannot be written; that is reported, not a crash
      }
    }
  } catch (const mocaplabel::FileFormatError&) {
  }
  return 0;
}
