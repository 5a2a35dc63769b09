#pragma once
// The project's placement format: a GeoJSON FeatureCollection of Points, one feature per
// component placement (core/placement.hpp), so GIS tools can show and edit them.
//
//   {"type":"FeatureCollection",
//    "crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32650"}},
//    "features":[
//   {"type":"Feature","geometry":{"type":"Point","coordinates":[x,y,z]},
//    "properties":{"id":"w1","building":"b7","component":"window","normal":[0,-1,0],
//                  "up":[0,0,1],"width":1.2,"height":1.5,"depth":0.2,
//                  "expect":"fuse","reason":"..."}},
//   ...
//   ]}
//
// crs: absent = unknown (PlacementSet::crs stays empty). Its name may be
//   "urn:ogc:def:crs:EPSG::<code>" (written for EPSG; a version between the colons is
//   accepted), "EPSG:<code>", "ENU:<lat>,<lon>" (written for ENU) or WKT (written for WKT).
// properties: id (string, unique, required), building (string, optional), component
//   (string, required), normal and up (3 numbers, not zero-length; kept as written, not
//   normalised), width and height (numbers, metres, required), depth (number, optional),
//   expect ("fuse" or "reject", optional), reason (string, optional). null counts as
//   absent for the optional ones; other properties are ignored. Sizes are only checked to
//   be finite: whether they make sense is the pipeline's call (synthetic sets hold
//   deliberately bad placements).
//
// Written one feature per line, keys in the order above, optional keys only when set,
// numbers shortest round-trip: read -> write -> read is bit-exact and the same set always
// gives the same bytes.
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <filesystem>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/placement.hpp"

namespace semanticmesh::io {

// File-level problems are errors and give no value: missing file, JSON syntax error
// (with its line), not a FeatureCollection, no "features" array, an unusable crs.
// A bad feature (missing or wrong-typed property, non-finite number, 2D coordinates,
// zero-length normal or up, unknown expect, duplicate id) does not fail the file: it is
// left out with a warning "placement <id>: skipped: <why>" (or "placement features[<i>]:
// ..." when it has no id) and listed in PlacementSet::unread, so one bad detection does
// not lose a whole façade and a report can still account for it. NaN and Infinity (not
// JSON, but Python writes them) count as non-finite numbers, with one warning.
Result<PlacementSet> read_placements(const std::filesystem::path& path);
// The same for the file's text already in memory; `display_name` names it in diagnostics.
Result<PlacementSet> parse_placements(std::string_view text, const std::string& display_name);

// The file's text. Strings that are not valid UTF-8 get U+FFFD for the bad bytes.
std::string format_placements(const PlacementSet& set);

// The same text in pieces, for writers that stream districts too large to hold:
// format_placements(set) == header, then each feature preceded by "\n" (the first) or
// ",\n" (the others), then footer(set.placements.empty()).
std::string format_placements_header(const std::optional<Crs>& crs);
std::string format_placement_feature(const Placement& p);  // one line, no separator
std::string format_placements_footer(bool empty);

// Refuses (errors, nothing written) what read_placements would skip: empty or duplicate
// ids, empty component, non-finite numbers, zero-length vectors, unknown expect.
// All or nothing: written to "<path>.part" and renamed when complete.
Diagnostics write_placements(const std::filesystem::path& path, const PlacementSet& set);

}  // namespace semanticmesh::io
