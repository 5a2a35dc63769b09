#pragma once
// From a local frame (CRS + origin) to the globe: geodetic WGS84 coordinates (through
// GDAL/PROJ) and Earth-centred ECEF (through GeographicLib), as 3D Tiles needs.
// Heights: a CRS that says their datum (compound: EPSG:7415, EPSG:32650+5773, see
// vertical_datum.hpp) has them converted by PROJ to heights above the WGS84 ellipsoid,
// through its geoid model - or fails to be created, naming the missing grid's cause,
// rather than pass them through. Any other CRS's z is taken as ellipsoidal height.
// Thread safety: a FrameToGlobe is not shared between threads (PROJ transformations
// keep state); make one per thread.

#include <memory>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::tiling {

struct Geodetic {
  double lat = 0.0;  // degrees
  double lon = 0.0;  // degrees
  double height = 0.0;
};

// Earth-centred, Earth-fixed (WGS84) coordinates of a geodetic point.
Vec3 geodetic_to_ecef(const Geodetic& g);
Geodetic ecef_to_geodetic(const Vec3& ecef);

class FrameToGlobe {
 public:
  // Fails when PROJ does not know the CRS.
  static Result<FrameToGlobe> create(const LocalFrame& frame);
  FrameToGlobe(FrameToGlobe&&) noexcept;
  FrameToGlobe& operator=(FrameToGlobe&&) noexcept;
  ~FrameToGlobe();

  // `local` is relative to the frame's origin. Fails only for points PROJ cannot map.
  Result<Geodetic> to_geodetic(const Vec3& local) const;
  Result<Vec3> to_ecef(const Vec3& local) const;

 private:
  struct Impl;
  explicit FrameToGlobe(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace semanticmesh::tiling

namespace semanticmesh::tiling {

// Point transformation between two CRSs (GDAL/PROJ, GIS axis order: x = easting or
// longitude). An ENU end (east, north, up metres from its tangent point on the WGS84
// ellipsoid) goes through WGS84 geodetic coordinates with GeographicLib; PROJ does not
// know such local planes.
// Thread safety: as FrameToGlobe, one per thread.
class CrsTransform {
 public:
  static Result<CrsTransform> create(const Crs& from, const Crs& to);
  CrsTransform(CrsTransform&&) noexcept;
  CrsTransform& operator=(CrsTransform&&) noexcept;
  ~CrsTransform();
  Result<Vec3> apply(const Vec3& p) const;
  // Every point, in place and in batches (much faster than apply() one by one). On an
  // error, naming the first point PROJ cannot map, the points are partly transformed.
  Diagnostics apply_all(std::vector<Vec3>& points) const;

 private:
  struct Impl;
  explicit CrsTransform(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace semanticmesh::tiling
