#pragma once
// A building's texture atlas (internal to synth): one rectangle per wall (s across,
// height down) and one for the roof (plan x across, y down), shelf-packed, painted as a
// procedural façade: wall colour with grain, floor lines, darker openings exactly where
// the valid components go. 0.25 m per texel.

#include <vector>

#include "components_plan.hpp"
#include "layout.hpp"
#include "semanticmesh/core/image.hpp"

namespace semanticmesh::synth::detail {

inline constexpr double kTexel = 0.25;

struct AtlasRect {
  int x = 0, y = 0, w = 0, h = 0;  // pixels, including a 1-pixel margin all round
  double top_z = 0;                // walls: height at the rectangle's top row
};

struct TextureAtlas {
  int width = 0, height = 0;
  std::vector<std::vector<AtlasRect>> walls;  // [ring][wall]
  AtlasRect roof;
  double min_x = 0, max_y = 0;  // plan origin of the roof rectangle

  Vec2 wall_uv(int ring, int wall, double s, double z) const;
  Vec2 roof_uv(double x, double y) const;
  Vec2 pixel_uv(double px, double py) const { return {px / width, 1.0 - py / height}; }
};

TextureAtlas layout_atlas(const BuildingPlan& plan);
ImageRgb paint_atlas(const TextureAtlas& atlas, const BuildingPlan& plan,
                     const std::vector<PlannedComponent>& comps, uint64_t seed);

}  // namespace semanticmesh::synth::detail
