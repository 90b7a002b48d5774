// C3D reading. The file is 512-byte blocks: a header block, the parameter
// section, then the data: per frame, per point X Y Z and a residual word
// (int16 or float), then the frame's analog samples, which are skipped.
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "io/c3d_bytes.hpp"
#include "io/c3d_carry.hpp"
#include "io/c3d_parameters.hpp"
#include "io/file_bytes.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/c3d.hpp"

namespace mocaplabel::io {
namespace {

constexpr std::size_t kBlock = 512;

// Header words are numbered from 1 as in the C3D manual.
std::size_t word(int n) { return static_cast<std::size_t>(n - 1) * 2; }

C3dProcessor processor_of(const C3dBytes& bytes, std::size_t parameter_start) {
  const int p = bytes.u8(parameter_start + 3);
  if (p == 84 || p == 85 || p == 86) return static_cast<C3dProcessor>(p);
  bytes.fail("bad parameter block: unknown processor type " + std::to_string(p) + " (expected 84, 85 or 86)");
}

// The frame range: Vicon's TRIAL:ACTUAL_START/END_FIELD (two 16-bit words
// each, low first) go beyond the header's 65535; then POINT:FRAMES; then the
// header words.
void frame_range(const C3dBytes& bytes, const C3dParameters& params, std::int64_t& first, std::int64_t& frames) {
  first = bytes.u16(word(4));
  const std::int64_t last = bytes.u16(word(5));
  frames = last >= first ? last - first + 1 : 0;
  auto s0 = params.count("TRIAL", "ACTUAL_START_FIELD", 0), s1 = params.count("TRIAL", "ACTUAL_START_FIELD", 1);
  auto e0 = params.count("TRIAL", "ACTUAL_END_FIELD", 0), e1 = params.count("TRIAL", "ACTUAL_END_FIELD", 1);
  auto word16 = [](const std::optional<double>& v) { return v && *v >= 0 && *v <= 65535 && *v == std::floor(*v); };
  if (word16(s0) && word16(s1) && word16(e0) && word16(e1)) {
    const auto start = static_cast<std::int64_t>(*s0) + (static_cast<std::int64_t>(*s1) << 16);
    const auto end = static_cast<std::int64_t>(*e0) + (static_cast<std::int64_t>(*e1) << 16);
    if (end >= start && start >= 0) {
      first = start;
      frames = end - start + 1;
      return;
    }
  }
  // (Beyond 1e15 the truncation check rejects it anyway; the bound keeps the cast defined.)
  if (auto n = params.count("POINT", "FRAMES"); n && *n >= 0 && *n < 1e15 && *n > static_cast<double>(frames))
    frames = static_cast<std::int64_t>(*n);  // the header's last frame stops at 65535
}

// Analog words stored per point frame: ANALOG:USED channels times analog
// samples per point frame; the header word 3 is the fallback.
std::int64_t analog_words(const C3dBytes& bytes, const C3dParameters& params, double point_rate) {
  auto used = params.count("ANALOG", "USED");
  auto rate = params.number("ANALOG", "RATE");
  if (used && *used >= 0 && *used <= 65535 && rate && *rate > 0 && point_rate > 0 && std::isfinite(*rate)) {
    if (*used == 0) return 0;
    const double per_frame = std::round(*rate / point_rate);
    if (per_frame >= 1 && per_frame < 65536)
      return static_cast<std::int64_t>(*used) * static_cast<std::int64_t>(per_frame);
  }
  return bytes.u16(word(3));
}

std::vector<std::string> labels_of(const C3dParameters& params, const char* base, std::size_t n) {
  std::vector<std::string> out = params.strings("POINT", base);
  for (int k = 2; out.size() < n; ++k) {
    auto more = params.strings("POINT", std::string(base) + std::to_string(k));
    if (more.empty()) break;
    out.insert(out.end(), more.begin(), more.end());
  }
  if (out.size() > n) out.resize(n);
  return out;
}

std::string screen_axis(const C3dParameters& params, const char* name) {
  auto v = params.strings("POINT", name);
  return v.empty() ? std::string() : upper(v[0]);
}

char up_axis_of(const std::string& y_screen) { return y_screen.find('Y') != std::string::npos ? 'Y' : 'Z'; }

// The confidence our writer stores: analog channels 1..n hold the points'
// confidence, one sample per frame (MOCAPLABEL:CONFIDENCE_CHANNELS = n, the
// point count). Anything else, including other writers' analog data, is skipped.
std::vector<float> confidence_of(const C3dBytes& bytes, const C3dParameters& params, const Capture& c,
                                 std::size_t data_start, std::size_t frame_bytes, std::size_t word_size,
                                 std::int64_t analog_words) {
  const auto n = params.count(kOwnGroup, "CONFIDENCE_CHANNELS");
  if (!n || *n != static_cast<double>(c.columns) || c.columns == 0 || word_size != 4 ||
      analog_words < static_cast<std::int64_t>(c.columns))
    return {};
  std::vector<float> out(static_cast<std::size_t>(c.frames * c.columns));
  const std::size_t analog_at = static_cast<std::size_t>(c.columns) * 4 * word_size;
  for (Index f = 0; f < c.frames; ++f) {
    const std::uint8_t* row = bytes.at(data_start + static_cast<std::size_t>(f) * frame_bytes + analog_at);
    for (Index p = 0; p < c.columns; ++p)
      out[static_cast<std::size_t>(f * c.columns + p)] = bytes.f32_unchecked(row + static_cast<std::size_t>(p) * 4);
  }
  return out;
}

}  // namespace

Capture read_c3d_bytes(const std::uint8_t* data, std::size_t size, const std::string& name) {
  C3dBytes bytes(data, size, name);
  bytes.need(0, kBlock, "the header block");
  if (bytes.u8(1) != 0x50) bytes.fail("not a C3D file (byte 2 is not 0x50)");
  const int parameter_block = bytes.u8(0);
  if (parameter_block < 2) bytes.fail("bad header: parameter section at block " + std::to_string(parameter_block));
  const std::size_t parameter_start = static_cast<std::size_t>(parameter_block - 1) * kBlock;
  bytes.need(parameter_start, 4, "the parameter section");
  bytes.set_processor(processor_of(bytes, parameter_start));
  C3dParameters params(bytes, parameter_start + 4);

  Capture c;
  const double points = params.count("POINT", "USED").value_or(bytes.u16(word(2)));
  const double scale = params.number("POINT", "SCALE").value_or(bytes.f32(word(7)));
  c.rate = params.number("POINT", "RATE").value_or(bytes.f32(word(11)));
  const double data_block = params.count("POINT", "DATA_START").value_or(bytes.u16(word(9)));
  if (!std::isfinite(scale) || scale == 0.0) bytes.fail("bad POINT:SCALE " + std::to_string(scale));
  if (!is_sampling_rate(c.rate)) bytes.fail("bad POINT:RATE " + std::to_string(c.rate) + ": not " + rate_rule());
  if (!(points >= 0) || points > 65535) bytes.fail("impossible point count " + std::to_string(points));
  if (!(data_block >= 1) || data_block > 65535) bytes.fail("bad data start block " + std::to_string(data_block));
  const bool is_float = scale < 0;
  const std::size_t word_size = is_float ? 4 : 2;
  std::int64_t frames = 0;
  frame_range(bytes, params, c.first_frame, frames);
  const std::int64_t analog = analog_words(bytes, params, c.rate);

  c.columns = static_cast<Index>(points);
  const std::size_t data_start = static_cast<std::size_t>(data_block - 1) * kBlock;
  const std::size_t frame_bytes =
      (static_cast<std::size_t>(c.columns) * 4 + static_cast<std::size_t>(analog)) * word_size;
  if (data_start > size) bytes.fail("truncated file: the data section starts past its end");
  if (frame_bytes == 0) frames = frames > 0 ? frames : 0;
  else if (static_cast<std::size_t>(frames) > (size - data_start) / frame_bytes)
    bytes.fail("truncated file: " + std::to_string(frames) + " frames of " + std::to_string(frame_bytes) +
               " bytes declared, the data section holds " + std::to_string((size - data_start) / frame_bytes));
  if (c.columns == 0) frames = 0;  // nothing to read; a count without data cannot size anything
  c.frames = frames;

  c.units = params.strings("POINT", "UNITS").empty() ? "mm" : trim(params.strings("POINT", "UNITS")[0]);
  double unit = metres_per_unit(c.units);
  if (unit == 0.0) {
    unit = 0.001;  // most writers mean mm; keep what the file said in `units`
  }
  c.labels = labels_of(params, "LABELS", static_cast<std::size_t>(c.columns));
  for (std::size_t i = c.labels.size(); i < static_cast<std::size_t>(c.columns); ++i)
    c.labels.push_back("Point" + std::to_string(i + 1));
  c.descriptions = labels_of(params, "DESCRIPTIONS", static_cast<std::size_t>(c.columns));
  if (c.descriptions.size() != c.labels.size()) c.descriptions.clear();
  c.x_screen = screen_axis(params, "X_SCREEN");
  c.y_screen = screen_axis(params, "Y_SCREEN");
  c.up_axis = up_axis_of(c.y_screen);
  c.c3d_parameters = carried_parameters(params, c.labels);

  const std::size_t samples = static_cast<std::size_t>(c.frames * c.columns);
  c.xyz.assign(samples * 3, std::numeric_limits<float>::quiet_NaN());
  c.residuals.assign(samples, -1.0f);
  const double coordinate_scale = (is_float ? 1.0 : scale) * unit;
  const double residual_scale = std::fabs(scale) * unit;  // residuals in metres, like the points
  for (Index f = 0; f < c.frames; ++f) {
    const std::uint8_t* row = bytes.at(data_start + static_cast<std::size_t>(f) * frame_bytes);
    for (Index p = 0; p < c.columns; ++p) {
      const std::uint8_t* q = row + static_cast<std::size_t>(p) * 4 * word_size;
      double v[4];
      for (int k = 0; k < 4; ++k)
        v[k] = is_float ? static_cast<double>(bytes.f32_unchecked(q + k * word_size))
                        : static_cast<double>(static_cast<std::int16_t>(bytes.u16_unchecked(q + k * word_size)));
      const bool all_zero = v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0;
      const bool finite = std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]);
      if (v[3] < 0.0 || all_zero || !finite) continue;  // missing
      const std::size_t s = static_cast<std::size_t>(f * c.columns + p);
      for (int k = 0; k < 3; ++k) c.xyz[s * 3 + k] = static_cast<float>(v[k] * coordinate_scale);
      // The residual word: camera mask in the high byte, residual in the low.
      const auto w = static_cast<std::uint32_t>(std::fmin(v[3], 65535.0));
      c.residuals[s] = static_cast<float>(static_cast<double>(w & 0xffu) * residual_scale);
    }
  }
  c.confidence = confidence_of(bytes, params, c, data_start, frame_bytes, word_size, analog);
  return c;
}

Capture read_c3d(const std::string& path) {
  const auto bytes = read_file_bytes(path);
  return read_c3d_bytes(bytes.data(), bytes.size(), path);
}

}  // namespace mocaplabel::io
