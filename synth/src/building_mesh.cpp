#include "building_mesh.hpp"

#include <algorithm>
#include <cmath>

#include "photogrammetric_wall.hpp"
#include "random.hpp"
#include "semanticmesh/core/footprint.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/mesh/repair.hpp"
#include "texture_atlas.hpp"
#include "triangulate_domain.hpp"

namespace semanticmesh::synth::detail {
namespace {

// Breaks from lo to hi (both included) with random spacings in [min_step, max_step].
std::vector<double> random_breaks(double lo, double hi, double min_step, double max_step,
                                  Rng& rng) {
  std::vector<double> b{lo};
  double at = lo;
  while (true) {
    at += rng.uniform(min_step, max_step);
    if (at > hi - 0.5 * min_step) break;
    b.push_back(at);
  }
  b.push_back(hi);
  return b;
}

std::vector<double> even_breaks(double lo, double hi, double max_step) {
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / max_step - 1e-9)));
  std::vector<double> b;
  for (int i = 0; i < n; ++i)
    b.push_back(lo + (hi - lo) * i / n);
  b.push_back(hi);
  return b;
}

struct Spacing {
  double s_min, s_max, z_min, z_max, noise;
};

Spacing spacing_for(FacadeKind kind, const WallCurve& wall) {
  switch (kind) {
    case FacadeKind::Planar:
      return {1.5, 8.0, 2.0, 8.0, 0.015};  // few large triangles
    case FacadeKind::Curved:
      return wall.kind == WallCurve::Kind::Arc ? Spacing{0.5, 1.4, 1.0, 2.5, 0.01}
                                               : Spacing{1.5, 4.0, 1.0, 2.5, 0.01};
    case FacadeKind::Noisy:
      return {0.5, 1.5, 0.5, 1.5, 0.04};
    case FacadeKind::Photogrammetric:  // the wall sides; the rest follows photogrammetric_wall
      return {1.5, 3.0, 1.0, 2.5, 0.01};
  }
  return {1, 2, 1, 2, 0};
}

struct Bump {
  double s, z, sigma, amplitude;
};

// 0.3 inside an opening's box, rising to 1 at 1 m from it.
double opening_weight(const std::vector<std::array<double, 4>>& boxes, double s, double z) {
  double nearest = 1.0;
  for (const auto& b : boxes) {
    const double ds = std::max({b[0] - s, 0.0, s - b[1]}), dz = std::max({b[2] - z, 0.0, z - b[3]});
    nearest = std::min(nearest, std::hypot(ds, dz));
  }
  return 0.3 + 0.7 * nearest;
}

// Strip triangulation between two polylines that both run from t = 0 to t = 1 ("zipper"),
// `bottom` and `top` given as parameters t with their vertex ids; faces face the side
// the (bottom[i], bottom[i+1], top[j]) order gives.
void zipper(MeshSoup& m, const std::vector<double>& tb, const std::vector<int32_t>& vb,
            const std::vector<double>& tt, const std::vector<int32_t>& vt,
            const std::vector<int32_t>& uvb, const std::vector<int32_t>& uvt, int32_t material,
            int32_t group) {
  size_t i = 0, j = 0;
  while (i + 1 < vb.size() || j + 1 < vt.size()) {
    const bool advance_bottom = j + 1 >= vt.size() || (i + 1 < vb.size() && tb[i + 1] <= tt[j + 1]);
    if (advance_bottom) {
      m.add_triangle({vb[i], vb[i + 1], vt[j]}, material, group, {uvb[i], uvb[i + 1], uvt[j]});
      ++i;
    } else {
      m.add_triangle({vb[i], vt[j + 1], vt[j]}, material, group, {uvb[i], uvt[j + 1], uvt[j]});
      ++j;
    }
  }
}

int32_t add_vertex(MeshSoup& m, const Vec3& p, const Vec2& uv) {
  m.positions.push_back(p);
  m.texcoords.push_back(uv);
  return static_cast<int32_t>(m.positions.size() - 1);
}

// Gable roofs (rectangles only): which walls carry the eaves and which the gable ends.
struct Gable {
  int eave0, eave1, end0, end1;  // end0 is where the ridge starts (t = 0 along eave0)
};
Gable gable_walls(const BuildingPlan& p) {
  // Walls 0 (south, west->east) and 2 (north) run along x.
  return p.gable_along_x ? Gable{0, 2, 3, 1} : Gable{1, 3, 0, 2};
}

