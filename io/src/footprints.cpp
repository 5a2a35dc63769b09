#include "semanticmesh/io/footprints.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "gdal_errors.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/io/durable_file.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;

void register_gdal() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// Sets a GDAL configuration option for this thread only, restoring it afterwards.
class ThreadConfigOption {
 public:
  ThreadConfigOption(const char* key, const char* value) : key_(key) {
    if (const char* old = CPLGetThreadLocalConfigOption(key, nullptr)) old_ = old;
    CPLSetThreadLocalConfigOption(key, value);
  }
  ~ThreadConfigOption() { CPLSetThreadLocalConfigOption(key_, old_ ? old_->c_str() : nullptr); }
  ThreadConfigOption(const ThreadConfigOption&) = delete;
  ThreadConfigOption& operator=(const ThreadConfigOption&) = delete;

 private:
  const char* key_;
  std::optional<std::string> old_;
};

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s.empty() ? "none" : s;
}

Crs crs_of(const OGRSpatialReference& layer_srs) {
  // AutoIdentifyEPSG also stamps codes on parts it recognises (the base geographic CRS):
  // identify on a copy, so a WKT we return is the file's, and round trips are stable.
  OGRSpatialReference srs(layer_srs);
  auto epsg_code = [&srs]() -> int {
    const char* authority = srs.GetAuthorityName(nullptr);
    const char* code = srs.GetAuthorityCode(nullptr);
    int epsg = 0;
    if (authority && code && EQUAL(authority, "EPSG")) {
      const std::string_view c(code);
      std::from_chars(c.data(), c.data() + c.size(), epsg);
    }
    return epsg;
  };
  Crs crs;
  crs.epsg = epsg_code();
  // Shapefile .prj files carry ESRI WKT without codes; OGR recognises the common ones.
  if (crs.epsg <= 0 && srs.AutoIdentifyEPSG() == OGRERR_NONE) crs.epsg = epsg_code();
  if (crs.epsg > 0) return crs;
  crs.kind = Crs::Kind::Wkt;
  crs.epsg = 0;
  char* wkt = nullptr;
  const char* const options[] = {"FORMAT=WKT2_2019", nullptr};
  if (layer_srs.exportToWkt(&wkt, options) == OGRERR_NONE && wkt) crs.wkt = wkt;
  CPLFree(wkt);
  return crs;
}

// True when the layer's first data axis is a north/south one (x would be northing or
// latitude). OGR's drivers normally hand out easting first, but the layer's axis mapping
// is what says so, and our x must be easting / longitude.
bool northing_first(const OGRSpatialReference& srs) {
  const std::vector<int>& mapping = srs.GetDataAxisToSRSAxisMapping();
  if (mapping.empty()) return false;
  OGRAxisOrientation orientation = OAO_Other;
  srs.GetAxis(nullptr, std::abs(mapping[0]) - 1, &orientation);
  return orientation == OAO_North || orientation == OAO_South;
}

// An open ring from OGR's closed one; empty `problem` when usable.
Ring ring_of(const OGRLinearRing& r, bool swap_xy, std::string& problem) {
  Ring ring;
  ring.reserve(static_cast<size_t>(r.getNumPoints()));
  for (int i = 0; i < r.getNumPoints(); ++i) {
    const Point2 p = swap_xy ? Point2{r.getY(i), r.getX(i)} : Point2{r.getX(i), r.getY(i)};
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
      problem = "a coordinate is not finite";
      return {};
    }
    ring.push_back(p);
  }
  if (ring.size() > 1 && ring.back() == ring.front()) ring.pop_back();
  // Zero area is left to the validity check: a symmetric bow-tie has zero signed area
  // but two lobes worth keeping.
  if (ring.size() < 3)
    problem = "a ring has " + std::to_string(ring.size()) + " distinct points, at least 3 needed";
  return ring;
}

// Counter-clockwise when `ccw`, else clockwise; the first point stays first.
void orient(Ring& ring, bool ccw) {
  if ((signed_area(ring) > 0) != ccw) std::reverse(ring.begin() + 1, ring.end());
}

