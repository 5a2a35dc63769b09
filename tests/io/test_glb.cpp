// GLB writer: read back with tinygltf (the implementation in semanticmesh_io) and checked
// field by field, and every file written passes the Khronos glTF validator.

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>  // the implementation is in semanticmesh_io (stb_impl.cpp)
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "gltf_validator.hpp"
#include "io_test_helpers.hpp"
#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/io/glb.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using semanticmesh::testing::each_is;
using semanticmesh::testing::has_error;
using semanticmesh::testing::has_warning;
using semanticmesh::testing::read_text;
using semanticmesh::testing::TempDir;

constexpr double kPi = 3.14159265358979323846;

// Soup axes -> ENU: 30 degrees about up (a meridian convergence, exaggerated) after a
// horizontal scale factor, so the test sees a general linear map, not the identity.
constexpr double kScale = 1.0004;
std::array<double, 9> rotation() {
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  return {c * kScale, -s * kScale, 0, s * kScale, c * kScale, 0, 0, 0, 1};
}

// glTF (x east, y up, z south) back to the soup's coordinates.
Vec3 undo(const float* p, const Vec3& anchor) {
  const double e = p[0], n = -static_cast<double>(p[2]), u = p[1];
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  return {anchor[0] + (c * e + s * n) / kScale, anchor[1] + (-s * e + c * n) / kScale,
          anchor[2] + u};
}

// 16 x 16, a gradient: a real JPEG for the texture.
fs::path write_texture(const fs::path& path) {
  ImageRgb image(16, 16);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      uint8_t* p = image.at(x, y);
      p[0] = static_cast<uint8_t>(16 * x);
      p[1] = static_cast<uint8_t>(16 * y);
      p[2] = 128;
    }
  }
  EXPECT_TRUE(write_jpeg(path, image).empty());
  return path;
}

// A wall (two triangles, a uv seam at vertex 0) and a window in front of it: a glass
// quad without texture coordinates and a textured frame triangle. Positions far from the
// frame origin, as in a tile.
MeshSoup building(const fs::path& texture) {
  MeshSoup s;
  const Vec3 o{512.25, 734.5, 31.0};
  auto at = [&](double x, double y, double z) { return Vec3{o[0] + x, o[1] + y, o[2] + z}; };
  s.positions = {at(0, 0, 0),    at(4, 0, 0),    at(4, 0, 3),    at(0, 0, 3),
                 at(1, -0.1, 1), at(2, -0.1, 1), at(2, -0.1, 2), at(1, -0.1, 2)};
  s.texcoords = {{0, 0},         {1, 0},       {1, 0.75},   {0, 0.75},
                 {0.999, 0.001}, {0.25, 0.25}, {0.5, 0.25}, {0.5, 0.5}};
  Material facade;
  facade.name = "facade";
  facade.texture = texture.filename().string();
  facade.texture_path = texture;
  Material glass;
  glass.name = "glass";
  glass.diffuse = std::array<double, 3>{0.2, 0.3, 0.4};
  s.materials = {facade, glass};
  const int32_t wall = s.group_index("wall");
  const int32_t window = s.group_index("window_0001");
  s.groups[window].semantic = SemanticClass::Window;
  s.groups[window].instance = 1;
  s.groups[wall].semantic = SemanticClass::WallSurface;
  const Tri none{kNone, kNone, kNone};
  s.add_triangle({0, 1, 2}, 0, wall, {0, 1, 2});
  s.add_triangle({0, 2, 3}, 0, wall, {4, 2, 3});  // vertex 0 again, another uv: split
  s.add_triangle({4, 5, 6}, 1, window, none);
  s.add_triangle({4, 6, 7}, 1, window, none);
  s.add_triangle({4, 5, 6}, 0, window, {5, 6, 7});
  return s;
}

GlbOptions options_for(const MeshSoup& soup) {
  GlbOptions o;
  o.building_id = "B042";
  o.crs_text = "EPSG:32650";
  o.origin = {512000, 3456000, 0};
  const Bounds b = bounds(soup);
  for (int k = 0; k < 3; ++k)
    o.enu_origin_local[k] = 0.5 * (b.min[k] + b.max[k]);
  o.enu_rotation = rotation();
  o.component_of_group = {{"window_0001", "window"}};
  return o;
}

bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

tinygltf::Model load(const fs::path& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_bytes, nullptr);  // no decoder is compiled in
  tinygltf::Model model;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) << err;
  EXPECT_EQ(err, "");
  EXPECT_EQ(warn, "");
  return model;
}

std::string view_bytes(const tinygltf::Model& m, int view) {
  const tinygltf::BufferView& v = m.bufferViews.at(view);
  const auto* p = m.buffers.at(v.buffer).data.data() + v.byteOffset;
  return std::string(reinterpret_cast<const char*>(p), v.byteLength);
}

