#include "texture_atlas.hpp"

#include <algorithm>
#include <cmath>

#include "random.hpp"

namespace semanticmesh::synth::detail {
namespace {

// Packs rectangles in rows of at most `width` pixels, in the order given (deterministic).
int shelf_pack(std::vector<AtlasRect*>& rects, int width) {
  int x = 0, y = 0, row = 0;
  for (AtlasRect* r : rects) {
    if (x + r->w > width) {
      x = 0;
      y += row;
      row = 0;
    }
    r->x = x;
    r->y = y;
    x += r->w;
    row = std::max(row, r->h);
  }
  return y + row;
}

uint8_t clamp_byte(double v) {
  return static_cast<uint8_t>(std::clamp(v, 0.0, 255.0));
}

void fill(ImageRgb& img, const AtlasRect& r, const uint8_t base[3], double grain, uint64_t seed) {
  for (int y = r.y; y < r.y + r.h; ++y) {
    for (int x = r.x; x < r.x + r.w; ++x) {
      const double n =
          grain * (0.6 * lattice_noise(seed, x, y) + 0.4 * lattice_noise(seed + 1, x / 6, y / 6));
      uint8_t* px = img.at(x, y);
      for (int c = 0; c < 3; ++c)
        px[c] = clamp_byte(base[c] + n);
    }
  }
}

void darken(ImageRgb& img, int x0, int y0, int x1, int y1, double factor, const AtlasRect& clip) {
  x0 = std::max(x0, clip.x);
  y0 = std::max(y0, clip.y);
  x1 = std::min(x1, clip.x + clip.w - 1);
  y1 = std::min(y1, clip.y + clip.h - 1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      uint8_t* px = img.at(x, y);
      for (int c = 0; c < 3; ++c)
        px[c] = clamp_byte(px[c] * factor);
    }
  }
}

}  // namespace

Vec2 TextureAtlas::wall_uv(int ring, int wall, double s, double z) const {
  const AtlasRect& r = walls[ring][wall];
  return pixel_uv(r.x + 1 + s / kTexel, r.y + 1 + (r.top_z - z) / kTexel);
}

Vec2 TextureAtlas::roof_uv(double x, double y) const {
  return pixel_uv(roof.x + 1 + (x - min_x) / kTexel, roof.y + 1 + (max_y - y) / kTexel);
}

TextureAtlas layout_atlas(const BuildingPlan& p) {
  TextureAtlas a;
  const double top = p.eave_z + p.ridge_rise;
  std::vector<AtlasRect*> order;
  a.walls.resize(p.rings.size());
  int widest = 0;
  double area = 0;
  for (size_t r = 0; r < p.rings.size(); ++r) {
    a.walls[r].resize(p.rings[r].size());
    for (size_t w = 0; w < p.rings[r].size(); ++w) {
      AtlasRect& rect = a.walls[r][w];
      rect.top_z = top;
      rect.w = static_cast<int>(std::ceil(p.rings[r][w].length / kTexel)) + 2;
      rect.h = static_cast<int>(std::ceil((top - p.base_z) / kTexel)) + 2;
      widest = std::max(widest, rect.w);
      area += static_cast<double>(rect.w) * rect.h;
    }
  }
  a.min_x = p.min_x;
  a.max_y = p.max_y;
  a.roof.w = static_cast<int>(std::ceil((p.max_x - p.min_x) / kTexel)) + 2;
  a.roof.h = static_cast<int>(std::ceil((p.max_y - p.min_y) / kTexel)) + 2;
  area += static_cast<double>(a.roof.w) * a.roof.h;
  widest = std::max(widest, a.roof.w);
  for (auto& ring : a.walls) {
    for (AtlasRect& rect : ring)
      order.push_back(&rect);
  }
  order.push_back(&a.roof);
  a.width = std::max(widest, static_cast<int>(std::ceil(std::sqrt(area) * 1.15)));
  a.width = (a.width + 15) / 16 * 16;
  a.height = (shelf_pack(order, a.width) + 15) / 16 * 16;
  return a;
}

ImageRgb paint_atlas(const TextureAtlas& a, const BuildingPlan& p,
                     const std::vector<PlannedComponent>& comps, uint64_t seed) {
  ImageRgb img(a.width, a.height);
  const uint64_t s = seed * 31 + static_cast<uint64_t>(p.index);
  for (size_t r = 0; r < a.walls.size(); ++r) {
    for (size_t w = 0; w < a.walls[r].size(); ++w) {
      const AtlasRect& rect = a.walls[r][w];
      fill(img, rect, p.colour, 10.0, s);
      // Floor lines: a darker band at each floor slab.
      for (int f = 1; f <= p.floors; ++f) {
        const int y =
            rect.y + 1 + static_cast<int>((rect.top_z - (p.ground_z + f * kFloorHeight)) / kTexel);
        darken(img, rect.x, y, rect.x + rect.w - 1, y, 0.85, rect);
      }
    }
  }
  for (const PlannedComponent& pc : comps) {
    if (!pc.valid) continue;
    const AtlasRect& rect = a.walls[pc.ring][pc.wall];
    const auto px = [&](double sv) {
      return rect.x + 1 + static_cast<int>(std::floor(sv / kTexel));
    };
    const auto py = [&](double zv) {
      return rect.y + 1 + static_cast<int>(std::floor((rect.top_z - zv) / kTexel));
    };
    const double hw = pc.exact.width / 2, hh = pc.exact.height / 2;
    // The opening is dark, exactly where the component goes.
    darken(img, px(pc.s - hw), py(pc.z + hh), px(pc.s + hw) - 1, py(pc.z - hh) - 1, 0.3, rect);
  }
  const uint8_t roof[3] = {118, 108, 100};
  fill(img, a.roof, roof, 14.0, s + 7);
  return img;
}

}  // namespace semanticmesh::synth::detail
