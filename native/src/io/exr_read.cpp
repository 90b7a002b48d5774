#include <sys/stat.h>
#include <cmath>
#include <limits>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfStringVectorAttribute.h>

#include "io/exr_attributes.hpp"
#include "io/text_numbers.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/exr.hpp"

namespace mocaplabel::io {
namespace {

const std::string* string_attribute(const Imf::Header& h, const char* name) {
  const auto* a = h.findTypedAttribute<Imf::StringAttribute>(name);
  return a ? &a->value() : nullptr;
}

}  // namespace

Capture read_exr(const std::string& path, double default_rate) {
  auto fail = [&](const std::string& what) { throw FileFormatError(path + ": " + what); };
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) fail("cannot open for reading (no such file)");
  Capture c;
  std::vector<float> pixels;
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& h = file.header();
    const Imath::Box2i dw = h.dataWindow();
    const long long width = static_cast<long long>(dw.max.x) - dw.min.x + 1;
    const long long height = static_cast<long long>(dw.max.y) - dw.min.y + 1;
    if (width < 1 || height < 1) fail("impossible counts: empty data window");
    for (const char* ch : {"R", "G", "B"})
      if (!h.channels().findChannel(ch)) fail(std::string("not a point cache: no ") + ch + " channel");
    // ZIP compresses at most about 1000:1, so a pixel count far beyond the
    // file size is a corrupt header, not data.
    const auto n = static_cast<unsigned long long>(width) * static_cast<unsigned long long>(height);
    if (n * 16 > static_cast<unsigned long long>(st.st_size) * 2048 + (1ull << 24))
      fail("impossible counts: " + std::to_string(width) + " x " + std::to_string(height) + " pixels in " +
           std::to_string(st.st_size) + " bytes");
    c.columns = width;
    c.frames = height;
    pixels.assign(static_cast<std::size_t>(n) * 4, 1.0f);  // alpha defaults to present
    Imf::FrameBuffer fb;
    const char* names[4] = {"R", "G", "B", "A"};
    const std::size_t x_stride = sizeof(float) * 4, y_stride = x_stride * static_cast<std::size_t>(width);
    for (int k = 0; k < 4; ++k)
      fb.insert(names[k],
                Imf::Slice::Make(Imf::FLOAT, pixels.data() + k, dw, x_stride, y_stride, 1, 1, k == 3 ? 1.0 : 0.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);

    const auto* labels = h.findTypedAttribute<Imf::StringVectorAttribute>(exr_attribute::kLabels);
    if (labels && labels->value().size() == static_cast<std::size_t>(width)) c.labels = labels->value();
    else
      for (long long p = 0; p < width; ++p) c.labels.push_back("P" + std::to_string(p + 1));
    c.rate = default_rate;
    if (const auto* r = string_attribute(h, exr_attribute::kRate))
      if (auto v = parse_number(*r); v && *v > 0 && std::isfinite(*v)) c.rate = *v;
    if (const auto* f = string_attribute(h, exr_attribute::kFirstFrame))
      if (auto v = parse_number(*f); v && std::fabs(*v) < 1e15) c.first_frame = static_cast<std::int64_t>(*v);
    if (const auto* u = string_attribute(h, exr_attribute::kUpAxis))
      if (*u == "Y" || *u == "Z") c.up_axis = (*u)[0];
  } catch (const FileFormatError&) {
    throw;
  } catch (const std::exception& e) {
    fail(std::string("cannot read EXR (") + e.what() + ")");
  }
  if (!(c.rate > 0.0) || !std::isfinite(c.rate)) throw InvalidArgument("the EXR default rate must be positive");
  c.units = "m";
  const std::size_t n = static_cast<std::size_t>(c.frames * c.columns);
  c.xyz.resize(n * 3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t s = 0; s < n; ++s) {
    const float* q = &pixels[s * 4];
    const bool present = q[3] != 0.0f && std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
    for (int k = 0; k < 3; ++k) c.xyz[s * 3 + static_cast<std::size_t>(k)] = present ? q[k] : nan;
  }
  return c;
}

}  // namespace mocaplabel::io