template <class T>
std::vector<T> accessor_values(const tinygltf::Model& m, int accessor, size_t components) {
  const tinygltf::Accessor& a = m.accessors.at(accessor);
  EXPECT_EQ(m.bufferViews.at(a.bufferView).byteStride, 0u);  // tightly packed
  const std::string bytes = view_bytes(m, a.bufferView);
  std::vector<T> out(a.count * components);
  EXPECT_GE(bytes.size(), a.byteOffset + out.size() * sizeof(T));
  std::memcpy(out.data(), bytes.data() + a.byteOffset, out.size() * sizeof(T));
  return out;
}

std::vector<uint32_t> indices(const tinygltf::Model& m, int accessor) {
  const int type = m.accessors.at(accessor).componentType;
  if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    const std::vector<uint16_t> narrow = accessor_values<uint16_t>(m, accessor, 1);
    return {narrow.begin(), narrow.end()};
  }
  EXPECT_EQ(type, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  return accessor_values<uint32_t>(m, accessor, 1);
}

// A property table STRING column, decoded through its stringOffsets.
std::vector<std::string> string_column(const tinygltf::Model& m, const tinygltf::Value& p,
                                       size_t count) {
  EXPECT_EQ(p.Get("stringOffsetType").Get<std::string>(), "UINT32");
  const std::string bytes = view_bytes(m, p.Get("values").GetNumberAsInt());
  const std::string offsets = view_bytes(m, p.Get("stringOffsets").GetNumberAsInt());
  EXPECT_EQ(offsets.size(), (count + 1) * 4);
  std::vector<uint32_t> at(count + 1);
  std::memcpy(at.data(), offsets.data(), at.size() * 4);
  EXPECT_EQ(at.back(), bytes.size());
  std::vector<std::string> out;
  for (size_t i = 0; i < count; ++i)
    out.push_back(bytes.substr(at[i], at[i + 1] - at[i]));
  return out;
}

// Every bufferView a property table names, in order.
std::vector<int> property_table_views(const tinygltf::Value& table) {
  std::vector<int> out;
  const tinygltf::Value& props = table.Get("properties");
  for (const std::string& key : props.Keys()) {
    for (const char* field : {"values", "stringOffsets", "arrayOffsets"}) {
      if (props.Get(key).Has(field)) out.push_back(props.Get(key).Get(field).GetNumberAsInt());
    }
  }
  return out;
}

