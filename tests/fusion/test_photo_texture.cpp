// Photo texture on fused components: every component corner takes the texture coordinate
// of the original surface at its projection, so a fused window shows the photographed
// window. Checked exactly on a planar wall (with and without a texture seam under the
// window) and by sampling the texture on the synthetic district, whose façade textures
// have dark openings where the components go.

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"
#include "semanticmesh/io/component_library.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/mesh/mesh.hpp"
#include "semanticmesh/synth/components.hpp"
#include "semanticmesh/synth/district.hpp"
#include "test_support.hpp"

namespace semanticmesh::fusion {
namespace {

using testing::window_at;

bool is_component(SemanticClass c) {
  return c == SemanticClass::Window || c == SemanticClass::Door ||
         c == SemanticClass::BuildingInstallation;
}

// The faces of `soup` in a component group.
std::vector<size_t> component_faces(const MeshSoup& soup) {
  std::vector<size_t> faces;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const int32_t g = soup.face_group[f];
    if (g != kNone && is_component(soup.groups[g].semantic)) faces.push_back(f);
  }
  return faces;
}

Vec2 corner_uv(const MeshSoup& s, size_t f, int k) {
  const int32_t t = s.triangle_texcoords[f][k];
  return t == kNone ? Mesh::no_uv() : s.texcoords[t];
}

// The 12 m x 10 m grid wall (z = 0, facing +z, uv = position / size); with `seam`, the
// faces right of x = 6 map to another place of the atlas: uv + (1, 0).
MeshSoup wall_soup(bool seam) {
  MeshSoup s = testing::grid_soup(12, 10, true, false);
  if (!seam) return s;
  const size_t n = s.texcoords.size();
  for (size_t i = 0; i < n; ++i)
    s.texcoords.push_back({s.texcoords[i][0] + 1, s.texcoords[i][1]});
  for (size_t f = 0; f < s.triangles.size(); ++f) {
    double cx = 0;
    for (int32_t v : s.triangles[f])
      cx += s.positions[v][0] / 3;
    if (cx > 6) {
      for (int32_t& t : s.triangle_texcoords[f])
        t += static_cast<int32_t>(n);
    }
  }
  return s;
}

TEST(PhotoTexture, OnAPlanarWallEveryCornerTakesTheUvOfItsProjection) {
  for (const bool seam : {false, true}) {
    SCOPED_TRACE(seam ? "a texture seam at x = 6 under the window" : "one chart");
    Result<Mesh> mesh = build_mesh(wall_soup(seam));
    ASSERT_TRUE(mesh.ok());
    Fuser fuser(*mesh, synth::default_component_library());
    // Across the seam (x 5.53 .. 6.73) when there is one; off-grid so no centroid is on it.
    const ComponentResult r = fuser.fuse(window_at(6.13, 5.2), 1);
    ASSERT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
    EXPECT_EQ(r.texture, "photo");
    EXPECT_EQ(r.texture_reason, "");
    const MeshSoup out = to_soup(*mesh);
    const std::vector<size_t> faces = component_faces(out);
    ASSERT_GT(faces.size(), 20u);
    size_t right = 0;
    for (size_t f : faces) {
      EXPECT_EQ(out.face_material[f], 0) << "the facade's material";
      double cx = 0;
      for (int32_t v : out.triangles[f])
        cx += out.positions[v][0] / 3;
      // The chart under the centroid, extended past the seam for the corners beyond it;
      // the glass, set back from the wall, takes the uv of the spot in front of it.
      const double shift = seam && cx > 6 ? 1 : 0;
      right += cx > 6;
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = out.positions[out.triangles[f][k]];
        const Vec2 uv = corner_uv(out, f, k);
        EXPECT_NEAR(uv[0], p[0] / 12 + shift, 1e-9) << "face " << f << " corner " << k;
        EXPECT_NEAR(uv[1], p[1] / 10, 1e-9) << "face " << f << " corner " << k;
      }
    }
    EXPECT_GT(right, 5u);
    EXPECT_LT(right, faces.size() - 5);
  }
}

