// The `photogrammetric` façade kind: chosen by option, dense where the components are and
// coarse elsewhere, recessed openings, holes, spikes, fragments, detection-like placement
// errors. Measured on the written files against the exact reference. (Its bytes for any
// thread count: test_district.cpp.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <unordered_map>

#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/synth/district.hpp"
#include "test_support.hpp"

namespace semanticmesh::synth {
namespace {

namespace fs = std::filesystem;
using testing::has_error;
using testing::TempDir;

constexpr double kPi = 3.141592653589793;

SynthOptions photogrammetric(int buildings) {
  SynthOptions o;
  o.buildings = buildings;
  o.seed = 1;  // two rectangles, an L-shape and a cylinder of 2-3 floors: 160 placements
  o.facade_kinds = {FacadeKind::Photogrammetric};
  return o;
}

// Made once per ctest run (testing::shared_output).
const fs::path& district() {
  return testing::shared_output("synth_photogrammetric_4", [](const fs::path& d) {
    return write_district(d, photogrammetric(4)).ok();
  });
}

double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// A valid placement's exact pose, read off its component's rim in the reference (the rim
// is the exact box, on the noise-free wall). On an arc wall the frame is the chord's: a
// few centimetres off the wall, good for telling near from far only.
struct ExactBox {
  Placement written;
  Vec3 centre, right, up{0, 0, 1}, normal;
  double width = 0, height = 0;
  bool straight = true;
};

std::vector<ExactBox> exact_boxes(const MeshSoup& reference, const std::vector<Placement>& written,
                                  const std::string& building) {
  std::map<std::string, const Placement*> by_id;
  for (const Placement& p : written) {
    if (p.building == building && p.expect == "fuse") by_id[p.id] = &p;
  }
  std::vector<std::map<std::pair<int32_t, int32_t>, int>> edges(reference.groups.size());
  for (size_t f = 0; f < reference.triangles.size(); ++f) {
    const int32_t g = reference.face_group[f];
    if (g == kNone || reference.groups[g].instance < 0) continue;
    const Tri& t = reference.triangles[f];
    for (int k = 0; k < 3; ++k)
      ++edges[g][std::minmax(t[k], t[(k + 1) % 3])];
  }
  std::vector<ExactBox> out;
  for (size_t g = 0; g < reference.groups.size(); ++g) {
    const auto it = by_id.find(building + "-" + reference.groups[g].name);
    if (it == by_id.end()) continue;
    std::set<int32_t> rim;
    for (const auto& [e, n] : edges[g]) {
      if (n == 1) rim.insert({e.first, e.second});
    }
    ExactBox b;
    b.written = *it->second;
    const Vec3 n0 = b.written.normal;
    const double h = std::hypot(n0[0], n0[1]);
    // The wall's direction: the written normal is within 3 degrees; refine it from the rim.
    Vec3 right{-n0[1] / h, n0[0] / h, 0};  // up x normal
    double lo = 1e300, hi = -1e300;
    Vec3 a{}, c{};
    for (int32_t v : rim) {
      const double x = dot(reference.positions[v], right);
      if (x < lo) {
        lo = x;
        a = reference.positions[v];
      }
      if (x > hi) {
        hi = x;
        c = reference.positions[v];
      }
    }
    const double len = std::hypot(c[0] - a[0], c[1] - a[1]);
    b.right = {(c[0] - a[0]) / len, (c[1] - a[1]) / len, 0};
    b.normal = cross(b.right, b.up);
    double s0 = 1e300, s1 = -1e300, z0 = 1e300, z1 = -1e300, n_lo = 1e300, n_hi = -1e300;
    for (int32_t v : rim) {
      const Vec3& q = reference.positions[v];
      s0 = std::min(s0, dot(q, b.right));
      s1 = std::max(s1, dot(q, b.right));
      z0 = std::min(z0, q[2]);
      z1 = std::max(z1, q[2]);
      n_lo = std::min(n_lo, dot(q, b.normal));
      n_hi = std::max(n_hi, dot(q, b.normal));
    }
    b.straight = n_hi - n_lo < 1e-6;  // on an arc the rim is not in one plane
    for (int k = 0; k < 3; ++k)
      b.centre[k] = b.right[k] * (s0 + s1) / 2 + b.normal[k] * n_lo;
    b.centre[2] = (z0 + z1) / 2;
    b.width = s1 - s0;
    b.height = z1 - z0;
    out.push_back(b);
  }
  return out;
}

struct Building {
  Footprint footprint;
  MeshSoup mesh, reference;
  std::vector<ExactBox> boxes;
};

const std::vector<Building>& buildings() {
  static const std::vector<Building> all = [] {
    std::vector<Building> out;
    Result<FootprintSet> fp = io::read_footprints(district() / "footprints.gpkg");
    Result<PlacementSet> pl = io::read_placements(district() / "placements.geojson");
    EXPECT_TRUE(fp.ok() && pl.ok());
    if (!fp.ok() || !pl.ok()) return out;
    for (const Footprint& f : fp->footprints) {
      Building b;
      b.footprint = f;
      Result<MeshSoup> m = io::read_obj(district() / "buildings" / (f.id + ".obj"));
      Result<MeshSoup> r = io::read_obj(district() / "reference" / (f.id + ".obj"));
      EXPECT_TRUE(m.ok() && r.ok()) << f.id;
      if (!m.ok() || !r.ok()) continue;
      b.mesh = std::move(*m);
      b.reference = std::move(*r);
      const Vec3 o = b.mesh.frame->origin;
      b.boxes = exact_boxes(b.reference, testing::placements_of(pl->placements, f.id, o), f.id);
      out.push_back(std::move(b));
    }
    return out;
  }();
  return all;
}

// In the box's frame: along the wall, up, out of the wall.
Vec3 local(const ExactBox& b, const Vec3& p) {
  const Vec3 d = sub(p, b.centre);
  return {dot(d, b.right), d[2], dot(d, b.normal)};
}

// Distance in the wall plane from the box (0 inside).
double outside(const ExactBox& b, const Vec3& q) {
  return std::hypot(std::max(0.0, std::abs(q[0]) - b.width / 2),
                    std::max(0.0, std::abs(q[1]) - b.height / 2));
}

TEST(Photogrammetric, FacadeKindsOptionChoosesTheKinds) {
  Result<std::vector<FacadeKind>> ok = parse_facade_kinds("planar, photogrammetric,planar");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(*ok, (std::vector<FacadeKind>{FacadeKind::Planar, FacadeKind::Photogrammetric}));
  Result<std::vector<FacadeKind>> bad = parse_facade_kinds("planar,glass");
  ASSERT_FALSE(bad.ok());
  const std::string message = bad.diagnostics.items()[0].message;
  EXPECT_NE(message.find("'glass'"), std::string::npos) << message;
  EXPECT_NE(message.find("planar, curved, noisy, photogrammetric"), std::string::npos) << message;
  // An option, not a file: no file or line.
  EXPECT_TRUE(has_error(bad.diagnostics, "", 0,
                        "--facade-kinds: unknown kind 'glass' (valid: planar, curved, noisy, "
                        "photogrammetric)"));
  const Result<std::vector<FacadeKind>> empty = parse_facade_kinds(" , ");
  EXPECT_FALSE(empty.ok());
  EXPECT_EQ(empty.diagnostics.error_count(), 2u);  // one per empty name
  EXPECT_TRUE(has_error(empty.diagnostics, "", 0, "--facade-kinds: unknown kind '' (valid: "));

  TempDir dir;
  SynthOptions none = photogrammetric(2);
  none.facade_kinds.clear();
  const Result<SynthSummary> refused = write_district(dir / "x", none);
  EXPECT_FALSE(refused.ok());
  EXPECT_TRUE(has_error(refused.diagnostics, "", 0, "--facade-kinds must name at least one kind"));
  // Only straight-wall kinds: no arc or cylinder shapes are drawn.
  SynthOptions planar = photogrammetric(16);
  planar.facade_kinds = {FacadeKind::Planar};
  ASSERT_TRUE(write_district(dir / "p", planar).ok());
  Result<FootprintSet> fp = io::read_footprints(dir / "p/footprints.gpkg");
  ASSERT_TRUE(fp.ok());
  for (const Footprint& f : fp->footprints)
    EXPECT_EQ(f.facade_kind, "planar") << f.id;
  const std::string summary = testing::read_text(dir / "p/summary.json");
  EXPECT_EQ(summary.find("cylinder"), std::string::npos);
  EXPECT_EQ(summary.find("arc-front"), std::string::npos);
}

void dense_around_the_components_and_coarse_elsewhere() {
  size_t total = 0;
  for (const Building& b : buildings()) {
    SCOPED_TRACE(b.footprint.id);
    ASSERT_FALSE(b.boxes.empty());
    std::vector<double> near, far;
    for (const Tri& t : b.mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        const Vec3 &p = b.mesh.positions[t[k]], &q = b.mesh.positions[t[(k + 1) % 3]];
        const Vec3 mid{(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2};
        const double len = std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
        double nearest = 1e300;
        bool in_band = false;
        for (const ExactBox& x : b.boxes) {
          const Vec3 l = local(x, mid);
          const double d = outside(x, l);
          if (std::abs(l[2]) < 0.5) {
            nearest = std::min(nearest, d);
            in_band = in_band || (d > 0 && d < 0.25);  // the wall just around the box
          } else {
            nearest = std::min(nearest, std::hypot(d, std::abs(l[2])));
          }
        }
        if (in_band) near.push_back(len);
        if (nearest > 1.5) far.push_back(len);
      }
    }
    const double n = median(near), f = median(far);
    std::printf("%s: %zu faces, median edge %.4f m around the components, %.3f m 1.5 m away\n",
                b.footprint.id.c_str(), b.mesh.face_count(), n, f);
    EXPECT_GE(n, 0.02);
    EXPECT_LE(n, 0.05);
    EXPECT_GT(f, 10 * n);
    EXPECT_LT(b.mesh.face_count(), 1500000u);
    total += b.mesh.face_count();
  }
  EXPECT_GT(total, 100000u);
}

void openings_are_recessed_into_the_wall() {
  size_t windows = 0, measured = 0;
  double shallowest = 1, deepest = 0;
  for (const Building& b : buildings()) {
    // Vertices binned by metre cell: each box looks at its own few cells only.
    std::unordered_map<int64_t, std::vector<int32_t>> cells;
    auto key = [](double x, double y, double z) {
      return (static_cast<int64_t>(std::floor(x)) + 1000) * 4000000 +
             (static_cast<int64_t>(std::floor(y)) + 1000) * 2000 +
             (static_cast<int64_t>(std::floor(z)) + 1000);
    };
    for (size_t v = 0; v < b.mesh.positions.size(); ++v) {
      const Vec3& p = b.mesh.positions[v];
      cells[key(p[0], p[1], p[2])].push_back(static_cast<int32_t>(v));
    }
    for (const ExactBox& x : b.boxes) {
      if (x.written.component == "balcony" || !x.straight) continue;
      ++windows;
      std::vector<double> depth;
      for (int dx = -2; dx <= 2; ++dx) {
        for (int dy = -2; dy <= 2; ++dy) {
          for (int dz = -2; dz <= 2; ++dz) {
            const auto it = cells.find(key(x.centre[0] + dx, x.centre[1] + dy, x.centre[2] + dz));
            if (it == cells.end()) continue;
            for (int32_t v : it->second) {
              const Vec3 l = local(x, b.mesh.positions[v]);
              if (std::abs(l[0]) < x.width / 4 && std::abs(l[1]) < x.height / 4 && l[2] > -0.8 &&
                  l[2] < 0.2)
                depth.push_back(-l[2]);
            }
          }
        }
      }
      if (depth.size() < 10) continue;  // a hole took the middle of the glass
      ++measured;
      const double d = median(depth);
      EXPECT_GE(d, 0.09) << x.written.id;  // 0.1-0.4 m, and the glass's noise on the median
      EXPECT_LE(d, 0.41) << x.written.id;
      shallowest = std::min(shallowest, d);
      deepest = std::max(deepest, d);
    }
  }
  std::printf("recess depth %.3f to %.3f m over %zu of %zu windows and doors\n", shallowest,
              deepest, measured, windows);
  EXPECT_GT(windows, 100u);
  EXPECT_GT(measured, windows * 9 / 10);
  EXPECT_LT(shallowest, 0.15);
  EXPECT_GT(deepest, 0.35);
}

// Vertex -> connected component (faces sharing a vertex), by union-find.
std::vector<int32_t> components_of(const MeshSoup& m) {
  std::vector<int32_t> parent(m.positions.size());
  for (size_t v = 0; v < parent.size(); ++v)
    parent[v] = static_cast<int32_t>(v);
  auto find = [&](int32_t v) {
    while (parent[v] != v)
      v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const Tri& t : m.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  for (size_t v = 0; v < parent.size(); ++v)
    parent[v] = find(static_cast<int32_t>(v));
  return parent;
}

void holes_spikes_and_fragments() {
  size_t holes = 0, fragments = 0, spikes = 0;
  for (const Building& b : buildings()) {
    SCOPED_TRACE(b.footprint.id);
    const TopologyReport t = analyze_topology(b.mesh);
    // The building is the largest component; the rest are floating fragments. Its border
    // loops beyond the walls' bottom edges (one per ring) are holes.
    const std::vector<int32_t> component = components_of(b.mesh);
    std::map<int32_t, size_t> size;
    for (const Tri& tri : b.mesh.triangles)
      ++size[component[tri[0]]];
    const int32_t main = std::max_element(size.begin(), size.end(), [](auto& x, auto& y) {
                           return x.second < y.second;
                         })->first;
    size_t loops = 0;
    for (const std::vector<int32_t>& loop : border_loops(b.mesh))
      loops += component[loop[0]] == main;
    const size_t rings = 1 + b.footprint.polygons[0].holes.size();
    EXPECT_GT(loops, rings);
    EXPECT_GT(t.components, 1u);
    holes += loops - std::min(loops, rings);
    fragments += t.components - 1;
    std::printf("%s: %zu holes, %zu fragments, %zu non-manifold vertices\n", b.footprint.id.c_str(),
                loops - std::min(loops, rings), t.components - 1, t.non_manifold_vertices);
    // Spikes: a vertex far out of its neighbours' mean while none of them is (a smooth
    // bulge, a reveal or a hole's rim moves its neighbours too).
    std::vector<std::vector<int32_t>> ring(b.mesh.positions.size());
    for (const Tri& tri : b.mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        ring[tri[k]].push_back(tri[(k + 1) % 3]);
        ring[tri[(k + 1) % 3]].push_back(tri[k]);
      }
    }
    std::vector<double> off(ring.size(), 0);
    for (size_t v = 0; v < ring.size(); ++v) {
      if (ring[v].size() < 10) continue;  // 5 neighbours or fewer, or on a border
      Vec3 mean{0, 0, 0};
      for (int32_t u : ring[v])
        for (int c = 0; c < 3; ++c)
          mean[c] += b.mesh.positions[u][c] / static_cast<double>(ring[v].size());
      off[v] = std::hypot(b.mesh.positions[v][0] - mean[0], b.mesh.positions[v][1] - mean[1],
                          b.mesh.positions[v][2] - mean[2]);
    }
    size_t here = 0;
    for (size_t v = 0; v < ring.size(); ++v) {
      here += off[v] > 0.09 && std::all_of(ring[v].begin(), ring[v].end(),
                                           [&](int32_t u) { return off[u] < off[v] / 2; });
    }
    EXPECT_GT(here, 0u);
    spikes += here;
  }
  std::printf("%zu holes, %zu fragments, %zu spikes\n", holes, fragments, spikes);
  EXPECT_GT(holes, 20u);  // in 40% of the windows
  EXPECT_GT(fragments, 20u);
}

void placements_have_detection_like_errors_within_their_bounds() {
  size_t n = 0;
  double worst_offset = 0, worst_angle = 0, low = 2, high = 0;
  for (const Building& b : buildings()) {
    for (const ExactBox& x : b.boxes) {
      if (!x.straight) continue;
      const Placement& w = x.written;
      const Vec3 d = local(x, w.centre);
      for (double c : d) {
        EXPECT_LE(std::abs(c), 0.05 + 1e-9) << w.id;
        worst_offset = std::max(worst_offset, std::abs(c));
      }
      const Vec3 r = cross(w.up, w.normal);
      const double trace = dot(r, x.right) + dot(w.up, x.up) + dot(w.normal, x.normal);
      const double angle = std::acos(std::clamp((trace - 1) / 2, -1.0, 1.0)) * 180 / kPi;
      EXPECT_LE(angle, 3.0 + 1e-6) << w.id;
      worst_angle = std::max(worst_angle, angle);
      for (double k : {w.width / x.width, w.height / x.height}) {
        EXPECT_GE(k, 0.9 - 1e-9) << w.id;
        EXPECT_LE(k, 1.1 + 1e-9) << w.id;
        low = std::min(low, k);
        high = std::max(high, k);
      }
      ++n;
    }
  }
  std::printf(
      "%zu placements: centre off up to %.3f m per axis, turned up to %.2f degrees, "
      "sized %.3f to %.3f\n",
      n, worst_offset, worst_angle, low, high);
  EXPECT_GT(n, 100u);
  EXPECT_GT(worst_offset, 0.045);  // the errors reach their bounds, too
  EXPECT_GT(worst_angle, 2.7);
  EXPECT_LT(low, 0.91);
  EXPECT_GT(high, 1.09);
}

// One test over one district: a process per test (ctest) would make it again each time.
TEST(Photogrammetric, IsMadeTheWayPhotogrammetryFails) {
  ASSERT_EQ(buildings().size(), 4u);
  for (const Building& b : buildings())
    EXPECT_EQ(b.footprint.facade_kind, "photogrammetric") << b.footprint.id;
  for (const auto& [name, check] :
       {std::pair{"dense around the components, coarse elsewhere",
                  &dense_around_the_components_and_coarse_elsewhere},
        std::pair{"openings recessed into the wall", &openings_are_recessed_into_the_wall},
        std::pair{"holes, spikes and fragments", &holes_spikes_and_fragments},
        std::pair{"placements with a detector's errors, within their bounds",
                  &placements_have_detection_like_errors_within_their_bounds}}) {
    SCOPED_TRACE(name);
    check();
  }
}

}  // namespace
}  // namespace semanticmesh::synth