uint32_t u32_at(const std::string& s, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

class GlbTest : public ::testing::Test {
 protected:
  TempDir dir;
  fs::path texture = write_texture(dir / "facade.jpg");
  MeshSoup soup = building(texture);
  GlbOptions options = options_for(soup);
  fs::path out = dir / "B042.glb";
};

TEST_F(GlbTest, WritesFeaturesPropertyTableAndExtras) {
  const Diagnostics d = write_glb(soup, out, options);
  ASSERT_TRUE(d.empty()) << (d.empty() ? "" : format(d.items()[0]));
  EXPECT_FALSE(fs::exists(out.string() + ".part"));
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);

  EXPECT_EQ(m.asset.version, "2.0");
  EXPECT_EQ(m.extensionsUsed,
            (std::vector<std::string>{"EXT_mesh_features", "EXT_structural_metadata"}));
  EXPECT_TRUE(m.extensionsRequired.empty());

  // The property table: one row per group, in group order.
  const tinygltf::Value& meta = m.extensions.at("EXT_structural_metadata");
  const tinygltf::Value& schema = meta.Get("schema");
  EXPECT_EQ(schema.Get("id").Get<std::string>(), "semanticmesh");
  const tinygltf::Value& values = schema.Get("enums").Get("Semantic").Get("values");
  EXPECT_EQ(schema.Get("enums").Get("Semantic").Get("valueType").Get<std::string>(), "UINT8");
  std::map<int, std::string> enum_names;
  for (size_t i = 0; i < values.ArrayLen(); ++i)
    enum_names[values.Get(int(i)).Get("value").GetNumberAsInt()] =
        values.Get(int(i)).Get("name").Get<std::string>();
  EXPECT_EQ(enum_names, (std::map<int, std::string>{{0, "Wall"},
                                                    {1, "Roof"},
                                                    {2, "Ground"},
                                                    {3, "Window"},
                                                    {4, "Door"},
                                                    {5, "Balcony"},
                                                    {6, "Unclassified"}}));
  const tinygltf::Value& props = schema.Get("classes").Get("building_part").Get("properties");
  EXPECT_EQ(props.Get("semantic").Get("type").Get<std::string>(), "ENUM");
  EXPECT_EQ(props.Get("semantic").Get("enumType").Get<std::string>(), "Semantic");
  for (const char* p : {"component_id", "building_id", "component"})
    EXPECT_EQ(props.Get(p).Get("type").Get<std::string>(), "STRING") << p;

  ASSERT_EQ(meta.Get("propertyTables").ArrayLen(), 1u);
  const tinygltf::Value& table = meta.Get("propertyTables").Get(0);
  EXPECT_EQ(table.Get("class").Get<std::string>(), "building_part");
  ASSERT_EQ(table.Get("count").GetNumberAsInt(), 2);  // wall, window_0001
  const tinygltf::Value& columns = table.Get("properties");
  EXPECT_EQ(view_bytes(m, columns.Get("semantic").Get("values").GetNumberAsInt()),
            std::string("\x00\x03", 2));  // Wall, Window
  EXPECT_EQ(string_column(m, columns.Get("component_id"), 2),
            (std::vector<std::string>{"wall", "window_0001"}));
  EXPECT_EQ(string_column(m, columns.Get("building_id"), 2),
            (std::vector<std::string>{"B042", "B042"}));
  EXPECT_EQ(string_column(m, columns.Get("component"), 2),
            (std::vector<std::string>{"", "window"}));
  const std::vector<int> table_views = property_table_views(table);
  EXPECT_EQ(table_views.size(), 7u);
  for (int v : table_views) {
    EXPECT_EQ(m.bufferViews[v].byteOffset % 8, 0u) << "bufferView " << v;
    EXPECT_EQ(m.bufferViews[v].target, 0) << "bufferView " << v;
  }

  // Nodes: the building's one, with the one mesh; each group's extras in the mesh's
  // extras, at its feature id.
  ASSERT_EQ(m.scenes.size(), 1u);
  ASSERT_EQ(m.scenes[0].nodes.size(), 1u);
  const tinygltf::Node& root = m.nodes.at(m.scenes[0].nodes[0]);
  EXPECT_EQ(root.name, "B042");
  EXPECT_TRUE(root.children.empty());
  ASSERT_EQ(m.meshes.size(), 1u);
  EXPECT_EQ(root.mesh, 0);
  const tinygltf::Value& features = m.meshes[0].extras.Get("features");
  ASSERT_EQ(features.ArrayLen(), 2u);
  const char* names[] = {"wall", "window_0001"};
  const char* classes[] = {"Wall", "Window"};
  const char* components[] = {"", "window"};
  for (int i = 0; i < 2; ++i) {
    const tinygltf::Value& f = features.Get(i);
    EXPECT_EQ(f.Get("class").Get<std::string>(), classes[i]);
    EXPECT_EQ(f.Get("component_id").Get<std::string>(), names[i]);
    EXPECT_EQ(f.Get("building_id").Get<std::string>(), "B042");
    EXPECT_EQ(f.Get("component").Get<std::string>(), components[i]);
  }
  const tinygltf::Value& scene = m.scenes[0].extras;
  EXPECT_EQ(scene.Get("building_id").Get<std::string>(), "B042");
  EXPECT_EQ(scene.Get("crs").Get<std::string>(), "EPSG:32650");
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(scene.Get("origin").Get(k).GetNumberAsDouble(), options.origin[k]);
    EXPECT_EQ(scene.Get("enu_anchor").Get(k).GetNumberAsDouble(), options.enu_origin_local[k]);
  }
  for (int k = 0; k < 9; ++k)
    EXPECT_EQ(scene.Get("enu_rotation").Get(k).GetNumberAsDouble(), options.enu_rotation[k]);
}

