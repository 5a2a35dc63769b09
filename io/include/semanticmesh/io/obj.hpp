#pragma once
// Wavefront OBJ + MTL, the format of photogrammetric tile sets.
// Reads v, vt, vn, f (negative indices; polygons triangulated), g, o, usemtl, mtllib and
// the frame comments "# SRS: <crs>" / "# SRSOrigin: x,y,z"; other statements are warned
// about once and skipped. Errors name the file and line. Writes what it reads: a round
// trip keeps positions bit-exact (shortest round-trip formatting), texture coordinates,
// normals, groups and materials.
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <filesystem>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io {

struct ObjReadOptions {
  bool load_materials = true;  // read the mtllib files and check their textures exist
  size_t max_errors = 20;      // errors listed one by one; the rest are counted
  // A file whose last line has no line end may have been cut short. false: that line, if
  // it does not parse, is an error. true (a tile of a district, where what is there is
  // worth having): the file is read up to the cut, and a warning with Lost::Geometry says
  // the rest is missing. A last line that parses is kept either way, with a warning that
  // loses nothing (many exporters omit the final newline).
  bool read_cut_short = false;
};

Result<MeshSoup> read_obj(const std::filesystem::path& path, const ObjReadOptions& options = {});

// Parses OBJ text already in memory. `display_name` names it in diagnostics and
// `base_dir` is where mtllib files are looked for.
Result<MeshSoup> parse_obj(std::string_view text, const std::string& display_name,
                           const std::filesystem::path& base_dir,
                           const ObjReadOptions& options = {});

// The extent of an OBJ's `v` lines (min and max of x, y, z), without building the mesh:
// one pass over the mapped file, other statements skipped unread, so a tile's box is
// known before it is read. Coordinates as written (relative to the file's frame origin);
// unreferenced vertices count too, as in bounds(MeshSoup). Errors (the value is then
// absent): the file cannot be read, a `v` line read_obj would reject (the first one,
// with its line), no `v` line at all.
Result<Bounds> scan_obj_bounds(const std::filesystem::path& obj);

struct ObjWriteOptions {
  bool write_mtl = true;  // write <stem>.mtl beside the .obj when there are materials
  std::string comment;    // extra header comment line (e.g. the program that wrote it)
};

// Writes path (and its .mtl) through a temporary file renamed at the end, so a failed
// write never leaves a file that looks complete. Texture paths are written relative to
// the output folder.
Diagnostics write_obj(const MeshSoup& soup, const std::filesystem::path& path,
                      const ObjWriteOptions& options = {});

}  // namespace semanticmesh::io
