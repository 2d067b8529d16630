// Starting points for multi-start: in the unit cube, a pure function of the
// index, the stratification each kind promises, and bad input rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

#include "engine/errors.hpp"
#include "sweeps/identification/start_sampler.hpp"

namespace attain {
namespace {

const SamplerKind kAllKinds[] = {SamplerKind::kSobol, SamplerKind::kLatinHypercube, SamplerKind::kUniform};

TEST(StartSampler, PointsLieInTheHalfOpenUnitCube) {
  for (const SamplerKind kind : kAllKinds)
    for (const int dim : {1, 5, 64}) {
      const StartSampler sampler(kind, dim, 257, 42);
      for (int i = 0; i < sampler.count(); ++i) {
        const auto x = sampler.point(i);
        ASSERT_EQ(static_cast<int>(x.size()), dim);
        for (const double v : x) {
          ASSERT_GE(v, 0.0) << to_string(kind) << " dim " << dim << " index " << i;
          ASSERT_LT(v, 1.0) << to_string(kind) << " dim " << dim << " index " << i;
        }
      }
    }
}

TEST(StartSampler, PointDependsOnlyOnItsArgumentsNotOnCallOrder) {
  for (const SamplerKind kind : kAllKinds) {
    const int count = 50;
    const StartSampler first(kind, 6, count, 7);
    std::vector<std::vector<double>> in_order;
    for (int i = 0; i < count; ++i) in_order.push_back(first.point(i));

    // A second sampler, asked in a shuffled order and twice for some points.
    const StartSampler second(kind, 6, count, 7);
    std::vector<int> order(count);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937(3));
    for (const int i : order) EXPECT_EQ(second.point(i), in_order[i]) << to_string(kind) << " index " << i;
    for (int i = count - 1; i >= 0; --i) EXPECT_EQ(first.point(i), in_order[i]) << to_string(kind);
  }
}

TEST(StartSampler, LeadingCoordinatesDoNotDependOnTheDimension) {
  // Randomness is seeded per coordinate, so adding a parameter keeps the others' starts.
  for (const SamplerKind kind : kAllKinds) {
    const StartSampler small(kind, 3, 40, 11), large(kind, 10, 40, 11);
    for (int i = 0; i < 40; ++i) {
      const auto a = small.point(i), b = large.point(i);
      EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin())) << to_string(kind) << " index " << i;
    }
  }
}

TEST(StartSampler, DifferentSeedsGiveDifferentPoints) {
  for (const SamplerKind kind : kAllKinds) {
    const StartSampler a(kind, 4, 16, 1), b(kind, 4, 16, 2);
    int equal = 0;
    for (int i = 0; i < 16; ++i)
      for (int d = 0; d < 4; ++d) equal += a.point(i)[d] == b.point(i)[d];
    EXPECT_EQ(equal, 0) << to_string(kind);
  }
}

TEST(StartSampler, LatinHypercubeUsesEachStratumOncePerDimension) {
  for (const int count : {1, 2, 7, 100, 1000}) {
    const int dim = 9;
    const StartSampler sampler(SamplerKind::kLatinHypercube, dim, count, 2024);
    std::vector<std::vector<int>> used(dim, std::vector<int>(count, 0));
    for (int i = 0; i < count; ++i) {
      const auto x = sampler.point(i);
      for (int d = 0; d < dim; ++d) ++used[d][static_cast<int>(x[d] * count)];
    }
    for (int d = 0; d < dim; ++d)
      for (int s = 0; s < count; ++s) ASSERT_EQ(used[d][s], 1) << "count " << count << " dim " << d << " stratum " << s;
  }
}

TEST(StartSampler, SobolOneDimensionalProjectionsAreNetsAfterScrambling) {
  // The first 2^k points of every coordinate put exactly one point in each of
  // 2^k equal bins: the (0,k,1)-net property survives the linear scramble + shift.
  const int dim = StartSampler::kMaxDimension;
  for (const std::uint64_t seed : {0ULL, 1ULL, 987654321ULL}) {
    const StartSampler sampler(SamplerKind::kSobol, dim, 256, seed);
    std::vector<std::vector<double>> points;
    for (int i = 0; i < 256; ++i) points.push_back(sampler.point(i));
    for (int k = 0; k <= 8; ++k) {
      const int n = 1 << k;
      for (int d = 0; d < dim; ++d) {
        std::vector<int> bins(n, 0);
        for (int i = 0; i < n; ++i) ++bins[static_cast<int>(points[i][d] * n)];
        ASSERT_EQ(*std::min_element(bins.begin(), bins.end()), 1) << "seed " << seed << " k " << k << " dim " << d;
      }
    }
  }
}

