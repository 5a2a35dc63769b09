#pragma once
// The plain value types shared by every module: doubles for positions (relative to a
// local frame), int32 indices with kNone for "absent".

#include <array>
#include <cstdint>

namespace semanticmesh {

using Vec2 = std::array<double, 2>;
using Vec3 = std::array<double, 3>;
using Tri = std::array<int32_t, 3>;
inline constexpr int32_t kNone = -1;

}  // namespace semanticmesh
