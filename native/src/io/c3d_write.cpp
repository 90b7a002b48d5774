// C3D writing: float data, Intel byte order, no analog channels. The
// parameter blocks are those the common readers (Vicon Nexus, Mokka, OpenSim
// through ezc3d, Blender's io_anim_c3d) look at.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/file_bytes.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/c3d.hpp"

namespace mocaplabel::io {
namespace {

constexpr std::size_t kBlock = 512;
constexpr std::size_t kSectionHeader = 4;
constexpr std::size_t kMaxLabelsPerParameter = 255;  // a dimension is one byte

void put16(std::vector<std::uint8_t>& out, int v) {
  const auto u = static_cast<std::uint16_t>(v);
  out.push_back(static_cast<std::uint8_t>(u & 0xff));
  out.push_back(static_cast<std::uint8_t>(u >> 8));
}
void put_float(std::vector<std::uint8_t>& out, float f) {
  std::uint8_t b[4];
  std::memcpy(b, &f, 4);  // the writer runs on little-endian hosts (x86, arm64), as Intel wants
  out.insert(out.end(), b, b + 4);
}
void set16(std::vector<std::uint8_t>& out, std::size_t at, int v) {
  const auto u = static_cast<std::uint16_t>(v);
  out[at] = static_cast<std::uint8_t>(u & 0xff);
  out[at + 1] = static_cast<std::uint8_t>(u >> 8);
}
void set_float(std::vector<std::uint8_t>& out, std::size_t at, float f) { std::memcpy(&out[at], &f, 4); }

// Builds the entries of the parameter section, each pointing to the next.
class ParameterWriter {
 public:
  void group(int id, const std::string& name, const std::string& description) {
    begin(-id, name);
    out_.push_back(static_cast<std::uint8_t>(description.size()));
    out_.insert(out_.end(), description.begin(), description.end());
  }
  // Returns where the values sit in the finished section, for patching.
  std::size_t int16(int group, const std::string& name, std::vector<int> values, bool array = false) {
    std::vector<std::uint8_t> data;
    for (int v : values) put16(data, v);
    param(group, name, 2,
          array || values.size() != 1 ? std::vector<int>{static_cast<int>(values.size())} : std::vector<int>{}, data);
    return kSectionHeader + out_.size() - 1 - data.size();
  }
  void real(int group, const std::string& name, float value) {
    std::vector<std::uint8_t> data;
    put_float(data, value);
    param(group, name, 4, {}, data);
  }
  void text(int group, const std::string& name, const std::string& value) {
    strings(group, name, {value}, /*as_array=*/false);
  }
  // Fixed-width blank-padded strings, dims (width, n).
  void strings(int group, const std::string& name, const std::vector<std::string>& values, bool as_array = true) {
    std::size_t width = 1;
    for (const auto& v : values) width = std::max(width, v.size());
    if (width > 255)
      throw InvalidArgument("C3D: '" + values.front().substr(0, 40) + "...' is longer than 255 characters");
    std::vector<std::uint8_t> data;
    for (const auto& v : values) {
      data.insert(data.end(), v.begin(), v.end());
      data.insert(data.end(), width - v.size(), ' ');
    }
    std::vector<int> dims{static_cast<int>(width)};
    if (as_array) dims.push_back(static_cast<int>(values.size()));
    param(group, name, -1, dims, data);
  }
  // The section: a 4-byte header, the entries (the last pointing nowhere),
  // padded to whole blocks.
  std::vector<std::uint8_t> finish() {
    if (last_offset_ != 0) set16(out_, last_offset_, 0);
    std::vector<std::uint8_t> section{1, 0x50, 0, 84};  // kSectionHeader bytes
    section.insert(section.end(), out_.begin(), out_.end());
    const std::size_t blocks = (section.size() + kBlock - 1) / kBlock;
    if (blocks > 255) throw InvalidArgument("C3D: the parameter section would exceed 255 blocks (too many labels)");
    section.resize(blocks * kBlock, 0);
    section[2] = static_cast<std::uint8_t>(blocks);
    return section;
  }

 private:
  void begin(int id, const std::string& name) {
    close_previous();
    out_.push_back(static_cast<std::uint8_t>(name.size()));
    out_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(id)));
    out_.insert(out_.end(), name.begin(), name.end());
    last_offset_ = out_.size();
    put16(out_, 0);  // patched when the next entry starts
  }
  void close_previous() {
    if (last_offset_ == 0) return;
    const std::size_t distance = out_.size() - last_offset_;
    if (distance > 32767) throw InvalidArgument("C3D: a parameter is too large for its 16-bit offset");
    set16(out_, last_offset_, static_cast<int>(distance));
  }
  void param(int group, const std::string& name, int type, const std::vector<int>& dims,
             const std::vector<std::uint8_t>& data) {
    begin(group, name);
    out_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(type)));
    out_.push_back(static_cast<std::uint8_t>(dims.size()));
    for (int d : dims) out_.push_back(static_cast<std::uint8_t>(d));
    out_.insert(out_.end(), data.begin(), data.end());
    out_.push_back(0);  // no description
  }

  std::vector<std::uint8_t> out_;
  std::size_t last_offset_ = 0;
};

// LABELS, LABELS2, ... of at most 255 entries each.
void chunked_strings(ParameterWriter& w, int group, const std::string& base, const std::vector<std::string>& values) {
  if (values.empty()) {
    w.strings(group, base, {""});
    return;
  }
  for (std::size_t start = 0, k = 1; start < values.size(); start += kMaxLabelsPerParameter, ++k) {
    const std::size_t end = std::min(values.size(), start + kMaxLabelsPerParameter);
    std::vector<std::string> chunk(values.begin() + static_cast<std::ptrdiff_t>(start),
                                   values.begin() + static_cast<std::ptrdiff_t>(end));
    w.strings(group, k == 1 ? base : base + std::to_string(k), chunk);
  }
}

