// The rim index answers signed distances exactly as the full loop over the rim does.
// (footprint.hpp is internal to fusion and CGAL-free: the test reads it from fusion/src.)
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "footprint.hpp"

namespace semanticmesh::fusion::detail {
namespace {

// A star-shaped, non-convex rim of n points (radius between 0.5 and 1.5 times r), posed on
// the z = 0 plane about the origin.
Footprint star_footprint(size_t n, double r, std::mt19937& rng) {
  std::uniform_real_distribution<double> radius(0.5 * r, 1.5 * r);
  std::vector<Vec3> rim;
  for (size_t k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    const double l = radius(rng);
    rim.push_back({l * std::cos(a), 0.6 * l * std::sin(a), 0});
  }
  return make_footprint(rim, {0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 0, 1}, 0.1);
}

TEST(RimIndex, SignedDistanceIsTheFullLoops) {
  std::mt19937 rng(11);
  for (size_t n : {4u, 9u, 28u, 120u}) {
    Footprint indexed = star_footprint(n, 1.3, rng);
    ASSERT_TRUE(indexed.index);
    Footprint plain = indexed;
    plain.index.reset();
    std::uniform_real_distribution<double> coord(-3, 3);
    size_t inside = 0, near = 0;
    for (int i = 0; i < 20000; ++i) {
      // Half the points right on or next to a rim segment, where the sign is decided.
      Vec3 p{coord(rng), coord(rng), 0};
      if (i % 2 == 0) {
        const size_t k = static_cast<size_t>(i / 2) % n;
        const Vec2 &a = indexed.rim[k], &b = indexed.rim[(k + 1) % n];
        const double t = std::uniform_real_distribution<double>(0, 1)(rng);
        const double off = std::uniform_real_distribution<double>(-0.02, 0.02)(rng);
        p = {a[0] + t * (b[0] - a[0]) + off, a[1] + t * (b[1] - a[1]) - off, 0};
      }
      for (double exact_within : {0.0, 0.3}) {
        const double want = plain.signed_distance(p, exact_within);
        EXPECT_EQ(indexed.signed_distance(p, exact_within), want)
            << "n " << n << " at (" << p[0] << ", " << p[1] << ")";
        inside += want < 0;
        near += std::abs(want) < 0.02;
      }
    }
    EXPECT_GT(inside, 2000u);  // the points do test both sides and the rim itself
    EXPECT_GT(near, 2000u);
  }
}

}  // namespace
}  // namespace semanticmesh::fusion::detail
