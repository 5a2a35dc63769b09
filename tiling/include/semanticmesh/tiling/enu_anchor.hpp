#pragma once
// Where a mesh sits on the globe, in the terms 3D Tiles and glTF want: an east-north-up
// frame at a point of the mesh, its transform to ECEF, and the rotation from the mesh's
// own axes to it. A GLB anchored there holds R * (p - local_point), in glTF's y-up axes
// (io::write_glb turns them), and its tile carries `transform`.
// Thread safety: free functions; the FrameToGlobe overload uses that object (one per thread).

#include <array>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/tiling/geodesy.hpp"

namespace semanticmesh::tiling {

using Mat3 = std::array<Vec3, 3>;  // rows: m[i][j] is row i, column j

struct EnuAnchor {
  Vec3 local_point{0, 0, 0};  // the anchor in the mesh's frame (relative to its origin)
  Geodetic geodetic;          // the same point, WGS84
  Vec3 ecef{0, 0, 0};
  // 4x4 column-major, ENU at the point -> ECEF: columns east, north, up, then the point.
  // What a 3D Tiles tile.transform holds.
  std::array<double, 16> transform{};
  // Mesh axes -> ENU axes, orthonormal (the nearest rotation to the map's derivative).
  // A projected CRS's easting/northing differ from east/north by the meridian
  // convergence; an ENU frame at another tangent point is tilted as well; an ENU frame
  // at this point gives the identity.
  Mat3 rotation{};
  // True metres per mesh metre along the mesh's horizontal axes, at the point's height:
  // 1 / the projection's point scale factor, times (1 + height / R) (UTM here: about
  // 1.0004, 2 cm over 50 m); 1 for an ENU frame. Heights are not scaled. Multiply x and
  // y by it before rotating for true-to-size positions.
  double scale = 1.0;
};

// Fails when PROJ does not know the frame's CRS or cannot map the point.
Result<EnuAnchor> enu_anchor(const LocalFrame& frame, const Vec3& local_point);
// The same with a FrameToGlobe made once for many anchors (creating one costs PROJ setup).
Result<EnuAnchor> enu_anchor(const FrameToGlobe& globe, const Vec3& local_point);

// R * (p - local_point): a mesh position in the anchor's ENU frame, rotated, not scaled.
Vec3 to_anchor_enu(const EnuAnchor& anchor, const Vec3& p);
// transform * p, for a point of the anchor's ENU frame.
Vec3 enu_to_ecef(const std::array<double, 16>& transform, const Vec3& enu);

}  // namespace semanticmesh::tiling
