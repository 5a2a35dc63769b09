#pragma once
// Geodesic-vector parameterization of a patch (method.md step 4, the paper's section 3.2,
// eqs. 2-5): the patch is flattened to the seed's tangent plane by accumulating edge
// vectors transported along geodesic paths, each vertex visited in order of distance from
// the seed and fed by all its already-visited neighbours (multi-path weighting).
// Linear, one pass, no energy minimisation. CGAL-free: the patch comes as a local copy.
// Thread safety: free functions over their arguments.

#include <limits>
#include <vector>

#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::fusion {

// A patch as parameterization needs it: local vertex ids 0..n-1.
struct PatchGeometry {
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;  // consistently oriented; normals follow the right-hand rule
  int32_t seed = 0;            // vertex 1 of the paper: where the seed frame sits
  // The seed frame F_1: its tangent x axis (projected on the seed's tangent plane before
  // use); y = normal × x. Callers pass the component's width direction, so u = (x, y)
  // lines up with the component's own axes.
  Vec3 x_axis{1, 0, 0};
  // Optional frames: per vertex unit normals to build the tangent frames from (the fusion
  // passes normals smoothed at the component's scale); empty: area-weighted vertex normals.
  std::vector<Vec3> normals;
  // Optional: the seed frame's normal (the fusion passes the rim's supporting plane, a
  // robust fit over the ring); zero: the seed's own normal.
  Vec3 seed_normal{0, 0, 0};
};

struct ParameterizeOptions {
  enum class Paths { MultiPath, ShortestPath };
  Paths paths = Paths::MultiPath;  // ShortestPath: eq. 3 along one Dijkstra path (baseline)
  // Weight of the normal-agreement term of eq. 5 (0: path length alone).
  double curvature_weight = 1.0;
  // v_{a,b}: the edge projected on a's tangent plane, rescaled to the edge's 3D length,
  // by at most this factor. Rescaling keeps lengths along a surface whose normals are its
  // own (infinity: always, the paper's reading). With frames smoothed at the component's
  // scale an edge of a dent's reveal or of a noisy zig-zag is steep to its frame, and
  // rescaling it in full would unroll the dent's depth into the plane: the fusion caps
  // it (1.1: edges within 25 degrees of the frame keep their length).
  double max_stretch = std::numeric_limits<double>::infinity();
};

// u_k = v_{1,k} expressed in F_1, for every patch vertex (the seed maps to (0, 0)).
// Vertices not connected to the seed get NaN coordinates.
std::vector<Vec2> parameterize_geodesic_vectors(const PatchGeometry& patch,
                                                const ParameterizeOptions& options = {});

// Area-weighted vertex normals of a patch (unit; zero for isolated vertices).
std::vector<Vec3> vertex_normals(const PatchGeometry& patch);

}  // namespace semanticmesh::fusion