// One primitive per material - a draw call each - whatever the groups: the wall and the
// window's frame share the facade material, the window's glass has its own.
TEST_F(GlbTest, GeometryMatchesTheSoupInOnePrimitivePerMaterial) {
  ASSERT_TRUE(write_glb(soup, out, options).empty());
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);
  ASSERT_EQ(m.meshes.size(), 1u);
  const tinygltf::Mesh& mesh = m.meshes[0];

  // Its material (facade 0, glass 1), vertices (a corner of two groups is two vertices)
  // and features.
  struct Expected {
    int32_t material;
    size_t vertices;
    int features;
  };
  const std::vector<Expected> expected{{0, 8, 2}, {1, 4, 1}};
  ASSERT_EQ(mesh.primitives.size(), expected.size());
  {
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      SCOPED_TRACE("primitive " + std::to_string(p));
      const tinygltf::Primitive& prim = mesh.primitives[p];
      const Expected& want = expected[p];
      EXPECT_EQ(prim.mode, TINYGLTF_MODE_TRIANGLES);
      const std::string material_name = soup.materials[want.material].name;
      EXPECT_EQ(m.materials.at(prim.material).name, material_name);
      const size_t n = m.accessors.at(prim.attributes.at("POSITION")).count;
      EXPECT_EQ(n, want.vertices);
      EXPECT_EQ(m.accessors.at(prim.attributes.at("NORMAL")).count, n);
      EXPECT_EQ(m.accessors.at(prim.attributes.at("_FEATURE_ID_0")).count, n);
      const bool textured = want.material == 0;
      EXPECT_EQ(prim.attributes.count("TEXCOORD_0"), textured ? 1u : 0u);

      // EXT_mesh_features: the primitive's features, rows of property table 0.
      const tinygltf::Value& ids = prim.extensions.at("EXT_mesh_features").Get("featureIds");
      ASSERT_EQ(ids.ArrayLen(), 1u);
      EXPECT_EQ(ids.Get(0).Get("featureCount").GetNumberAsInt(), want.features);
      EXPECT_EQ(ids.Get(0).Get("attribute").GetNumberAsInt(), 0);
      EXPECT_EQ(ids.Get(0).Get("propertyTable").GetNumberAsInt(), 0);
      const std::vector<float> feature =
          accessor_values<float>(m, prim.attributes.at("_FEATURE_ID_0"), 1);

      // Triangles in soup order: positions back within a millimetre (after undoing the
      // ENU anchor, rotation and scale), v flipped, unit normals across the face.
      const std::vector<float> pos = accessor_values<float>(m, prim.attributes.at("POSITION"), 3);
      const std::vector<float> nrm = accessor_values<float>(m, prim.attributes.at("NORMAL"), 3);
      const std::vector<float> uv =
          textured ? accessor_values<float>(m, prim.attributes.at("TEXCOORD_0"), 2)
                   : std::vector<float>{};
      const std::vector<uint32_t> idx = indices(m, prim.indices);
      std::vector<size_t> faces;
      for (size_t f = 0; f < soup.face_count(); ++f) {
        if (soup.face_material[f] == want.material) faces.push_back(f);
      }
      ASSERT_EQ(idx.size(), 3 * faces.size());
      for (size_t t = 0; t < faces.size(); ++t) {
        const float* a = &pos[3 * idx[3 * t]];
        const float* b = &pos[3 * idx[3 * t + 1]];
        const float* c = &pos[3 * idx[3 * t + 2]];
        const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const Vec3 e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        Vec3 face_normal{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
        const double len = std::hypot(face_normal[0], face_normal[1], face_normal[2]);
        for (double& x : face_normal)
          x /= len;
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = idx[3 * t + k];
          EXPECT_EQ(feature[v], static_cast<float>(soup.face_group[faces[t]]));
          const Vec3 back = undo(&pos[3 * v], options.enu_origin_local);
          const Vec3& want_p = soup.positions[soup.triangles[faces[t]][k]];
          for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(back[i], want_p[i], 1e-3) << "face " << faces[t] << " corner " << k;
          const float* n3 = &nrm[3 * v];
          EXPECT_NEAR(std::hypot(n3[0], n3[1], n3[2]), 1.0, 1e-6);
          // Flat faces: the vertex normal is the face normal (up to orientation).
          EXPECT_NEAR(
              std::abs(n3[0] * face_normal[0] + n3[1] * face_normal[1] + n3[2] * face_normal[2]),
              1.0, 1e-5);
          if (textured) {
            const Vec2& want_uv = soup.texcoords[soup.triangle_texcoords[faces[t]][k]];
            EXPECT_FLOAT_EQ(uv[2 * v], static_cast<float>(want_uv[0]));
            EXPECT_FLOAT_EQ(uv[2 * v + 1], static_cast<float>(1.0 - want_uv[1]));
          }
        }
      }
      // The anchor keeps positions small: the building is a few metres across.
      for (float x : pos)
        EXPECT_LT(std::abs(x), 5.0f);
    }
  }
}

TEST_F(GlbTest, EmbedsTheOriginalTextureBytesAndMaterials) {
  ASSERT_TRUE(write_glb(soup, out, options).empty());
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);
  ASSERT_EQ(m.images.size(), 1u);
  ASSERT_EQ(m.textures.size(), 1u);
  EXPECT_EQ(m.images[0].mimeType, "image/jpeg");
  EXPECT_EQ(m.images[0].uri, "");
  const std::string jpeg = read_text(texture);
  EXPECT_EQ(view_bytes(m, m.images[0].bufferView), jpeg);
  EXPECT_EQ(std::string(m.images[0].image.begin(), m.images[0].image.end()), jpeg);

  ASSERT_EQ(m.materials.size(), 2u);
  const tinygltf::Material& facade = m.materials[0];
  EXPECT_EQ(facade.name, "facade");
  EXPECT_EQ(facade.pbrMetallicRoughness.baseColorTexture.index, 0);
  EXPECT_EQ(m.textures[0].source, 0);
  EXPECT_EQ(facade.pbrMetallicRoughness.baseColorFactor, (std::vector<double>{1, 1, 1, 1}));
  const tinygltf::Material& glass = m.materials[1];
  EXPECT_EQ(glass.name, "glass");
  EXPECT_EQ(glass.pbrMetallicRoughness.baseColorTexture.index, -1);
  EXPECT_EQ(glass.pbrMetallicRoughness.baseColorFactor, (std::vector<double>{0.2, 0.3, 0.4, 1}));
  for (const tinygltf::Material& mat : m.materials) {
    EXPECT_EQ(mat.pbrMetallicRoughness.metallicFactor, 0.0);
    EXPECT_EQ(mat.pbrMetallicRoughness.roughnessFactor, 1.0);
    EXPECT_TRUE(mat.doubleSided);
  }
}

