#pragma once
// Seeded random streams that are functions of (seed, component, index) alone, so that the weather at time t
// depends only on the seed and t, never on how often or in what order it was asked.
#include <cstdint>
#include <random>

namespace fbsched::util {

// Component identifiers: one independent stream family per model.
enum class Stream : std::uint64_t {
  kSeeing = 1,
  kClouds = 2,
  kDowntime = 3,
  kDither = 4,
  kOptimizer = 5,
  kRotator = 6,
  kTooEvents = 7,
  kWind = 8
};

// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

inline std::uint64_t stream_key(std::uint64_t seed, Stream component, std::int64_t index) {
  return mix64(mix64(mix64(seed) ^ static_cast<std::uint64_t>(component)) ^
               static_cast<std::uint64_t>(index));
}

// Uniform in [0, 1) from a key (53 bits).
inline double key_uniform(std::uint64_t key) {
  return static_cast<double>(key >> 11) * 0x1.0p-53;
}

// A Mersenne Twister (fully specified by the C++ standard) seeded from the stream key.
inline std::mt19937_64 make_stream(std::uint64_t seed, Stream component, std::int64_t index) {
  return std::mt19937_64(stream_key(seed, component, index));
}

// Distributions written out rather than std:: ones, whose algorithms differ between standard libraries.
inline double uniform01(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}
inline double standard_normal(std::mt19937_64& g) {
  // Box-Muller; 1 - u keeps the logarithm finite.
  const double u1 = 1.0 - uniform01(g), u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}
inline double exponential(std::mt19937_64& g, double mean) {
  return -mean * std::log(1.0 - uniform01(g));
}

}  // namespace fbsched::util
