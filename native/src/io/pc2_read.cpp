#include <cmath>
#include <cstring>
#include <limits>

#include "io/file_bytes.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/pc2.hpp"

namespace mocaplabel::io {
namespace {

constexpr std::size_t kHeader = 32;

std::int32_t i32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
                                   static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24);
}
float f32(const std::uint8_t* p) {
  const auto bits = static_cast<std::uint32_t>(i32(p));
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

}  // namespace

Capture read_pc2(const std::string& path, double rate) {
  if (!(rate > 0.0) || !std::isfinite(rate)) throw InvalidArgument("the PC2 rate must be a positive number of Hz");
  const auto bytes = read_file_bytes(path);
  auto fail = [&](const std::string& what) { throw FileFormatError(path + ": " + what); };
  if (bytes.size() < kHeader) fail("truncated file: shorter than the 32-byte PC2 header");
  if (std::memcmp(bytes.data(), "POINTCACHE2\0", 12) != 0) fail("not a PC2 file (no POINTCACHE2 signature)");
  const std::int32_t points = i32(&bytes[16]);
  const float start = f32(&bytes[20]);
  const std::int32_t samples = i32(&bytes[28]);
  if (points < 0 || samples < 0) fail("impossible counts: negative points or samples");
  const auto need = static_cast<std::uint64_t>(points) * static_cast<std::uint64_t>(samples) * 12u;
  if (need > bytes.size() - kHeader)
    fail("truncated file: " + std::to_string(samples) + " samples of " + std::to_string(points) + " points need " +
         std::to_string(need + kHeader) + " bytes, the file has " + std::to_string(bytes.size()));
  Capture c;
  c.frames = samples;
  c.columns = points;
  c.rate = rate;
  c.first_frame = std::isfinite(start) && std::fabs(start) < 1e15 ? static_cast<std::int64_t>(std::lround(start)) : 1;
  c.units = "m";
  c.up_axis = 'Z';
  for (std::int32_t p = 0; p < points; ++p) c.labels.push_back("P" + std::to_string(p + 1));
  c.xyz.resize(static_cast<std::size_t>(need / 4));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t s = 0; s < c.xyz.size() / 3; ++s) {
    float v[3];
    for (int k = 0; k < 3; ++k) v[k] = f32(&bytes[kHeader + (s * 3 + static_cast<std::size_t>(k)) * 4]);
    const bool present = std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
    for (int k = 0; k < 3; ++k) c.xyz[s * 3 + static_cast<std::size_t>(k)] = present ? v[k] : nan;
  }
  return c;
}

}  // namespace mocaplabel::io