Vec3 apex_of(const BuildingPlan& p, const WallCurve& end_wall) {
  const Point2 m = end_wall.point(end_wall.length / 2);
  return {m[0], m[1], p.eave_z + p.ridge_rise};
}

// Per ring, per wall: one row of values (the walls' top rows, in s order).
template <typename T>
using WallRows = std::vector<std::vector<std::vector<T>>>;

// A roof vertex's texture coordinate, from its plan position; kNone without an atlas.
int32_t add_roof_uv(MeshSoup& m, const TextureAtlas* atlas, const Vec3& q) {
  if (!atlas) return kNone;
  m.texcoords.push_back(atlas->roof_uv(q[0], q[1]));
  return static_cast<int32_t>(m.texcoords.size() - 1);
}

// A gable roof's ridge: its points at the fractions t of the eave's top row (s values
// `eave_s`), from apex a0 (t = 0) to apex a1, with their vertex and texture ids.
struct Ridge {
  std::vector<double> t;
  std::vector<int32_t> ids, uvs;
};
Ridge add_ridge(MeshSoup& m, const WallCurve& eave, const std::vector<double>& eave_s,
                const Vec3& a0, const Vec3& a1, const TextureAtlas* atlas) {
  Ridge ridge;
  for (double s : eave_s) {
    const double t = s / eave.length;
    ridge.t.push_back(t);
    const Vec3 q = t <= 0   ? a0
                   : t >= 1 ? a1
                            : Vec3{a0[0] + (a1[0] - a0[0]) * t, a0[1] + (a1[1] - a0[1]) * t, a0[2]};
    m.positions.push_back(q);
    ridge.ids.push_back(static_cast<int32_t>(m.positions.size() - 1));
    ridge.uvs.push_back(add_roof_uv(m, atlas, q));
  }
  return ridge;
}

// The two slopes of a gable roof: each eave's top row zipped to the ridge.
void add_slopes(MeshSoup& m, const BuildingPlan& p, const Gable& g, const Ridge& ridge,
                const WallRows<int32_t>& top_ids, const WallRows<double>& top_s,
                const TextureAtlas* atlas, int32_t material, int32_t roof_group) {
  const auto& walls = p.rings[0];
  for (int e : {g.eave0, g.eave1}) {
    std::vector<double> tb;
    std::vector<int32_t> uvb;
    for (double s : top_s[0][e])
      tb.push_back(e == g.eave0 ? s / walls[e].length : 1 - s / walls[e].length);
    for (int32_t v : top_ids[0][e])
      uvb.push_back(add_roof_uv(m, atlas, m.positions[v]));
    if (e == g.eave0) {
      zipper(m, tb, top_ids[0][e], ridge.t, ridge.ids, uvb, ridge.uvs, material, roof_group);
    } else {  // the far slope runs the other way along the ridge
      std::vector<double> trr(ridge.t.rbegin(), ridge.t.rend());
      for (double& t : trr)
        t = 1 - t;
      std::vector<double> tbb = tb;
      for (double& t : tbb)
        t = 1 - t;
      zipper(m, tbb, top_ids[0][e], trr, std::vector<int32_t>(ridge.ids.rbegin(), ridge.ids.rend()),
             uvb, std::vector<int32_t>(ridge.uvs.rbegin(), ridge.uvs.rend()), material, roof_group);
    }
  }
}