TEST(PhotoTexture, LibraryTextureIsTheComponentsOwnMaterialPerPlacementOrForTheRun) {
  // A library window with a material of its own and uv = its rest (x, y).
  std::vector<Component> library = synth::default_component_library();
  Component& window = *std::find_if(library.begin(), library.end(),
                                    [](const Component& c) { return c.spec.name == "window"; });
  MeshSoup& c = window.mesh;
  Material glass;
  glass.name = "glass";
  glass.texture = "glass.png";
  c.materials = {glass};
  c.texcoords.clear();
  for (const Vec3& p : c.positions)
    c.texcoords.push_back({p[0], p[1]});
  c.triangle_texcoords = c.triangles;
  c.face_material.assign(c.triangles.size(), 0);

  Result<Mesh> mesh = build_mesh(wall_soup(false));
  ASSERT_TRUE(mesh.ok());
  Fuser fuser(*mesh, library);
  Placement own = window_at(3.1, 5.2, "own");
  own.texture = "library";
  const ComponentResult a = fuser.fuse(own, 1);
  const ComponentResult b = fuser.fuse(window_at(9.1, 5.2, "photo"), 2);
  ASSERT_EQ(a.status, ComponentResult::Status::Fused) << a.reason;
  ASSERT_EQ(b.status, ComponentResult::Status::Fused) << b.reason;
  EXPECT_EQ(a.texture, "library");
  EXPECT_EQ(b.texture, "photo");
  const MeshSoup out = to_soup(*mesh);
  size_t own_faces = 0;
  for (size_t f : component_faces(out)) {
    const bool is_own = out.groups[out.face_group[f]].name == "window_0001";
    const std::string& material = out.materials[out.face_material[f]].name;
    EXPECT_EQ(material, is_own ? "component_window_glass" : "facade");
    if (!is_own) continue;
    ++own_faces;
    for (int k = 0; k < 3; ++k) {
      // Rest (x, y) of the corner: on a plane the component stays rigid at its pose.
      const Vec3& p = out.positions[out.triangles[f][k]];
      const Vec2 uv = corner_uv(out, f, k);
      // Rim points that slid along the rim or were inserted on it are interpolated there.
      EXPECT_NEAR(uv[0], p[0] - 3.1, 1e-9) << "face " << f << " corner " << k;
      EXPECT_NEAR(uv[1], p[1] - 5.2, 1e-9) << "face " << f << " corner " << k;
    }
  }
  EXPECT_GT(own_faces, 20u);

  // The run's choice, for placements that make none: the class colour for a component
  // without materials of its own (the shipped library's).
  Result<Mesh> plain = build_mesh(wall_soup(false));
  ASSERT_TRUE(plain.ok());
  FuseOptions o;
  o.texture = FuseOptions::Texture::Library;
  Fuser library_fuser(*plain, synth::default_component_library(), o);
  const ComponentResult d = library_fuser.fuse(window_at(6.13, 5.2), 1);
  ASSERT_EQ(d.status, ComponentResult::Status::Fused) << d.reason;
  EXPECT_EQ(d.texture, "library");
  const MeshSoup plain_out = to_soup(*plain);
  for (size_t f : component_faces(plain_out)) {
    EXPECT_EQ(plain_out.materials[plain_out.face_material[f]].name, "component_window");
    EXPECT_FALSE(Mesh::has_uv(corner_uv(plain_out, f, 0)));
  }
}

TEST(PhotoTexture, AnUntexturedSurfaceGivesTheLibraryTextureAndSaysWhy) {
  Result<Mesh> mesh = build_mesh(testing::grid_soup(12, 10, false, false));
  ASSERT_TRUE(mesh.ok());
  Fuser fuser(*mesh, synth::default_component_library());
  const ComponentResult r = fuser.fuse(window_at(6.13, 5.2), 1);
  ASSERT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
  EXPECT_EQ(r.texture, "library");
  EXPECT_EQ(r.texture_reason,
            "the surface under it has no texture (no texture coordinates or image)");
}

