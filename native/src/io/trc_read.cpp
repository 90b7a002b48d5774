// TRC reading: five header lines (file type; names and values of the header
// fields; Frame#, Time and the marker names, each followed by two empty
// fields; X1 Y1 Z1 ...), then one tab-separated row per frame.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <vector>

#include "io/c3d_parameters.hpp"
#include "io/file_bytes.hpp"
#include "io/text_encoding.hpp"
#include "io/text_numbers.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/trc.hpp"

namespace mocaplabel::io {
namespace {

std::vector<std::string_view> split_tabs(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    std::size_t tab = line.find('\t', start);
    fields.push_back(line.substr(start, tab == std::string_view::npos ? std::string_view::npos : tab - start));
    if (tab == std::string_view::npos) break;
    start = tab + 1;
  }
  return fields;
}

class Lines {
 public:
  Lines(const char* data, std::size_t size) : text_(data, size) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  int number() const { return number_; }
  bool at_end() const { return pos_ >= text_.size(); }
  bool ended_with_break() const { return !text_.empty() && text_.back() == '\n'; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

}  // namespace

Capture read_trc_bytes(const char* data, std::size_t size, const std::string& name) {
  auto fail = [&](const std::string& what) -> void { throw FileFormatError(name + ": " + what); };
  Lines lines(data, size);
  std::string_view type_line, keys_line, values_line, names_line, axes_line;
  if (!lines.next(type_line) || !lines.next(keys_line) || !lines.next(values_line) || !lines.next(names_line) ||
      !lines.next(axes_line))
    fail("truncated file: a TRC file has five header lines");
  if (strip(type_line).substr(0, 12) != "PathFileType") fail("not a TRC file (it does not start with PathFileType)");

  const auto keys = split_tabs(keys_line);
  const auto values = split_tabs(values_line);
  auto header = [&](std::string_view key) -> std::string_view {
    for (std::size_t i = 0; i < keys.size() && i < values.size(); ++i)
      if (strip(keys[i]) == key) return strip(values[i]);
    return {};
  };
  Capture c;
  c.up_axis = 'Y';
  auto rate = parse_number(header("DataRate"));
  if (!rate) rate = parse_number(header("CameraRate"));
  if (!rate || !is_sampling_rate(*rate))
    fail("bad header: DataRate " + std::string(strip(header("DataRate"))) + " is not " + rate_rule());
  c.rate = *rate;
  auto markers = parse_number(header("NumMarkers"));
  const auto names = split_tabs(names_line);
  // Marker names sit in fields 2, 5, 8, ...: the header line bounds the count.
  const std::size_t named = names.size() >= 3 ? (names.size() - 2 + 2) / 3 : 0;
  if (!markers || *markers < 0 || *markers != std::floor(*markers)) fail("bad header: NumMarkers must be a count");
  if (*markers > static_cast<double>(named))
    fail("bad header: NumMarkers is " + number_text(*markers) + " but the marker line names " + std::to_string(named));
  c.columns = static_cast<Index>(*markers);
  c.units = header("Units").empty() ? std::string("mm") : std::string(header("Units"));
  double unit = metres_per_unit(c.units);
  if (unit == 0.0) fail("unknown Units '" + c.units + "' (expected mm, cm or m)");
  for (Index m = 0; m < c.columns; ++m) {
    std::string label = trim(utf8_text(names[static_cast<std::size_t>(2 + 3 * m)]));
    c.labels.push_back(label.empty() ? "M" + std::to_string(m + 1) : label);
  }

  // Rows: blank lines are skipped; a short row's absent fields are missing.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::size_t floats_per_row = static_cast<std::size_t>(c.columns) * 3;
  // Every row is at least two bytes, so rows <= size / 2; cap the samples an
  // adversarial file could make us allocate at a generous multiple of its size.
  const std::size_t budget = std::max<std::size_t>(size * 64, std::size_t(1) << 26);
  const auto declared = parse_number(header("NumFrames"));
  std::string_view line;
  bool first_row = true;
  while (lines.next(line)) {
    if (strip(line).empty()) continue;
    const auto fields = split_tabs(line);
    auto frame = parse_number(fields[0]);
    if (!frame) fail("line " + std::to_string(lines.number()) + ": the frame number is not a number");
    if (first_row) {
      if (std::fabs(*frame) > 1e15) fail("line " + std::to_string(lines.number()) + ": impossible frame number");
      c.first_frame = static_cast<std::int64_t>(*frame);
      first_row = false;
    }
    if ((c.xyz.size() + floats_per_row) > budget) fail("impossible counts: more samples than the file could hold");
    const std::size_t base = c.xyz.size();
    c.xyz.resize(base + floats_per_row, nan);
    for (Index m = 0; m < c.columns; ++m) {
      float v[3];
      bool present = true;
      for (int k = 0; k < 3; ++k) {
        const std::size_t at = static_cast<std::size_t>(2 + 3 * m + k);
        const std::string_view field = at < fields.size() ? strip(fields[at]) : std::string_view();
        if (field.empty()) {  // an empty field is a missing sample
          present = false;
          continue;
        }
        const auto x = parse_number(field);
        // NaN is how some writers mark a missing sample; anything else must be a coordinate.
        if (x && std::isnan(*x)) {
          present = false;
          continue;
        }
        const auto where = [&] {
          return "line " + std::to_string(lines.number()) + ", marker " + c.labels[static_cast<std::size_t>(m)] + " " +
                 "XYZ"[k] + ": '" + std::string(field) + "' ";
        };
        if (!x) fail(where() + "is not a number");
        const double metres = *x * unit;
        if (!(std::fabs(metres) <= std::numeric_limits<float>::max()))
          fail(where() + "is beyond the range of a coordinate (float32)");
        v[k] = static_cast<float>(metres);
      }
      // All-zero coordinates are how several exporters write a missing marker
      // (as in C3D); no real marker sits exactly on the lab origin.
      if (present && v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f) present = false;
      if (present)
        for (int k = 0; k < 3; ++k) c.xyz[base + static_cast<std::size_t>(3 * m + k)] = v[k];
    }
    ++c.frames;
    // A last line without its line break and short of fields was cut off.
    if (lines.at_end() && !lines.ended_with_break() && fields.size() < 2 + floats_per_row)
      fail("truncated file: the last row is cut off");
  }
  if (declared && *declared > static_cast<double>(c.frames))
    fail("truncated file: NumFrames is " + number_text(*declared) + " but it holds " + std::to_string(c.frames) +
         " rows");
  return c;
}

Capture read_trc(const std::string& path) {
  const auto bytes = read_file_bytes(path);
  return read_trc_bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size(), path);
}

}  // namespace mocaplabel::io