// The gable ends: fans from the apex (a0 over end0, a1 over end1), textured like their wall.
void add_gable_ends(MeshSoup& m, const BuildingPlan& p, const Gable& g, const Vec3& a0,
                    const Vec3& a1, const WallRows<int32_t>& top_ids, const WallRows<double>& top_s,
                    const TextureAtlas* atlas, int32_t material, int32_t wall_group) {
  const auto& walls = p.rings[0];
  for (int e : {g.end0, g.end1}) {
    const Vec3 apex = e == g.end0 ? a0 : a1;
    m.positions.push_back(apex);
    const auto apex_id = static_cast<int32_t>(m.positions.size() - 1);
    int32_t apex_uv = kNone;
    std::vector<int32_t> uvs;
    if (atlas) {
      m.texcoords.push_back(atlas->wall_uv(0, e, walls[e].length / 2, apex[2]));
      apex_uv = static_cast<int32_t>(m.texcoords.size() - 1);
      for (double s : top_s[0][e]) {
        m.texcoords.push_back(atlas->wall_uv(0, e, s, p.eave_z));
        uvs.push_back(static_cast<int32_t>(m.texcoords.size() - 1));
      }
    } else {
      uvs.assign(top_s[0][e].size(), kNone);
    }
    const auto& ids = top_ids[0][e];
    for (size_t i = 0; i + 1 < ids.size(); ++i) {
      m.add_triangle({ids[i], ids[i + 1], apex_id}, material, wall_group,
                     {uvs[i], uvs[i + 1], apex_uv});
    }
  }
}

// A flat roof's boundary: the walls' top rows as rings, and their vertex ids in ring order
// appended to `ids`.
std::vector<Ring> roof_rings(const MeshSoup& m, const BuildingPlan& p,
                             const WallRows<int32_t>& top_ids, std::vector<int32_t>& ids) {
  std::vector<Ring> rings;
  for (size_t r = 0; r < p.rings.size(); ++r) {
    Ring ring;
    for (size_t w = 0; w < p.rings[r].size(); ++w) {
      const auto& row = top_ids[r][w];
      for (size_t i = 0; i + 1 < row.size(); ++i) {  // the last is the next wall's first
        ring.push_back({m.positions[row[i]][0], m.positions[row[i]][1]});
        ids.push_back(row[i]);
      }
    }
    rings.push_back(std::move(ring));
  }
  return rings;
}

// Whether q is inside the outer ring (rings[0]), outside the courtyards and at least
// `clearance` from every wall.
bool clear_of_walls(const std::vector<Ring>& rings, const Point2& q, double clearance) {
  for (size_t r = 0; r < rings.size(); ++r) {
    const Ring& ring = rings[r];
    for (size_t i = 0, k = ring.size() - 1; i < ring.size(); k = i++) {
      if (segment_distance(q, ring[i], ring[k]) < clearance) return false;
    }
    if (ring_contains(ring, q) != (r == 0)) return false;
  }
  return true;
}

// A sparse jittered grid inside the roof, clear of its walls; denser on a noisy
// building, whose roof is then as noisy.
std::vector<Point2> roof_grid(const BuildingPlan& p, const std::vector<Ring>& rings, Rng& rng,
                              double noise) {
  std::vector<Point2> inner;
  const double step = noise > 0.02 ? 2.5 : 6.0;
  for (double y = p.min_y + step / 2; y < p.max_y; y += step) {
    for (double x = p.min_x + step / 2; x < p.max_x; x += step) {
      const Point2 q{x + rng.uniform(-0.3, 0.3) * step, y + rng.uniform(-0.3, 0.3) * step};
      if (clear_of_walls(rings, q, 0.4 * step)) inner.push_back(q);
    }
  }
  return inner;
}

// Flat roof: the walls' top rows as rings and, with `rng`, a grid inside at the eaves'
// height plus `noise`, triangulated.
void add_flat_roof(MeshSoup& m, const BuildingPlan& p, const WallRows<int32_t>& top_ids,
                   const TextureAtlas* atlas, int32_t material, int32_t roof_group, Rng* rng,
                   double noise) {
  std::vector<int32_t> ids;
  const std::vector<Ring> rings = roof_rings(m, p, top_ids, ids);
  const std::vector<Point2> inner = rng ? roof_grid(p, rings, *rng, noise) : std::vector<Point2>{};
  const std::vector<std::array<int32_t, 3>> tris = triangulate_domain(rings, inner);
  for (const Point2& q : inner) {
    const double z = p.eave_z + (rng ? noise * rng->normal() : 0.0);
    m.positions.push_back({q[0], q[1], z});
    ids.push_back(static_cast<int32_t>(m.positions.size() - 1));
  }
  std::vector<int32_t> uv_of(ids.size(), kNone);
  for (size_t i = 0; i < ids.size(); ++i)
    uv_of[i] = add_roof_uv(m, atlas, m.positions[ids[i]]);
  for (const auto& t : tris) {
    m.add_triangle({ids[t[0]], ids[t[1]], ids[t[2]]}, material, roof_group,
                   {uv_of[t[0]], uv_of[t[1]], uv_of[t[2]]});
  }
}