std::optional<FootprintPolygon> polygon_of(const OGRPolygon& p, bool swap_xy,
                                           std::string& problem) {
  if (p.IsEmpty() || !p.getExteriorRing()) {
    problem = "an empty polygon";
    return std::nullopt;
  }
  FootprintPolygon out;
  out.outer = ring_of(*p.getExteriorRing(), swap_xy, problem);
  orient(out.outer, true);
  for (int i = 0; problem.empty() && i < p.getNumInteriorRings(); ++i) {
    out.holes.push_back(ring_of(*p.getInteriorRing(i), swap_xy, problem));
    orient(out.holes.back(), false);
  }
  if (!problem.empty()) return std::nullopt;
  return out;
}

// The polygons of a feature's geometry; empty with `problem` set when unusable.
std::vector<FootprintPolygon> polygons_of(const OGRGeometry* g, bool swap_xy,
                                          std::string& problem) {
  std::vector<FootprintPolygon> out;
  if (!g) {
    problem = "no geometry";
    return out;
  }
  const OGRwkbGeometryType type = wkbFlatten(g->getGeometryType());
  if (type == wkbPolygon) {
    if (auto p = polygon_of(*g->toPolygon(), swap_xy, problem)) out.push_back(std::move(*p));
  } else if (type == wkbMultiPolygon) {
    const OGRMultiPolygon& mp = *g->toMultiPolygon();
    for (int i = 0; problem.empty() && i < mp.getNumGeometries(); ++i) {
      if (auto p = polygon_of(*mp.getGeometryRef(i), swap_xy, problem))
        out.push_back(std::move(*p));
    }
    if (problem.empty() && out.empty()) problem = "an empty MultiPolygon";
  } else {
    problem = "geometry is a ";
    problem += OGRGeometryTypeToName(g->getGeometryType());
    problem += ", expected Polygon or MultiPolygon";
  }
  if (!problem.empty()) out.clear();
  return out;
}

// The non-empty polygons in `g` (a Polygon, or inside multi-geometries and collections,
// as MakeValid returns them) added to `out`; lines and points are dropped.
void add_polygons(const OGRGeometry& g, OGRMultiPolygon& out) {
  const OGRwkbGeometryType type = wkbFlatten(g.getGeometryType());
  if (type == wkbPolygon) {
    if (!g.IsEmpty()) out.addGeometry(&g);
  } else if (OGR_GT_IsSubClassOf(type, wkbGeometryCollection)) {
    const OGRGeometryCollection& c = *g.toGeometryCollection();
    for (int i = 0; i < c.getNumGeometries(); ++i)
      add_polygons(*c.getGeometryRef(i), out);
  }
}

struct Repair {
  std::string reason;                      // GEOS's words for what is wrong
  std::string method;                      // the repair that worked
  std::unique_ptr<OGRMultiPolygon> parts;  // its polygonal parts, possibly none
};

// nullopt when OGR (GEOS) finds `g` valid, else its repair. MakeValid's STRUCTURE method
// first (GEOS >= 3.10): parts are unioned and holes subtracted, which is what a footprint
// means (the default LINEWORK turns overlapping parts into holes); then the default
// method; then Buffer(0), which keeps only one lobe of a bow-tie but is all older GDALs
// have.
std::optional<Repair> repair_if_invalid(const OGRGeometry& g) {
  detail::GdalErrors geos;  // GEOS's messages go into the warning, not to stderr
  if (g.IsValid()) return std::nullopt;
  Repair r;
  r.reason = geos.last_warning("GEOS gave no reason");
  const char* const structure[] = {"METHOD=STRUCTURE", nullptr};
  std::unique_ptr<OGRGeometry> fixed(g.MakeValid(structure));
  r.method = "MakeValid";
  if (!fixed) fixed.reset(g.MakeValid());
  if (!fixed) {
    fixed.reset(g.Buffer(0));
    r.method = "Buffer(0)";
  }
  r.parts = std::make_unique<OGRMultiPolygon>();
  if (fixed) add_polygons(*fixed, *r.parts);
  return r;
}