// Texture lookups on an image: bilinear, uv (0, 0) at the bottom-left as OBJ has it.
struct Texture {
  ImageRgb image;
  std::array<double, 3> at(const Vec2& uv) const {
    const double x = uv[0] * image.width - 0.5, y = (1 - uv[1]) * image.height - 0.5;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    std::array<double, 3> c{};
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        const int px = std::clamp(x0 + dx, 0, image.width - 1);
        const int py = std::clamp(y0 + dy, 0, image.height - 1);
        const double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
        for (int k = 0; k < 3; ++k)
          c[k] += w * image.at(px, py)[k];
      }
    }
    return c;
  }
};

double luminance(const std::array<double, 3>& c) {
  return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
}

// The original surface's texture coordinate at the point of it closest to a point.
class OriginalUv {
 public:
  explicit OriginalUv(const MeshSoup& s) : soup_(s) {
    for (const Tri& t : s.triangles) {
      const auto p = [&](int k) {
        const Vec3& v = s.positions[t[k]];
        return Point3(v[0], v[1], v[2]);
      };
      triangles_.emplace_back(p(0), p(1), p(2));
    }
    tree_.insert(triangles_.cbegin(), triangles_.cend());
    tree_.accelerate_distance_queries();
  }
  Vec2 at(const Vec3& q) const {
    const auto [point, primitive] = tree_.closest_point_and_primitive(Point3(q[0], q[1], q[2]));
    const auto f = static_cast<size_t>(primitive - triangles_.cbegin());
    const Tri& t = soup_.triangles[f];
    const Vec3 &a = soup_.positions[t[0]], &b = soup_.positions[t[1]], &c = soup_.positions[t[2]];
    const Vec3 p{point.x(), point.y(), point.z()};
    // Barycentric coordinates in 3D, from the sub-triangle areas.
    const Vec3 n = cross(sub(b, a), sub(c, a));
    const double area = dot(n, n);
    const double wa = dot(cross(sub(b, p), sub(c, p)), n) / area;
    const double wb = dot(cross(sub(c, p), sub(a, p)), n) / area;
    const double wc = 1 - wa - wb;
    Vec2 uv{0, 0};
    for (int k = 0; k < 2; ++k) {
      uv[k] = wa * soup_.texcoords[soup_.triangle_texcoords[f][0]][k] +
              wb * soup_.texcoords[soup_.triangle_texcoords[f][1]][k] +
              wc * soup_.texcoords[soup_.triangle_texcoords[f][2]][k];
    }
    return uv;
  }

 private:
  using Triangles = std::vector<Kernel::Triangle_3>;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
  const MeshSoup& soup_;
  Triangles triangles_;
  CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>> tree_;
};

