#include <gtest/gtest.h>

#include <cmath>

#include "semanticmesh/fusion/quality.hpp"
#include "test_support.hpp"

namespace semanticmesh::fusion {
namespace {

TEST(Quality, EquilateralIsOneDegenerateIsZero) {
  EXPECT_NEAR(triangle_quality({0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}), 1.0, 1e-12);
  EXPECT_EQ(triangle_quality({0, 0, 0}, {1, 0, 0}, {2, 0, 0}), 0.0);
  EXPECT_EQ(triangle_quality({1, 1, 1}, {1, 1, 1}, {1, 1, 1}), 0.0);
  // Right isosceles: 4√3 · ½ / (1 + 1 + 2) = √3 / 2, whatever the scale.
  EXPECT_NEAR(triangle_quality({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(triangle_quality({0, 0, 0}, {0, 0, 1e4}, {0, 1e4, 0}), std::sqrt(3.0) / 2, 1e-12);
}

TEST(Quality, StatsOverAGrid) {
  const QualityStats s = triangle_quality_stats(testing::grid_soup(4, 4));
  EXPECT_EQ(s.faces, 32u);
  EXPECT_NEAR(s.mean, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(s.min, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_EQ(s.below_0_1, 0u);
  EXPECT_EQ(triangle_quality_stats(MeshSoup{}).faces, 0u);
}

TEST(Quality, FaceCountRatio) {
  EXPECT_DOUBLE_EQ(face_count_ratio(110, 100, 10), 1.0);
  EXPECT_DOUBLE_EQ(face_count_ratio(120, 100, 50), 0.8);
  EXPECT_EQ(face_count_ratio(5, 0, 0), 0.0);
}

}  // namespace
}  // namespace semanticmesh::fusion
