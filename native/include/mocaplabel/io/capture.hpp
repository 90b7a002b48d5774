// A capture as the file formats hold it: named trajectories (columns) over
// frames, in metres, in flat row-major buffers so the bindings hand them to
// NumPy without copying. Python's mocaplabel.Capture is its face there.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::io {

struct Capture {
  std::vector<std::string> labels;  // one name per column
  std::vector<std::string> descriptions;  // empty, or one per column (C3D POINT:DESCRIPTIONS)
  Index frames = 0;
  Index columns = 0;
  double rate = 0.0;  // samples per second
  std::int64_t first_frame = 1;  // number of the first frame in the file
  std::vector<float> xyz;  // (frames, columns, 3) metres, NaN = missing sample
  std::vector<float> residuals;  // empty, or (frames, columns); negative = missing
  char up_axis = 'Z';  // 'Y' or 'Z', as the file gives it
  std::string units = "mm";  // length unit of the source file; writers use it ("mm" or "m")
};

// A sampling rate in Hz that a file may carry: above 0 and at most a megahertz.
// No optical system samples faster, and past float range a C3D cannot store it.
constexpr double kMaxRate = 1e6;
inline bool is_sampling_rate(double rate) { return rate > 0.0 && rate <= kMaxRate; }
std::string rate_rule();  // the rule, in the words of an error message

// Throws InvalidArgument when the buffers disagree with the counts, the rate
// is not a sampling rate or the up axis is not Y/Z. Writers call it first.
void validate(const Capture& capture);

// Metres per unit for "mm", "cm", "m", "in"; 0 for anything else.
double metres_per_unit(const std::string& units);

}  // namespace mocaplabel::io
