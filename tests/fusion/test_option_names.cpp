// The fusion options' names: every value has one, and each name reads back to its value.

#include <gtest/gtest.h>

#include "semanticmesh/fusion/option_names.hpp"

namespace semanticmesh::fusion {
namespace {

TEST(OptionNames, EveryFramesAndTextureNameReadsBackToItsValue) {
  using F = FuseOptions::Frames;
  using T = FuseOptions::Texture;
  EXPECT_EQ(frames_names(), (std::vector<std::string>{"auto", "surface", "component"}));
  for (F f : {F::Auto, F::Surface, F::Component})
    EXPECT_EQ(parse_frames(frames_name(f)), f);
  EXPECT_EQ(texture_names(), (std::vector<std::string>{"photo", "library"}));
  for (T t : {T::Photo, T::Library})
    EXPECT_EQ(parse_texture(texture_name(t)), t);
  EXPECT_FALSE(parse_frames("Auto"));  // names are exact
  EXPECT_FALSE(parse_texture(""));
}

}  // namespace
}  // namespace semanticmesh::fusion
