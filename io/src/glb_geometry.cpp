#include "glb_geometry.hpp"

#include <cmath>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>

#include "glb_buffer.hpp"
#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::io::detail {

namespace {

Vec3 mul(const std::array<double, 9>& m, const Vec3& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

// ENU -> glTF: x east, y up, z south.
Vec3 y_up(const Vec3& enu) {
  return {enu[0], enu[2], -enu[1]};
}

// Unit length, or empty for a zero or non-finite vector.
std::optional<Vec3> unit_or_none(const Vec3& v) {
  const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(len > 0) || !std::isfinite(len)) return std::nullopt;
  return Vec3{v[0] / len, v[1] / len, v[2] / len};
}

uint64_t pair_key(int32_t a, int32_t b) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

struct Corner {
  int32_t position, texcoord, normal, feature;
  bool operator==(const Corner&) const = default;
};
struct CornerHash {
  size_t operator()(const Corner& c) const {
    return std::hash<uint64_t>()(pair_key(c.position, c.texcoord)) ^
           (std::hash<uint64_t>()(pair_key(c.normal, c.feature)) * 0x9E3779B97F4A7C15ull);
  }
};

// Area-weighted face normals summed per (feature, position), in soup axes.
std::unordered_map<uint64_t, Vec3> vertex_normals(const MeshSoup& soup,
                                                  const std::vector<int32_t>& face_feature) {
  std::unordered_map<uint64_t, Vec3> sums;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const Tri& t = soup.triangles[f];
    const Vec3 n = cross(sub(soup.positions[t[1]], soup.positions[t[0]]),
                         sub(soup.positions[t[2]], soup.positions[t[0]]));
    for (int k = 0; k < 3; ++k) {
      Vec3& s = sums[pair_key(face_feature[f], t[k])];
      for (int i = 0; i < 3; ++i)
        s[i] += n[i];
    }
  }
  return sums;
}

}  // namespace

std::optional<GlbTransform> GlbTransform::create(const Vec3& anchor,
                                                 const std::array<double, 9>& m) {
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  double scale = 1;  // product of the row lengths: |det| relative to it is scale-free
  for (int r = 0; r < 3; ++r)
    scale *=
        std::sqrt(m[3 * r] * m[3 * r] + m[3 * r + 1] * m[3 * r + 1] + m[3 * r + 2] * m[3 * r + 2]);
  if (!std::isfinite(det) || !std::isfinite(scale) || !(std::abs(det) > 1e-9 * scale))
    return std::nullopt;
  for (double a : anchor) {
    if (!std::isfinite(a)) return std::nullopt;
  }
  GlbTransform t;
  t.anchor_ = anchor;
  t.m_ = m;
  // (M^-1)^T = cofactor matrix / det.
  t.normal_m_ = {(m[4] * m[8] - m[5] * m[7]) / det, (m[5] * m[6] - m[3] * m[8]) / det,
                 (m[3] * m[7] - m[4] * m[6]) / det, (m[2] * m[7] - m[1] * m[8]) / det,
                 (m[0] * m[8] - m[2] * m[6]) / det, (m[1] * m[6] - m[0] * m[7]) / det,
                 (m[1] * m[5] - m[2] * m[4]) / det, (m[2] * m[3] - m[0] * m[5]) / det,
                 (m[0] * m[4] - m[1] * m[3]) / det};
  return t;
}

Vec3 GlbTransform::position(const Vec3& p) const {
  return y_up(mul(m_, sub(p, anchor_)));
}

Vec3 GlbTransform::normal(const Vec3& n) const {
  return y_up(mul(normal_m_, n));
}

