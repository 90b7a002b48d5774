// Builds small C3D files by hand, in any processor's byte order, so the
// reader's tests do not depend on the writer.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/c3d_bytes.hpp"

namespace c3d_test {

using mocaplabel::io::C3dProcessor;

class Builder {
 public:
  Builder(C3dProcessor p, bool floats) : p_(p), floats_(floats) {}

  void i16(std::vector<std::uint8_t>& out, int v) const {
    auto u = static_cast<std::uint16_t>(v);
    if (p_ == C3dProcessor::Mips) {
      out.push_back(static_cast<std::uint8_t>(u >> 8));
      out.push_back(static_cast<std::uint8_t>(u & 0xff));
    } else {
      out.push_back(static_cast<std::uint8_t>(u & 0xff));
      out.push_back(static_cast<std::uint8_t>(u >> 8));
    }
  }
  void f32(std::vector<std::uint8_t>& out, float f) const {
    std::uint8_t b[4];
    if (p_ == C3dProcessor::Dec) {
      mocaplabel::io::float_to_dec(f, b);
    } else {
      std::uint32_t bits;
      std::memcpy(&bits, &f, 4);
      for (int k = 0; k < 4; ++k)
        b[k] = static_cast<std::uint8_t>(p_ == C3dProcessor::Mips ? bits >> (24 - 8 * k) : bits >> (8 * k));
    }
    out.insert(out.end(), b, b + 4);
  }

  // Parameters: name, group id, then data.
  void param_i16(int group, const std::string& name, std::vector<int> values) {
    std::vector<std::uint8_t> d;
    for (int v : values) i16(d, v);
    add(group, name, 2, values.size() == 1 ? std::vector<int>{} : std::vector<int>{int(values.size())}, d);
  }
  void param_f32(int group, const std::string& name, float value) {
    std::vector<std::uint8_t> d;
    f32(d, value);
    add(group, name, 4, {}, d);
  }
  void param_strings(int group, const std::string& name, const std::vector<std::string>& values, int width) {
    std::vector<std::uint8_t> d;
    for (auto v : values) {
      v.resize(static_cast<std::size_t>(width), ' ');
      d.insert(d.end(), v.begin(), v.end());
    }
    add(group, name, -1, {width, int(values.size())}, d);
  }
  void group(int id, const std::string& name) {
    entries_.push_back(static_cast<std::uint8_t>(name.size()));
    entries_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(-id)));
    entries_.insert(entries_.end(), name.begin(), name.end());
    i16(entries_, 3);
    entries_.push_back(0);
  }

  // points: frames x n x 4 values (x, y, z, residual word) in file units;
  // analog: words per frame to put after the points (value 7 each).
  std::vector<std::uint8_t> build(int n, int frames, float scale, float rate, const std::vector<float>& points,
                                  int analog_words = 0) const {
    std::vector<std::uint8_t> params{1, 0x50, 1, static_cast<std::uint8_t>(p_)};
    params.insert(params.end(), entries_.begin(), entries_.end());
    params.resize(512, 0);
    std::vector<std::uint8_t> header;
    header.push_back(2);
    header.push_back(0x50);
    i16(header, n);
    i16(header, analog_words);
    i16(header, 1);
    i16(header, frames);
    i16(header, 0);
    f32(header, scale);
    i16(header, 3);  // data start block
    i16(header, 0);
    f32(header, rate);
    header.resize(512, 0);
    std::vector<std::uint8_t> out = header;
    out.insert(out.end(), params.begin(), params.end());
    std::size_t k = 0;
    for (int f = 0; f < frames; ++f) {
      for (int i = 0; i < n * 4; ++i, ++k) {
        if (floats_) f32(out, points[k]);
        else i16(out, static_cast<int>(points[k]));
      }
      for (int a = 0; a < analog_words; ++a) {
        if (floats_) f32(out, 7.0f);
        else i16(out, 7);
      }
    }
    return out;
  }

 private:
  void add(int group, const std::string& name, int type, const std::vector<int>& dims,
           const std::vector<std::uint8_t>& data) {
    entries_.push_back(static_cast<std::uint8_t>(name.size()));
    entries_.push_back(static_cast<std::uint8_t>(group));
    entries_.insert(entries_.end(), name.begin(), name.end());
    i16(entries_, static_cast<int>(2 + 2 + dims.size() + data.size() + 1));
    entries_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(type)));
    entries_.push_back(static_cast<std::uint8_t>(dims.size()));
    for (int d : dims) entries_.push_back(static_cast<std::uint8_t>(d));
    entries_.insert(entries_.end(), data.begin(), data.end());
    entries_.push_back(0);
  }

  C3dProcessor p_;
  bool floats_;
  std::vector<std::uint8_t> entries_;
};

}  // namespace c3d_test
