// The SOM's only source of randomness, kept simple enough to reproduce
// bit for bit in NumPy (tests/python/som_reference.py): splitmix64 and a
// Fisher-Yates shuffle driven by it.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace mocaplabel {

// splitmix64's finalizer: a bijective 64-bit mix.
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// splitmix64 (Steele, Lea, Flood 2014): state += golden gamma, output mix64(state).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    return mix64(state_);
  }

 private:
  std::uint64_t state_;
};

// Each frame gets its own stream, so a frame's presentation orders do not
// depend on how many iterations earlier frames needed (a grid search then
// compares parameters on the same shuffles).
inline SplitMix64 frame_stream(std::uint64_t seed, std::uint64_t frame) {
  return SplitMix64(mix64(mix64(seed) + frame));
}

// Fisher-Yates from the back: for i = n-1 .. 1 swap items i and next() % (i+1).
// The modulo bias (below 2^-40 for any take) does not matter here.
template <class T>
void shuffle(std::vector<T>& items, SplitMix64& rng) {
  for (std::size_t i = items.size(); i > 1; --i) {
    std::size_t j = static_cast<std::size_t>(rng.next() % static_cast<std::uint64_t>(i));
    std::swap(items[i - 1], items[j]);
  }
}

}  // namespace mocaplabel
