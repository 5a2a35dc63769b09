#include "tiles.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <unordered_map>

#include "building_mesh.hpp"
#include "random.hpp"

namespace semanticmesh::synth::detail {
namespace {

constexpr double kTreeReach = 8.0;  // how far a tree may stand from its building's box
constexpr double kTerrainStep = 2.5;

struct Corner {
  Vec3 p;
  Vec2 uv;
};

// Where the edge a-b crosses the line `axis` = c. The end points are ordered first so
// that both tiles sharing the border compute bit-identical points.
Corner cross(Corner a, Corner b, int axis, double c) {
  if (std::tie(b.p[0], b.p[1], b.p[2]) < std::tie(a.p[0], a.p[1], a.p[2])) std::swap(a, b);
  const double t = (c - a.p[axis]) / (b.p[axis] - a.p[axis]);
  Corner r;
  for (int k = 0; k < 3; ++k)
    r.p[k] = a.p[k] + (b.p[k] - a.p[k]) * t;
  r.p[axis] = c;
  for (int k = 0; k < 2; ++k)
    r.uv[k] = a.uv[k] + (b.uv[k] - a.uv[k]) * t;
  return r;
}

// Sutherland-Hodgman against one half-plane: keep `sign * (p[axis] - c) >= 0`.
void clip(std::vector<Corner>& poly, int axis, double c, double sign) {
  std::vector<Corner> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Corner& a = poly[i];
    const Corner& b = poly[(i + 1) % poly.size()];
    const bool ina = sign * (a.p[axis] - c) >= 0, inb = sign * (b.p[axis] - c) >= 0;
    if (ina) out.push_back(a);
    if (ina != inb) out.push_back(cross(a, b, axis, c));
  }
  poly = std::move(out);
}

struct Key {
  uint64_t x, y, z;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    return k.x * 0x9E3779B97F4A7C15ull ^ k.y * 0xC2B2AE3D27D4EB4Full ^ k.z;
  }
};

// Adds a soup's faces, cut to [x0, x1] x [y0, y1], into the tile; texture coordinates
// are mapped into the tile atlas by uv' = offset + uv * scale.
class TileBuilder {
 public:
  TileBuilder(double x0, double y0, double x1, double y1) : x0_(x0), y0_(y0), x1_(x1), y1_(y1) {
    mesh.materials.push_back({});
  }

  size_t add(const MeshSoup& src, Vec2 offset, Vec2 scale) {
    size_t added = 0;
    for (size_t f = 0; f < src.triangles.size(); ++f) {
      std::vector<Corner> poly(3);
      double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
      for (int k = 0; k < 3; ++k) {
        poly[k].p = src.positions[src.triangles[f][k]];
        const int32_t t = src.triangle_texcoords[f][k];
        const Vec2 uv = t == kNone ? Vec2{0.5, 0.5} : src.texcoords[t];
        poly[k].uv = {offset[0] + uv[0] * scale[0], offset[1] + uv[1] * scale[1]};
        for (int a = 0; a < 2; ++a) {
          lo[a] = std::min(lo[a], poly[k].p[a]);
          hi[a] = std::max(hi[a], poly[k].p[a]);
        }
      }
      if (hi[0] < x0_ || lo[0] >= x1_ || hi[1] < y0_ || lo[1] >= y1_) continue;
      if (lo[0] < x0_) clip(poly, 0, x0_, 1);
      if (hi[0] > x1_) clip(poly, 0, x1_, -1);
      if (lo[1] < y0_) clip(poly, 1, y0_, 1);
      if (hi[1] > y1_) clip(poly, 1, y1_, -1);
      if (poly.size() < 3) continue;
      std::vector<int32_t> ids;
      std::vector<int32_t> uvs;
      for (const Corner& c : poly) {
        ids.push_back(position(c.p));
        uvs.push_back(texcoord(c.uv));
      }
      for (size_t i = 1; i + 1 < poly.size(); ++i) {
        if (ids[0] == ids[i] || ids[i] == ids[i + 1] || ids[0] == ids[i + 1])
          continue;  // a sliver cut to nothing
        mesh.add_triangle({ids[0], ids[i], ids[i + 1]}, 0, kNone, {uvs[0], uvs[i], uvs[i + 1]});
        ++added;
      }
    }
    return added;
  }