TEST(StartSampler, SobolFirstTwoCoordinatesFormATwoDimensionalNet) {
  // Sobol' coordinates 1 and 2 form a (0,m,2)-net: each elementary box of area
  // 2^-m (2^-a by 2^-(m-a)) holds exactly one of the first 2^m points. This
  // checks the direction numbers of coordinate 2, not only the scramble.
  const int m = 8, n = 1 << m;
  const StartSampler sampler(SamplerKind::kSobol, 2, n, 5);
  for (int a = 0; a <= m; ++a) {
    const int nx = 1 << a, ny = 1 << (m - a);
    std::vector<int> boxes(n, 0);
    for (int i = 0; i < n; ++i) {
      const auto x = sampler.point(i);
      ++boxes[static_cast<int>(x[0] * nx) * ny + static_cast<int>(x[1] * ny)];
    }
    EXPECT_EQ(*std::min_element(boxes.begin(), boxes.end()), 1) << "boxes " << nx << " x " << ny;
  }
}

TEST(StartSampler, SobolIndexZeroIsNotTheZeroCorner) {
  for (const std::uint64_t seed : {0ULL, 1ULL, 2ULL}) {
    const auto x = StartSampler(SamplerKind::kSobol, 8, 1, seed).point(0);
    EXPECT_TRUE(std::any_of(x.begin(), x.end(), [](double v) { return v != 0.0; })) << "seed " << seed;
    EXPECT_EQ(std::count(x.begin(), x.end(), 0.0), 0) << "seed " << seed;
  }
}

TEST(StartSampler, UniformHasTheMomentsOfTheUniformDistribution) {
  const int count = 10000, dim = 3;
  const StartSampler sampler(SamplerKind::kUniform, dim, count, 99);
  std::vector<double> sum(dim, 0.0), sum_sq(dim, 0.0);
  for (int i = 0; i < count; ++i) {
    const auto x = sampler.point(i);
    for (int d = 0; d < dim; ++d) {
      sum[d] += x[d];
      sum_sq[d] += x[d] * x[d];
    }
  }
  for (int d = 0; d < dim; ++d) {
    const double mean = sum[d] / count;
    EXPECT_NEAR(mean, 0.5, 0.01) << "dim " << d;  // ~3.5 standard errors
    EXPECT_NEAR(sum_sq[d] / count - mean * mean, 1.0 / 12.0, 0.005) << "dim " << d;
  }
}

TEST(StartSampler, ParsesAndNamesTheKinds) {
  for (const SamplerKind kind : kAllKinds) EXPECT_EQ(parse_sampler_kind(std::string(to_string(kind))), kind);
  EXPECT_EQ(parse_sampler_kind("sobol"), SamplerKind::kSobol);
  EXPECT_EQ(parse_sampler_kind("lhs"), SamplerKind::kLatinHypercube);
  EXPECT_EQ(parse_sampler_kind("uniform"), SamplerKind::kUniform);
  try {
    parse_sampler_kind("halton");
    FAIL() << "no error for an unknown sampler";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("halton"), std::string::npos) << message;
    EXPECT_NE(message.find("multistart.sampler: 'halton' is not one of \"sobol\", \"lhs\" or \"uniform\""),
              std::string::npos)
        << message;
  }
}

TEST(StartSampler, RejectsBadInputNamingTheValue) {
  const auto message_of = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  for (const SamplerKind kind : kAllKinds) {
    std::string m = message_of([&] { StartSampler(kind, 0, 10, 1); });
    EXPECT_NE(m.find("dimension 0"), std::string::npos) << m;
    m = message_of([&] { StartSampler(kind, 65, 10, 1); });
    EXPECT_NE(m.find("65"), std::string::npos) << m;
    EXPECT_NE(m.find("64"), std::string::npos) << m;
    m = message_of([&] { StartSampler(kind, 3, 0, 1); });
    EXPECT_NE(m.find("count 0"), std::string::npos) << m;
    const StartSampler sampler(kind, 3, 10, 1);
    m = message_of([&] { sampler.point(10); });
    EXPECT_NE(m.find("index 10"), std::string::npos) << m;
    m = message_of([&] { sampler.point(-1); });
    EXPECT_NE(m.find("index -1"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(StartSampler(SamplerKind::kSobol, 64, 1, 0));
}

}  // namespace
}  // namespace attain
