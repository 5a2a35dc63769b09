#include "semanticmesh/tiling/enu_anchor.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <vector>

#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::tiling {
namespace {

// Central differences over +-1 m: the maps are smooth at that scale (UTM's convergence
// changes by ~1e-7 rad per metre), and the step is large against the nanometres of
// rounding in PROJ and in ECEF doubles.
constexpr double kStep = 1.0;

// The transpose of m's inverse: cofactors over the determinant.
Mat3 inverse_transpose(const Mat3& m) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      c[i][j] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];
    }
  }
  const double det = m[0][0] * c[0][0] + m[0][1] * c[0][1] + m[0][2] * c[0][2];
  for (Vec3& row : c)
    row = scale(row, 1.0 / det);
  return c;
}

// The rotation of the polar decomposition (Newton: R <- (R + R^-T) / 2), the orthonormal
// matrix nearest to `m`, treating all axes alike. Converges quadratically for the near-
// rotations given here; a fixed count keeps it deterministic.
Mat3 nearest_rotation(Mat3 m) {
  for (int k = 0; k < 8; ++k) {
    const Mat3 it = inverse_transpose(m);
    for (int i = 0; i < 3; ++i)
      m[i] = scale(add(m[i], it[i]), 0.5);
  }
  return m;
}

}  // namespace

Result<EnuAnchor> enu_anchor(const LocalFrame& frame, const Vec3& local_point) {
  Result<FrameToGlobe> globe = FrameToGlobe::create(frame);
  if (!globe) return {std::nullopt, std::move(globe.diagnostics)};
  return enu_anchor(*globe, local_point);
}

Result<EnuAnchor> enu_anchor(const FrameToGlobe& globe, const Vec3& local_point) {
  Result<Geodetic> g = globe.to_geodetic(local_point);
  if (!g) return {std::nullopt, std::move(g.diagnostics)};
  EnuAnchor a;
  a.local_point = local_point;
  a.geodetic = *g;
  std::vector<double> m(9);
  GeographicLib::Geocentric::WGS84().Forward(g->lat, g->lon, g->height, a.ecef[0], a.ecef[1],
                                             a.ecef[2], m);
  // m is row-major ENU -> ECEF: its columns are east, north and up.
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row)
      a.transform[4 * col + row] = m[3 * row + col];
    a.transform[4 * col + 3] = 0.0;
  }
  for (int row = 0; row < 3; ++row)
    a.transform[12 + row] = a.ecef[row];
  a.transform[15] = 1.0;

  // The derivative of mesh -> ENU at the point, column by column: where small steps
  // along each mesh axis land in the ENU frame there.
  const GeographicLib::LocalCartesian enu(g->lat, g->lon, g->height,
                                          GeographicLib::Geocentric::WGS84());
  Mat3 jacobian{};
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 ends[2];
    for (int side = 0; side < 2; ++side) {
      Vec3 p = local_point;
      p[axis] += side == 0 ? -kStep : kStep;
      Result<Geodetic> q = globe.to_geodetic(p);
      if (!q) return {std::nullopt, std::move(q.diagnostics)};
      enu.Forward(q->lat, q->lon, q->height, ends[side][0], ends[side][1], ends[side][2]);
    }
    const Vec3 d = scale(sub(ends[1], ends[0]), 0.5 / kStep);
    for (int row = 0; row < 3; ++row)
      jacobian[row][axis] = d[row];
  }
  a.rotation = nearest_rotation(jacobian);
  const double sx = norm({jacobian[0][0], jacobian[1][0], jacobian[2][0]});
  const double sy = norm({jacobian[0][1], jacobian[1][1], jacobian[2][1]});
  a.scale = 0.5 * (sx + sy);
  return make_result(std::move(a), {});
}

Vec3 to_anchor_enu(const EnuAnchor& anchor, const Vec3& p) {
  const Vec3 d = sub(p, anchor.local_point);
  return {dot(anchor.rotation[0], d), dot(anchor.rotation[1], d), dot(anchor.rotation[2], d)};
}

Vec3 enu_to_ecef(const std::array<double, 16>& t, const Vec3& enu) {
  Vec3 out{};
  for (int row = 0; row < 3; ++row)
    out[row] = t[row] * enu[0] + t[4 + row] * enu[1] + t[8 + row] * enu[2] + t[12 + row];
  return out;
}

}  // namespace semanticmesh::tiling