  MeshSoup mesh;

 private:
  int32_t position(const Vec3& p) {
    const Key k{std::bit_cast<uint64_t>(p[0] + 0.0), std::bit_cast<uint64_t>(p[1] + 0.0),
                std::bit_cast<uint64_t>(p[2] + 0.0)};
    auto [it, fresh] = positions_.try_emplace(k, static_cast<int32_t>(mesh.positions.size()));
    if (fresh) mesh.positions.push_back(p);
    return it->second;
  }
  int32_t texcoord(const Vec2& uv) {
    const Key k{std::bit_cast<uint64_t>(uv[0] + 0.0), std::bit_cast<uint64_t>(uv[1] + 0.0), 0};
    auto [it, fresh] = texcoords_.try_emplace(k, static_cast<int32_t>(mesh.texcoords.size()));
    if (fresh) mesh.texcoords.push_back(uv);
    return it->second;
  }

  double x0_, y0_, x1_, y1_;
  std::unordered_map<Key, int32_t, KeyHash> positions_, texcoords_;
};

bool inside(const Ring& ring, double x, double y) {
  return ring_contains(ring, {x, y});
}

bool under_building(const std::vector<const BuildingPlan*>& near,
                    const std::vector<std::vector<Ring>>& rings, double x, double y) {
  for (size_t b = 0; b < near.size(); ++b) {
    const BuildingPlan& p = *near[b];
    if (x < p.min_x || x > p.max_x || y < p.min_y || y > p.max_y) continue;
    if (!inside(rings[b][0], x, y)) continue;
    bool in_courtyard = false;
    for (size_t h = 1; h < rings[b].size(); ++h)
      in_courtyard = in_courtyard || inside(rings[b][h], x, y);
    if (!in_courtyard) return true;
  }
  return false;
}

MeshSoup terrain(const TileIndex& t, double size, const std::vector<const BuildingPlan*>& near,
                 uint64_t seed) {
  const double x0 = t.ix * size, y0 = t.iy * size;
  const int n = std::max(2, static_cast<int>(std::ceil(size / kTerrainStep)));
  Rng rng = Rng::stream(seed, static_cast<uint64_t>(t.ix * 100003 + t.iy), 4);
  std::vector<std::vector<Ring>> rings;
  for (const BuildingPlan* p : near) {
    std::vector<Ring>& r = rings.emplace_back();
    for (const WallRing& wr : p->rings)
      r.push_back(footprint_ring(wr));
  }
  MeshSoup m;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      double x = i == n ? x0 + size : x0 + size * i / n, y = j == n ? y0 + size : y0 + size * j / n;
      double dz = 0;
      if (i > 0 && i < n && j > 0 && j < n) {  // the border stays shared with the neighbours
        x += rng.uniform(-0.3, 0.3) * size / n;
        y += rng.uniform(-0.3, 0.3) * size / n;
        dz = 0.03 * rng.normal();
      }
      m.positions.push_back({x, y, terrain_height(x, y) + dz});
      m.texcoords.push_back({(x - x0) / size, (y - y0) / size});
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      for (const Tri& tri : {Tri{a, b, d}, Tri{a, d, c}}) {
        const Vec3 &p = m.positions[tri[0]], &q = m.positions[tri[1]], &r = m.positions[tri[2]];
        if (under_building(near, rings, (p[0] + q[0] + r[0]) / 3, (p[1] + q[1] + r[1]) / 3))
          continue;
        m.add_triangle(tri, 0, kNone, tri);
      }
    }
  }
  return m;
}

