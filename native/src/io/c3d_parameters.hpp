// The parameter section of a C3D file: groups (POINT, ANALOG, TRIAL, ...) of
// typed, dimensioned parameters, looked up by "GROUP", "NAME".
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/c3d_bytes.hpp"

namespace mocaplabel::io {

struct C3dParameter {
  std::string group;
  std::string name;
  int type = 0;  // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;  // none for a scalar
  std::size_t offset = 0;  // of the first data byte in the buffer
  std::size_t elements = 0;  // product of dims (1 for a scalar)
  std::string description;
  std::string written_group, written_name;  // as the file spells them (lookups use the upper-case ones)
};

class C3dParameters {
 public:
  // Parses the entries starting 4 bytes into the section at `start` (after
  // the section header) until the terminating entry or the buffer's end.
  C3dParameters(const C3dBytes& bytes, std::size_t start);

  const C3dParameter* find(const std::string& group, const std::string& name) const;
  // Every parameter, in file order, and a group's description ("" when none).
  const std::vector<C3dParameter>& all() const { return parameters_; }
  std::string group_description(const std::string& group) const;
  const C3dBytes& bytes() const { return bytes_; }

  // Element `index` as a number (int16 signed, bytes unsigned); empty when the
  // parameter is absent, too short or a string.
  std::optional<double> number(const std::string& group, const std::string& name, std::size_t index = 0) const;
  // An int16 element read as unsigned 16-bit (C3D counts beyond 32767 wrap), or a float/byte as is.
  std::optional<double> count(const std::string& group, const std::string& name, std::size_t index = 0) const;
  // A char parameter as strings: dims (length, n) gives n strings, trailing blanks trimmed.
  std::vector<std::string> strings(const std::string& group, const std::string& name) const;

 private:
  const C3dBytes& bytes_;
  std::vector<C3dParameter> parameters_;
  struct Group {
    std::string name, written_name, description;
  };
  std::vector<Group> groups_;
};

std::string upper(std::string s);
std::string trim(const std::string& s);

}  // namespace mocaplabel::io
