#pragma once
// Deterministic random numbers for the synthetic district (internal to synth).
// SplitMix64 with our own uniform/normal mappings: std:: distributions are
// implementation-defined, and the district must be byte-identical for a given seed.

#include <cmath>
#include <cstdint>

namespace semanticmesh::synth::detail {

class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  // A stream for one purpose of one item: independent of how many numbers others drew.
  static Rng stream(uint64_t seed, uint64_t item, uint64_t purpose) {
    Rng r(seed ^ (item * 0x9E3779B97F4A7C15ull) ^ (purpose * 0xC2B2AE3D27D4EB4Full));
    r.next();
    return r;
  }

  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int uniform_int(int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(uniform() * (hi - lo + 1));
  }
  bool chance(double p) { return uniform() < p; }
  double normal() {  // Box-Muller, one value per call
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t state_;
};

// Value noise in [-1, 1] at integer lattice points: a hash, so textures need no storage.
inline double lattice_noise(uint64_t seed, int64_t x, int64_t y) {
  Rng r(seed ^ (static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ull) ^
        (static_cast<uint64_t>(y) * 0xD1B54A32D192ED03ull));
  return r.uniform() * 2.0 - 1.0;
}

}  // namespace semanticmesh::synth::detail
