// Bounds-checked reads of a C3D buffer in the byte order and float format of
// the processor that wrote it: Intel (84) little-endian IEEE, DEC (85)
// little-endian integers and VAX F floats, MIPS (86) big-endian IEEE.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel::io {

enum class C3dProcessor : std::uint8_t { Intel = 84, Dec = 85, Mips = 86 };

// A VAX F float as stored by a DEC machine (16-bit words, high word first,
// each little-endian) to IEEE: the bit layout matches IEEE once the words are
// swapped, but the exponent bias is 2 larger, so the value is a quarter.
inline float dec_to_float(const std::uint8_t* b) {
  std::uint32_t bits = static_cast<std::uint32_t>(b[2]) | static_cast<std::uint32_t>(b[3]) << 8 |
                       static_cast<std::uint32_t>(b[0]) << 16 | static_cast<std::uint32_t>(b[1]) << 24;
  if ((bits & 0x7f800000u) == 0) return 0.0f;  // VAX exponent 0 is zero (or a reserved operand)
  float f;
  std::memcpy(&f, &bits, 4);
  return f / 4.0f;
}

// The inverse, for tests that build DEC buffers by hand.
inline void float_to_dec(float value, std::uint8_t* b) {
  float f = value * 4.0f;
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  if (value == 0.0f) bits = 0;
  b[2] = static_cast<std::uint8_t>(bits);
  b[3] = static_cast<std::uint8_t>(bits >> 8);
  b[0] = static_cast<std::uint8_t>(bits >> 16);
  b[1] = static_cast<std::uint8_t>(bits >> 24);
}

class C3dBytes {
 public:
  C3dBytes(const std::uint8_t* data, std::size_t size, const std::string& name)
      : data_(data), size_(size), name_(name) {}

  void set_processor(C3dProcessor p) { processor_ = p; }
  C3dProcessor processor() const { return processor_; }
  std::size_t size() const { return size_; }
  const std::string& name() const { return name_; }
  const std::uint8_t* at(std::size_t offset) const { return data_ + offset; }

  [[noreturn]] void fail(const std::string& what) const { throw FileFormatError(name_ + ": " + what); }

  // Throws unless [offset, offset + count) lies inside the buffer.
  void need(std::size_t offset, std::size_t count, const char* what) const {
    if (offset > size_ || count > size_ - offset)
      fail(std::string("truncated file: ") + what + " runs past its end (" + std::to_string(size_) + " bytes)");
  }

  std::uint8_t u8(std::size_t o) const {
    need(o, 1, "a byte");
    return data_[o];
  }
  std::int8_t i8(std::size_t o) const { return static_cast<std::int8_t>(u8(o)); }
  std::uint16_t u16(std::size_t o) const {
    need(o, 2, "a word");
    return u16_unchecked(data_ + o);
  }
  std::int16_t i16(std::size_t o) const { return static_cast<std::int16_t>(u16(o)); }
  float f32(std::size_t o) const {
    need(o, 4, "a float");
    return f32_unchecked(data_ + o);
  }

  std::uint16_t u16_unchecked(const std::uint8_t* p) const {
    if (processor_ == C3dProcessor::Mips) return static_cast<std::uint16_t>(p[0] << 8 | p[1]);
    return static_cast<std::uint16_t>(p[1] << 8 | p[0]);
  }
  float f32_unchecked(const std::uint8_t* p) const {
    if (processor_ == C3dProcessor::Dec) return dec_to_float(p);
    std::uint32_t bits;
    if (processor_ == C3dProcessor::Mips)
      bits = static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
             static_cast<std::uint32_t>(p[2]) << 8 | static_cast<std::uint32_t>(p[3]);
    else
      bits = static_cast<std::uint32_t>(p[3]) << 24 | static_cast<std::uint32_t>(p[2]) << 16 |
             static_cast<std::uint32_t>(p[1]) << 8 | static_cast<std::uint32_t>(p[0]);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::string name_;
  C3dProcessor processor_ = C3dProcessor::Intel;
};

}  // namespace mocaplabel::io
