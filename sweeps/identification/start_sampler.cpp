// Starting points for multi-start: scrambled Sobol', Latin hypercube, uniform.
// All randomness comes from splitmix64 / xoshiro256** seeded by hashes of
// (purpose, seed, coordinate[, index]), so no point depends on another call.
#include "sweeps/identification/start_sampler.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <initializer_list>
#include <numeric>
#include <string>
#include <utility>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain {
namespace {

// ---- random bits ------------------------------------------------------------

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

// The splitmix64 output function: a bijective 64-bit mixer (Steele, Lea, Flood 2014).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A counter-based hash of several words; `purpose` keeps the streams of the
// different uses (Sobol' scramble, strata, offsets, uniform) unrelated.
enum class Purpose : std::uint64_t { kSobolScramble = 1, kStrata, kStratumOffset, kUniform };

std::uint64_t hash_words(Purpose purpose, std::initializer_list<std::uint64_t> words) {
  std::uint64_t h = mix64(static_cast<std::uint64_t>(purpose) * kGolden);
  for (const std::uint64_t w : words) h = mix64(h ^ mix64(w + kGolden));
  return h;
}

// 53 random bits as a double in [0,1).
double unit_double(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// xoshiro256** (Blackman, Vigna 2018), its state filled by splitmix64 as its authors advise.
class Xoshiro256 {
 public:
  explicit Xoshiro256(std::uint64_t seed) {
    for (auto& s : state_) {
      seed += kGolden;
      s = mix64(seed);
    }
  }
  std::uint64_t next() {
    const std::uint64_t result = std::rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = std::rotl(state_[3], 45);
    return result;
  }
  // Uniform in [0, range) without modulo bias: reject the incomplete last block.
  std::uint64_t below(std::uint64_t range) {
    const std::uint64_t threshold = (0 - range) % range;  // 2^64 mod range
    for (;;) {
      const std::uint64_t r = next();
      if (r >= threshold) return r % range;
    }
  }

 private:
  std::array<std::uint64_t, 4> state_{};
};

// ---- Sobol' -----------------------------------------------------------------

// Points carry 52 bits, so every point is exactly a double and index bits up
// to 2^31 (the largest int count) each have their own direction number.
constexpr int kSobolBits = 52;
constexpr std::uint64_t kSobolMask = (std::uint64_t{1} << kSobolBits) - 1;

struct JoeKuoEntry {
  int degree;                      // s: degree of the primitive polynomial
  std::uint32_t coefficients;      // a: its inner coefficients, highest first
  std::array<std::uint32_t, 9> m;  // the s initial direction integers m_1..m_s
};

// Dimensions 2..64 of S. Joe and F. Y. Kuo, "Constructing Sobol sequences with
// better two-dimensional projections", SIAM J. Sci. Comput. 30 (2008) 2635–2654,
// file new-joe-kuo-6.21201 (columns d, s, a, m_i; d in the comment). Dimension 1
// is the van der Corput sequence (all m_i = 1) and has no entry.
constexpr std::array<JoeKuoEntry, StartSampler::kMaxDimension - 1> kJoeKuo{{
    {1, 0, {1}},                                   // 2
    {2, 1, {1, 3}},                                // 3
    {3, 1, {1, 3, 1}},                             // 4
    {3, 2, {1, 1, 1}},                             // 5
    {4, 1, {1, 1, 3, 3}},                          // 6
    {4, 4, {1, 3, 5, 13}},                         // 7
    {5, 2, {1, 1, 5, 5, 17}},                      // 8
    {5, 4, {1, 1, 5, 5, 5}},                       // 9
    {5, 7, {1, 1, 7, 11, 19}},                     // 10
    {5, 11, {1, 1, 5, 1, 1}},                      // 11
    {5, 13, {1, 1, 1, 3, 11}},                     // 12
    {5, 14, {1, 3, 5, 5, 31}},                     // 13
    {6, 1, {1, 3, 3, 9, 7, 49}},                   // 14
    {6, 13, {1, 1, 1, 15, 21, 21}},                // 15
    {6, 16, {1, 3, 1, 13, 27, 49}},                // 16
    {6, 19, {1, 1, 1, 15, 7, 5}},                  // 17
    {6, 22, {1, 3, 1, 15, 13, 25}},                // 18
    {6, 25, {1, 1, 5, 5, 19, 61}},                 // 19
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},            // 20
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},             // 21
    {7, 7, {1, 1, 3, 13, 7, 35, 63}},              // 22
    {7, 8, {1, 3, 5, 9, 1, 25, 53}},               // 23
    {7, 14, {1, 3, 1, 13, 9, 35, 107}},            // 24
    {7, 19, {1, 3, 1, 5, 27, 61, 31}},             // 25
    {7, 21, {1, 1, 5, 11, 19, 41, 61}},            // 26
    {7, 28, {1, 3, 5, 3, 3, 13, 69}},              // 27
    {7, 31, {1, 1, 7, 13, 1, 19, 1}},              // 28
    {7, 32, {1, 3, 7, 5, 13, 19, 59}},             // 29
    {7, 37, {1, 1, 3, 9, 25, 29, 41}},             // 30
    {7, 41, {1, 3, 5, 13, 23, 1, 55}},             // 31
    {7, 42, {1, 3, 7, 3, 13, 59, 17}},             // 32
    {7, 50, {1, 3, 1, 3, 5, 53, 69}},              // 33
    {7, 55, {1, 1, 5, 5, 23, 33, 13}},             // 34
    {7, 56, {1, 1, 7, 7, 1, 61, 123}},             // 35
    {7, 59, {1, 1, 7, 9, 13, 61, 49}},             // 36
    {7, 62, {1, 3, 3, 5, 3, 55, 33}},              // 37
    {8, 14, {1, 3, 1, 15, 31, 13, 49, 245}},       // 38
    {8, 21, {1, 3, 5, 15, 31, 59, 63, 97}},        // 39
    {8, 22, {1, 3, 1, 11, 11, 11, 77, 249}},       // 40
    {8, 38, {1, 3, 1, 11, 27, 43, 71, 9}},         // 41
    {8, 47, {1, 1, 7, 15, 21, 11, 81, 45}},        // 42
    {8, 49, {1, 3, 7, 3, 25, 31, 65, 79}},         // 43
    {8, 50, {1, 3, 1, 1, 19, 11, 3, 205}},         // 44
    {8, 52, {1, 1, 5, 9, 19, 21, 29, 157}},        // 45
    {8, 56, {1, 3, 7, 11, 1, 33, 89, 185}},        // 46
    {8, 67, {1, 3, 3, 3, 15, 9, 79, 71}},          // 47
    {8, 70, {1, 3, 7, 11, 15, 39, 119, 27}},       // 48
    {8, 84, {1, 1, 3, 1, 11, 31, 97, 225}},        // 49
    {8, 97, {1, 1, 1, 3, 23, 43, 57, 177}},        // 50
    {8, 103, {1, 3, 7, 7, 17, 17, 37, 71}},        // 51
    {8, 115, {1, 3, 1, 5, 27, 63, 123, 213}},      // 52
    {8, 122, {1, 1, 3, 5, 11, 43, 53, 133}},       // 53
    {9, 8, {1, 3, 5, 5, 29, 17, 47, 173, 479}},    // 54
    {9, 13, {1, 3, 3, 11, 3, 1, 109, 9, 69}},      // 55
    {9, 16, {1, 1, 1, 5, 17, 39, 23, 5, 343}},     // 56
    {9, 22, {1, 3, 1, 5, 25, 15, 31, 103, 499}},   // 57
    {9, 25, {1, 1, 1, 11, 11, 17, 63, 105, 183}},  // 58
    {9, 44, {1, 1, 5, 11, 9, 29, 97, 231, 363}},   // 59
    {9, 47, {1, 1, 5, 15, 19, 45, 41, 7, 383}},    // 60
    {9, 52, {1, 3, 7, 7, 31, 19, 83, 137, 221}},   // 61
    {9, 55, {1, 1, 1, 3, 23, 15, 111, 223, 83}},   // 62
    {9, 59, {1, 1, 5, 13, 31, 15, 55, 25, 161}},   // 63
    {9, 62, {1, 1, 3, 13, 25, 47, 39, 87, 257}},   // 64
}};

