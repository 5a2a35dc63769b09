#include <gtest/gtest.h>

#include "semanticmesh/core/semantic.hpp"

namespace semanticmesh {
namespace {

TEST(Semantic, ParsesComponentInstanceNames) {
  const SemanticGroup g = parse_group_name("window_0007");
  EXPECT_EQ(g.semantic, SemanticClass::Window);
  EXPECT_EQ(g.instance, 7);
  EXPECT_EQ(g.name, "window_0007");
  EXPECT_EQ(parse_group_name("balcony_12").semantic, SemanticClass::BuildingInstallation);
  EXPECT_EQ(parse_group_name("balcony_12").instance, 12);
  EXPECT_EQ(parse_group_name("Door_3").semantic, SemanticClass::Door);
}

TEST(Semantic, ParsesSurfaceNamesAndCityJsonNames) {
  EXPECT_EQ(parse_group_name("wall").semantic, SemanticClass::WallSurface);
  EXPECT_EQ(parse_group_name("wall").instance, -1);
  EXPECT_EQ(parse_group_name("RoofSurface").semantic, SemanticClass::RoofSurface);
  EXPECT_EQ(parse_group_name("GROUND").semantic, SemanticClass::GroundSurface);
  EXPECT_EQ(parse_group_name("facade").semantic, SemanticClass::WallSurface);
}

TEST(Semantic, UnknownNamesAreUnclassifiedAndKept) {
  for (const char* name :
       {"tree", "window_", "window_x1", "window_-3", "_0001", "Tile_+000_+001"}) {
    const SemanticGroup g = parse_group_name(name);
    EXPECT_EQ(g.semantic, SemanticClass::Unclassified) << name;
    EXPECT_EQ(g.instance, -1) << name;
    EXPECT_EQ(g.name, name);
  }
}

TEST(Semantic, GroupNamesRoundTripForEveryClass) {
  for (int c = 0; c < kSemanticClassCount; ++c) {
    const auto cls = static_cast<SemanticClass>(c);
    const SemanticGroup surface = parse_group_name(group_name(cls));
    EXPECT_EQ(surface.semantic, cls);
    EXPECT_EQ(surface.instance, -1);
    const SemanticGroup instance = parse_group_name(group_name(cls, 42));
    EXPECT_EQ(instance.semantic, cls);
    EXPECT_EQ(instance.instance, 42);
    EXPECT_EQ(parse_semantic_class(cityjson_name(cls)), cls);
  }
  EXPECT_EQ(group_name(SemanticClass::Window, 7), "window_0007");
  EXPECT_EQ(group_name(SemanticClass::BuildingInstallation, 123456), "balcony_123456");
  EXPECT_EQ(cityjson_name(SemanticClass::BuildingInstallation), "BuildingInstallation");
}

}  // namespace
}  // namespace semanticmesh
