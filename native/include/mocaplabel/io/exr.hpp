// EXR position textures: one row per frame, one pixel per point, FLOAT
// R,G,B = x,y,z in metres and A = 1 for a sample, 0 (with NaN xyz) for a
// missing one. Labels, rate, first frame and up axis are stored as header
// attributes mocaplabel:labels (string vector), mocaplabel:rate,
// mocaplabel:first_frame, mocaplabel:up_axis (strings).
#pragma once

#include <string>

#include "mocaplabel/io/capture.hpp"

namespace mocaplabel::io {

// Reads an EXR point cache; a pixel is missing when A is 0 or any of R,G,B is
// not finite. Without the mocaplabel attributes points are named P1, ... and
// the rate is `default_rate`.
Capture read_exr(const std::string& path, double default_rate);

// Writes an EXR point cache (ZIP-compressed, lossless). Needs at least one
// frame and one column.
void write_exr(const std::string& path, const Capture& capture);

}  // namespace mocaplabel::io