// The unscrambled direction numbers of one coordinate: bit k of the index
// contributes directions[k], most significant point digit at bit kSobolBits − 1.
std::array<std::uint64_t, kSobolBits> sobol_directions(int coordinate) {
  std::array<std::uint64_t, kSobolBits> v{};
  if (coordinate == 0) {
    for (int k = 0; k < kSobolBits; ++k) v[k] = std::uint64_t{1} << (kSobolBits - 1 - k);
    return v;
  }
  const JoeKuoEntry& e = kJoeKuo[coordinate - 1];
  const int s = e.degree;
  for (int k = 0; k < s; ++k) v[k] = std::uint64_t{e.m[k]} << (kSobolBits - 1 - k);
  // Bratley–Fox recurrence on the direction numbers, as in Joe and Kuo's sobol.cc.
  for (int k = s; k < kSobolBits; ++k) {
    std::uint64_t d = v[k - s] ^ (v[k - s] >> s);
    for (int j = 1; j < s; ++j)
      if ((e.coefficients >> (s - 1 - j)) & 1u) d ^= v[k - j];
    v[k] = d;
  }
  return v;
}

// Random linear matrix scramble (Matoušek 1998): digit i of the output is digit i
// of the input plus a random combination of the more significant digits. The
// matrix is lower triangular with unit diagonal, hence invertible on every
// leading block, so each (t,m,s)-net of the sequence stays a (t,m,s)-net.
class LinearScramble {
 public:
  explicit LinearScramble(Xoshiro256& rng) {
    for (int bit = 0; bit < kSobolBits; ++bit) {
      const std::uint64_t self = std::uint64_t{1} << bit;
      const std::uint64_t more_significant = kSobolMask & ~((self << 1) - 1);
      rows_[bit] = self | (rng.next() & more_significant);
    }
  }
  std::uint64_t apply(std::uint64_t digits) const {
    std::uint64_t out = 0;
    for (int bit = 0; bit < kSobolBits; ++bit)
      out |= static_cast<std::uint64_t>(std::popcount(rows_[bit] & digits) & 1) << bit;
    return out;
  }

