// C3D writing: float data, Intel byte order. The parameters the common
// readers (Vicon Nexus, Mokka, OpenSim through ezc3d, py-c3d, Blender's
// io_anim_c3d) look at are derived from the capture; those of the source file
// that we do not own are carried through (io/c3d_carry.hpp). Analog channels
// hold only the labeling's confidence, when the capture has one.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "io/c3d_carry.hpp"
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
    put_description(description);
  }
  // A parameter as the source file held it (values already Intel bytes).
  void carried(int group, const C3dCarriedParameter& p) {
    if (p.data.size() > 32000) throw InvalidArgument("C3D: the parameter " + p.group + ":" + p.name + " is too large");
    param(group, p.name, p.type, p.dims, p.data, p.description);
  }
  // Returns where the values sit in the finished section, for patching.
  std::size_t int16(int group, const std::string& name, std::vector<int> values, bool array = false) {
    std::vector<std::uint8_t> data;
    for (int v : values) put16(data, v);
    param(group, name, 2,
          array || values.size() != 1 ? std::vector<int>{static_cast<int>(values.size())} : std::vector<int>{}, data);
    return kSectionHeader + out_.size() - 1 - data.size();
  }
  void real(int group, const std::string& name, float value) { reals(group, name, {value}, false); }
  void reals(int group, const std::string& name, const std::vector<float>& values, bool array = true) {
    std::vector<std::uint8_t> data;
    for (float v : values) put_float(data, v);
    param(group, name, 4, array ? std::vector<int>{static_cast<int>(values.size())} : std::vector<int>{}, data);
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
    const std::size_t blocks = (kSectionHeader + out_.size() + kBlock - 1) / kBlock;
    if (blocks > 255)
      throw InvalidArgument("C3D: the parameter section would exceed 255 blocks (too many labels or parameters)");
    // Sized once and filled by memcpy, not insert: GCC 12 warns falsely about the insert.
    std::vector<std::uint8_t> section(blocks * kBlock, 0);
    const std::uint8_t header[kSectionHeader] = {1, 0x50, static_cast<std::uint8_t>(blocks), 84};
    std::memcpy(section.data(), header, kSectionHeader);
    if (!out_.empty()) std::memcpy(section.data() + kSectionHeader, out_.data(), out_.size());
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
             const std::vector<std::uint8_t>& data, const std::string& description = "") {
    begin(group, name);
    out_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(type)));
    out_.push_back(static_cast<std::uint8_t>(dims.size()));
    for (int d : dims) out_.push_back(static_cast<std::uint8_t>(d));
    out_.insert(out_.end(), data.begin(), data.end());
    put_description(description);
  }
  void put_description(const std::string& description) {
    const std::size_t n = std::min<std::size_t>(description.size(), 255);
    out_.push_back(static_cast<std::uint8_t>(n));
    out_.insert(out_.end(), description.begin(), description.begin() + static_cast<std::ptrdiff_t>(n));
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

// The residual step in metres: 0.1 mm, so that the byte's top (25.5 mm) is
// beyond any limit a residual filter uses and a wrong label, clamped there,
// is filtered out; coarser when 1 % of the fit errors or more exceed that
// range. The largest few (a ghost's point kept unlabeled, a fit that failed)
// clamp to the byte's top instead of coarsening everyone else's.
constexpr float kFinestResidualStep = 1e-4f;
constexpr double kResidualShareKept = 0.99;
float residual_step(const Capture& c) {
  std::vector<float> positive;
  for (float r : c.residuals)
    if (r > 0.0f && std::isfinite(r)) positive.push_back(r);
  if (positive.empty()) return kFinestResidualStep;
  const auto k = static_cast<std::ptrdiff_t>(kResidualShareKept * static_cast<double>(positive.size() - 1));
  std::nth_element(positive.begin(), positive.begin() + k, positive.end());
  return std::max(kFinestResidualStep, positive[static_cast<std::size_t>(k)] / 255.0f);
}

// "+X", "-Z", ...: a sign and an axis.
bool is_screen_axis(const std::string& s) {
  return s.size() == 2 && (s[0] == '+' || s[0] == '-') && (s[1] == 'X' || s[1] == 'Y' || s[1] == 'Z');
}

// The file's screen axes when they agree with the capture's up axis, else the
// default view for that up axis.
std::pair<std::string, std::string> screen_axes(const Capture& c) {
  if (is_screen_axis(c.x_screen) && is_screen_axis(c.y_screen) && c.y_screen[1] == c.up_axis &&
      c.x_screen[1] != c.y_screen[1])
    return {c.x_screen, c.y_screen};
  return {"+X", std::string("+") + c.up_axis};
}

// A POINT list naming points keeps the entries whose point is written.
std::vector<std::string> entries_written(const C3dCarriedParameter& p, const std::vector<std::string>& labels) {
  std::vector<std::string> kept;
  if (p.dims.size() != 2 || p.dims[0] <= 0) return kept;
  const auto width = static_cast<std::size_t>(p.dims[0]);
  for (std::size_t at = 0; at + width <= p.data.size(); at += width) {
    std::string entry(p.data.begin() + static_cast<std::ptrdiff_t>(at),
                      p.data.begin() + static_cast<std::ptrdiff_t>(at + width));
    entry = trim(entry);
    if (std::find(labels.begin(), labels.end(), entry) != labels.end()) kept.push_back(entry);
  }
  return kept;
}

// The carried parameters, each group under one id after POINT, ANALOG and TRIAL,
// then what the source lacked of MANUFACTURER and TRIAL:CAMERA_RATE, then our
// own group, whose id it returns.
int write_carried(ParameterWriter& w, const Capture& c) {
  bool wrote_manufacturer = false, wrote_camera_rate = false;
  // Groups by their upper-case names (as readers match them), each written as first spelled.
  std::vector<std::string> groups{"POINT", "ANALOG", "TRIAL"};
  for (const auto& p : c.c3d_parameters) {
    const std::string group = upper(p.group), name = upper(p.name);
    if (c3d_owned(group, name)) continue;  // a capture built by hand may hold any
    auto g = std::find(groups.begin(), groups.end(), group);
    if (g == groups.end()) {
      groups.push_back(group);
      w.group(static_cast<int>(groups.size()), p.group, p.group_description);
      g = groups.end() - 1;
    }
    const int id = static_cast<int>(g - groups.begin()) + 1;
    if (p.names_points) {
      const auto kept = entries_written(p, c.labels);
      if (!kept.empty()) w.strings(id, p.name, kept);
    } else {
      w.carried(id, p);
    }
    wrote_manufacturer = wrote_manufacturer || group == "MANUFACTURER";
    wrote_camera_rate = wrote_camera_rate || (group == "TRIAL" && name == "CAMERA_RATE");
  }
  if (!wrote_manufacturer) {
    const int id = static_cast<int>(groups.size()) + 1;
    groups.push_back("MANUFACTURER");
    w.group(id, "MANUFACTURER", "Writer of the file");
    w.text(id, "COMPANY", "Mocap Labeler");
    w.text(id, "SOFTWARE", "mocaplabel");
  }
  if (!wrote_camera_rate) w.real(3, "CAMERA_RATE", static_cast<float>(c.rate));
  const int own = static_cast<int>(groups.size()) + 1;
  w.group(own, kOwnGroup, "Mocap Labeler: the labeling");
  return own;
}

}  // namespace

