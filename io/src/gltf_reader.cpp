#include "gltf_reader.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "gltf_features.hpp"
#include "gltf_images.hpp"
#include "semanticmesh/io/tiles3d.hpp"

namespace semanticmesh::io::detail {
namespace {

namespace fs = std::filesystem;
using Matrix = Tiles3dMatrix;  // column-major, as glTF

constexpr Matrix kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

// The node's local matrix: `matrix`, else translation * rotation * scale.
Matrix local_matrix(const tinygltf::Node& node) {
  Matrix m = kIdentity;
  if (node.matrix.size() == 16) {
    for (int i = 0; i < 16; ++i)
      m[i] = node.matrix[i];
    return m;
  }
  double t[3] = {0, 0, 0}, s[3] = {1, 1, 1}, q[4] = {0, 0, 0, 1};
  if (node.translation.size() == 3) std::memcpy(t, node.translation.data(), sizeof t);
  if (node.scale.size() == 3) std::memcpy(s, node.scale.data(), sizeof s);
  if (node.rotation.size() == 4) std::memcpy(q, node.rotation.data(), sizeof q);
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                       2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                       2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row)
      m[col * 4 + row] = r[col * 3 + row] * s[col];
  }
  m[12] = t[0], m[13] = t[1], m[14] = t[2];
  return m;
}

double normalized(double v, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return std::max(v / 127.0, -1.0);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return v / 255.0;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return std::max(v / 32767.0, -1.0);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return v / 65535.0;
    default:
      return v;
  }
}

double component(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// Accessor `index` as doubles, `components` per element; integer components as their
// values, or in [0, 1] / [-1, 1] when normalized (KHR_mesh_quantization uses both).
// False with `problem` set when the accessor does not fit its buffer.
bool read_accessor(const tinygltf::Model& model, int index, int components,
                   std::vector<double>& out, std::string& problem) {
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
    problem = "accessor " + std::to_string(index) + " does not exist";
    return false;
  }
  const tinygltf::Accessor& a = model.accessors[index];
  const std::string who = "accessor " + std::to_string(index);
  const int size = tinygltf::GetComponentSizeInBytes(a.componentType);
  if (size <= 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_INT ||
      a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE) {
    problem = who + " has an invalid componentType " + std::to_string(a.componentType);
    return false;
  }
  if (tinygltf::GetNumComponentsInType(a.type) != components) {
    problem = who + " has " + std::to_string(tinygltf::GetNumComponentsInType(a.type)) +
              " components per element, expected " + std::to_string(components);
    return false;
  }
  if (a.sparse.isSparse) {
    problem = who + " is sparse, which is not supported";
    return false;
  }
  out.assign(a.count * components, 0.0);  // no bufferView: zeros, as glTF says
  if (a.bufferView < 0) return true;
  if (static_cast<size_t>(a.bufferView) >= model.bufferViews.size()) {
    problem = who + " names bufferView " + std::to_string(a.bufferView) + ", which does not exist";
    return false;
  }
  const tinygltf::BufferView& view = model.bufferViews[a.bufferView];
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size()) {
    problem = who + "'s bufferView names a buffer that does not exist";
    return false;
  }
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  const uint64_t element = uint64_t(size) * components;
  const uint64_t stride = view.byteStride ? view.byteStride : element;
  const uint64_t end = a.count == 0 ? 0 : a.byteOffset + stride * (a.count - 1) + element;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset ||
      end > view.byteLength) {
    problem = who + " runs past its bufferView or buffer (a truncated or corrupt file)";
    return false;
  }
  const unsigned char* base = data.data() + view.byteOffset + a.byteOffset;
  for (size_t i = 0; i < a.count; ++i) {
    for (int k = 0; k < components; ++k) {
      double v = component(base + i * stride + k * size, a.componentType);
      if (a.normalized) v = normalized(v, a.componentType);
      out[i * components + k] = v;
    }
  }
  return true;
}

struct TextureTransform {
  double offset[2] = {0, 0};
  double rotation = 0;
  double scale[2] = {1, 1};
  bool any = false;
};

class SoupBuilder {
 public:
  SoupBuilder(const tinygltf::Model& model, const Vec3& center, const fs::path& file,
              Diagnostics& d)
      : model_(model), center_(center), file_(file), d_(d) {}

  void node(int index, const Matrix& parent, std::set<int>& path) {
    if (index < 0 || static_cast<size_t>(index) >= model_.nodes.size() || path.count(index)) {
      return error("node " + std::to_string(index) + " does not exist or is its own ancestor");
    }
    if (path.size() > 1000) return error("nodes nested over 1000 deep");
    const tinygltf::Node& n = model_.nodes[index];
    const Matrix m = multiply_transforms(parent, local_matrix(n));
    if (n.mesh >= 0) {
      if (static_cast<size_t>(n.mesh) >= model_.meshes.size())
        return error("node " + std::to_string(index) + " names a mesh that does not exist");
      const tinygltf::Mesh& mesh = model_.meshes[n.mesh];
      for (size_t p = 0; p < mesh.primitives.size(); ++p)
        primitive(mesh.primitives[p], m, n.mesh, p);
    }
    path.insert(index);
    for (int child : n.children)
      node(child, m, path);
    path.erase(index);
  }

