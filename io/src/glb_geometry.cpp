#include "glb_geometry.hpp"

#include <meshoptimizer.h>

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

Quantization quantization_of(const std::vector<GlbPrimitive>& primitives) {
  std::array<double, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (const GlbPrimitive& p : primitives) {
    for (size_t i = 0; i < p.positions.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], static_cast<double>(p.positions[i]));
      hi[i % 3] = std::max(hi[i % 3], static_cast<double>(p.positions[i]));
    }
  }
  Quantization q;
  if (!(lo[0] <= hi[0])) return q;  // no positions
  q.origin = lo;
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  q.step = extent > 0 ? extent / 65535.0 : 1.0;
  return q;
}

namespace {

// `a` (its min and max, when it has them) completed with quantized `data` as a vertex
// attribute of `count` elements `stride` bytes apart, appended; returns its index.
template <class T>
int append_quantized_accessor(tinygltf::Model& model, tinygltf::Accessor a,
                              const std::vector<T>& data, int stride, int component_type,
                              bool normalized, int type, size_t count) {
  a.bufferView = append_buffer_view(model, data, TINYGLTF_TARGET_ARRAY_BUFFER);
  model.bufferViews[a.bufferView].byteStride = stride;
  a.componentType = component_type;
  a.normalized = normalized;
  a.type = type;
  a.count = count;
  model.accessors.push_back(std::move(a));
  return static_cast<int>(model.accessors.size()) - 1;
}

// Positions on the grid as UNSIGNED_SHORT x 4 (the fourth 0: meshopt wants elements of a
// multiple of 4 bytes), min and max the stored integers.
int append_quantized_positions(tinygltf::Model& model, const std::vector<float>& xyz,
                               const Quantization& q) {
  std::vector<uint16_t> data(xyz.size() / 3 * 4, 0);
  tinygltf::Accessor a;
  a.minValues.assign(3, 65535);
  a.maxValues.assign(3, 0);
  for (size_t v = 0; v < xyz.size() / 3; ++v) {
    for (int k = 0; k < 3; ++k) {
      const double t = std::round((xyz[3 * v + k] - q.origin[k]) / q.step);
      const auto u = static_cast<uint16_t>(std::clamp(t, 0.0, 65535.0));
      data[4 * v + k] = u;
      a.minValues[k] = std::min(a.minValues[k], static_cast<double>(u));
      a.maxValues[k] = std::max(a.maxValues[k], static_cast<double>(u));
    }
  }
  return append_quantized_accessor(model, std::move(a), data, 8,
                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, false,
                                   TINYGLTF_TYPE_VEC3, xyz.size() / 3);
}

// Unit normals as normalized BYTE x 4 (the fourth 0).
int append_quantized_normals(tinygltf::Model& model, const std::vector<float>& xyz) {
  std::vector<int8_t> data(xyz.size() / 3 * 4, 0);
  for (size_t v = 0; v < xyz.size() / 3; ++v) {
    for (int k = 0; k < 3; ++k)
      data[4 * v + k] =
          static_cast<int8_t>(std::clamp(std::round(xyz[3 * v + k] * 127.0), -127.0, 127.0));
  }
  return append_quantized_accessor(model, {}, data, 4, TINYGLTF_COMPONENT_TYPE_BYTE, true,
                                   TINYGLTF_TYPE_VEC3, xyz.size() / 3);
}

// Texture coordinates in [0, 1] as normalized UNSIGNED_SHORT x 2 (a 65535th of the image:
// a thirtieth of a texel of a 2048 texture); -1 when one is outside (kept as float).
int append_quantized_texcoords(tinygltf::Model& model, const std::vector<float>& uv) {
  for (float x : uv) {
    if (!(x >= 0.0f && x <= 1.0f)) return -1;
  }
  std::vector<uint16_t> data(uv.size());
  for (size_t i = 0; i < uv.size(); ++i)
    data[i] = static_cast<uint16_t>(std::lround(static_cast<double>(uv[i]) * 65535.0));
  return append_quantized_accessor(model, {}, data, 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, true,
                                   TINYGLTF_TYPE_VEC2, uv.size() / 2);
}

}  // namespace

tinygltf::Primitive append_primitive(tinygltf::Model& model, const GlbPrimitive& primitive,
                                     int material, const Quantization* quantized,
                                     std::vector<MeshoptView>* views) {
  using Object = tinygltf::Value::Object;
  const size_t vertices = primitive.positions.size() / 3;
  tinygltf::Primitive out;
  out.mode = TINYGLTF_MODE_TRIANGLES;
  out.material = material;
  auto compressible = [&](int accessor, size_t stride) {
    if (views) views->push_back({model.accessors[accessor].bufferView, false, stride, vertices});
    return accessor;
  };
  if (quantized) {
    out.attributes["POSITION"] =
        compressible(append_quantized_positions(model, primitive.positions, *quantized), 8);
    out.attributes["NORMAL"] = compressible(append_quantized_normals(model, primitive.normals), 4);
  } else {
    out.attributes["POSITION"] = append_float_accessor(model, primitive.positions, 3);
    out.attributes["NORMAL"] = append_float_accessor(model, primitive.normals, 3);
  }
  if (!primitive.texcoords.empty()) {
    const int q = quantized ? append_quantized_texcoords(model, primitive.texcoords) : -1;
    out.attributes["TEXCOORD_0"] =
        q >= 0 ? compressible(q, 4) : append_float_accessor(model, primitive.texcoords, 2);
    if (quantized && q < 0) compressible(out.attributes["TEXCOORD_0"], 8);
  }
  // FLOAT holds feature ids exactly up to 2^24 (write_glb checks the count) and keeps
  // every element 4-byte aligned, as glTF requires of vertex attributes.
  out.attributes["_FEATURE_ID_0"] = append_float_accessor(model, primitive.feature_ids, 1);
  if (quantized) {
    compressible(out.attributes["_FEATURE_ID_0"], 4);
    // Vertex-cache order: what meshopt's index codec compresses best (and GPUs draw fastest).
    std::vector<uint32_t> ordered(primitive.indices.size());
    meshopt_optimizeVertexCache(ordered.data(), primitive.indices.data(), primitive.indices.size(),
                                vertices);
    out.indices = append_index_accessor(model, ordered, static_cast<uint32_t>(vertices));
    const tinygltf::Accessor& a = model.accessors[out.indices];
    if (views)
      views->push_back({a.bufferView, true,
                        a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2u : 4u,
                        ordered.size()});
  } else {
    out.indices = append_index_accessor(model, primitive.indices, static_cast<uint32_t>(vertices));
  }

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
