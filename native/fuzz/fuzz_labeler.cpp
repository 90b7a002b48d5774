// libFuzzer target: both labelers must give a well-formed labeling or throw
// InvalidArgument for any small take, fragment ids and template the bytes
// decode to. Any other exception, a label out of range or on no point, or a
// confidence outside [0, 1] aborts (a finding).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/robust/robust_label.hpp"
#include "mocaplabel/som/som_labeler.hpp"

namespace {

using namespace mocaplabel;

// Reads the input front to back; past its end every read is 0.
struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  std::uint8_t u8() { return at < size ? data[at++] : 0; }
  std::int32_t i32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(u8()) << (8 * k);
    std::int32_t out;
    std::memcpy(&out, &v, sizeof out);
    return out;
  }
  // A coordinate: mostly metres within a few metres, sometimes a value no
  // capture should hold (NaN, an infinity, 1e30, 0).
  float coordinate() {
    const std::uint8_t kind = u8();
    if (kind == 255) return std::numeric_limits<float>::quiet_NaN();
    if (kind == 254)
      return (u8() & 1) ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
    if (kind == 253) return 1e30f;
    if (kind == 252) return 0.0f;
    const auto raw = static_cast<std::int16_t>(static_cast<std::uint16_t>(u8() | (u8() << 8)));
    return static_cast<float>(raw) / 8192.0f;  // -4 m .. 4 m in 0.12 mm steps
  }
};

void check(const Labeling& out, const PointFrames& take, int markers) {
  if (out.frames != take.frames || out.points != take.points) std::abort();
  if (out.labels.size() != static_cast<std::size_t>(take.frames * take.points)) std::abort();
  if (out.confidence.size() != out.labels.size()) std::abort();
  for (Index f = 0; f < take.frames; ++f)
    for (Index s = 0; s < take.points; ++s) {
      const auto c = static_cast<std::size_t>(f * take.points + s);
      if (out.labels[c] < -1 || out.labels[c] >= markers) std::abort();
      if (out.labels[c] >= 0 && !take.present(f, s)) std::abort();
      if (!(out.confidence[c] >= 0.0f && out.confidence[c] <= 1.0f)) std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  // The template: 1-4 segments in a chain or star, 1-12 markers on them.
  const int segments = 1 + in.u8() % 4, markers = 1 + in.u8() % 12;
  std::vector<std::string> segment_names, marker_names;
  std::vector<int> parents, marker_segments;
  for (int s = 0; s < segments; ++s) {
    segment_names.push_back("s" + std::to_string(s));
    parents.push_back(s == 0 ? -1 : in.u8() % s);
  }
  Positions rest(markers, 3);
  for (int m = 0; m < markers; ++m) {
    marker_names.push_back("m" + std::to_string(m));
    marker_segments.push_back(in.u8() % segments);
    for (int k = 0; k < 3; ++k) rest(m, k) = in.coordinate();
  }
  // The take: 0-24 frames of 0-20 slots, coordinates and fragment ids from the bytes.
  const Index frames = in.u8() % 25, slots = in.u8() % 21;
  std::vector<float> xyz(static_cast<std::size_t>(frames * slots * 3));
  std::vector<std::int32_t> ids(static_cast<std::size_t>(frames * slots));
  for (auto& v : xyz) v = in.coordinate();
  const std::uint8_t id_style = in.u8();
  for (auto& id : ids) id = (id_style & 1) ? in.i32() : static_cast<std::int32_t>(in.u8() % 16) - 1;
  const std::uint8_t options = in.u8();
  try {
    const SkeletonModel model(MarkerSet("fuzz", segment_names, parents, marker_names, marker_segments), rest);
    const PointFrames take{xyz.data(), frames, slots};
    robust::RobustParams rp;
    rp.backward_pass = options & 1;
    rp.keep_positions = options & 2;
    rp.confirm_frames = (options & 4) ? 0 : 10;
    try {
      check(robust::robust_label(model, take, (options & 8) ? nullptr : ids.data(), rp, 2, {}), take, markers);
    } catch (const InvalidArgument&) {
    }
    SomParams sp;
    sp.max_iterations = 1 + (options >> 4);
    try {
      check(som_label(model, take, sp, options), take, markers);
    } catch (const InvalidArgument&) {
    }
  } catch (const InvalidArgument&) {
    // a template the model refuses (no extent, a bad tree): said, not a crash
  }
  return 0;
}
