#include "photogrammetric_wall.hpp"

#include <algorithm>
#include <cmath>

#include "building_mesh.hpp"
#include "photogrammetric_sizing.hpp"
#include "triangulate_domain.hpp"

namespace semanticmesh::synth::detail {
namespace {

constexpr double kWallNoise = 0.01;    // RMS along the normal: faces of 3 cm turn ~30 degrees
constexpr double kGlassNoise = 0.015;  // the recess bottom: glass matches worse

struct Bump {
  double s, z, sigma, amplitude;
};

// A hole in a recess bottom: an ellipse with a wavy outline.
struct Hole {
  double s, z, rs, rz, phase1, phase2;
  bool contains(double ps, double pz) const {
    const double u = (ps - s) / rs, v = (pz - z) / rz;
    const double a = std::atan2(v, u);
    return u * u + v * v < 1 + 0.25 * std::sin(3 * a + phase1) + 0.15 * std::sin(5 * a + phase2);
  }
};

std::vector<WallOpening> openings_on(const std::vector<PlannedComponent>& comps, int r, int w,
                                     Rng& rng, std::vector<Hole>& holes) {
  std::vector<WallOpening> out;
  for (const PlannedComponent& pc : comps) {
    if (!pc.valid || pc.ring != r || pc.wall != w) continue;
    WallOpening o;
    o.s0 = pc.s - pc.exact.width / 2;
    o.s1 = pc.s + pc.exact.width / 2;
    o.z0 = pc.z - pc.exact.height / 2;
    o.z1 = pc.z + pc.exact.height / 2;
    o.recessed = pc.semantic == SemanticClass::Window || pc.semantic == SemanticClass::Door;
    o.depth = rng.uniform(0.1, 0.4);
    o.reveal = rng.uniform(0.08, 0.2);
    o.blur = rng.uniform(0.03, 0.08);
    o.edge = rng.uniform(0.028, 0.042);  // Delaunay edges of such a lattice: 3-5 cm
    o.margin = rng.uniform(0.25, 0.4);
    o.glass_edge = rng.uniform(0.06, 0.12);
    if (pc.semantic == SemanticClass::Window && rng.chance(0.4)) {
      // Inside the flat bottom, whatever its wavy outline does.
      const double half_s = (o.s1 - o.s0) / 2 - o.reveal, half_z = (o.z1 - o.z0) / 2 - o.reveal;
      Hole h;
      h.rs = half_s * rng.uniform(0.2, 0.5);
      h.rz = half_z * rng.uniform(0.2, 0.5);
      h.s = pc.s + (half_s - 1.2 * h.rs) * rng.uniform(-1, 1);
      h.z = pc.z + (half_z - 1.2 * h.rz) * rng.uniform(-1, 1);
      h.phase1 = rng.uniform(0, 6.283185307179586);
      h.phase2 = rng.uniform(0, 6.283185307179586);
      holes.push_back(h);
    }
    out.push_back(o);
  }
  return out;
}

double signed_distance(const WallOpening& o, double s, double z) {
  const double ds = std::max(o.s0 - s, s - o.s1), dz = std::max(o.z0 - z, z - o.z1);
  if (ds > 0 || dz > 0) return std::hypot(std::max(ds, 0.0), std::max(dz, 0.0));
  return std::max(ds, dz);
}

// How far into its recess (s, z) is: 0 on the wall, 1 on the bottom, a smooth step
// across the reveal (sloped and blurred, never a vertical face); and the recess's depth.
std::pair<double, double> recess_at(const std::vector<WallOpening>& openings, double s, double z) {
  for (const WallOpening& o : openings) {
    if (!o.recessed) continue;
    const double d = signed_distance(o, s, z);
    if (d >= o.blur) continue;
    const double t = std::clamp((o.blur - d) / (o.blur + o.reveal), 0.0, 1.0);
    return {t * t * (3 - 2 * t), o.depth};
  }
  return {0.0, 0.0};
}

// 0.3 inside a box, rising to 1 at 1 m from it: bulges are flattened under the components
// as on noisy façades (no fusion that keeps the surface can come nearer the truth).
double bulge_weight(const std::vector<WallOpening>& openings, double s, double z) {
  double nearest = 1.0;
  for (const WallOpening& o : openings)
    nearest = std::min(nearest, std::max(0.0, signed_distance(o, s, z)));
  return 0.3 + 0.7 * nearest;
}

struct Surface {
  const std::vector<WallOpening>& openings;
  const std::vector<Bump>& bumps;
  double length, base_z, eave_z;