std::vector<GlbPrimitive> build_primitives(const MeshSoup& soup,
                                           const std::vector<int32_t>& face_feature,
                                           const GlbTransform& transform,
                                           const std::vector<bool>& textured_material) {
  // Which primitives exist (one per material), and which need texture coordinates.
  std::map<int32_t, bool> needs_uv;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const int32_t m = soup.face_material[f];
    bool& uv = needs_uv[m];
    const Tri& t = soup.triangle_texcoords[f];
    uv = uv || (m != kNone && textured_material[m]) || t[0] != kNone || t[1] != kNone ||
         t[2] != kNone;
  }
  std::vector<GlbPrimitive> out;
  std::map<int32_t, size_t> index;
  for (const auto& [material, uv] : needs_uv) {
    index[material] = out.size();
    GlbPrimitive p;
    p.material = material;
    out.push_back(std::move(p));
  }

  const std::unordered_map<uint64_t, Vec3> smooth = vertex_normals(soup, face_feature);
  std::vector<std::unordered_map<Corner, uint32_t, CornerHash>> vertex_of(out.size());
  std::vector<std::set<int32_t>> features_of(out.size());
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const size_t pi = index[soup.face_material[f]];
    GlbPrimitive& prim = out[pi];
    const bool with_uv = needs_uv[prim.material];
    const int32_t feature = face_feature[f];
    features_of[pi].insert(feature);
    for (int k = 0; k < 3; ++k) {
      const Corner c{soup.triangles[f][k], soup.triangle_texcoords[f][k],
                     soup.triangle_normals[f][k], feature};
      auto [it, added] =
          vertex_of[pi].try_emplace(c, static_cast<uint32_t>(prim.positions.size() / 3));
      prim.indices.push_back(it->second);
      if (!added) continue;

      const Vec3 p = transform.position(soup.positions[c.position]);
      for (double x : p)
        prim.positions.push_back(static_cast<float>(x));
      prim.feature_ids.push_back(static_cast<float>(feature));

      std::optional<Vec3> n;
      if (c.normal != kNone) n = unit_or_none(transform.normal(soup.normals[c.normal]));
      // No usable normal of its own: the smooth one of its group; up when even that is
      // zero (a vertex of degenerate faces only), since glTF requires unit normals.
      if (!n) n = unit_or_none(transform.normal(smooth.at(pair_key(feature, c.position))));
      for (double x : n.value_or(Vec3{0, 1, 0}))
        prim.normals.push_back(static_cast<float>(x));

      if (!with_uv) continue;
      if (c.texcoord == kNone) {
        ++prim.corners_without_uv;
        prim.texcoords.insert(prim.texcoords.end(), {0.0f, 0.0f});
      } else {
        const Vec2& uv = soup.texcoords[c.texcoord];
        prim.texcoords.push_back(static_cast<float>(uv[0]));
        prim.texcoords.push_back(static_cast<float>(1.0 - uv[1]));
      }
    }
  }
  for (size_t pi = 0; pi < out.size(); ++pi)
    out[pi].feature_count = features_of[pi].size();
  return out;
}

tinygltf::Primitive append_primitive(tinygltf::Model& model, const GlbPrimitive& primitive,
                                     int material) {
  using Object = tinygltf::Value::Object;
  const size_t vertices = primitive.positions.size() / 3;
  tinygltf::Primitive out;
  out.mode = TINYGLTF_MODE_TRIANGLES;
  out.material = material;
  out.attributes["POSITION"] = append_float_accessor(model, primitive.positions, 3);
  out.attributes["NORMAL"] = append_float_accessor(model, primitive.normals, 3);
  if (!primitive.texcoords.empty())
    out.attributes["TEXCOORD_0"] = append_float_accessor(model, primitive.texcoords, 2);
  // FLOAT holds feature ids exactly up to 2^24 (write_glb checks the count) and keeps
  // every element 4-byte aligned, as glTF requires of vertex attributes.
  out.attributes["_FEATURE_ID_0"] = append_float_accessor(model, primitive.feature_ids, 1);
  out.indices = append_index_accessor(model, primitive.indices, static_cast<uint32_t>(vertices));

  // featureCount is the number of distinct ids in the attribute (EXT_mesh_features); the
  // ids index the property table's rows.
  Object feature_id{{"featureCount", tinygltf::Value(static_cast<int>(primitive.feature_count))},
                    {"attribute", tinygltf::Value(0)},
                    {"propertyTable", tinygltf::Value(0)}};
  out.extensions["EXT_mesh_features"] = tinygltf::Value(
      Object{{"featureIds", tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(feature_id)})}});
  return out;
}

}  // namespace semanticmesh::io::detail
