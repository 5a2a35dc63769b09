#pragma once
// The surface seen at the component's scale (internal to fusion; CGAL-free). A
// photogrammetric façade with 1-2 cm triangles turns single faces by 40 degrees all the
// time; what the method must judge - the wall's plane under a rim, a crease the rim
// would cross, the frames the deformation follows - is the wall's, not one triangle's.
// So every normal the fusion judges by is averaged over a disc of the component's size,
// and the rim's supporting plane is a robust fit over the ring the rim lies in.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::fusion::detail {

// One face as the fits see it.
struct FaceSample {
  Vec3 centroid{0, 0, 0};
  Vec3 normal{0, 0, 0};  // unit (zero for a degenerate face)
  double area = 0;
};

FaceSample face_sample(const Vec3& a, const Vec3& b, const Vec3& c);

// Normals smoothed at radius rho: at a point, the area-weighted mean normal of the faces
// whose centroid lies within rho of it. A crease of the wall (roof edge, building corner)
// still shows within about a fifth of rho of it; a single noisy triangle does not.
// Faces are bucketed in a grid of rho-sized cells, so a query costs the faces near it.
class SmoothedNormals {
 public:
  SmoothedNormals(std::vector<FaceSample> faces, double rho);
  // Unit; when no face is within rho (or they cancel out), the nearest face's normal.
  Vec3 at(const Vec3& p) const;
  // The same over the faces facing within acos(min_cos) of `wall` only: the frames the
  // parameterization and the deformation follow are the wall's, not the ground's or the
  // next wall's where the rim passes near an edge.
  Vec3 along(const Vec3& p, const Vec3& wall, double min_cos) const;
  double rho() const { return rho_; }

 private:
  std::vector<FaceSample> faces_;
  double rho_;
  std::unordered_map<uint64_t, std::vector<int32_t>> cells_;
  uint64_t key(int64_t x, int64_t y, int64_t z) const;
};

// A plane through face samples, robust to the outliers photogrammetry brings (spikes,
// floaters, the reveals of a recess): area-weighted least squares (the smallest
// eigenvector of the weighted covariance of the centroids), reweighted a few times with
// Tukey's biweight on the distance to the plane (scale from the weighted median absolute
// distance). The normal is oriented like the samples' area-weighted mean normal.
struct PlaneFit {
  bool ok = false;   // false: no samples, or no area
  Vec3 origin{0, 0, 0};  // the weighted centroid
  Vec3 normal{0, 0, 1};
  double rms = 0;      // weighted RMS distance of the inliers
  double inlier_area_share = 0;  // area with a non-zero final weight / all area
};
PlaneFit fit_plane_robust(const std::vector<FaceSample>& samples, const Vec3& normal_hint);

}  // namespace semanticmesh::fusion::detail