void paint_terrain(ImageRgb& img, int y_offset, int size, uint64_t seed) {
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double n = 14 * lattice_noise(seed, x, y) + 10 * lattice_noise(seed + 3, x / 8, y / 8);
      uint8_t* px = img.at(x, y_offset + y);
      px[0] = static_cast<uint8_t>(std::clamp(112 + n, 0.0, 255.0));
      px[1] = static_cast<uint8_t>(std::clamp(128 + n, 0.0, 255.0));
      px[2] = static_cast<uint8_t>(std::clamp(84 + n, 0.0, 255.0));
    }
  }
}

}  // namespace

std::string TileIndex::name() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "Tile_%+04d_%+04d", ix, iy);
  return buf;
}

std::vector<TileIndex> tiles_of(const Extent& e, double size) {
  std::vector<TileIndex> out;
  const int x0 = static_cast<int>(std::floor(e.min_x / size)),
            x1 = static_cast<int>(std::ceil(e.max_x / size));
  const int y0 = static_cast<int>(std::floor(e.min_y / size)),
            y1 = static_cast<int>(std::ceil(e.max_y / size));
  for (int iy = y0; iy < y1; ++iy) {
    for (int ix = x0; ix < x1; ++ix)
      out.push_back({ix, iy});
  }
  return out;
}

std::vector<int> buildings_near(const std::vector<BuildingPlan>& plans, const TileIndex& t,
                                double size) {
  std::vector<int> out;
  const double x0 = t.ix * size, y0 = t.iy * size, x1 = x0 + size, y1 = y0 + size;
  for (const BuildingPlan& p : plans) {
    if (p.max_x + kTreeReach < x0 || p.min_x - kTreeReach > x1 || p.max_y + kTreeReach < y0 ||
        p.min_y - kTreeReach > y1)
      continue;
    out.push_back(p.index);
  }
  return out;
}

MeshSoup tree_for(const BuildingPlan& p, uint64_t seed) {
  Rng rng = Rng::stream(seed, static_cast<uint64_t>(p.index), 5);
  MeshSoup m;
  if (!rng.chance(0.3)) return m;
  const WallCurve& wall = p.rings[0][0];
  const double crown = rng.uniform(2.5, 4.0);
  const double s = wall.length * rng.uniform(0.1, 0.25);
  const Point2 at = wall.point(s), out = wall.outward(s);
  // The crown reaches 0.3 m into the façade: a tree touching the wall.
  const Point2 c{at[0] + out[0] * (crown - 0.3), at[1] + out[1] * (crown - 0.3)};
  const double ground = terrain_height(c[0], c[1]);
  const double trunk_top = ground + rng.uniform(2.5, 4.0);
  // Trunk: a hexagonal prism.
  for (int k = 0; k < 6; ++k) {
    const double a = k * 1.0471975511965976;
    m.positions.push_back({c[0] + 0.25 * std::cos(a), c[1] + 0.25 * std::sin(a), ground - 0.2});
    m.positions.push_back({c[0] + 0.25 * std::cos(a), c[1] + 0.25 * std::sin(a), trunk_top});
  }
  for (int k = 0; k < 6; ++k) {
    const int32_t a = 2 * k, b = 2 * ((k + 1) % 6);
    m.add_triangle({a, b, b + 1});
    m.add_triangle({a, b + 1, a + 1});
  }
  // Crown: a noisy UV sphere.
  const int rings = 6, segs = 10;
  const auto base = static_cast<int32_t>(m.positions.size());
  const double cz = trunk_top + crown * 0.8;
  m.positions.push_back({c[0], c[1], cz - crown});
  for (int i = 1; i < rings; ++i) {
    const double phi = std::numbers::pi * i / rings;
    for (int j = 0; j < segs; ++j) {
      const double th = 6.283185307179586 * j / segs;
      const double r = crown * (1 + 0.12 * rng.normal());
      m.positions.push_back({c[0] + r * std::sin(phi) * std::cos(th),
                             c[1] + r * std::sin(phi) * std::sin(th), cz - r * std::cos(phi)});
    }
  }
  m.positions.push_back({c[0], c[1], cz + crown});
  const int32_t bottom = base, top = static_cast<int32_t>(m.positions.size() - 1);
  auto ring_at = [&](int i, int j) { return base + 1 + (i - 1) * segs + (j % segs); };
  for (int j = 0; j < segs; ++j)
    m.add_triangle({bottom, ring_at(1, j + 1), ring_at(1, j)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segs; ++j) {
      m.add_triangle({ring_at(i, j), ring_at(i, j + 1), ring_at(i + 1, j + 1)});
      m.add_triangle({ring_at(i, j), ring_at(i + 1, j + 1), ring_at(i + 1, j)});
    }
  }
  for (int j = 0; j < segs; ++j)
    m.add_triangle({ring_at(rings - 1, j), ring_at(rings - 1, j + 1), top});
  return m;
}

