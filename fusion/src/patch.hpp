#pragma once
// Step 3: the supporting patch U around the seed, by radius, as a
// local copy (internal to fusion). Cost: the patch's size times a log.

#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "semanticmesh/fusion/parameterize.hpp"
#include "semanticmesh/mesh/mesh.hpp"

namespace semanticmesh::fusion::detail {

struct Patch {
  std::vector<FaceIndex> faces;                 // local face id -> mesh face
  std::vector<VertexIndex> vertices;            // local vertex id -> mesh vertex
  std::unordered_map<uint32_t, int32_t> local;  // mesh vertex index -> local id
  PatchGeometry geometry;                       // positions and triangles in local ids
  std::vector<std::array<Vec2, 3>> face_uv;     // per local face corner (NaN: none)
  int boundary_loops = 0;
  // A disk with holes (V - E + F = 2 - loops, no handles): what the parameterization
  // needs. The faces under a component are left out of the patch, so around a component
  // the patch is a ring; the mesh's own holes nearby add loops.
  bool is_planar = false;
};

// The faces within `radius` of `centre`, connected across edges to `seed_face` (which
// holds `seed_point`, the parameterization's seed), leaving out the faces in `excluded`
// (mesh face indices; may be null).
Patch select_patch(const Mesh& mesh, FaceIndex seed_face, const Vec3& seed_point,
                   const Vec3& centre, double radius,
                   const std::unordered_set<uint32_t>* excluded = nullptr);

Vec3 face_normal(const SurfaceMesh& sm, FaceIndex f);

// RMS distance of `points` from the quadratic height field h(x, y) over the frame
// (origin, x, y, n) that fits them best (least squares); 0 for fewer than 6 points.
double quadric_residual(const std::vector<Vec3>& points, const Vec3& origin, const Vec3& x,
                        const Vec3& y, const Vec3& n);

}  // namespace semanticmesh::fusion::detail