  // Offset along the outward normal without the noise. The recess bottom lies at its
  // depth behind the true wall, whatever the bulges do: the reveal blends the two.
  double offset(double s, double z, double wall_noise, double glass_noise) const {
    const double taper = std::clamp(std::min({s, length - s, z - base_z, eave_z - z}), 0.0, 1.0);
    double bulge = 0;
    for (const Bump& b : bumps) {
      const double r2 = (s - b.s) * (s - b.s) + (z - b.z) * (z - b.z);
      bulge += b.amplitude * std::exp(-r2 / (2 * b.sigma * b.sigma));
    }
    const double wall = taper * (wall_noise + bulge * bulge_weight(openings, s, z));
    const auto [rho, depth] = recess_at(openings, s, z);
    return (1 - rho) * wall + rho * (glass_noise - depth);
  }
};

// A few triangles, disconnected from everything: stray matches in front of the wall, or
// floating in a recess in front of its bottom.
void add_fragments(MeshSoup& m, const WallCurve& wall, const Surface& surface,
                   const std::vector<WallOpening>& openings, const TextureAtlas& atlas, int r,
                   int w, Rng& rng) {
  std::vector<const WallOpening*> recessed;
  for (const WallOpening& o : openings) {
    if (o.recessed) recessed.push_back(&o);
  }
  if (recessed.empty()) return;
  const int n = std::clamp(static_cast<int>(recessed.size() / 2), 1, 12);
  for (int k = 0; k < n; ++k) {
    const WallOpening& o = *recessed[std::min(
        recessed.size() - 1,
        static_cast<size_t>(rng.uniform() * static_cast<double>(recessed.size())))];
    const double radius = rng.uniform(0.04, 0.15);
    double s = 0, z = 0, out = 0;
    if (rng.chance(0.5)) {  // inside, clear of the reveal
      const double inset = o.reveal + radius + 0.02;
      s = rng.uniform(o.s0 + inset, o.s1 - inset);
      z = rng.uniform(o.z0 + inset, o.z1 - inset);
      out = surface.offset(s, z, 0, 0) + rng.uniform(0.04, 0.12);
    } else {  // in front, within half a metre of the box
      s = rng.uniform(o.s0 - 0.5, o.s1 + 0.5);
      z = rng.uniform(o.z0 - 0.5, o.z1 + 0.5);
      out = std::max(0.0, surface.offset(s, z, 0, 0)) + radius + rng.uniform(0.05, 0.3);
    }
    const int corners = rng.uniform_int(3, 5);
    const double a0 = rng.uniform(0, 6.283185307179586);
    std::vector<int32_t> ids, uvs;
    auto add = [&](double ps, double pz, double pout) {
      m.positions.push_back(facade_point(wall, ps, pz, pout));
      m.texcoords.push_back(atlas.wall_uv(r, w, ps, pz));
      ids.push_back(static_cast<int32_t>(m.positions.size() - 1));
      uvs.push_back(static_cast<int32_t>(m.texcoords.size() - 1));
    };
    add(s, z, out);
    for (int c = 0; c < corners; ++c) {
      const double a = a0 + 6.283185307179586 * (c + rng.uniform(-0.2, 0.2)) / corners;
      add(s + radius * std::cos(a), z + radius * std::sin(a), out + rng.uniform(-0.03, 0.03));
    }
    for (int c = 1; c < corners; ++c)  // an open fan: corners - 1 triangles
      m.add_triangle({ids[0], ids[c], ids[c + 1]}, 0, kNone, {uvs[0], uvs[c], uvs[c + 1]});
  }
}

}  // namespace

WallRow add_photogrammetric_wall(MeshSoup& m, const BuildingPlan& p, int r, int w,
                                 const std::vector<double>& z_breaks,
                                 const std::vector<PlannedComponent>& comps,
                                 const TextureAtlas& atlas, Rng& rng) {
  const WallCurve& wall = p.rings[r][w];
  std::vector<Hole> holes;
  const std::vector<WallOpening> openings = openings_on(comps, r, w, rng, holes);
  const WallDomain domain{wall.length, p.base_z, p.eave_z,
                          wall.kind == WallCurve::Kind::Arc ? 1.0 : 3.0};
  std::vector<Bump> bumps;
  const int nb = std::clamp(static_cast<int>(wall.length * (p.eave_z - p.base_z) / 60), 1, 12);
  for (int k = 0; k < nb; ++k) {
    bumps.push_back({rng.uniform(0, wall.length), rng.uniform(p.base_z, p.eave_z),
                     rng.uniform(0.7, 2.0), (rng.chance(0.5) ? 1 : -1) * rng.uniform(0.1, 0.5)});
  }
  const Surface surface{openings, bumps, wall.length, p.base_z, p.eave_z};

  // The outline, counter-clockwise in (s, z): bottom row, right side, top row, left side.
  const std::vector<double> bottom = row_breaks(openings, domain, p.base_z);
  const std::vector<double> top = row_breaks(openings, domain, p.eave_z);
  const Ring outline = wall_outline(bottom, top, z_breaks, wall.length, p.base_z, p.eave_z);
  const std::vector<Point2> inner = sample_wall(openings, domain, rng);
  const auto tris = triangulate_domain({outline}, inner, /*coherent=*/true);

  // Offsets: none on the outline (it is shared with the neighbouring walls and the roof),
  // noise, bulges and recesses inside, and spikes on a few single vertices.
  std::vector<double> offset(outline.size(), 0.0);
  for (const Point2& q : inner)
    offset.push_back(
        surface.offset(q[0], q[1], kWallNoise * rng.normal(), kGlassNoise * rng.normal()));
  const int spikes = std::clamp(static_cast<int>(wall.length * (p.eave_z - p.base_z) / 20), 1, 40);
  for (int k = 0; k < spikes && !inner.empty(); ++k) {
    const size_t v =
        outline.size() +
        std::min(inner.size() - 1,
                 static_cast<size_t>(rng.uniform() * static_cast<double>(inner.size())));
    offset[v] += (rng.chance(0.5) ? 1 : -1) * rng.uniform(0.1, 0.5);
  }

  const auto first = static_cast<int32_t>(m.positions.size());
  const auto first_uv = static_cast<int32_t>(m.texcoords.size());
  auto point = [&](size_t i) -> const Point2& {
    return i < outline.size() ? outline[i] : inner[i - outline.size()];
  };
  for (size_t i = 0; i < offset.size(); ++i) {
    const Point2& q = point(i);
    m.positions.push_back(facade_point(wall, q[0], q[1], offset[i]));
    m.texcoords.push_back(atlas.wall_uv(r, w, q[0], q[1]));
  }
  for (const auto& t : tris) {
    const Point2 &a = point(t[0]), &b = point(t[1]), &c = point(t[2]);
    const double cs = (a[0] + b[0] + c[0]) / 3, cz = (a[1] + b[1] + c[1]) / 3;
    if (std::any_of(holes.begin(), holes.end(), [&](const Hole& h) { return h.contains(cs, cz); }))
      continue;  // glass not reconstructed
    m.add_triangle({first + t[0], first + t[1], first + t[2]}, 0, kNone,
                   {first_uv + t[0], first_uv + t[1], first_uv + t[2]});
  }
  add_fragments(m, wall, surface, openings, atlas, r, w, rng);

  // The top row runs backwards in the outline, from s = length down to s = 0.
  WallRow row;
  const size_t top_first = (bottom.size() - 1) + (z_breaks.size() - 1);
  for (size_t i = 0; i < top.size(); ++i) {
    const size_t k = top_first + (top.size() - 1 - i);
    row.ids.push_back(first + static_cast<int32_t>(k));
    row.s.push_back(top[i]);
  }
  return row;
}

}  // namespace semanticmesh::synth::detail