TEST_F(GlbTest, ChunksAreEightByteAlignedAndOutputIsDeterministic) {
  ASSERT_TRUE(write_glb(soup, out, options).empty());
  const std::string glb = read_text(out);
  ASSERT_GE(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(u32_at(glb, 8), glb.size());
  const uint32_t json_length = u32_at(glb, 12);
  // EXT_structural_metadata: the BIN chunk starts and ends on 8-byte boundaries.
  EXPECT_EQ((20 + json_length) % 8, 0u);
  const size_t bin = 20 + json_length;
  EXPECT_EQ(glb.substr(bin + 4, 4), std::string("BIN\0", 4));
  EXPECT_EQ(u32_at(glb, bin) % 8, 0u);
  EXPECT_EQ(bin + 8 + u32_at(glb, bin), glb.size());

  ASSERT_TRUE(write_glb(soup, dir / "again.glb", options).empty());
  EXPECT_EQ(read_text(dir / "again.glb"), glb);
}

TEST_F(GlbTest, UsesTheSoupNormalsWhereGiven) {
  soup.normals = {{0, -3, 0}};  // not unit: written normalised, through the rotation
  soup.triangle_normals[2] = {0, 0, 0};
  ASSERT_TRUE(write_glb(soup, out, options).empty());
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);
  // The window's glass primitive: its first face's corners carry the soup normal, so they
  // are vertices of their own (3 + 3: the second face has none and shares none of them).
  const tinygltf::Primitive& glass = m.meshes.at(0).primitives.at(1);
  EXPECT_EQ(m.accessors.at(glass.attributes.at("POSITION")).count, 6u);
  const std::vector<float> n = accessor_values<float>(m, glass.attributes.at("NORMAL"), 3);
  // (0, -1, 0) in soup axes: south, turned 30 degrees, as glTF (x east, y up, z south).
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  EXPECT_NEAR(n[0], s, 1e-6);
  EXPECT_NEAR(n[1], 0, 1e-6);
  EXPECT_NEAR(n[2], c, 1e-6);
}

TEST_F(GlbTest, FacesWithoutGroupFormAnUnclassifiedFeature) {
  soup.add_triangle({1, 2, 5}, kNone, kNone);       // no group, no material
  soup.groups.push_back(parse_group_name("roof"));  // a group without faces: no feature
  ASSERT_TRUE(write_glb(soup, out, options).empty());
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);
  const tinygltf::Value& table =
      m.extensions.at("EXT_structural_metadata").Get("propertyTables").Get(0);
  ASSERT_EQ(table.Get("count").GetNumberAsInt(), 3);
  EXPECT_EQ(string_column(m, table.Get("properties").Get("component_id"), 3),
            (std::vector<std::string>{"wall", "window_0001", "unclassified"}));
  EXPECT_EQ(view_bytes(m, table.Get("properties").Get("semantic").Get("values").GetNumberAsInt()),
            std::string("\x00\x03\x06", 3));
  EXPECT_EQ(m.meshes.at(0).extras.Get("features").Get(2).Get("component_id").Get<std::string>(),
            "unclassified");
  // Faces without a material come first, in a primitive of glTF's default material.
  const tinygltf::Primitive& p = m.meshes.at(0).primitives.at(0);
  EXPECT_EQ(p.material, -1);
  for (float id : accessor_values<float>(m, p.attributes.at("_FEATURE_ID_0"), 1))
    EXPECT_EQ(id, 2.0f);
}

TEST_F(GlbTest, SurfacesOnlyOmitTheEmptyComponentColumn) {
  soup.face_group = {0, 0, 0, 0, 0};
  ASSERT_TRUE(write_glb(soup, out, options).empty());
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);
  const tinygltf::Value& columns =
      m.extensions.at("EXT_structural_metadata").Get("propertyTables").Get(0).Get("properties");
  EXPECT_FALSE(columns.Has("component"));  // optional, default ""; a view may not be empty
  EXPECT_TRUE(columns.Has("component_id"));
}

