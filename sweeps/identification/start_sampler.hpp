// Starting points for multi-start identification, in the unit cube [0,1)^dim;
// the caller maps them to the parameter bounds (linear or log scale).
//
// Every point is a pure function of (kind, dim, count, seed, index): no state
// advances between calls, so point(i) is the same whichever thread asks and in
// whatever order, and a multi-start run does not depend on the thread count.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace attain {

// kSobol: a scrambled Sobol' sequence (Joe–Kuo direction numbers, random linear
//   matrix scramble + digital shift); the most even cover for a given count,
//   best when count is a power of two.
// kLatinHypercube: each coordinate takes each of `count` equal strata exactly once.
// kUniform: independent uniform points (a counter-based hash of seed and index).
enum class SamplerKind { kSobol, kLatinHypercube, kUniform };

// "sobol", "lhs", "uniform"; InputError for anything else, listing the valid names.
SamplerKind parse_sampler_kind(const std::string& name, const std::string& field = "multistart.sampler");
std::string_view to_string(SamplerKind kind);

class StartSampler {
 public:
  // The Sobol' table holds 64 dimensions, and the other kinds share that limit
  // so that switching the kind never changes which problems are accepted.
  static constexpr int kMaxDimension = 64;

  // InputError: dim < 1 or dim > kMaxDimension, count < 1.
  StartSampler(SamplerKind kind, int dim, int count, std::uint64_t seed);

  // The index-th point, every coordinate in [0,1). InputError unless 0 <= index < count.
  std::vector<double> point(int index) const;

  SamplerKind kind() const { return kind_; }
  int dimension() const { return dim_; }
  int count() const { return count_; }

 private:
  SamplerKind kind_;
  int dim_;
  int count_;
  std::uint64_t seed_;
  // Sobol': per coordinate the scrambled direction numbers (kSobolBits each,
  // row-major dim × bits) and the digital shift. Scrambling is linear, so it is
  // applied once to the direction numbers instead of to every point.
  std::vector<std::uint64_t> scrambled_directions_;
  std::vector<std::uint64_t> digital_shift_;
  // Latin hypercube: per coordinate a permutation of the strata (row-major dim × count).
  std::vector<int> strata_;
};

}  // namespace attain