// Roof and gable ends of a building whose walls are already in `m`: `top_ids[r][w]` are
// the vertex ids of each wall's top row (in s order), `top_s` their s values.
void add_roof(MeshSoup& m, const BuildingPlan& p, const WallRows<int32_t>& top_ids,
              const WallRows<double>& top_s, const TextureAtlas* atlas, int32_t material,
              int32_t roof_group, int32_t wall_group, Rng* rng, double noise) {
  if (p.roof != Roof::Gable) {
    add_flat_roof(m, p, top_ids, atlas, material, roof_group, rng, noise);
    return;
  }
  const Gable g = gable_walls(p);
  const auto& walls = p.rings[0];
  const Vec3 a0 = apex_of(p, walls[g.end0]), a1 = apex_of(p, walls[g.end1]);
  const Ridge ridge = add_ridge(m, walls[g.eave0], top_s[0][g.eave0], a0, a1, atlas);
  add_slopes(m, p, g, ridge, top_ids, top_s, atlas, material, roof_group);
  add_gable_ends(m, p, g, a0, a1, top_ids, top_s, atlas, material, wall_group);
}

void weld(MeshSoup& m) {
  RepairOptions weld_only;
  weld_only.remove_degenerate_faces = false;
  weld_only.remove_duplicate_faces = false;
  weld_only.make_manifold = false;
  repair_soup(m, weld_only);
}

}  // namespace

Vec3 facade_point(const WallCurve& wall, double s, double z, double out) {
  const Point2 q = wall.point(s);
  if (out == 0.0) return {q[0], q[1], z};
  const Point2 n = wall.outward(s);
  return {q[0] + out * n[0], q[1] + out * n[1], z};
}

