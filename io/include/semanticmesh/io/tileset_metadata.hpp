#pragma once
// ContextCapture tile set metadata (metadata.xml beside the tile set's Data folder): the
// CRS the tiles' coordinates are in and the origin subtracted from them. Written as
// ContextCapture writes it:
//   <?xml version="1.0" encoding="utf-8"?>
//   <ModelMetadata version="1">
//   	<SRS>EPSG:32650</SRS>
//   	<SRSOrigin>512000,3456000,0</SRSOrigin>
//   	<Texture>
//   		<ColorSource>Visible</ColorSource>
//   	</Texture>
//   </ModelMetadata>
// SRS is EPSG:<code>, ENU:<lat>,<lon> or WKT (XML-escaped). SRSOrigin is optional on
// read (absent: 0,0,0) and always written. Other elements are ignored on read.
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <filesystem>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/frame.hpp"

namespace semanticmesh::io {

// Errors (file and line): missing file, no <ModelMetadata>, an element or comment that is
// never closed, no <SRS>, an SRS parse_crs rejects or PROJ does not know, an SRSOrigin
// without three numbers.
Result<LocalFrame> read_tileset_metadata(const std::filesystem::path& metadata_xml);
// The same for the file's text already in memory; `display_name` names it in diagnostics.
Result<LocalFrame> parse_tileset_metadata(std::string_view text, const std::string& display_name);

// All or nothing: written to "<path>.part" and renamed when complete.
Diagnostics write_tileset_metadata(const std::filesystem::path& metadata_xml,
                                   const LocalFrame& frame);

}  // namespace semanticmesh::io
