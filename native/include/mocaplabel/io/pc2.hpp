// PC2: Blender's (and 3ds Max's) point cache: a 32-byte header
// 'POINTCACHE2\0', int32 version 1, int32 points, float32 start frame,
// float32 sampling (frames per sample), int32 samples; then little-endian
// float32 xyz per point per sample. It carries no names and no rate in Hz.
#pragma once

#include <string>

#include "mocaplabel/io/capture.hpp"

namespace mocaplabel::io {

// Reads a PC2 file; points are named P1, P2, ... and `rate` (Hz) is the
// capture rate, since the file does not say. A NaN coordinate is a missing
// sample. Units are metres, up axis Z (Blender's).
Capture read_pc2(const std::string& path, double rate);

// Writes a PC2 file with start frame = first_frame and sampling 1 (one sample
// per scene frame); missing samples are written as NaN xyz.
void write_pc2(const std::string& path, const Capture& capture);

}  // namespace mocaplabel::io