TEST_F(GlbTest, LargeMeshUsesThirtyTwoBitIndices) {
  MeshSoup grid = testing::grid_soup(256, 256, false, true);  // 66049 vertices
  options = options_for(grid);
  ASSERT_TRUE(write_glb(grid, out, options).empty());
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);
  size_t faces = 0, wide = 0;
  for (const tinygltf::Mesh& mesh : m.meshes) {
    for (const tinygltf::Primitive& p : mesh.primitives) {
      const tinygltf::Accessor& a = m.accessors.at(p.indices);
      faces += a.count / 3;
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ++wide;
      EXPECT_EQ(a.componentType, m.accessors.at(p.attributes.at("POSITION")).count > 65535
                                     ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT
                                     : TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    }
  }
  EXPECT_EQ(faces, grid.face_count());
  // Its two halves (groups) share a material, so one primitive: 2 x 33153 vertices (the
  // seam's 257 corners are one vertex per group), too many for 16 bits.
  ASSERT_EQ(m.meshes.size(), 1u);
  ASSERT_EQ(m.meshes[0].primitives.size(), 1u);
  EXPECT_EQ(m.accessors.at(m.meshes[0].primitives[0].attributes.at("POSITION")).count, 66306u);
  EXPECT_EQ(wide, 1u);

  ASSERT_TRUE(write_glb(soup, out, options_for(soup)).empty());  // a small building
  const tinygltf::Model small = load(out);
  for (const tinygltf::Primitive& p : small.meshes.at(0).primitives)
    EXPECT_EQ(small.accessors.at(p.indices).componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
}

TEST_F(GlbTest, EmbedsPngTexturesAsPng) {
  const uint8_t rgb[4 * 4 * 3] = {200, 10, 10, 10, 200, 10, 10, 10, 200, 90, 90, 90};
  const fs::path png = dir / "atlas.png";  // found by its bytes, not its name
  ASSERT_TRUE(stbi_write_png(png.c_str(), 4, 4, 3, rgb, 4 * 3));
  soup.materials[0].texture_path = png;
  ASSERT_TRUE(write_glb(soup, out, options).empty());
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);
  ASSERT_EQ(m.images.size(), 1u);
  EXPECT_EQ(m.images[0].mimeType, "image/png");
  EXPECT_EQ(view_bytes(m, m.images[0].bufferView), read_text(png));
}

// A texture a tile file embeds (OSGB, glTF) has no file: its bytes are embedded as given.
TEST_F(GlbTest, EmbedsATextureHeldInMemory) {
  const std::string jpeg = read_text(texture);
  soup.materials[0].texture_bytes = std::make_shared<const std::string>(jpeg);
  soup.materials[0].texture_path = dir / "not-on-disk.jpg";
  ASSERT_TRUE(write_glb(soup, out, options).empty());
  const tinygltf::Model m = load(out);
  ASSERT_EQ(m.images.size(), 1u);
  EXPECT_EQ(m.images[0].mimeType, "image/jpeg");
  EXPECT_EQ(view_bytes(m, m.images[0].bufferView), jpeg);
}

TEST_F(GlbTest, CornersWithoutTextureCoordinatesInATexturedPrimitiveAreAWarning) {
  soup.triangle_texcoords[4][2] = kNone;
  const Diagnostics d = write_glb(soup, out, options);
  EXPECT_TRUE(each_is(d, Severity::Warning, out.string(), 0));
  EXPECT_EQ(messages(d), (std::vector<std::string>{
                             "1 face corners without texture coordinates, in primitives that "
                             "need them, were given (0, 0)"}));
  EXPECT_TRUE(passes_gltf_validator(out));
}

TEST_F(GlbTest, MissingTextureIsAWarningAndTheMaterialGoesWithoutIt) {
  fs::remove(texture);
  const Diagnostics d = write_glb(soup, out, options);
  EXPECT_FALSE(d.has_errors());
  EXPECT_EQ(d.warning_count(), 1u);
  // The warning names the texture that is missing, not the GLB.
  EXPECT_TRUE(has_warning(d, texture.string(), 0,
                          "cannot open: No such file or directory; material 'facade' is "
                          "written without its texture"));
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);
  EXPECT_TRUE(m.images.empty());
  EXPECT_EQ(m.materials.at(0).pbrMetallicRoughness.baseColorTexture.index, -1);

  testing::write_text(texture, "BM not an image glTF allows");
  const Diagnostics bmp = write_glb(soup, out, options);
  EXPECT_TRUE(each_is(bmp, Severity::Warning, texture.string(), 0));
  EXPECT_EQ(messages(bmp), (std::vector<std::string>{
                               "not a JPEG or PNG file (the only texture formats glTF allows); "
                               "material 'facade' is written without its texture"}));
}

TEST_F(GlbTest, TheValidatorCatchesABrokenFile) {
  // A check that cannot fail checks nothing: a GLB cut short must not pass.
  ASSERT_TRUE(write_glb(soup, out, options).empty());
  testing::write_text(dir / "cut.glb", read_text(out).substr(0, 100));
  const ::testing::AssertionResult r = passes_gltf_validator(dir / "cut.glb");
  EXPECT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("\"numErrors\""), std::string::npos) << r.message();
}

// The messages of a write_glb that failed, each checked to be an error naming `file`.
std::vector<std::string> refused(const Diagnostics& d, const fs::path& file) {
  EXPECT_TRUE(each_is(d, Severity::Error, file.string(), 0));
  return messages(d);
}