std::vector<std::uint8_t> c3d_bytes(const Capture& c) {
  validate(c);
  if (c.columns > 65535) throw InvalidArgument("C3D holds at most 65535 points per frame");
  const std::string units = c.units == "m" ? "m" : "mm";
  const float per_metre = units == "m" ? 1.0f : 1000.0f;
  const float step = residual_step(c) * per_metre;  // in the file's unit, as POINT:SCALE is
  const auto frames = static_cast<std::int64_t>(c.frames);
  const std::int64_t first = std::clamp<std::int64_t>(c.first_frame, 1, 0x7fffffff);
  const std::int64_t last = first + frames - 1;  // below first for an empty take
  // The confidence rides in analog channels, one per point at one sample per
  // frame: every reader takes analog data, none reads it as a residual. An
  // analog parameter's per-channel arrays hold at most 255 entries.
  const int channels = !c.confidence.empty() && c.columns <= 255 ? static_cast<int>(c.columns) : 0;
  const auto [x_screen, y_screen] = screen_axes(c);

  // Data comes right after the parameters: write them first to learn where.
  ParameterWriter w;
  w.group(1, "POINT", "3-D point parameters");
  w.group(2, "ANALOG", "Analog data parameters");
  w.group(3, "TRIAL", "Trial range");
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
  w.text(1, "X_SCREEN", x_screen);
  w.text(1, "Y_SCREEN", y_screen);
  // One analog sample per point frame, so header and parameters agree (readers
  // check that ANALOG:RATE / POINT:RATE is the header's samples per frame).
  w.int16(2, "USED", {channels});
  w.real(2, "RATE", static_cast<float>(c.rate));
  chunked_strings(w, 2, "LABELS", channels ? c.labels : std::vector<std::string>{});
  chunked_strings(
      w, 2, "DESCRIPTIONS",
      channels ? std::vector<std::string>(c.labels.size(), "label confidence (0-1)") : std::vector<std::string>{});
  w.real(2, "GEN_SCALE", 1.0f);
  if (channels) {
    w.reals(2, "SCALE", std::vector<float>(static_cast<std::size_t>(channels), 1.0f));
    w.int16(2, "OFFSET", std::vector<int>(static_cast<std::size_t>(channels), 0), true);
    w.strings(2, "UNITS", std::vector<std::string>(static_cast<std::size_t>(channels), "1"));
  }
  w.text(2, "FORMAT", "SIGNED");
  w.int16(2, "BITS", {16});
  w.int16(3, "ACTUAL_START_FIELD", {static_cast<int>(first & 0xffff), static_cast<int>(first >> 16)}, true);
  w.int16(3, "ACTUAL_END_FIELD", {static_cast<int>(last & 0xffff), static_cast<int>(last >> 16)}, true);
  const int own = write_carried(w, c);
  w.text(own, "SOFTWARE", "mocaplabel");
  if (channels) w.int16(own, "CONFIDENCE_CHANNELS", {channels});
  std::vector<std::uint8_t> params = w.finish();
  const int data_block = 2 + static_cast<int>(params.size() / kBlock);
  set16(params, data_start_at, data_block);

  std::vector<std::uint8_t> header(kBlock, 0);
  header[0] = 2;
  header[1] = 0x50;
  set16(header, 2, static_cast<int>(c.columns));
  set16(header, 4, channels);  // analog words per frame: channels x 1 sample
  set16(header, 6, static_cast<int>(std::min<std::int64_t>(first, 65535)));
  set16(header, 8, static_cast<int>(std::clamp<std::int64_t>(last, 0, 65535)));
  set16(header, 10, 10);  // maximum interpolation gap
  set_float(header, 12, -step);
  set16(header, 16, data_block);
  set16(header, 18, 1);  // analog samples per point frame
  set_float(header, 20, static_cast<float>(c.rate));
  // One allocation for the whole file; memcpy rather than insert, about which
  // GCC 12 gives false -Wstringop-overflow warnings.
  std::vector<std::uint8_t> out(kBlock + params.size());
  out.reserve(out.size() + static_cast<std::size_t>(c.frames * (c.columns * 16 + channels * 4)) + kBlock);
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
      for (int k = 0; k < 3; ++k) put_float(out, q[k] * per_metre);
      float byte = 1.0f;  // measured, residual unknown
      if (!c.residuals.empty()) {
        const float r = c.residuals[s] * per_metre;
        byte = std::isfinite(r) ? std::clamp(std::round(r / step), 0.0f, 255.0f) : 255.0f;
        if (r > 0.0f && byte == 0.0f) byte = 1.0f;  // only an exact 0 means "filled"
      }
      put_float(out, byte);
    }
    for (int p = 0; p < channels; ++p) {
      const float v = c.confidence[static_cast<std::size_t>(f * c.columns + p)];
      put_float(out, std::isfinite(v) ? v : 0.0f);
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
