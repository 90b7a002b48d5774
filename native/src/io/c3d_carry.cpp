#include "io/c3d_carry.hpp"

#include <algorithm>
#include <cctype>

namespace mocaplabel::io {
namespace {

// LABELS, LABELS2, LABELS3, ... (Vicon splits long lists so).
bool is_numbered(const std::string& name, const std::string& base) {
  if (name.compare(0, base.size(), base) != 0) return false;
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(base.size()), name.end(),
                     [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)) != 0; });
}

void put_le(std::vector<std::uint8_t>& out, const void* value, std::size_t size) {
  const auto* b = static_cast<const std::uint8_t*>(value);
  out.insert(out.end(), b, b + size);  // the writer's hosts are little-endian (x86, arm64)
}

}  // namespace

bool c3d_owned(const std::string& group, const std::string& name) {
  if (group == "ANALOG" || group == "FORCE_PLATFORM" || group == kOwnGroup) return true;
  if (group == "POINT") {
    static const char* const owned[] = {"USED", "DATA_START", "FRAMES",   "LONG_FRAMES", "SCALE",
                                        "RATE", "UNITS",      "X_SCREEN", "Y_SCREEN"};
    for (const char* o : owned)
      if (name == o) return true;
    return is_numbered(name, "LABELS") || is_numbered(name, "DESCRIPTIONS");
  }
  if (group == "TRIAL") return name == "ACTUAL_START_FIELD" || name == "ACTUAL_END_FIELD";
  return false;
}

std::vector<C3dCarriedParameter> carried_parameters(const C3dParameters& params,
                                                    const std::vector<std::string>& labels) {
  std::vector<C3dCarriedParameter> out;
  const C3dBytes& bytes = params.bytes();
  for (const C3dParameter& p : params.all()) {
    if (p.group.empty() || p.name.empty() || c3d_owned(p.group, p.name)) continue;
    C3dCarriedParameter c;
    // Written back as the source spelled them: readers look names up case-sensitively.
    c.group = p.written_group.empty() ? p.group : p.written_group;
    c.group_description = params.group_description(p.group);
    c.name = p.written_name.empty() ? p.name : p.written_name;
    c.description = p.description;
    c.type = p.type;
    c.dims = p.dims;
    const std::size_t size = static_cast<std::size_t>(std::abs(p.type));
    c.data.reserve(p.elements * size);
    for (std::size_t i = 0; i < p.elements; ++i) {
      const std::size_t at = p.offset + i * size;
      if (p.type == 2) {
        const std::uint16_t v = bytes.u16(at);
        put_le(c.data, &v, 2);
      } else if (p.type == 4) {
        const float v = bytes.f32(at);
        put_le(c.data, &v, 4);
      } else {
        c.data.push_back(bytes.u8(at));
      }
    }
    if (p.group == "POINT" && p.type == -1 && p.dims.size() == 2) {
      const auto entries = params.strings(p.group, p.name);
      bool any = false, all_points = true;
      for (const auto& e : entries) {
        if (e.empty()) continue;
        any = true;
        all_points = all_points && std::find(labels.begin(), labels.end(), e) != labels.end();
      }
      c.names_points = any && all_points;
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace mocaplabel::io
