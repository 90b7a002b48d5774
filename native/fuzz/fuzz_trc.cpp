// libFuzzer target: the TRC reader must throw FileFormatError or return a
// consistent capture for any text.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/trc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto c = mocaplabel::io::read_trc_bytes(reinterpret_cast<const char*>(data), size, "fuzz.trc");
    if (c.xyz.size() != static_cast<std::size_t>(c.frames * c.columns) * 3 ||
        c.labels.size() != static_cast<std::size_t>(c.columns))
      std::abort();
    if (c.frames * c.columns <= 100000) {
      try {
        (void)mocaplabel::io::trc_text(c, "fuzz.trc");
      } catch (const mocaplabel::InvalidArgument&) {
        // a label holding a tab cannot be written; reported, not a crash
      }
    }
  } catch (const mocaplabel::FileFormatError&) {
  }
  return 0;
}
