// C3D (www.c3d.org): the binary format every optical system writes.
// Reading accepts Intel, DEC (VAX floats) and MIPS (big-endian) files with
// integer or float data; writing produces float, Intel files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mocaplabel/io/capture.hpp"

namespace mocaplabel::io {

// Reads a C3D file. Coordinates become metres (POINT:UNITS, POINT:SCALE);
// residuals are |POINT:SCALE| times the residual byte, in metres too, -1
// where the sample is missing (negative residual word, or all-zero
// coordinates). The confidence our writer stores is read back; the
// parameters a writer does not own are kept (Capture::c3d_parameters).
// Throws FileFormatError naming the file.
Capture read_c3d(const std::string& path);

// The same from a memory buffer; `name` is used in error messages.
Capture read_c3d_bytes(const std::uint8_t* data, std::size_t size, const std::string& name);

// Writes float, Intel C3D in the capture's units ("m", else "mm"). Residuals
// (metres): missing samples get -1; a sample with residual r >= 0 stores the
// byte round(r / s), s = |POINT:SCALE| (0.1 mm, or coarser when 1 % or more
// of the residuals exceed 25.5 mm; larger ones and infinity store 255), at
// least 1 when r > 0 so that only r == 0 reads back as "filled"; without
// residuals every present sample stores byte 1. A confidence is written as
// one analog channel per point (one sample per frame, labeled as the point;
// MOCAPLABEL:CONFIDENCE_CHANNELS says how many), when there are at most 255
// points. The capture's c3d_parameters are written back; of a POINT list
// naming points only the entries naming a written point are kept.
void write_c3d(const std::string& path, const Capture& capture);

// The bytes write_c3d would write.
std::vector<std::uint8_t> c3d_bytes(const Capture& capture);

}  // namespace mocaplabel::io