bool has_zero_area_ring(const std::vector<FootprintPolygon>& polygons) {
  for (const FootprintPolygon& p : polygons) {
    if (signed_area(p.outer) == 0) return true;
    for (const Ring& h : p.holes) {
      if (signed_area(h) == 0) return true;
    }
  }
  return false;
}

bool is_integer(OGRFieldType t) {
  return t == OFTInteger || t == OFTInteger64;
}

// Why a footprint cannot be written, or empty.
std::string write_problem(const Footprint& f) {
  if (f.polygons.empty()) return "has no polygon";
  for (const FootprintPolygon& p : f.polygons) {
    for (size_t r = 0; r <= p.holes.size(); ++r) {
      const Ring& ring = r == 0 ? p.outer : p.holes[r - 1];
      if (ring.size() < 3) return "has a ring with fewer than 3 points";
      for (const Point2& q : ring) {
        if (!std::isfinite(q[0]) || !std::isfinite(q[1])) return "has a non-finite coordinate";
      }
    }
  }
  return {};
}

OGRLinearRing closed_ring(const Ring& ring) {
  OGRLinearRing r;
  for (const Point2& p : ring)
    r.addPoint(p[0], p[1]);
  r.addPoint(ring.front()[0], ring.front()[1]);
  return r;
}

OGRPolygon ogr_polygon(const FootprintPolygon& p) {
  OGRPolygon out;
  OGRLinearRing outer = closed_ring(p.outer);
  out.addRing(&outer);
  for (const Ring& h : p.holes) {
    OGRLinearRing hole = closed_ring(h);
    out.addRing(&hole);
  }
  return out;
}

// The layer `wanted` (empty: the first) of `ds`, or null with `problem` naming the
// layers there are.
OGRLayer* find_layer(GDALDataset& ds, const std::string& wanted, std::string& problem) {
  std::vector<std::string> layer_names;
  for (int i = 0; i < ds.GetLayerCount(); ++i)
    layer_names.emplace_back(ds.GetLayer(i)->GetName());
  OGRLayer* layer = wanted.empty() ? (layer_names.empty() ? nullptr : ds.GetLayer(0))
                                   : ds.GetLayerByName(wanted.c_str());
  if (!layer) {
    problem = wanted.empty() ? "has no layers" : "no layer '" + wanted + "'";
    problem += " (layers: " + join(layer_names) + ")";
  }
  return layer;
}

// The fields a footprint is read from; -1 for an optional one the layer does not have.
struct FootprintFields {
  int id = -1;
  OGRFieldType id_type = OFTString;
  int height = -1;
  int kind = -1;
};

// The id field's index and type into `fields`, or why the layer's ids cannot be read
// (the message lists the fields there are).
std::string find_id_field(const OGRFeatureDefn& defn, const std::string& id_field,
                          const std::string& layer_name, FootprintFields& fields) {
  fields.id = defn.GetFieldIndex(id_field.c_str());
  if (fields.id < 0) {
    std::vector<std::string> field_names;
    for (int i = 0; i < defn.GetFieldCount(); ++i)
      field_names.emplace_back(defn.GetFieldDefn(i)->GetNameRef());
    std::string m = "layer '" + layer_name + "' has no field '" + id_field + "' (fields: ";
    m += join(field_names);
    m += "); name the id field (semanticmesh: --id-field)";
    return m;
  }
  fields.id_type = defn.GetFieldDefn(fields.id)->GetType();
  if (fields.id_type != OFTString && !is_integer(fields.id_type)) {
    std::string m = "field '" + id_field + "' of layer '" + layer_name + "' is of type ";
    m += OGRFieldDefn::GetFieldTypeName(fields.id_type);
    m += "; ids must be a String or Integer field";
    return m;
  }
  return {};
}

