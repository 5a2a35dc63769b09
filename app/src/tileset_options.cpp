#include "tileset_options.hpp"

namespace semanticmesh::app {

void add_tileset_options(CLI::App& cmd, pipeline::TilesetArgs& a) {
  cmd.add_option("--tiles", a.tiles,
                 "tile set, its format found by itself: a ContextCapture folder (metadata.xml, "
                 "Data/Tile_*/ with OBJ or OSGB tiles), a 3D Tiles tileset.json or its folder, "
                 "or one mesh file (.obj, .ply, .off, .osgb, .glb, .b3dm) with --srs and --origin")
      ->required();
  cmd.add_option("--srs", a.srs,
                 "the CRS to work in (EPSG:n, ENU:lat,lon or WKT): a single mesh's (required); "
                 "for 3D Tiles the projected CRS its ECEF tiles are brought into (default: "
                 "the UTM zone of its centre)");
  cmd.add_option("--origin", a.origin,
                 "X,Y,Z subtracted from coordinates in that CRS: a single mesh's SRSOrigin "
                 "(default 0,0,0); for 3D Tiles default its centre in whole metres");
  cmd.add_option("--lod", a.lod,
                 "level of detail n: OBJ tiles' _L<n>_ children instead of the root OBJ, OSGB "
                 "tiles' _L<n>_ level instead of the finest");
  cmd.add_option("--geometric-error", a.geometric_error,
                 "3D Tiles: read the tiles where refinement stops at this geometric error "
                 "(metres) instead of the finest");
  cmd.add_option("--geoid", a.geoid,
                 "what the tile set's heights are above when its CRS does not say (a compound "
                 "CRS such as EPSG:7415 does, and PROJ converts them): egm96, egm2008, "
                 "EPSG:<vertical CRS> or a geoid grid file (GTX/GeoTIFF); default: heights "
                 "above the WGS84 ellipsoid");
}

}  // namespace semanticmesh::app
