// TRC writing in the layout OpenSim writes and reads.
#include <cmath>

#include "io/file_bytes.hpp"
#include "io/text_numbers.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/trc.hpp"

namespace mocaplabel::io {
namespace {

// A coordinate in the file's unit, as short as possible while reading back
// (text -> double -> * metres per unit -> float) to exactly the same float.
void append_coordinate(std::string& out, float metres, double per_metre, double unit) {
  std::string text;
  append_number(text, static_cast<float>(static_cast<double>(metres) * per_metre));
  // The reader parses the text as a double, then scales: check that path.
  if (auto v = parse_number(text); v && static_cast<float>(*v * unit) == metres) {
    out += text;
    return;
  }
  append_number(out, static_cast<double>(metres) * per_metre);
}

void check_name(const std::string& name) {
  if (name.find_first_of("\t\n\r") != std::string::npos)
    throw InvalidArgument("TRC: the label '" + name + "' holds a tab or line break");
}

}  // namespace

std::string trc_text(const Capture& c, const std::string& file_name) {
  validate(c);
  for (const auto& l : c.labels) check_name(l);
  const std::string units = c.units == "m" ? "m" : "mm";
  const double unit = metres_per_unit(units);
  const double per_metre = 1.0 / unit;
  std::string out;
  out.reserve(static_cast<std::size_t>(c.frames * c.columns) * 30 + 4096);
  out += "PathFileType\t4\t(X/Y/Z)\t" + file_name + "\n";
  out += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  auto rate = [&] { append_number(out, c.rate); };
  rate(), out += '\t', rate();
  out += "\t" + std::to_string(c.frames) + "\t" + std::to_string(c.columns) + "\t" + units + "\t";
  rate();
  out += "\t" + std::to_string(c.first_frame) + "\t" + std::to_string(c.frames) + "\n";
  out += "Frame#\tTime";
  for (const auto& l : c.labels) out += "\t" + l + "\t\t";
  out += "\n\t";
  for (Index m = 1; m <= c.columns; ++m) {
    const std::string n = std::to_string(m);
    out += "\tX" + n + "\tY" + n + "\tZ" + n;
  }
  out += "\n\n";
  for (Index f = 0; f < c.frames; ++f) {
    out += std::to_string(c.first_frame + f);
    out += '\t';
    append_number(out, static_cast<double>(f) / c.rate);
    for (Index m = 0; m < c.columns; ++m) {
      const float* q = &c.xyz[static_cast<std::size_t>((f * c.columns + m) * 3)];
      const bool present = std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
      // A missing sample is NaN, as OpenSim writes it: an empty field at a
      // row's end is dropped by OpenSim's reader, leaving the row short.
      for (int k = 0; k < 3; ++k) {
        out += '\t';
        if (present) append_coordinate(out, q[k], per_metre, unit);
        else out += "NaN";
      }
    }
    out += '\n';
  }
  return out;
}

void write_trc(const std::string& path, const Capture& capture, const std::string& file_name) {
  const std::string& named = file_name.empty() ? path : file_name;
  const auto slash = named.find_last_of("/\\");
  const std::string text = trc_text(capture, slash == std::string::npos ? named : named.substr(slash + 1));
  write_file_bytes(path, text.data(), text.size());
}

}  // namespace mocaplabel::io