  // The building_part rows as the soup's groups; false (said) when the table is corrupt.
  bool read_features(std::vector<GlbGroupFeature>& features) {
    std::string problem;
    const auto rows = read_building_parts(model_, problem);
    if (!problem.empty()) {
      error("EXT_structural_metadata: " + problem);
      return false;
    }
    if (!rows) return true;
    for (const BuildingPartRow& row : *rows) {
      SemanticGroup g = parse_group_name(row.component_id);
      g.semantic = row.semantic;
      soup_.groups.push_back(std::move(g));
      features.push_back(row.feature);
    }
    with_features_ = true;
    return true;
  }

  MeshSoup take() { return std::move(soup_); }
  bool failed() const { return failed_; }

 private:
  void error(const std::string& what) {
    failed_ = true;
    d_.error(file_.string(), 0, what);
  }

  // The soup material of glTF material `index`, made on first use.
  int32_t material(int index, int& texcoord_set, TextureTransform& tt) {
    if (index < 0 || static_cast<size_t>(index) >= model_.materials.size()) return kNone;
    const tinygltf::Material& g = model_.materials[index];
    const tinygltf::TextureInfo& base = g.pbrMetallicRoughness.baseColorTexture;
    texcoord_set = base.texCoord;
    const auto ext = base.extensions.find("KHR_texture_transform");
    if (ext != base.extensions.end()) {
      const tinygltf::Value& v = ext->second;
      auto number = [](const tinygltf::Value& x, double fallback) {
        return x.IsNumber() ? x.GetNumberAsDouble() : fallback;
      };
      for (int k = 0; k < 2; ++k) {
        if (v.Has("offset") && v.Get("offset").ArrayLen() == 2)
          tt.offset[k] = number(v.Get("offset").Get(k), 0);
        if (v.Has("scale") && v.Get("scale").ArrayLen() == 2)
          tt.scale[k] = number(v.Get("scale").Get(k), 1);
      }
      if (v.Has("rotation")) tt.rotation = number(v.Get("rotation"), 0);
      if (v.Has("texCoord") && v.Get("texCoord").IsInt())
        texcoord_set = v.Get("texCoord").Get<int>();
      tt.any = true;
    }
    const auto found = materials_.find(index);
    if (found != materials_.end()) return found->second;
    Material m;
    // Unique names (an MTL needs them); appended, not "x" + ...: GCC 12 warns falsely
    // (-Wrestrict) on operator+ with a literal on the left.
    const std::string number = std::to_string(index);
    m.name = g.name.empty() ? std::string("material_").append(number) : g.name;
    while (!names_.insert(m.name).second)
      m.name.append("_").append(number);
    const std::vector<double>& f = g.pbrMetallicRoughness.baseColorFactor;
    if (f.size() >= 3) m.diffuse = std::array<double, 3>{f[0], f[1], f[2]};
    if (base.index >= 0) {
      const int image = texture_image(model_, base.index, file_, d_);
      if (image >= 0) {
        auto cached = images_.find(image);
        if (cached == images_.end())
          cached = images_.emplace(image, gltf_image(model_, image, file_, d_)).first;
        if (cached->second.bytes) {
          m.texture = file_.stem().string() + "_img" + std::to_string(image) + "." +
                      cached->second.extension;
          m.texture_path = file_.parent_path() / m.texture;
          m.texture_bytes = cached->second.bytes;
        }
      }
    }
    soup_.materials.push_back(std::move(m));
    const int32_t k = static_cast<int32_t>(soup_.materials.size() - 1);
    materials_.emplace(index, k);
    return k;
  }

