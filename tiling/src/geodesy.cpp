#include "semanticmesh/tiling/geodesy.hpp"

#include <ogr_spatialref.h>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <optional>
#include <vector>

#include "quiet_gdal.hpp"

namespace semanticmesh::tiling {

Vec3 geodetic_to_ecef(const Geodetic& g) {
  Vec3 out{};
  GeographicLib::Geocentric::WGS84().Forward(g.lat, g.lon, g.height, out[0], out[1], out[2]);
  return out;
}

Geodetic ecef_to_geodetic(const Vec3& ecef) {
  Geodetic g;
  GeographicLib::Geocentric::WGS84().Reverse(ecef[0], ecef[1], ecef[2], g.lat, g.lon, g.height);
  return g;
}

namespace {

using detail::QuietGdal;

// A CRS that says its heights' datum has them converted, never passed through: PROJ's
// "ballpark" fallback when a geoid grid is missing keeps them, tens of metres off.
OGRCoordinateTransformationOptions height_options(const OGRSpatialReference& a,
                                                  const OGRSpatialReference* b = nullptr) {
  OGRCoordinateTransformationOptions options;
  if (a.IsCompound() || (b && b->IsCompound())) options.SetBallparkAllowed(false);
  return options;
}

std::string no_transformation(const std::string& from, const std::string& to,
                              const OGRSpatialReference& source,
                              const OGRSpatialReference* target = nullptr) {
  std::string m =
      "no transformation from '" + from.substr(0, 80) + "' to '" + to.substr(0, 80) + "'";
  if (source.IsCompound() || (target && target->IsCompound())) {
    m += ": the vertical datum of its heights needs a geoid grid PROJ does not have (EGM96's "
         "is in Debian's proj-data; put others in PROJ's data folder, /usr/share/proj or "
         "~/.local/share/proj) - its heights cannot be taken as they are";
  }
  return m;
}

}  // namespace

struct FrameToGlobe::Impl {
  LocalFrame frame;
  // ENU frames are exact local tangent planes: GeographicLib, no PROJ.
  std::optional<GeographicLib::LocalCartesian> enu;
  std::unique_ptr<OGRCoordinateTransformation> to_wgs84;
  bool vertical = false;  // the CRS says its heights' datum
};

FrameToGlobe::FrameToGlobe(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FrameToGlobe::FrameToGlobe(FrameToGlobe&&) noexcept = default;
FrameToGlobe& FrameToGlobe::operator=(FrameToGlobe&&) noexcept = default;
FrameToGlobe::~FrameToGlobe() = default;

Result<FrameToGlobe> FrameToGlobe::create(const LocalFrame& frame) {
  QuietGdal quiet;
  auto impl = std::make_unique<Impl>();
  impl->frame = frame;
  if (frame.crs.kind == Crs::Kind::Enu) {
    impl->enu.emplace(frame.crs.lat, frame.crs.lon, 0.0, GeographicLib::Geocentric::WGS84());
    return make_result(FrameToGlobe(std::move(impl)), {});
  }
  OGRSpatialReference source, target;
  const std::string definition = to_string(frame.crs);
  // GIS axis order everywhere: x = easting / longitude, y = northing / latitude.
  source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  if (source.SetFromUserInput(definition.c_str()) != OGRERR_NONE) {
    return make_error<FrameToGlobe>("", 0,
                                    "PROJ does not know the CRS '" + definition.substr(0, 80) +
                                        "'; give an EPSG code, ENU:lat,lon or WKT it knows");
  }
  impl->vertical = source.IsCompound();
  target.importFromEPSG(4979);  // with ellipsoidal heights
  impl->to_wgs84.reset(OGRCreateCoordinateTransformation(&source, &target, height_options(source)));
  if (!impl->to_wgs84) {
    return make_error<FrameToGlobe>("", 0, no_transformation(definition, "WGS84", source));
  }
  return make_result(FrameToGlobe(std::move(impl)), {});
}

Result<Geodetic> FrameToGlobe::to_geodetic(const Vec3& local) const {
  QuietGdal quiet;
  const Vec3& o = impl_->frame.origin;
  double x = local[0] + o[0], y = local[1] + o[1], z = local[2] + o[2];
  Geodetic g;
  if (impl_->enu) {
    impl_->enu->Reverse(x, y, z, g.lat, g.lon, g.height);
    return make_result(std::move(g), {});
  }
  if (!impl_->to_wgs84->Transform(1, &x, &y, &z)) {
    return make_error<Geodetic>("", 0,
                                "PROJ cannot map the point (" + std::to_string(x) + ", " +
                                    std::to_string(y) + ") to WGS84" +
                                    (impl_->vertical ? " (outside its geoid grid?)" : ""));
  }
  g.lon = x;
  g.lat = y;
  g.height = z;
  return make_result(std::move(g), {});
}

Result<Vec3> FrameToGlobe::to_ecef(const Vec3& local) const {
  Result<Geodetic> g = to_geodetic(local);
  if (!g) return {std::nullopt, std::move(g.diagnostics)};
  return make_result(geodetic_to_ecef(*g), {});
}

}  // namespace semanticmesh::tiling

namespace semanticmesh::tiling {

struct CrsTransform::Impl {
  // An ENU end is a tangent plane PROJ does not know: GeographicLib maps it to WGS84
  // geodetic coordinates, and PROJ does the rest (none when both ends are ENU).
  std::optional<GeographicLib::LocalCartesian> from_enu, to_enu;
  std::unique_ptr<OGRCoordinateTransformation> transform;
};

CrsTransform::CrsTransform(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CrsTransform::CrsTransform(CrsTransform&&) noexcept = default;
CrsTransform& CrsTransform::operator=(CrsTransform&&) noexcept = default;
CrsTransform::~CrsTransform() = default;

Result<CrsTransform> CrsTransform::create(const Crs& from, const Crs& to) {
  QuietGdal quiet;
  auto impl = std::make_unique<Impl>();
  Crs wgs84;
  wgs84.epsg = 4979;  // with ellipsoidal heights: a compound other end converts them
  Crs proj_from = from, proj_to = to;
  if (from.kind == Crs::Kind::Enu) {
    impl->from_enu.emplace(from.lat, from.lon, 0.0, GeographicLib::Geocentric::WGS84());
    proj_from = wgs84;
  }
  if (to.kind == Crs::Kind::Enu) {
    impl->to_enu.emplace(to.lat, to.lon, 0.0, GeographicLib::Geocentric::WGS84());
    proj_to = wgs84;
  }
  if (impl->from_enu && impl->to_enu) return make_result(CrsTransform(std::move(impl)), {});
  OGRSpatialReference source, target;
  source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  for (auto [crs, ref] : {std::pair{&proj_from, &source}, std::pair{&proj_to, &target}}) {
    const std::string definition = to_string(*crs);
    if (ref->SetFromUserInput(definition.c_str()) != OGRERR_NONE) {
      return make_error<CrsTransform>(
          "", 0, "PROJ does not know the CRS '" + definition.substr(0, 80) + "'");
    }
  }
  impl->transform.reset(
      OGRCreateCoordinateTransformation(&source, &target, height_options(source, &target)));
  if (!impl->transform) {
    return make_error<CrsTransform>(
        "", 0, no_transformation(to_string(from), to_string(to), source, &target));
  }
  return make_result(CrsTransform(std::move(impl)), {});
}

Result<Vec3> CrsTransform::apply(const Vec3& p) const {
  double x = p[0], y = p[1], z = p[2];
  if (impl_->from_enu) {
    double lat = 0, lon = 0, h = 0;
    impl_->from_enu->Reverse(x, y, z, lat, lon, h);
    x = lon, y = lat, z = h;
  }
  if (impl_->transform && !impl_->transform->Transform(1, &x, &y, &z)) {
    return make_error<Vec3>("", 0,
                            "PROJ cannot transform the point (" + std::to_string(p[0]) + ", " +
                                std::to_string(p[1]) + ")");
  }
  if (impl_->to_enu) {
    const double lon = x, lat = y, h = z;
    impl_->to_enu->Forward(lat, lon, h, x, y, z);
  }
  return make_result(Vec3{x, y, z}, {});
}

Diagnostics CrsTransform::apply_all(std::vector<Vec3>& points) const {
  // PROJ's per-call setup dominates one point at a time; a tile's vertices go in batches.
  constexpr size_t kBatch = 4096;
  std::vector<double> x, y, z;
  std::vector<int> ok;
  for (size_t begin = 0; begin < points.size(); begin += kBatch) {
    const size_t n = std::min(kBatch, points.size() - begin);
    x.resize(n), y.resize(n), z.resize(n), ok.assign(n, 1);
    for (size_t i = 0; i < n; ++i) {
      const Vec3& p = points[begin + i];
      x[i] = p[0], y[i] = p[1], z[i] = p[2];
      if (impl_->from_enu) {
        double lat = 0, lon = 0, h = 0;
        impl_->from_enu->Reverse(x[i], y[i], z[i], lat, lon, h);
        x[i] = lon, y[i] = lat, z[i] = h;
      }
    }
    if (impl_->transform)
      impl_->transform->Transform(static_cast<int>(n), x.data(), y.data(), z.data(), ok.data());
    for (size_t i = 0; i < n; ++i) {
      if (!ok[i]) {
        const Vec3& p = points[begin + i];
        Diagnostics d;
        d.error("", 0,
                "PROJ cannot transform point " + std::to_string(begin + i) + " (" +
                    std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " +
                    std::to_string(p[2]) + ")");
        return d;
      }
      if (impl_->to_enu) {
        const double lon = x[i], lat = y[i], h = z[i];
        impl_->to_enu->Forward(lat, lon, h, x[i], y[i], z[i]);
      }
      points[begin + i] = {x[i], y[i], z[i]};
    }
  }
  return {};
}

}  // namespace semanticmesh::tiling
