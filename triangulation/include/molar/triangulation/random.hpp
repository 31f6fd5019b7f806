#pragma once
/// \file random.hpp
/// The one random generator of molar: splitmix64 (Steele, Lea, Flood, "Fast splittable
/// pseudorandom number generators", OOPSLA 2014). Every shuffle (BRIO included), every perturbation
/// and every generated point family draws from it, with integer-only mappings to ranges, so the same
/// seed gives the same stream, the same permutation and the same points with any compiler and
/// standard library (std::shuffle and std::uniform_*_distribution are implementation-defined).
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <utility>

namespace molar::triangulation {

class SplitMix64 {
 public:
  // A UniformRandomBitGenerator, so tests may hand it to the standard algorithms too (molar's own
  // code uses the portable mappings below).
  using result_type = std::uint64_t;
  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return ~result_type{0}; }

  explicit SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}

  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t operator()() noexcept { return next(); }

  /// Uniform in [0, 1): the top 53 bits.
  double uniform() noexcept { return double(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [-1, 1).
  double symmetric() noexcept { return double(next() >> 11) * 0x1.0p-52 - 1.0; }
  /// Uniform integer in [0, bound), bound > 0, without modulo bias: Lemire's multiply-and-shift
  /// with rejection ("Fast random integer generation in an interval", ACM TOMACS 2019), which needs a
  /// division only in the rare rejection branch — BRIO shuffles a million points with it.
  std::uint64_t below(std::uint64_t bound) noexcept {
    unsigned __int128 m = static_cast<unsigned __int128>(next()) * bound;
    auto low = static_cast<std::uint64_t>(m);
    if (low < bound) {
      const std::uint64_t threshold = -bound % bound;  // 2^64 mod bound
      while (low < threshold) {
        m = static_cast<unsigned __int128>(next()) * bound;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }
  /// Standard normal (Box–Muller on two uniforms).
  double normal() noexcept {
    double u = uniform();
    while (u <= 0) u = uniform();
    const double v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }

 private:
  std::uint64_t state_;
};

/// Fisher–Yates shuffle with SplitMix64::below: the same permutation on every platform.
/// The draws are made `ahead` swaps early (the same draws in the same order) so that the item each
/// swap reads at random is prefetched: on 10M words (BRIO's shuffle) the swaps were cache misses
/// one after another, 0.14 s, and 0.09 s with the prefetch.
template <class T>
void shuffle(std::span<T> items, SplitMix64& rng) noexcept {
  constexpr std::size_t ahead = 16;
  std::size_t drawn[ahead];
  std::size_t next = items.size();  // the i of the next draw
  const auto draw = [&](std::size_t slot) {
    drawn[slot] = static_cast<std::size_t>(rng.below(next--));
    __builtin_prefetch(&items[drawn[slot]], 1);
  };
  for (std::size_t k = 0; k < ahead && next > 1; ++k) draw(k);
  for (std::size_t i = items.size(), slot = 0; i > 1; --i, slot = (slot + 1) % ahead) {
    const std::size_t j = drawn[slot];
    if (next > 1) draw(slot);
    std::swap(items[i - 1], items[j]);
  }
}

}  // namespace molar::triangulation
