#include "io/c3d_parameters.hpp"

#include <algorithm>
#include <cctype>
#include <map>

#include "io/text_encoding.hpp"

namespace mocaplabel::io {
namespace {

// The description after an entry's data: a length byte, then the text. A
// file that ends or points elsewhere first simply has none.
std::string description_at(const C3dBytes& bytes, std::size_t at, std::size_t next_entry) {
  if (at >= next_entry || at >= bytes.size()) return {};
  const std::size_t length = bytes.u8(at);
  if (length == 0 || at + 1 + length > next_entry || at + 1 + length > bytes.size()) return {};
  return trim(utf8_text({reinterpret_cast<const char*>(bytes.at(at + 1)), length}));
}

}  // namespace

std::string upper(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

std::string trim(const std::string& s) {
  auto blank = [](char ch) { return ch == ' ' || ch == '\0' || ch == '\t' || ch == '\r' || ch == '\n'; };
  std::size_t b = 0, e = s.size();
  while (b < e && blank(s[b])) ++b;
  while (e > b && blank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

C3dParameters::C3dParameters(const C3dBytes& bytes, std::size_t start) : bytes_(bytes) {
  std::map<int, std::size_t> group_of_id;  // a group's id -> its entry in groups_
  struct Pending {
    C3dParameter p;
    int group_id;
  };
  std::vector<Pending> pending;
  std::size_t pos = start;
  // Each entry is at least 5 bytes, so the loop ends within size/5 steps even
  // when the offsets are garbage (they can only move forward).
  while (pos + 2 <= bytes.size()) {
    const int name_length = std::abs(static_cast<int>(bytes.i8(pos)));
    const int id = bytes.i8(pos + 1);
    if (name_length == 0 || id == 0) break;  // the terminating entry
    bytes.need(pos + 2, static_cast<std::size_t>(name_length) + 2, "a parameter entry");
    const std::string written =
        trim(utf8_text({reinterpret_cast<const char*>(bytes.at(pos + 2)), static_cast<std::size_t>(name_length)}));
    std::string name = upper(written);
    const std::size_t offset_at = pos + 2 + static_cast<std::size_t>(name_length);
    const std::uint16_t next = bytes.u16(offset_at);
    const std::size_t body = offset_at + 2;
    // Where the next entry starts bounds this one's description (a last entry: the buffer's end).
    const std::size_t next_entry = next == 0 ? bytes.size() : offset_at + next;
    if (id < 0) {
      group_of_id[-id] = groups_.size();
      groups_.push_back({name, written, description_at(bytes, body, next_entry)});
    } else {
      Pending e{{}, id};
      e.p.name = name;
      e.p.written_name = written;
      e.p.type = bytes.i8(body);
      // An error names the parameter, or where it starts when its name is blank.
      const std::string shown = name.empty() ? "(no name, at byte " + std::to_string(pos) + ")" : name;
      if (e.p.type != -1 && e.p.type != 1 && e.p.type != 2 && e.p.type != 4)
        bytes.fail("bad parameter block: parameter " + shown + " has data type " + std::to_string(e.p.type));
      const int ndims = bytes.u8(body + 1);
      bytes.need(body + 2, static_cast<std::size_t>(ndims), "a parameter's dimensions");
      std::size_t elements = 1;
      for (int d = 0; d < ndims; ++d) {
        int dim = bytes.u8(body + 2 + static_cast<std::size_t>(d));
        e.p.dims.push_back(dim);
        elements *= static_cast<std::size_t>(dim);  // at most 255^255 in theory: checked against the size below
        if (elements > bytes.size()) bytes.fail("bad parameter block: parameter " + shown + " is larger than the file");
      }
      e.p.offset = body + 2 + static_cast<std::size_t>(ndims);
      e.p.elements = elements;
      const std::size_t data_bytes = elements * static_cast<std::size_t>(std::abs(e.p.type));
      bytes.need(e.p.offset, data_bytes, "a parameter's data");
      e.p.description = description_at(bytes, e.p.offset + data_bytes, next_entry);
      pending.push_back(std::move(e));
    }
    if (next == 0) break;  // the last entry
    pos = offset_at + next;
  }
  for (auto& e : pending) {
    if (auto g = group_of_id.find(e.group_id); g != group_of_id.end()) {
      e.p.group = groups_[g->second].name;
      e.p.written_group = groups_[g->second].written_name;
    }
    parameters_.push_back(std::move(e.p));
  }
}

std::string C3dParameters::group_description(const std::string& group) const {
  for (const auto& g : groups_)
    if (g.name == group) return g.description;
  return {};
}

const C3dParameter* C3dParameters::find(const std::string& group, const std::string& name) const {
  for (const auto& p : parameters_)
    if (p.group == group && p.name == name) return &p;
  return nullptr;
}

std::optional<double> C3dParameters::number(const std::string& group, const std::string& name,
                                            std::size_t index) const {
  const C3dParameter* p = find(group, name);
  if (!p || index >= p->elements) return std::nullopt;
  const std::size_t o = p->offset + index * static_cast<std::size_t>(std::abs(p->type));
  switch (p->type) {
    case 1:
      return bytes_.u8(o);
    case 2:
      return bytes_.i16(o);
    case 4:
      return bytes_.f32(o);
    default:
      return std::nullopt;
  }
}

std::optional<double> C3dParameters::count(const std::string& group, const std::string& name, std::size_t index) const {
  const C3dParameter* p = find(group, name);
  if (p && p->type == 2 && index < p->elements) return bytes_.u16(p->offset + index * 2);
  return number(group, name, index);
}

std::vector<std::string> C3dParameters::strings(const std::string& group, const std::string& name) const {
  std::vector<std::string> out;
  const C3dParameter* p = find(group, name);
  if (!p || p->type != -1) return out;
  const auto* chars = reinterpret_cast<const char*>(bytes_.at(p->offset));
  if (p->dims.empty()) {
    out.push_back(trim(utf8_text({chars, 1})));
    return out;
  }
  const std::size_t length = static_cast<std::size_t>(p->dims[0]);
  if (length == 0) return out;
  const std::size_t n = p->elements / length;
  for (std::size_t i = 0; i < n; ++i) out.push_back(trim(utf8_text({chars + i * length, length})));
  return out;
}

}  // namespace mocaplabel::io
