#pragma once
// The surface seen at the component's scale (internal to fusion; CGAL-free). A
// photogrammetric façade with 1-2 cm triangles turns single faces by 40 degrees all the
// time; what the method must judge - the wall's plane under a rim, a crease the rim
// would cross, the frames the deformation follows - is the wall's, not one triangle's.
// So every normal the fusion judges by is averaged over a disc of the component's size,
// and the rim's supporting plane is a robust fit over the ring the rim lies in.

#include <array>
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

// Triangle abc as samples no longer than `max_edge` (halved at its longest edge until
// each piece is that small), keeping only the pieces that come within `reach` of
// `centre`: the smoothed normals below know a face by its centroid, and a roof of three
// large triangles beside a window would otherwise not be near it at all.
void add_face_samples(const Vec3& a, const Vec3& b, const Vec3& c, double max_edge,
                      const Vec3& centre, double reach, std::vector<FaceSample>& out);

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
};
PlaneFit fit_plane_robust(const std::vector<FaceSample>& samples, const Vec3& normal_hint);

// The wall at a component's scale as a height field over a frame: h(x, y), a quadric in
// the frame's (x, y), fitted to face samples as the plane above is (area-weighted least
// squares, reweighted with Tukey's biweight on the height residual). A quadric follows a
// curved wall and a bulge metres wide; the noise, the spikes and a recess's reveals are
// its outliers. Fewer than a dozen samples (or quadric = false) fit the plane alone
// (h = a + bx + cy).
struct HeightFit {
  bool ok = false;
  Vec3 origin{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, normal{0, 0, 1};
  std::array<double, 6> coef{};  // 1, x, y, x², xy, y²
  double height(double px, double py) const;
  // p moved along the frame's normal onto the fitted surface.
  Vec3 onto(const Vec3& p) const;
  // The fitted surface's unit normal under p.
  Vec3 normal_at(const Vec3& p) const;
};
HeightFit fit_height_robust(const std::vector<FaceSample>& samples, const Vec3& origin,
                            const Vec3& x, const Vec3& y, const Vec3& normal, bool quadric = true);

}  // namespace semanticmesh::fusion::detail