TileContent make_tile(const TileIndex& t, double size, const std::vector<BuildingPlan>& plans,
                      uint64_t seed) {
  TileContent out;
  const double x0 = t.ix * size, y0 = t.iy * size;
  TileBuilder builder(x0, y0, x0 + size, y0 + size);
  std::vector<const BuildingPlan*> near;
  for (int b : buildings_near(plans, t, size))
    near.push_back(&plans[b]);

  // The atlas: terrain square on top, a green strip for trees, then each building's atlas.
  const int terrain_px = 256;
  struct Part {
    PhotoBuilding photo;
    int y;
  };
  std::vector<Part> parts;
  int width = terrain_px, height = terrain_px + 8;
  for (const BuildingPlan* p : near) {
    PhotoBuilding photo = make_photogrammetric(*p, plan_components(*p, seed, 0.0), seed);
    width = std::max(width, photo.texture.width);
    parts.push_back({std::move(photo), height});
    height += parts.back().photo.texture.height;
  }
  out.texture = ImageRgb(width, height);
  paint_terrain(out.texture, 0, terrain_px, seed + static_cast<uint64_t>(t.ix * 7 + t.iy * 13));
  for (int y = terrain_px; y < terrain_px + 8; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* px = out.texture.at(x, y);
      px[0] = 60, px[1] = 105, px[2] = 45;
    }
  }
  const double W = width, H = height;
  auto place = [&](int px_w, int px_h, int y) {  // offset and scale of a sub-image's uv
    return std::pair<Vec2, Vec2>{{0.0, 1.0 - (y + px_h) / H}, {px_w / W, px_h / H}};
  };
  const auto [toff, tscale] = place(terrain_px, terrain_px, 0);
  builder.add(terrain(t, size, near, seed), toff, tscale);
  const Vec2 green{4.0 / W, 1.0 - (terrain_px + 4.0) / H};
  for (const BuildingPlan* p : near)
    builder.add(tree_for(*p, seed), green, {0.0, 0.0});
  for (size_t i = 0; i < parts.size(); ++i) {
    const ImageRgb& img = parts[i].photo.texture;
    for (int y = 0; y < img.height; ++y) {
      std::copy(img.at(0, y), img.at(0, y) + 3 * img.width, out.texture.at(0, parts[i].y + y));
    }
    const auto [off, scale] = place(img.width, img.height, parts[i].y);
    if (builder.add(parts[i].photo.mesh, off, scale) > 0) out.buildings.push_back(near[i]->index);
  }
  out.mesh = std::move(builder.mesh);
  out.mesh.materials[0].name = t.name();
  out.mesh.materials[0].diffuse = std::array<double, 3>{1, 1, 1};
  out.mesh.materials[0].texture = t.name() + ".jpg";
  return out;
}

}  // namespace semanticmesh::synth::detail