// The 'height' field's index; -1 when the layer has none, or when it is not a number
// field (a warning: heights are then left unknown, the footprints are still usable).
int find_height_field(const OGRFeatureDefn& defn, const std::string& layer_name,
                      const std::string& file, Diagnostics& diags) {
  const int index = defn.GetFieldIndex("height");
  if (index < 0) return index;
  const OGRFieldType t = defn.GetFieldDefn(index)->GetType();
  if (t == OFTReal || is_integer(t)) return index;
  std::string m = "field 'height' of layer '" + layer_name;
  m += "' is not a number field; heights are left unknown";
  diags.warning(file, 0, std::move(m));
  return -1;
}

// The polygons of `g` into f.polygons, repaired when OGR (GEOS, with `have_geos`) finds
// `g` invalid, and what the repair did into `repaired`; why `g` is unusable, or empty.
std::string read_geometry(const OGRGeometry* g, bool swap_xy, bool have_geos, Footprint& f,
                          std::string& repaired) {
  std::string problem;
  f.polygons = polygons_of(g, swap_xy, problem);
  if (problem.empty() && !have_geos && has_zero_area_ring(f.polygons)) {
    problem = "a ring has zero area";
  } else if (problem.empty() && have_geos) {
    if (std::optional<Repair> r = repair_if_invalid(*g)) {
      const std::string wrong = "invalid geometry (" + r->reason + ")";
      const int n = r->parts->getNumGeometries();
      if (n == 0) {
        problem = wrong + " and nothing polygonal is left after repairing it with " + r->method +
                  " (it collapses to lines or points)";
      } else {
        f.polygons = polygons_of(r->parts.get(), swap_xy, problem);
        if (!problem.empty()) problem = wrong + "; its repair is unusable too: " + problem;
      }
      repaired = wrong + " repaired with " + r->method + " into " + std::to_string(n) +
                 (n == 1 ? " polygon" : " polygons");
    }
  }
  return problem;
}

// The layer's features into `set`: the usable ones as footprints, the others skipped
// (listed, with a warning each); a repair is reported when its feature is kept.
void read_features(OGRLayer& layer, const FootprintFields& fields, bool swap_xy, bool have_geos,
                   const std::string& file, FootprintSet& set, Diagnostics& diags) {
  std::unordered_set<std::string> seen;
  layer.ResetReading();
  for (const OGRFeatureUniquePtr& feature : layer) {
    Footprint f;
    std::string problem;
    std::string repaired;  // what the repair did, reported when the feature is kept
    if (feature->IsFieldSetAndNotNull(fields.id)) {
      f.id = is_integer(fields.id_type) ? std::to_string(feature->GetFieldAsInteger64(fields.id))
                                        : feature->GetFieldAsString(fields.id);
    }
    if (f.id.empty()) {
      problem = "no id";
    } else {
      problem = read_geometry(feature->GetGeometryRef(), swap_xy, have_geos, f, repaired);
      // Only usable features claim their id, so a bad one does not shadow a good one.
      if (problem.empty() && !seen.insert(f.id).second)
        problem = "duplicate id (the first usable feature with it is kept)";
    }
    if (!problem.empty()) {
      std::string m = "footprint ";
      m += f.id.empty() ? "with FID " + std::to_string(feature->GetFID()) : f.id;
      m += ": skipped: " + problem;
      diags.warning(file, 0, std::move(m));
      set.skipped.push_back({f.id, problem});
      continue;
    }
    if (!repaired.empty()) diags.warning(file, 0, "footprint " + f.id + ": " + repaired);
    if (fields.height >= 0 && feature->IsFieldSetAndNotNull(fields.height))
      f.height = feature->GetFieldAsDouble(fields.height);
    if (fields.kind >= 0 && feature->IsFieldSetAndNotNull(fields.kind))
      f.facade_kind = feature->GetFieldAsString(fields.kind);
    set.footprints.push_back(std::move(f));
  }
}