  void primitive(const tinygltf::Primitive& prim, const Matrix& m, int mesh, size_t p) {
    const std::string who =
        "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(p) + "]";
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      d_.warning(file_.string(), 0,
                 who + " is points or lines (mode " + std::to_string(prim.mode) +
                     "), not triangles; skipped",
                 Lost::Geometry);
      return;
    }
    const auto position = prim.attributes.find("POSITION");
    if (position == prim.attributes.end()) {
      d_.warning(file_.string(), 0, who + " has no POSITION; skipped", Lost::Geometry);
      return;
    }
    std::string problem;
    std::vector<double> xyz, uv, index_values;
    if (!read_accessor(model_, position->second, 3, xyz, problem))
      return error(who + ": " + problem);
    int set = 0;
    TextureTransform tt;
    const int32_t mat = material(prim.material, set, tt);
    const auto texcoord = prim.attributes.find("TEXCOORD_" + std::to_string(set));
    const bool has_uv = texcoord != prim.attributes.end();
    if (has_uv && !read_accessor(model_, texcoord->second, 2, uv, problem))
      return error(who + ": " + problem);
    const size_t count = xyz.size() / 3;
    if (has_uv && uv.size() / 2 != count)
      return error(who + ": TEXCOORD count differs from POSITION");
    std::vector<double> feature_ids;
    const auto feature = prim.attributes.find("_FEATURE_ID_0");
    if (with_features_ && feature != prim.attributes.end()) {
      if (!read_accessor(model_, feature->second, 1, feature_ids, problem))
        return error(who + ": " + problem);
      if (feature_ids.size() != count)
        return error(who + ": _FEATURE_ID_0 count differs from POSITION");
    }
    std::vector<uint32_t> corners;
    if (prim.indices >= 0) {
      if (!read_accessor(model_, prim.indices, 1, index_values, problem))
        return error(who + ": " + problem);
      const int type = model_.accessors[prim.indices].componentType;
      if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
          type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        return error(who + ": indices are not unsigned integers");
      corners.reserve(index_values.size());
      for (double v : index_values) {
        if (v >= static_cast<double>(count))
          return error(who + ": index " + std::to_string(static_cast<uint64_t>(v)) +
                       " is past its " + std::to_string(count) + " vertices");
        corners.push_back(static_cast<uint32_t>(v));
      }
    } else {
      for (size_t i = 0; i < count; ++i)
        corners.push_back(static_cast<uint32_t>(i));
    }
    const int32_t base = static_cast<int32_t>(soup_.positions.size());
    const int32_t uv_base = static_cast<int32_t>(soup_.texcoords.size());
    for (size_t i = 0; i < count; ++i) {
      const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
      const double wx = m[0] * x + m[4] * y + m[8] * z + m[12];
      const double wy = m[1] * x + m[5] * y + m[9] * z + m[13];
      const double wz = m[2] * x + m[6] * y + m[10] * z + m[14];
      // glTF's y-up -> the tile's z-up, as 3D Tiles specifies for glTF content.
      soup_.positions.push_back({wx + center_[0], -wz + center_[1], wy + center_[2]});
    }
    if (has_uv) {
      const double c = std::cos(tt.rotation), s = std::sin(tt.rotation);
      for (size_t i = 0; i < count; ++i) {
        double u = uv[2 * i], v = uv[2 * i + 1];
        if (tt.any) {
          // KHR_texture_transform: translation * rotation * scale, as the extension defines.
          const double su = u * tt.scale[0], sv = v * tt.scale[1];
          u = c * su + s * sv + tt.offset[0];
          v = -s * su + c * sv + tt.offset[1];
        }
        soup_.texcoords.push_back({u, 1.0 - v});  // glTF's origin is the top left, OBJ's not
      }
    }
    auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
      const Tri t{base + int32_t(a), base + int32_t(b), base + int32_t(c)};
      const Tri tuv = has_uv ? Tri{uv_base + int32_t(a), uv_base + int32_t(b), uv_base + int32_t(c)}
                             : Tri{kNone, kNone, kNone};
      int32_t group = kNone;
      if (!feature_ids.empty() && feature_ids[a] >= 0 &&
          feature_ids[a] < static_cast<double>(soup_.groups.size()))
        group = static_cast<int32_t>(feature_ids[a]);
      soup_.add_triangle(t, mat, group, tuv);
    };
    if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
      for (size_t i = 0; i + 2 < corners.size(); i += 3)
        add(corners[i], corners[i + 1], corners[i + 2]);
    } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 0; i + 2 < corners.size(); ++i) {
        if (i % 2 == 0)
          add(corners[i], corners[i + 1], corners[i + 2]);
        else
          add(corners[i + 1], corners[i], corners[i + 2]);
      }
    } else {
      for (size_t i = 1; i + 1 < corners.size(); ++i)
        add(corners[0], corners[i], corners[i + 1]);
    }
  }

  const tinygltf::Model& model_;
  Vec3 center_;
  const fs::path& file_;
  Diagnostics& d_;
  MeshSoup soup_;
  std::map<int, int32_t> materials_;  // glTF material -> soup material
  std::map<int, GltfImage> images_;   // glTF image -> its bytes, shared by materials
  std::set<std::string> names_;
  bool with_features_ = false;
  bool failed_ = false;
};

}  // namespace

MeshSoup gltf_to_soup(const tinygltf::Model& model, const Vec3& center, const fs::path& file,
                      Diagnostics& d, std::vector<GlbGroupFeature>* features) {
  SoupBuilder builder(model, center, file, d);
  if (features && !builder.read_features(*features)) return builder.take();
  std::vector<int> roots;
  const int scene = model.defaultScene >= 0 ? model.defaultScene : model.scenes.empty() ? -1 : 0;
  if (scene >= 0 && static_cast<size_t>(scene) < model.scenes.size()) {
    roots = model.scenes[scene].nodes;
  } else {
    // No scene: every node that is nobody's child, so a tile without one still reads.
    std::vector<bool> child(model.nodes.size(), false);
    for (const tinygltf::Node& n : model.nodes) {
      for (int c : n.children) {
        if (c >= 0 && static_cast<size_t>(c) < child.size()) child[c] = true;
      }
    }
    for (size_t i = 0; i < child.size(); ++i) {
      if (!child[i]) roots.push_back(static_cast<int>(i));
    }
  }
  std::set<int> path;
  for (int root : roots) {
    builder.node(root, kIdentity, path);
    if (builder.failed()) break;
  }
  return builder.take();
}

}  // namespace semanticmesh::io::detail