 private:
  std::array<std::uint64_t, kSobolBits> rows_{};
};

// LHS: (stratum + offset) / count, kept inside its stratum and below 1 despite
// rounding, so that floor(x · count) is exactly the stratum.
double in_stratum(int stratum, double offset, int count) {
  double x = (stratum + offset) / count;
  while (x >= 1.0 || std::floor(x * count) > stratum) x = std::nextafter(x, 0.0);
  while (std::floor(x * count) < stratum) x = std::nextafter(x, 1.0);
  return x;
}

}  // namespace

SamplerKind parse_sampler_kind(const std::string& name, const std::string& field) {
  return parse_choice<SamplerKind>(
      field, name,
      {{"sobol", SamplerKind::kSobol}, {"lhs", SamplerKind::kLatinHypercube}, {"uniform", SamplerKind::kUniform}});
}

std::string_view to_string(SamplerKind kind) {
  switch (kind) {
    case SamplerKind::kSobol:
      return "sobol";
    case SamplerKind::kLatinHypercube:
      return "lhs";
    case SamplerKind::kUniform:
      return "uniform";
  }
  return "unknown";
}

StartSampler::StartSampler(SamplerKind kind, int dim, int count, std::uint64_t seed)
    : kind_(kind), dim_(dim), count_(count), seed_(seed) {
  if (dim < 1 || dim > kMaxDimension)
    throw InputError("start sampler dimension " + std::to_string(dim) + " is outside 1.." +
                     std::to_string(kMaxDimension) + " (the Sobol' table holds " + std::to_string(kMaxDimension) +
                     " dimensions)");
  if (count < 1) throw InputError("start sampler count " + std::to_string(count) + " must be at least 1");

  if (kind == SamplerKind::kSobol) {
    scrambled_directions_.resize(static_cast<std::size_t>(dim) * kSobolBits);
    digital_shift_.resize(dim);
    for (int d = 0; d < dim; ++d) {
      // Seeded per coordinate, so the first coordinates do not change with dim.
      Xoshiro256 rng(hash_words(Purpose::kSobolScramble, {seed, static_cast<std::uint64_t>(d)}));
      const LinearScramble scramble(rng);
      const auto v = sobol_directions(d);
      for (int k = 0; k < kSobolBits; ++k)
        scrambled_directions_[static_cast<std::size_t>(d) * kSobolBits + k] = scramble.apply(v[k]);
      // The shift also moves index 0 off the all-zero corner.
      digital_shift_[d] = rng.next() & kSobolMask;
    }
  } else if (kind == SamplerKind::kLatinHypercube) {
    strata_.resize(static_cast<std::size_t>(dim) * count);
    for (int d = 0; d < dim; ++d) {
      int* perm = strata_.data() + static_cast<std::size_t>(d) * count;
      std::iota(perm, perm + count, 0);
      Xoshiro256 rng(hash_words(Purpose::kStrata, {seed, static_cast<std::uint64_t>(d)}));
      for (int i = count - 1; i > 0; --i)  // Fisher–Yates
        std::swap(perm[i], perm[rng.below(static_cast<std::uint64_t>(i) + 1)]);
    }
  }
}

std::vector<double> StartSampler::point(int index) const {
  if (index < 0 || index >= count_)
    throw InputError("start index " + std::to_string(index) + " is outside 0.." + std::to_string(count_ - 1));
  std::vector<double> x(dim_);
  const auto i = static_cast<std::uint64_t>(index);
  for (int d = 0; d < dim_; ++d) {
    const auto coordinate = static_cast<std::uint64_t>(d);
    switch (kind_) {
      case SamplerKind::kSobol: {
        // Direct construction: XOR the directions of the index's set bits.
        const std::uint64_t* v = scrambled_directions_.data() + static_cast<std::size_t>(d) * kSobolBits;
        std::uint64_t digits = digital_shift_[d];
        for (int k = 0; (i >> k) != 0; ++k)
          if ((i >> k) & 1u) digits ^= v[k];
        x[d] = static_cast<double>(digits) * 0x1.0p-52;
        break;
      }
      case SamplerKind::kLatinHypercube: {
        const int stratum = strata_[static_cast<std::size_t>(d) * count_ + index];
        const double offset = unit_double(hash_words(Purpose::kStratumOffset, {seed_, i, coordinate}));
        x[d] = in_stratum(stratum, offset, count_);
        break;
      }
      case SamplerKind::kUniform:
        x[d] = unit_double(hash_words(Purpose::kUniform, {seed_, i, coordinate}));
        break;
    }
  }
  return x;
}

}  // namespace attain