// The test: on every façade kind of the synthetic district, the texture colour at
// each component face's centroid is the colour the original texture has at the same
// façade spot, and the photographed openings are dark.
TEST(PhotoTexture, FusedComponentsShowTheOriginalTextureOnTheSyntheticDistrict) {
  testing::TempDir dir;
  synth::SynthOptions o;
  o.buildings = 4;  // seed 1: planar, curved and noisy façades
  ASSERT_TRUE(synth::write_district(dir / "d", o).ok());
  Result<PlacementSet> placements = io::read_placements(dir / "d/placements.geojson");
  Result<std::vector<Component>> library = io::read_component_library(dir / "d/components");
  Result<FootprintSet> footprints = io::read_footprints(dir / "d/footprints.gpkg");
  ASSERT_TRUE(placements.ok() && library.ok() && footprints.ok());
  std::map<std::string, std::vector<double>> differences;  // per façade kind, per face
  std::map<std::string, size_t> fused;
  for (const Footprint& fp : footprints->footprints) {
    SCOPED_TRACE(fp.id + " (" + fp.facade_kind + ")");
    Result<MeshSoup> soup = io::read_obj(dir / "d/buildings" / (fp.id + ".obj"));
    ASSERT_TRUE(soup.ok() && soup->frame);
    ASSERT_EQ(soup->materials.size(), 1u);
    Result<ImageRgb> image = io::read_image(soup->materials[0].texture_path);
    ASSERT_TRUE(image.ok());
    const Texture texture{*image};
    Result<Mesh> mesh = build_mesh(*soup);
    ASSERT_TRUE(mesh.ok());
    const std::vector<Placement> local =
        testing::placements_of(placements->placements, fp.id, soup->frame->origin);
    BuildingFuseOptions options;
    options.building = fp.id;
    const BuildingFuseResult r = fuse_building(*mesh, local, *library, options);
    for (const ComponentResult& c : r.components) {
      if (c.status != ComponentResult::Status::Fused) continue;
      ++fused[fp.facade_kind];
      EXPECT_EQ(c.texture, "photo") << c.id;
    }
    const MeshSoup out = to_soup(*mesh);
    const OriginalUv original(*soup);
    std::vector<double> photo_luminance, wall_luminance;
    for (size_t f = 0; f < out.triangles.size(); ++f) {
      const int32_t g = out.face_group[f];
      const bool component = g != kNone && is_component(out.groups[g].semantic);
      Vec3 c{0, 0, 0};
      Vec2 uv{0, 0};
      for (int k = 0; k < 3; ++k) {
        const Vec2 t = corner_uv(out, f, k);
        ASSERT_TRUE(Mesh::has_uv(t)) << "face " << f;
        for (int i = 0; i < 3; ++i)
          c[i] += out.positions[out.triangles[f][k]][i] / 3;
        uv[0] += t[0] / 3;
        uv[1] += t[1] / 3;
      }
      const auto colour = texture.at(uv);
      if (!component) {
        wall_luminance.push_back(luminance(colour));
        continue;
      }
      EXPECT_EQ(out.face_material[f], 0);
      const auto expected = texture.at(original.at(c));
      double d = 0;
      for (int k = 0; k < 3; ++k)
        d = std::max(d, std::abs(colour[k] - expected[k]));
      differences[fp.facade_kind].push_back(d);
      if (out.groups[g].semantic == SemanticClass::Window)
        photo_luminance.push_back(luminance(colour));
    }
    // Dark openings: the windows' median is well below the rest of the building's.
    if (!photo_luminance.empty()) {
      std::sort(photo_luminance.begin(), photo_luminance.end());
      std::sort(wall_luminance.begin(), wall_luminance.end());
      const double window = photo_luminance[photo_luminance.size() / 2];
      const double wall = wall_luminance[wall_luminance.size() / 2];
      std::printf("%s (%s): window median luminance %.1f, other faces %.1f\n", fp.id.c_str(),
                  fp.facade_kind.c_str(), window, wall);
      EXPECT_LT(window, 0.6 * wall);
    }
  }
  ASSERT_EQ(differences.size(), 3u) << "planar, curved and noisy façades";
  for (auto& [kind, d] : differences) {
    std::sort(d.begin(), d.end());
    const double median = d[d.size() / 2], p99 = d[d.size() * 99 / 100], worst = d.back();
    std::printf(
        "%s: %zu components, %zu faces: colour difference median %.2f, 99%% %.2f, "
        "max %.2f (of 255)\n",
        kind.c_str(), fused[kind], d.size(), median, p99, worst);
    EXPECT_GT(fused[kind], 10u) << kind;
    // Measured (seed 1): median 0.04 / 0.19 / 0.11, 99% 1.9 / 6.7 / 5.7, max 5.4 / 12.5 /
    // 17.3 on planar / curved / noisy façades; the differences are the deformed
    // component's centroid against its projection, at the openings' sharp edges.
    EXPECT_LT(median, 0.5) << kind;
    EXPECT_LT(p99, 12.0) << kind;
    EXPECT_LT(worst, 30.0) << kind;
  }
}

}  // namespace
}  // namespace semanticmesh::fusion
