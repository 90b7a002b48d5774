// Locale-independent number parsing and printing for the text formats (a host
// such as Blender may set a locale whose decimal point is a comma).
#pragma once

#include <charconv>
#include <optional>
#include <string>
#include <string_view>

namespace mocaplabel::io {

inline std::string_view strip(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\r' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The whole (blank-stripped) field as a number; empty when it is empty or not a number.
inline std::optional<double> parse_number(std::string_view field) {
  field = strip(field);
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return std::nullopt;
  double v = 0.0;
  auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || end != field.data() + field.size()) return std::nullopt;
  return v;
}

// Shortest text that reads back to exactly `v`.
inline void append_number(std::string& out, double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ec == std::errc() ? end : buf);
}
inline void append_number(std::string& out, float v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ec == std::errc() ? end : buf);
}

inline std::string number_text(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

}  // namespace mocaplabel::io
