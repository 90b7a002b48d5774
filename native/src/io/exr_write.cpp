#include <cmath>
#include <limits>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfStringVectorAttribute.h>

#include "io/exr_attributes.hpp"
#include "io/text_numbers.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/exr.hpp"

namespace mocaplabel::io {

void write_exr(const std::string& path, const Capture& c) {
  validate(c);
  if (c.frames < 1 || c.columns < 1) throw InvalidArgument("an EXR point cache needs at least one frame and one point");
  if (c.frames > 0x7fffffff || c.columns > 0x7fffffff) throw InvalidArgument("too many frames or points for EXR");
  const int width = static_cast<int>(c.columns), height = static_cast<int>(c.frames);
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  // RGBA interleaved, missing pixels NaN with alpha 0.
  std::vector<float> pixels(n * 4);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t s = 0; s < n; ++s) {
    const float* q = &c.xyz[s * 3];
    const bool present = std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
    for (int k = 0; k < 3; ++k) pixels[s * 4 + static_cast<std::size_t>(k)] = present ? q[k] : nan;
    pixels[s * 4 + 3] = present ? 1.0f : 0.0f;
  }
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    const char* names[4] = {"R", "G", "B", "A"};
    for (const char* name : names) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    header.insert(exr_attribute::kLabels, Imf::StringVectorAttribute(c.labels));
    std::string rate;
    append_number(rate, c.rate);
    header.insert(exr_attribute::kRate, Imf::StringAttribute(rate));
    header.insert(exr_attribute::kFirstFrame, Imf::StringAttribute(std::to_string(c.first_frame)));
    header.insert(exr_attribute::kUpAxis, Imf::StringAttribute(std::string(1, c.up_axis)));
    Imf::FrameBuffer fb;
    const std::size_t x_stride = sizeof(float) * 4, y_stride = x_stride * static_cast<std::size_t>(width);
    for (int k = 0; k < 4; ++k)
      fb.insert(names[k], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(pixels.data() + k), x_stride, y_stride));
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(height);
  } catch (const std::exception& e) {
    throw FileFormatError(path + ": cannot write EXR (" + e.what() + ")");
  }
}

}  // namespace mocaplabel::io