// Errors for the footprints that cannot be written: an empty or repeated id, no polygon,
// a ring too short or not finite.
void check_writable(const FootprintSet& set, const std::string& file, Diagnostics& diags) {
  std::unordered_set<std::string_view> ids;
  for (const Footprint& f : set.footprints) {
    std::string problem = f.id.empty() ? "has an empty id" : write_problem(f);
    const bool fresh = ids.insert(f.id).second;
    if (problem.empty() && !fresh) problem = "is there twice (ids are unique)";
    if (!problem.empty()) {
      diags.error(file, 0, "footprint '" + f.id + "' " + problem + "; nothing was written");
    }
  }
}

// `crs` as an OGR spatial reference in `srs`; an error for a CRS GDAL cannot write.
void import_crs(const Crs& crs, const std::string& file, OGRSpatialReference& srs,
                Diagnostics& diags) {
  OGRErr err = OGRERR_NONE;
  switch (crs.kind) {
    case Crs::Kind::Epsg:
      err = srs.importFromEPSG(crs.epsg);
      break;
    case Crs::Kind::Wkt:
      err = srs.importFromWkt(crs.wkt.c_str());
      break;
    case Crs::Kind::Enu:
      diags.error(file, 0,
                  "footprints in an ENU frame (" + to_string(crs) +
                      ") are not supported yet: give them in an EPSG or WKT CRS; nothing was "
                      "written");
      break;
  }
  if (err != OGRERR_NONE) {
    diags.error(file, 0,
                "GDAL/PROJ do not know the CRS '" + to_string(crs).substr(0, 80) +
                    "'; nothing was written");
  }
  // Our x is easting / longitude, whatever order the CRS's definition gives its axes.
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
}

// Footprint f as a feature's id, height and facade_kind (null when unknown) and its
// geometry: a MultiPolygon when the layer's are (`multi`), else its one polygon.
void fill_feature(OGRFeature& feature, const Footprint& f, bool multi) {
  feature.SetField(0, f.id.c_str());
  if (std::isnan(f.height)) {
    feature.SetFieldNull(1);
  } else {
    feature.SetField(1, f.height);
  }
  if (f.facade_kind.empty()) {
    feature.SetFieldNull(2);
  } else {
    feature.SetField(2, f.facade_kind.c_str());
  }
  if (multi) {
    OGRMultiPolygon mp;
    for (const FootprintPolygon& p : f.polygons) {
      OGRPolygon polygon = ogr_polygon(p);
      mp.addGeometry(&polygon);
    }
    feature.SetGeometry(&mp);
  } else {
    OGRPolygon polygon = ogr_polygon(f.polygons.front());
    feature.SetGeometry(&polygon);
  }
}

}  // namespace

Result<FootprintSet> read_footprints(const fs::path& path, const FootprintReadOptions& options) {
  register_gdal();
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    return make_error<FootprintSet>(
        file, 0, "not found (expected building footprints: GeoPackage, GeoJSON, Shapefile, ...)");
  }
  detail::GdalErrors errors;
  GDALDatasetUniquePtr ds(GDALDataset::Open(file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!ds) {
    std::string m = "cannot open as GIS vector data (GeoPackage, GeoJSON, Shapefile, ...): ";
    m += errors.last("no GDAL driver recognises it");
    return make_error<FootprintSet>(file, 0, std::move(m));
  }
  std::string problem;
  OGRLayer* layer = find_layer(*ds, options.layer, problem);
  if (!layer) return make_error<FootprintSet>(file, 0, std::move(problem));
  const std::string layer_name = layer->GetName();
  const OGRFeatureDefn& defn = *layer->GetLayerDefn();
  // An empty layer (GeoJSON's has no fields at all) is an empty set, not a missing field.
  if (layer->GetFeatureCount(TRUE) == 0) {
    FootprintSet empty;
    if (const OGRSpatialReference* srs = layer->GetSpatialRef()) empty.crs = crs_of(*srs);
    return make_result(std::move(empty), {});
  }
  FootprintFields fields;
  problem = find_id_field(defn, options.id_field, layer_name, fields);
  if (!problem.empty()) return make_error<FootprintSet>(file, 0, std::move(problem));
  Diagnostics diags;
  fields.height = find_height_field(defn, layer_name, file, diags);
  fields.kind = defn.GetFieldIndex("facade_kind");

  FootprintSet set;
  bool swap_xy = false;
  if (const OGRSpatialReference* srs = layer->GetSpatialRef()) {
    set.crs = crs_of(*srs);
    swap_xy = northing_first(*srs);
  }
  const bool have_geos = OGRGeometryFactory::haveGEOS();
  if (!have_geos) {
    diags.warning(file, 0,
                  "this GDAL is built without GEOS: footprints are not checked for validity "
                  "(self-intersections, holes outside their shell) and are used as they are");
  }
  read_features(*layer, fields, swap_xy, have_geos, file, set, diags);
  if (errors.any()) {
    diags.error(file, 0, "reading layer '" + layer_name + "' failed: " + errors.last({}));
  }
  return make_result(std::move(set), std::move(diags));
}