TEST_F(GlbTest, ErrorsWriteNothing) {
  GlbOptions no_id = options;
  no_id.building_id.clear();
  EXPECT_EQ(refused(write_glb(soup, out, no_id), out),
            (std::vector<std::string>{
                "no building id given: every feature of the GLB names its building"}));

  GlbOptions singular = options;
  singular.enu_rotation = {1, 0, 0, 2, 0, 0, 0, 0, 1};
  const Diagnostics singular_d = write_glb(soup, out, singular);
  EXPECT_EQ(singular_d.error_count(), 1u);
  EXPECT_TRUE(has_error(singular_d, out.string(), 0, "the ENU rotation is singular or not finite"));

  EXPECT_EQ(refused(write_glb(MeshSoup{}, out, options), out),
            (std::vector<std::string>{"the mesh has no faces: no GLB to write"}));

  MeshSoup bad = soup;
  bad.positions[3][1] = std::nan("");
  EXPECT_EQ(refused(write_glb(bad, out, options), out),
            (std::vector<std::string>{"vertex 4 has a non-finite coordinate"}));

  MeshSoup latin1 = soup;
  latin1.groups[0].name =
      "fa\xe7"
      "ade";
  EXPECT_EQ(refused(write_glb(latin1, out, options), out),
            (std::vector<std::string>{"group name 'fa?ade' is not valid UTF-8 text"}));

  const Diagnostics no_dir = write_glb(soup, dir / "none" / "b.glb", options);
  EXPECT_EQ(no_dir.error_count(), 1u);
  EXPECT_TRUE(has_error(no_dir, (dir / "none" / "b.glb").string(), 0,
                        "cannot write: No such file or directory"));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "none"));
}

TEST_F(GlbTest, FarFromTheAnchorIsAWarning) {
  options.enu_origin_local = {-20000, 0, 0};
  const Diagnostics d = write_glb(soup, out, options);
  EXPECT_FALSE(d.has_errors());
  EXPECT_TRUE(has_warning(d, out.string(), 0,
                          "m from the ENU anchor, where float32 keeps less than a millimetre"));
}

// What a level of detail is made from: a written GLB read back, its features the groups.
TEST_F(GlbTest, ReadsBackItsFeaturesAsGroups) {
  // Two buildings' groups in one content, one name in both (each building has its wall).
  const int32_t other_wall = static_cast<int32_t>(soup.groups.size());
  soup.groups.push_back(soup.groups[soup.group_index("wall")]);
  soup.face_group[1] = other_wall;
  options.group_features = {{"B042", ""}, {"B042", "window"}, {"B043", ""}};
  ASSERT_FALSE(write_glb(soup, out, options).has_errors());
  EXPECT_TRUE(passes_gltf_validator(out));

  const Result<GlbContent> back = read_glb(out);
  ASSERT_TRUE(back.ok()) << format(back.diagnostics.items().front());
  const MeshSoup& s = back->soup;
  ASSERT_EQ(s.groups.size(), 3u);
  EXPECT_EQ(s.groups[0].name, "wall");
  EXPECT_EQ(s.groups[0].semantic, SemanticClass::WallSurface);
  EXPECT_EQ(s.groups[1].name, "window_0001");
  EXPECT_EQ(s.groups[1].semantic, SemanticClass::Window);
  EXPECT_EQ(s.groups[1].instance, 1);
  EXPECT_EQ(s.groups[2].name, "wall");
  EXPECT_EQ(back->group_features,
            (std::vector<GlbGroupFeature>{{"B042", ""}, {"B042", "window"}, {"B043", ""}}));
  // The writer's anchor, which takes the positions back to the soup's coordinates.
  ASSERT_TRUE(back->anchor.has_value());
  EXPECT_EQ(back->anchor->origin, options.origin);
  EXPECT_EQ(back->anchor->enu_origin_local, options.enu_origin_local);
  EXPECT_EQ(back->anchor->enu_rotation, options.enu_rotation);
  // Every face back in its own group, with as much area (primitives reorder faces).
  ASSERT_EQ(s.face_count(), soup.face_count());
  std::vector<double> area(3, 0.0), expected(3, 0.0);
  for (size_t f = 0; f < soup.face_count(); ++f) {
    ASSERT_NE(s.face_group[f], kNone);
    area[s.face_group[f]] += triangle_area(s, f);
    expected[soup.face_group[f]] += triangle_area(soup, f);
  }
  for (int g = 0; g < 3; ++g)
    EXPECT_NEAR(area[g], expected[g], 1e-3 * expected[g]) << g;  // enu_rotation scales a little
}

TEST_F(GlbTest, GroupFeaturesMustBeOnePerGroup) {
  options.group_features = {{"B042", ""}};
  const Diagnostics d = write_glb(soup, out, options);
  EXPECT_TRUE(has_error(d, out.string(), 0, "1 group features for 2 groups: one each, or none"));
  EXPECT_FALSE(fs::exists(out));
}

