// A capture as the file formats hold it: named trajectories (columns) over
// frames, in metres, in flat row-major buffers so the bindings hand them to
// NumPy without copying. Python's mocaplabel.Capture is its face there.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::io {

// A parameter of a source C3D that no writer owns (EVENT, SUBJECTS,
// MANUFACTURER, TRIAL's other fields, Vicon's model-output lists, ...), kept
// so that a C3D written from the capture carries it unchanged. Its values are
// stored as Intel bytes, so one read from a DEC or MIPS file writes out right.
struct C3dCarriedParameter {
  std::string group;
  std::string group_description;
  std::string name;
  std::string description;
  int type = -1;  // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  std::vector<std::uint8_t> data;  // little-endian IEEE
  // A POINT list whose entries name point labels (ANGLES, MODELED_MARKERS, ...):
  // the writer keeps the entries whose point it writes.
  bool names_points = false;
};

struct Capture {
  std::vector<std::string> labels;  // one name per column
  std::vector<std::string> descriptions;  // empty, or one per column (C3D POINT:DESCRIPTIONS)
  Index frames = 0;
  Index columns = 0;
  double rate = 0.0;  // samples per second
  std::int64_t first_frame = 1;  // number of the first frame in the file
  std::vector<float> xyz;  // (frames, columns, 3) metres, NaN = missing sample
  // empty, or (frames, columns) metres: a measured sample's fit error (> 0), 0 = filled, negative = missing
  std::vector<float> residuals;
  std::vector<float> confidence;  // empty, or (frames, columns): the labeling's confidence in [0, 1]
  char up_axis = 'Z';  // 'Y' or 'Z', as the file gives it
  // C3D POINT:X_SCREEN and Y_SCREEN ("+X", "-Z", ...) as the file gives them; empty when it does not.
  // A writer keeps them when Y_SCREEN's axis is the up axis, else writes "+X" and "+<up axis>".
  std::string x_screen, y_screen;
  std::string units = "mm";  // length unit of the source file; writers use it ("mm" or "m")
  std::vector<C3dCarriedParameter> c3d_parameters;  // what a C3D writer carries through (see above)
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