Diagnostics write_footprints(const fs::path& gpkg, const FootprintSet& set,
                             const std::string& layer_name) {
  register_gdal();
  const std::string file = gpkg.string();
  Diagnostics diags;
  check_writable(set, file, diags);
  const bool multi = std::any_of(set.footprints.begin(), set.footprints.end(),
                                 [](const Footprint& f) { return f.polygons.size() > 1; });
  detail::GdalErrors errors;  // before the CRS's import, whose failures count too
  OGRSpatialReference srs;
  if (set.crs) import_crs(*set.crs, file, srs, diags);
  if (diags.has_errors()) return diags;

  // The GeoPackage records the time of writing; a fixed one makes the bytes reproducible.
  const ThreadConfigOption fixed_date("OGR_CURRENT_DATE", "1970-01-01T00:00:00.000Z");
  const fs::path part = file + ".part";
  std::error_code ec;
  fs::remove(part, ec);
  auto fail = [&](const std::string& what) {
    std::string m = what;
    m += ": ";
    m += errors.last("GDAL gave no reason");
    m += "; nothing was left behind";
    diags.error(file, 0, std::move(m));
    fs::remove(part, ec);
    return diags;
  };
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GPKG");
  if (!driver) return fail("this GDAL has no GeoPackage (GPKG) driver");
  {
    GDALDatasetUniquePtr ds(driver->Create(part.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    if (!ds) return fail("cannot create the GeoPackage (is the folder there and writable?)");
    OGRLayer* layer = ds->CreateLayer(layer_name.c_str(), set.crs ? &srs : nullptr,
                                      multi ? wkbMultiPolygon : wkbPolygon, nullptr);
    if (!layer) return fail("cannot create layer '" + layer_name + "'");
    OGRFieldDefn id_field("id", OFTString), height_field("height", OFTReal),
        kind_field("facade_kind", OFTString);
    if (layer->CreateField(&id_field) != OGRERR_NONE ||
        layer->CreateField(&height_field) != OGRERR_NONE ||
        layer->CreateField(&kind_field) != OGRERR_NONE)
      return fail("cannot create the fields of layer '" + layer_name + "'");
    // One transaction: SQLite otherwise syncs to disk per feature.
    if (ds->StartTransaction() != OGRERR_NONE) return fail("cannot start a transaction");
    for (const Footprint& f : set.footprints) {
      OGRFeature feature(layer->GetLayerDefn());
      fill_feature(feature, f, multi);
      if (layer->CreateFeature(&feature) != OGRERR_NONE)
        return fail("cannot write footprint '" + f.id + "'");
    }
    if (ds->CommitTransaction() != OGRERR_NONE) return fail("cannot commit the GeoPackage");
  }  // closing the data set finishes the file (spatial index, metadata)
  if (errors.any()) return fail("writing the GeoPackage failed");
  diags.append(move_into_place(part, gpkg));
  return diags;
}

}  // namespace semanticmesh::io