// Point 3 of issue 24: the compressed GLB reads back as the plain one, within the
// quantization step, with its features; and it is much smaller.
TEST_F(GlbTest, MeshoptCompressionReadsBackWithinItsQuantizationStep) {
  MeshSoup grid = testing::grid_soup(120, 80, /*uv=*/true, /*groups=*/true);
  for (Vec3& p : grid.positions)
    p[2] = 0.3 * std::sin(p[0] * 0.7) * std::cos(p[1] * 0.4);  // not flat
  GlbOptions o = options_for(grid);
  o.component_of_group.clear();
  const fs::path plain = dir / "plain.glb", packed = dir / "packed.glb";
  ASSERT_FALSE(write_glb(grid, plain, o).has_errors());
  o.compression = GlbOptions::Compression::Meshopt;
  ASSERT_FALSE(write_glb(grid, packed, o).has_errors());
  EXPECT_TRUE(passes_gltf_validator(packed));
  {
    // tinygltf cannot load the fallback buffer (it has no bytes); the JSON says enough.
    const std::string bytes = read_text(packed);
    const nlohmann::json j = nlohmann::json::parse(bytes.substr(20, u32_at(bytes, 12)));
    EXPECT_EQ(j["extensionsRequired"],
              nlohmann::json({"KHR_mesh_quantization", "EXT_meshopt_compression"}));
    EXPECT_TRUE(j["buffers"][1]["extensions"]["EXT_meshopt_compression"]["fallback"].get<bool>());
    EXPECT_FALSE(j["buffers"][1].contains("uri"));
  }
  EXPECT_LT(fs::file_size(packed), fs::file_size(plain) / 2)
      << fs::file_size(packed) << " bytes against " << fs::file_size(plain);

  const Result<GlbContent> a = read_glb(plain), b = read_glb(packed);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->soup.face_count(), b->soup.face_count());
  EXPECT_EQ(a->soup.groups, b->soup.groups);
  EXPECT_EQ(a->group_features, b->group_features);
  // Every vertex within the grid's step (the box's longest side, 120 m, / 65535) of one
  // of the plain GLB's; a sample of them, brute force.
  const double step = 120.0 * 1.0004 / 65535;
  for (size_t i = 0; i < b->soup.positions.size(); i += 97) {
    double best = 1e9;
    for (const Vec3& p : a->soup.positions)
      best = std::min(best, norm(sub(p, b->soup.positions[i])));
    EXPECT_LE(best, step) << i;
  }
  // Each group keeps its area.
  std::vector<double> area_a(a->soup.groups.size()), area_b(b->soup.groups.size());
  for (size_t f = 0; f < a->soup.face_count(); ++f) {
    area_a[a->soup.face_group[f]] += triangle_area(a->soup, f);
    area_b[b->soup.face_group[f]] += triangle_area(b->soup, f);
  }
  for (size_t g = 0; g < area_a.size(); ++g)
    EXPECT_NEAR(area_b[g], area_a[g], 1e-3 * area_a[g]) << g;
}

TEST_F(GlbTest, WebpTexturesReadBackAsTheirImage) {
  options.texture_format = GlbOptions::TextureFormat::Webp;
  options.texture_quality = 90;
  ASSERT_FALSE(write_glb(soup, out, options).has_errors());
  EXPECT_TRUE(passes_gltf_validator(out));
  const tinygltf::Model m = load(out);
  EXPECT_NE(std::find(m.extensionsRequired.begin(), m.extensionsRequired.end(), "EXT_texture_webp"),
            m.extensionsRequired.end());
  ASSERT_EQ(m.images.size(), 1u);
  EXPECT_EQ(m.images[0].mimeType, "image/webp");
  // Read back (WebP decoded, kept as PNG): the 16 x 16 gradient, within lossy error.
  const Result<GlbContent> back = read_glb(out);
  ASSERT_TRUE(back.ok());
  const Material* textured = nullptr;
  for (const Material& mat : back->soup.materials)
    if (mat.texture_bytes) textured = &mat;
  ASSERT_NE(textured, nullptr);
  Result<ImageRgb> image = decode_image(*textured->texture_bytes, "back");
  ASSERT_TRUE(image.ok());
  ASSERT_EQ(image->width, 16);
  ASSERT_EQ(image->height, 16);
  EXPECT_NEAR(image->at(12, 3)[0], 16 * 12, 24);
  EXPECT_NEAR(image->at(12, 3)[1], 16 * 3, 24);
  // Written as WebP again (a level of detail made from it): the same WebP bytes, not a
  // second lossy encoding of the decoded image.
  const fs::path again = dir / "again.glb";
  GlbOptions o = options;
  o.group_features = back->group_features;
  ASSERT_FALSE(write_glb(back->soup, again, o).has_errors());
  const tinygltf::Model n = load(again);
  ASSERT_EQ(n.images.size(), 1u);
  EXPECT_TRUE(view_bytes(n, n.images[0].bufferView) == view_bytes(m, m.images[0].bufferView));
}

}  // namespace
}  // namespace semanticmesh::io
