#include <cmath>
#include <cstring>
#include <limits>

#include "io/file_bytes.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/pc2.hpp"

namespace mocaplabel::io {
namespace {

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}
void put_float(std::vector<std::uint8_t>& out, float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  put32(out, bits);
}

}  // namespace

void write_pc2(const std::string& path, const Capture& c) {
  validate(c);
  if (c.columns > 0x7fffffff || c.frames > 0x7fffffff) throw InvalidArgument("PC2 counts are 32-bit");
  std::vector<std::uint8_t> out;
  out.reserve(32 + c.xyz.size() * 4);
  const char magic[12] = "POINTCACHE2";
  out.insert(out.end(), magic, magic + 12);
  put32(out, 1);
  put32(out, static_cast<std::uint32_t>(c.columns));
  put_float(out, static_cast<float>(c.first_frame));
  put_float(out, 1.0f);  // one sample per scene frame
  put32(out, static_cast<std::uint32_t>(c.frames));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t s = 0; s < c.xyz.size() / 3; ++s) {
    const float* q = &c.xyz[s * 3];
    const bool present = std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
    for (int k = 0; k < 3; ++k) put_float(out, present ? q[k] : nan);
  }
  write_file_bytes(path, out.data(), out.size());
}

}  // namespace mocaplabel::io
