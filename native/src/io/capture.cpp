#include "mocaplabel/io/capture.hpp"

#include <cmath>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel::io {

void validate(const Capture& c) {
  if (c.frames < 0 || c.columns < 0) throw InvalidArgument("frame and column counts must not be negative");
  const auto samples = static_cast<std::size_t>(c.frames * c.columns);
  if (c.labels.size() != static_cast<std::size_t>(c.columns))
    throw InvalidArgument(std::to_string(c.labels.size()) + " labels for " + std::to_string(c.columns) + " columns");
  if (!c.descriptions.empty() && c.descriptions.size() != c.labels.size())
    throw InvalidArgument("descriptions must be empty or one per column");
  if (c.xyz.size() != samples * 3) throw InvalidArgument("points must have shape (frames, columns, 3)");
  if (!c.residuals.empty() && c.residuals.size() != samples)
    throw InvalidArgument("residuals must be empty or have shape (frames, columns)");
  if (!c.confidence.empty() && c.confidence.size() != samples)
    throw InvalidArgument("confidence must be empty or have shape (frames, columns)");
  if (!is_sampling_rate(c.rate))
    throw InvalidArgument("the rate " + std::to_string(c.rate) + " Hz is not " + rate_rule());
  if (c.up_axis != 'Y' && c.up_axis != 'Z') throw InvalidArgument("the up axis must be 'Y' or 'Z'");
}

std::string rate_rule() { return "a sampling rate (above 0 Hz and at most 1e6 Hz)"; }

double metres_per_unit(const std::string& units) {
  if (units == "mm") return 0.001;
  if (units == "cm") return 0.01;
  if (units == "m") return 1.0;
  if (units == "in") return 0.0254;
  return 0.0;
}

}  // namespace mocaplabel::io
