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

// A key for the cell (x, y, z) of a uniform 3D grid (21 bits a coordinate, about +-10^6
// cells): the smoothed normals' cells and the Fuser's grid of added faces.
uint64_t cell_key(int64_t x, int64_t y, int64_t z);

// Normals smoothed at radius rho: at a point, the area-weighted mean normal of the faces
// near it - those in the cells of a grid of rho/2 whose centre lies within rho of it,
// so a disc of about rho. A crease of the wall (roof edge, building corner) still shows
// within about a fifth of rho of it; a single noisy triangle does not. Each cell keeps
// its faces' sums, so a query costs about a hundred cells whatever the mesh's density.
// `along` sums only the faces facing within acos(min_cos) of `wall`: the frames the
// parameterization and the deformation follow are the wall's, not the ground's or the
// next wall's where the rim passes near an edge.
class SmoothedNormals {
 public:
  SmoothedNormals(const std::vector<FaceSample>& faces, double rho, const Vec3& wall,
                  double min_cos);
  // Unit; when no face is near (or they cancel out), the nearest cell's largest face's.
  Vec3 at(const Vec3& p) const;
  Vec3 along(const Vec3& p) const;
  double rho() const { return rho_; }

 private:
  struct Cell {
    Vec3 all{0, 0, 0}, wall{0, 0, 0};  // area-weighted normal sums
    Vec3 largest{0, 0, 0};             // the normal of its largest face
    double largest_area = -1;
  };
  double rho_, cell_;
  std::unordered_map<uint64_t, Cell> cells_;
  Vec3 sum(const Vec3& p, bool wall_only) const;
};

// A plane through face samples, robust to the outliers photogrammetry brings (spikes,
// floaters, the reveals of a recess): area-weighted least squares (the smallest
// eigenvector of the weighted covariance of the centroids), reweighted a few times with
// Tukey's biweight on the distance to the plane (scale from the weighted median absolute
// distance). The normal is oriented like the samples' area-weighted mean normal.
struct PlaneFit {
  bool ok = false;       // false: no samples, or no area
  Vec3 origin{0, 0, 0};  // the weighted centroid
  Vec3 normal{0, 0, 1};
  double rms = 0;                // weighted RMS distance of the inliers
  double inlier_area_share = 0;  // area with a non-zero final weight / all area
};
PlaneFit fit_plane_robust(const std::vector<FaceSample>& samples, const Vec3& normal_hint);

}  // namespace semanticmesh::fusion::detail