PhotoBuilding make_photogrammetric(const BuildingPlan& p,
                                   const std::vector<PlannedComponent>& comps, uint64_t seed) {
  Rng rng = Rng::stream(seed, static_cast<uint64_t>(p.index), 3);
  PhotoBuilding out;
  MeshSoup& m = out.mesh;
  const TextureAtlas atlas = layout_atlas(p);
  out.texture = paint_atlas(atlas, p, comps, seed);
  Material mat;
  mat.name = p.id;
  mat.diffuse = std::array<double, 3>{1, 1, 1};
  mat.texture = p.id + ".jpg";
  m.materials.push_back(mat);

  const Spacing zs = spacing_for(p.facade, p.rings[0][0]);
  const std::vector<double> z_breaks = random_breaks(p.base_z, p.eave_z, zs.z_min, zs.z_max, rng);
  WallRows<int32_t> top_ids(p.rings.size());
  WallRows<double> top_s(p.rings.size());
  for (size_t r = 0; r < p.rings.size(); ++r) {
    top_ids[r].resize(p.rings[r].size());
    top_s[r].resize(p.rings[r].size());
    for (size_t w = 0; w < p.rings[r].size(); ++w) {
      if (p.facade == FacadeKind::Photogrammetric) {
        WallRow row = add_photogrammetric_wall(m, p, static_cast<int>(r), static_cast<int>(w),
                                               z_breaks, comps, atlas, rng);
        top_ids[r][w] = std::move(row.ids);
        top_s[r][w] = std::move(row.s);
        continue;
      }
      const WallCurve& wall = p.rings[r][w];
      const Spacing sp = spacing_for(p.facade, wall);
      const std::vector<double> s_breaks = random_breaks(0, wall.length, sp.s_min, sp.s_max, rng);
      std::vector<Bump> bumps;
      if (p.facade == FacadeKind::Noisy) {
        const int n = std::clamp(static_cast<int>(wall.length * (p.eave_z - p.base_z) / 60), 1, 12);
        for (int k = 0; k < n; ++k) {
          bumps.push_back({rng.uniform(0, wall.length), rng.uniform(p.base_z, p.eave_z),
                           rng.uniform(0.7, 2.0),
                           (rng.chance(0.5) ? 1 : -1) * rng.uniform(0.1, 0.5)});
        }
      }
      std::vector<std::array<double, 4>>
          openings;  // valid component boxes on this wall (s0, s1, z0, z1)
      for (const PlannedComponent& pc : comps) {
        if (!pc.valid || pc.ring != static_cast<int>(r) || pc.wall != static_cast<int>(w)) continue;
        openings.push_back({pc.s - pc.exact.width / 2, pc.s + pc.exact.width / 2,
                            pc.z - pc.exact.height / 2, pc.z + pc.exact.height / 2});
      }
      const size_t ns = s_breaks.size(), nz = z_breaks.size();
      const auto first = static_cast<int32_t>(m.positions.size());
      for (size_t j = 0; j < nz; ++j) {
        for (size_t i = 0; i < ns; ++i) {
          double s = s_breaks[i], z = z_breaks[j];
          const bool border = i == 0 || i + 1 == ns || j == 0 || j + 1 == nz;
          if (!border) {  // jitter inside: non-uniform, non-grid-like density
            s += rng.uniform(-0.25, 0.25) *
                 std::min(s_breaks[i] - s_breaks[i - 1], s_breaks[i + 1] - s_breaks[i]);
            z += rng.uniform(-0.25, 0.25) *
                 std::min(z_breaks[j] - z_breaks[j - 1], z_breaks[j + 1] - z_breaks[j]);
          }
          double d = 0;
          if (!border) {
            const double taper =
                std::clamp(std::min({s, wall.length - s, z - p.base_z, p.eave_z - z}), 0.0, 1.0);
            d = sp.noise * rng.normal();
            double bulge = 0;
            for (const Bump& b : bumps) {
              const double r2 = (s - b.s) * (s - b.s) + (z - b.z) * (z - b.z);
              bulge += b.amplitude * std::exp(-r2 / (2 * b.sigma * b.sigma));
            }
            // Under an opening a bulge is flattened to 30 %: a fusion that keeps the
            // surface cannot be nearer the truth than the surface itself is.
            d += bulge * opening_weight(openings, s, z);
            d *= taper;
          }
          add_vertex(m, facade_point(wall, s, z, d),
                     atlas.wall_uv(static_cast<int>(r), static_cast<int>(w), s, z));
        }
      }
      for (size_t j = 0; j + 1 < nz; ++j) {
        for (size_t i = 0; i + 1 < ns; ++i) {
          const int32_t a = first + static_cast<int32_t>(j * ns + i), b = a + 1;
          const int32_t c = a + static_cast<int32_t>(ns), d = c + 1;
          if (rng.chance(0.5)) {
            m.add_triangle({a, b, d}, 0, kNone, {a, b, d});
            m.add_triangle({a, d, c}, 0, kNone, {a, d, c});
          } else {
            m.add_triangle({a, b, c}, 0, kNone, {a, b, c});
            m.add_triangle({b, d, c}, 0, kNone, {b, d, c});
          }
        }
      }
      for (size_t i = 0; i < ns; ++i)
        top_ids[r][w].push_back(first + static_cast<int32_t>((nz - 1) * ns + i));
      top_s[r][w] = s_breaks;
    }
  }
  add_roof(m, p, top_ids, top_s, &atlas, 0, kNone, kNone, &rng, zs.noise);
  weld(m);
  return out;
}

