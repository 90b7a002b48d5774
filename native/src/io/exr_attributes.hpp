// Names of the header attributes an EXR point cache carries.
#pragma once

namespace mocaplabel::io::exr_attribute {

inline constexpr const char* kLabels = "mocaplabel:labels";
inline constexpr const char* kRate = "mocaplabel:rate";
inline constexpr const char* kFirstFrame = "mocaplabel:first_frame";
inline constexpr const char* kUpAxis = "mocaplabel:up_axis";

}  // namespace mocaplabel::io::exr_attribute
