#pragma once
// The geometry of a GLB (internal to io): soup coordinates to glTF's ENU-anchored y-up
// axes, and one primitive's vertex arrays per material, corners split where their
// attributes or features differ.

#include <tiny_gltf.h>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io::detail {

// p -> M * (p - anchor), then ENU (east, north, up) -> glTF (east, up, -north): glTF is
// y-up and 3D Tiles turns its content's y-up into the tile's z-up.
class GlbTransform {
 public:
  // Empty when `m` (row-major) is singular or not finite.
  static std::optional<GlbTransform> create(const Vec3& anchor, const std::array<double, 9>& m);
  Vec3 position(const Vec3& p) const;
  // Normals go through M's inverse transpose (M need not be a rotation); not normalised.
  Vec3 normal(const Vec3& n) const;

 private:
  Vec3 anchor_{0, 0, 0};
  std::array<double, 9> m_{};
  std::array<double, 9> normal_m_{};
};

struct GlbPrimitive {
  int32_t material = kNone;        // soup material index
  std::vector<float> positions;    // x, y, z per vertex
  std::vector<float> normals;      // unit length
  std::vector<float> texcoords;    // u, 1 - v per vertex; empty when none is needed
  std::vector<float> feature_ids;  // the vertex's feature (group), exact in float to 2^24
  size_t feature_count = 0;        // distinct features among them
  std::vector<uint32_t> indices;
  size_t corners_without_uv = 0;  // given (0, 0) in a primitive with texcoords
};

// One primitive per material (kNone first), its faces in soup order: one draw call each,
// the features (groups) told apart by their vertices' _FEATURE_ID_0, a corner shared by
// two features split in two. A primitive has texcoords when a corner of it has one or its
// material is textured (textured_material[m]), since a textured material needs TEXCOORD_0.
std::vector<GlbPrimitive> build_primitives(const MeshSoup& soup,
                                           const std::vector<int32_t>& face_feature,
                                           const GlbTransform& transform,
                                           const std::vector<bool>& textured_material);

// KHR_mesh_quantization's grid for a mesh's positions (glTF axes): q = round((p - origin)
// / step) in 0..65535; the mesh's node scales by step and translates by origin.
struct Quantization {
  std::array<double, 3> origin{0, 0, 0};
  double step = 1;
};
// The grid over every primitive's positions: their box's low corner, its longest side
// in 65535 steps.
Quantization quantization_of(const std::vector<GlbPrimitive>& primitives);

// A bufferView EXT_meshopt_compression may hold: vertex data (ATTRIBUTES) or triangle
// indices (TRIANGLES), `count` elements of `stride` bytes.
struct MeshoptView {
  int view = -1;
  bool indices = false;
  size_t stride = 0, count = 0;
};

// Adds the primitive's accessors (POSITION, NORMAL, TEXCOORD_0, _FEATURE_ID_0, indices)
// and its EXT_mesh_features, pointing at property table 0. `material` is the glTF index
// or -1 (glTF's default material). With `quantized`, positions are UNSIGNED_SHORT on that
// grid, normals normalized BYTE (each padded to 4-byte elements), texture coordinates
// normalized UNSIGNED_SHORT when all are in [0, 1] (else float), indices are put in
// vertex-cache order, and the views meshopt can compress are added to `views`.
tinygltf::Primitive append_primitive(tinygltf::Model& model, const GlbPrimitive& primitive,
                                     int material, const Quantization* quantized = nullptr,
                                     std::vector<MeshoptView>* views = nullptr);

}  // namespace semanticmesh::io::detail