MeshSoup make_reference(const BuildingPlan& p, const std::vector<PlannedComponent>& comps,
                        const std::vector<Component>& library) {
  MeshSoup m;
  const int32_t wall_group = m.group_index(group_name(SemanticClass::WallSurface));
  const int32_t roof_group = m.group_index(group_name(SemanticClass::RoofSurface));
  std::vector<double> z_breaks = even_breaks(p.base_z, p.eave_z, 1.0);
  WallRows<int32_t> top_ids(p.rings.size());
  WallRows<double> top_s(p.rings.size());
  auto find_component = [&](const std::string& name) -> const Component* {
    for (const Component& c : library) {
      if (c.spec.name == name) return &c;
    }
    return nullptr;
  };

  for (size_t r = 0; r < p.rings.size(); ++r) {
    top_ids[r].resize(p.rings[r].size());
    top_s[r].resize(p.rings[r].size());
    for (size_t w = 0; w < p.rings[r].size(); ++w) {
      const WallCurve& wall = p.rings[r][w];
      const bool arc = wall.kind == WallCurve::Kind::Arc;
      const std::vector<double> s_breaks = even_breaks(0, wall.length, arc ? 0.25 : 2.0);
      // The wall's outline in (s, z), counter-clockwise: bottom, right side, top, left side.
      const Ring outline =
          wall_outline(s_breaks, s_breaks, z_breaks, wall.length, p.base_z, p.eave_z);
      std::vector<Ring> rings{outline};

      // Holes: the rims of the valid components on this wall, and the components themselves.
      std::vector<std::array<double, 4>> hole_boxes;
      for (const PlannedComponent& pc : comps) {
        if (!pc.valid || pc.ring != static_cast<int>(r) || pc.wall != static_cast<int>(w)) continue;
        const Component* c = find_component(pc.exact.component);
        if (!c) continue;
        const double kx = pc.exact.width / c->spec.width, ky = pc.exact.height / c->spec.height;
        const std::vector<std::vector<int32_t>> loops = border_loops(c->mesh);
        if (loops.size() != 1) continue;
        Ring hole;
        for (int32_t v : loops[0]) {
          const Vec3& q = c->mesh.positions[v];
          hole.push_back({pc.s + q[0] * kx, pc.z + q[1] * ky});
        }
        rings.push_back(hole);
        hole_boxes.push_back({pc.s - pc.exact.width / 2, pc.s + pc.exact.width / 2,
                              pc.z - pc.exact.height / 2, pc.z + pc.exact.height / 2});
        const int32_t g = m.group_index(group_name(pc.semantic, pc.instance));
        const auto base = static_cast<int32_t>(m.positions.size());
        for (const Vec3& q : c->mesh.positions) {
          m.positions.push_back(facade_point(wall, pc.s + q[0] * kx, pc.z + q[1] * ky, q[2]));
        }
        for (const Tri& t : c->mesh.triangles)
          m.add_triangle({base + t[0], base + t[1], base + t[2]}, kNone, g);
      }
      // Arcs need interior vertices so that no triangle chords far across the curve.
      std::vector<Point2> inner;
      if (arc) {
        for (size_t i = 1; i + 1 < s_breaks.size(); ++i) {
          for (size_t j = 1; j + 1 < z_breaks.size(); ++j) {
            const double s = s_breaks[i], z = z_breaks[j];
            bool clear = true;
            for (const auto& b : hole_boxes) {
              if (s > b[0] - 0.1 && s < b[1] + 0.1 && z > b[2] - 0.1 && z < b[3] + 0.1)
                clear = false;
            }
            if (clear) inner.push_back({s, z});
          }
        }
      }
      const auto tris = triangulate_domain(rings, inner);
      std::vector<int32_t> ids;
      for (const Ring& ring : rings) {
        for (const Point2& q : ring) {
          m.positions.push_back(facade_point(wall, q[0], q[1]));
          ids.push_back(static_cast<int32_t>(m.positions.size() - 1));
        }
      }
      for (const Point2& q : inner) {
        m.positions.push_back(facade_point(wall, q[0], q[1]));
        ids.push_back(static_cast<int32_t>(m.positions.size() - 1));
      }
      for (const auto& t : tris)
        m.add_triangle({ids[t[0]], ids[t[1]], ids[t[2]]}, kNone, wall_group);
      // The top row, in s order: the outline's top edge runs backwards from s = L.
      const size_t top_first = (s_breaks.size() - 1) + (z_breaks.size() - 1);
      std::vector<int32_t> top;
      for (size_t i = 0; i < s_breaks.size(); ++i) {
        // s_breaks[i] at the top: outline index top_first + (n - 1 - i), where the left
        // side's first point (s = 0, z = eave) is index top_first + n - 1.
        const size_t n = s_breaks.size();
        top.push_back(ids[top_first + (n - 1 - i)]);
      }
      top_ids[r][w] = top;
      top_s[r][w] = s_breaks;
    }
  }
  add_roof(m, p, top_ids, top_s, nullptr, kNone, roof_group, wall_group, nullptr, 0.0);
  weld(m);
  return m;
}

}  // namespace semanticmesh::synth::detail
