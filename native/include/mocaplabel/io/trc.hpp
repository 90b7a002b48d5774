// TRC: the tab-separated marker text format of OpenSim and Motion Analysis.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "mocaplabel/io/capture.hpp"

namespace mocaplabel::io {

// Reads a TRC file: an empty field is a missing coordinate (a marker is missing
// when any of its three fields is empty or not a number, or all three are 0
// as some exporters write missing markers), frame numbers may
// start anywhere, the time column may be padded with spaces. Units "mm", "cm",
// "m" become metres; the up axis is Y (the OpenSim convention). Throws
// FileFormatError naming the file.
Capture read_trc(const std::string& path);
Capture read_trc_bytes(const char* data, std::size_t size, const std::string& name);

// Writes a TRC file in the capture's units ("m", else "mm"); missing samples
// are three NaN fields (every row has 2 + 3 x NumMarkers fields). Numbers are
// written so they read back to the same float32. Residuals are not stored.
// `file_name`: the name the header's first line gives (default: the path's),
// for a caller that writes a temporary file and renames it.
void write_trc(const std::string& path, const Capture& capture, const std::string& file_name = "");
std::string trc_text(const Capture& capture, const std::string& file_name);

}  // namespace mocaplabel::io
