// The fusion options' names and the failure kinds': every value has one, and each name
// reads back to its value.

#include <gtest/gtest.h>

#include <set>

#include "failure_printer.hpp"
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

// The table lists the kinds in the enum's order, from None to the last, each once, under
// a snake_case name that reads back to it.
TEST(OptionNames, EveryFailureNameReadsBackToItsKindAndNamesAreUnique) {
  const std::vector<std::string> names = failure_names();
  constexpr auto last = static_cast<size_t>(Failure::BuildingNotWritten);
  ASSERT_EQ(names.size(), last + 1);
  EXPECT_EQ(names.front(), "none");
  std::set<std::string> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto kind = static_cast<Failure>(i);
    EXPECT_EQ(failure_name(kind), names[i]);
    EXPECT_EQ(parse_failure(names[i]), kind) << names[i];
    EXPECT_TRUE(seen.insert(names[i]).second) << names[i] << " twice";
    EXPECT_EQ(names[i].find_first_not_of("abcdefghijklmnopqrstuvwxyz_"), std::string::npos)
        << names[i];
  }
  EXPECT_FALSE(parse_failure("Too_large"));  // names are exact
  EXPECT_FALSE(parse_failure(""));
}

}  // namespace
}  // namespace semanticmesh::fusion