// The residual step: 0.01 of the file's unit, coarser when residuals exceed
// what one byte holds at that step.
float residual_step(const Capture& c) {
  float largest = 0.0f;
  for (float r : c.residuals)
    if (std::isfinite(r)) largest = std::max(largest, r);
  return largest / 0.01f > 255.0f ? largest / 255.0f : 0.01f;
}

}  // namespace

std::vector<std::uint8_t> c3d_bytes(const Capture& c) {
  validate(c);
  if (c.columns > 65535) throw InvalidArgument("C3D holds at most 65535 points per frame");
  const std::string units = c.units == "m" ? "m" : "mm";
  const float unit_scale = units == "m" ? 1.0f : 1000.0f;
  const float step = residual_step(c);
  const auto frames = static_cast<std::int64_t>(c.frames);
  const std::int64_t first = std::clamp<std::int64_t>(c.first_frame, 1, 0x7fffffff);
  const std::int64_t last = first + frames - 1;  // below first for an empty take

  // Data comes right after the parameters: write them first to learn where.
  ParameterWriter w;
  w.group(1, "POINT", "3-D point parameters");
  w.group(2, "ANALOG", "Analog data parameters");
  w.group(3, "TRIAL", "Trial range");
  w.group(4, "MANUFACTURER", "Writer of the file");
  w.int16(1, "USED", {static_cast<int>(c.columns)});
  // DATA_START depends on the section's size, known only at the end: patched then.
  const std::size_t data_start_at = w.int16(1, "DATA_START", {0});
  // FRAMES is read as unsigned 16 bits; beyond that a float, and TRIAL gives the exact range.
  if (frames <= 65535) w.int16(1, "FRAMES", {static_cast<int>(frames)});
  else w.real(1, "FRAMES", static_cast<float>(frames));
  w.real(1, "SCALE", -step);
  w.real(1, "RATE", static_cast<float>(c.rate));
  w.text(1, "UNITS", units);
  chunked_strings(w, 1, "LABELS", c.labels);
  chunked_strings(w, 1, "DESCRIPTIONS",
                  c.descriptions.empty() ? std::vector<std::string>(c.labels.size()) : c.descriptions);
  w.text(1, "X_SCREEN", "+X");
  w.text(1, "Y_SCREEN", c.up_axis == 'Y' ? "+Y" : "+Z");
  w.int16(2, "USED", {0});
  w.real(2, "RATE", static_cast<float>(c.rate));
  w.int16(3, "ACTUAL_START_FIELD", {static_cast<int>(first & 0xffff), static_cast<int>(first >> 16)}, true);
  w.int16(3, "ACTUAL_END_FIELD", {static_cast<int>(last & 0xffff), static_cast<int>(last >> 16)}, true);
  w.real(3, "CAMERA_RATE", static_cast<float>(c.rate));
  w.text(4, "COMPANY", "Mocap Labeler");
  w.text(4, "SOFTWARE", "mocaplabel");
  std::vector<std::uint8_t> params = w.finish();
  const int data_block = 2 + static_cast<int>(params.size() / kBlock);
  set16(params, data_start_at, data_block);

  std::vector<std::uint8_t> header(kBlock, 0);
  header[0] = 2;
  header[1] = 0x50;
  set16(header, 2, static_cast<int>(c.columns));
  set16(header, 4, 0);  // analog words per frame
  set16(header, 6, static_cast<int>(std::min<std::int64_t>(first, 65535)));
  set16(header, 8, static_cast<int>(std::clamp<std::int64_t>(last, 0, 65535)));
  set16(header, 10, 10);  // maximum interpolation gap
  set_float(header, 12, -step);
  set16(header, 16, data_block);
  set16(header, 18, 0);  // analog samples per frame
  set_float(header, 20, static_cast<float>(c.rate));
  // One allocation for the whole file; memcpy rather than insert, about which
  // GCC 12 gives false -Wstringop-overflow warnings.
  std::vector<std::uint8_t> out(kBlock + params.size());
  out.reserve(out.size() + static_cast<std::size_t>(c.frames * c.columns) * 16 + kBlock);
  std::memcpy(out.data(), header.data(), kBlock);
  std::memcpy(out.data() + kBlock, params.data(), params.size());

  for (Index f = 0; f < c.frames; ++f) {
    for (Index p = 0; p < c.columns; ++p) {
      const std::size_t s = static_cast<std::size_t>(f * c.columns + p);
      const float* q = &c.xyz[s * 3];
      const bool present = std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) &&
                           (c.residuals.empty() || c.residuals[s] >= 0.0f);
      if (!present) {
        for (int k = 0; k < 3; ++k) put_float(out, 0.0f);
        put_float(out, -1.0f);
        continue;
      }
      for (int k = 0; k < 3; ++k) put_float(out, q[k] * unit_scale);
      float byte = 1.0f;  // measured, residual unknown
      if (!c.residuals.empty()) {
        const float r = c.residuals[s];
        byte = std::clamp(std::round(r / step), 0.0f, 255.0f);
        if (r > 0.0f && byte == 0.0f) byte = 1.0f;  // only an exact 0 means "filled"
      }
      put_float(out, byte);
    }
  }
  out.resize((out.size() + kBlock - 1) / kBlock * kBlock, 0);
  return out;
}

void write_c3d(const std::string& path, const Capture& capture) {
  const auto bytes = c3d_bytes(capture);
  write_file_bytes(path, bytes.data(), bytes.size());
}

}  // namespace mocaplabel::io
